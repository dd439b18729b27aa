# Probe: plain concatenation s = s + "x" for n parts (python3 string_concat.py N).
# Inside a function CPython resizes the string in place when nothing else refers to it.
import sys
import time


def build(n):
    s = ""
    for i in range(n):
        s = s + "x"
    return s


n = int(sys.argv[1]) if len(sys.argv) > 1 else 10000
t0 = time.perf_counter()
s = build(n)
print(f"result={len(s)}")
print(f"time_ms={(time.perf_counter() - t0) * 1e3:.3f}")
