# string_build: a string of n = 1e6 parts ("x" each): parts in a list, then "".join.
# Plain Python.
import sys

import harness  # the timing protocol (harness.py)


def kernel(n):
    parts = []
    for i in range(n):
        parts.append("x")
    return "".join(parts)


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    s = harness.run(lambda: kernel(n))
    print(f"result={len(s)}")


main()
