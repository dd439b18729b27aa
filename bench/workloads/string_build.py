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
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    w = kernel(n)
    while time.perf_counter() - w0 < warm_s:
        w = kernel(n)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        s = None  # frees the last run's string before the clock starts
        t0 = time.perf_counter()
        s = kernel(n)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={len(s)}")


main()
