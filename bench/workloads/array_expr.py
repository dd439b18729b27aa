# array_expr: (a * b).sum() over n = 5e6 float64 elements with NumPy (array workload).
import sys

import numpy as np

import harness  # the timing protocol (harness.py)


def kernel(a, b):
    return (a * b).sum()


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5_000_000
    i = np.arange(n)
    a = (i % 7) * 0.5
    b = (i % 5) * 0.25
    r = harness.run(lambda: kernel(a, b))
    print(f"result={float(r)!r}")


main()
