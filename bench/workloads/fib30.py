# fib30: recursive fib(n), n = 30 by default (argument 1 overrides). Plain Python.
import sys
import time


def fib(n):
    if n < 2:
        return n
    return fib(n - 1) + fib(n - 2)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    r = fib(n)  # warm-up (untimed)
    t0 = time.perf_counter()
    r = fib(n)
    t1 = time.perf_counter()
    print(f"result={r}")
    print(f"time_ms={(t1 - t0) * 1e3:.3f}")


main()
