# int_loop: nested integer loop summing n = 1e7 values (1000 x n/1000), s += i * j.
# Plain Python.
import sys

import harness  # the timing protocol (harness.py)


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
    r = harness.run(lambda: kernel(outer, inner))
    print(f"result={r}")


main()
