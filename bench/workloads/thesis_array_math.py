# thesis_array_math: the ch6_array_math listing with NumPy (array workload):
# N = 5e6, s = sin(x); y = s ** 2.0 + x * 2.0 + 1.0. Checksum: y[N // 2].
import sys
import time

import numpy as np


def kernel(x):
    s = np.sin(x)
    y = (s ** 2.0) + (x * 2.0) + 1.0
    return y


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5_000_000
    dx = 1e-6
    x = np.linspace(0.0, (n - 1) * dx, n)
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    w = kernel(x)
    while time.perf_counter() - w0 < warm_s:
        w = kernel(x)
    del w
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        y = None  # frees the last run's array before the clock starts
        t0 = time.perf_counter()
        y = kernel(x)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={float(y[n // 2])!r}")


main()
