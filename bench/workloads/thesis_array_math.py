# thesis_array_math: the ch6_array_math listing with NumPy (array workload):
# N = 5e6, s = sin(x); y = s ** 2.0 + x * 2.0 + 1.0. Checksum: y[N // 2].
import sys

import numpy as np

import harness  # the timing protocol (harness.py)


def kernel(x):
    s = np.sin(x)
    y = (s ** 2.0) + (x * 2.0) + 1.0
    return y


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5_000_000
    dx = 1e-6
    x = np.linspace(0.0, (n - 1) * dx, n)
    y = harness.run(lambda: kernel(x))
    print(f"result={float(y[n // 2])!r}")


main()
