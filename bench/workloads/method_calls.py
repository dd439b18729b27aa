# method_calls: n = 1e6 method calls on a class instance, s += p.add(i). Plain Python.
import sys

import harness  # the timing protocol (harness.py)


class P:
    def __init__(self, x):
        self.x = x

    def add(self, k):
        return self.x + k

def kernel(p, n):
    s = 0
    for i in range(n):
        s = s + p.add(i)
    return s


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 1_000_000
    p = P(3)
    r = harness.run(lambda: kernel(p, n))
    print(f"result={r}")


main()
