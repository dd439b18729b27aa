# array_expr: (a * b).sum() over n = 5e6 float64 elements with NumPy (array workload).
import sys
import time

import numpy as np


def kernel(a, b):
    return (a * b).sum()


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5_000_000
    i = np.arange(n)
    a = (i % 7) * 0.5
    b = (i % 5) * 0.25
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = kernel(a, b)
    while time.perf_counter() - w0 < warm_s:
        r = kernel(a, b)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        t0 = time.perf_counter()
        r = kernel(a, b)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={float(r)!r}")


main()
