# string_build: a string of n = 1e6 parts ("x" each): parts in a list, then "".join.
# Plain Python.
import sys
import time


def kernel(n):
    parts = []
    for i in range(n):
        parts.append("x")
    return "".join(parts)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    w = kernel(n)  # warm-up (untimed)
    t0 = time.perf_counter()
    s = kernel(n)
    t1 = time.perf_counter()
    print(f"result={len(s)}")
    print(f"time_ms={(t1 - t0) * 1e3:.3f}")


main()
