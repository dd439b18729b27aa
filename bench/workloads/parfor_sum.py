# parfor_sum: a[i] = f(i) = (i % 1000) * 0.5 over n = 1e7 elements, then the sum, with
# NumPy (array workload; NumPy runs it on one core).
import sys

import numpy as np

import harness  # the timing protocol (harness.py)


def kernel(a, n):
    np.multiply(np.arange(n) % 1000, 0.5, out=a)
    return a.sum()


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000_000
    a = np.zeros(n)
    r = harness.run(lambda: kernel(a, n))
    print(f"result={float(r)!r}")


main()
