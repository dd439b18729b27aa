# int_loop: nested integer loop summing n = 1e7 values (1000 x n/1000), s += i * j.
# Plain Python.
import sys
import time


def kernel(outer, inner):
    s = 0
    for i in range(outer):
        for j in range(inner):
            s = s + i * j
    return s


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000_000
    outer = 1000
    inner = n // outer
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = kernel(outer, inner)
    while time.perf_counter() - w0 < warm_s:
        r = kernel(outer, inner)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        t0 = time.perf_counter()
        r = kernel(outer, inner)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={r}")


main()
