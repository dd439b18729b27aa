# table_insert: n = 1e6 inserts with int keys 0..n-1 into a fresh dict. Plain Python.
import sys

import harness  # the timing protocol (harness.py)


def kernel(n):
    t = {}
    for i in range(n):
        t[i] = i
    return t


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    t = harness.run(lambda: kernel(n))
    print(f"result={len(t) + t[n - 1]}")


main()
