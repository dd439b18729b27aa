# fib30: recursive fib(n), n = 30 by default (argument 1 overrides). Plain Python.
import sys
import time


def fib(n):
    if n < 2:
        return n
    return fib(n - 1) + fib(n - 2)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = fib(n)
    while time.perf_counter() - w0 < warm_s:
        r = fib(n)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        t0 = time.perf_counter()
        r = fib(n)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={r}")


main()
