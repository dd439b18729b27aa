# fib30: recursive fib(n), n = 30 by default (argument 1 overrides). Plain Python.
import sys

import harness  # the timing protocol (harness.py)


def fib(n):
    if n < 2:
        return n
    return fib(n - 1) + fib(n - 2)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    r = harness.run(lambda: fib(n))
    print(f"result={r}")


main()
