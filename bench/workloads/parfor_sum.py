# parfor_sum: a[i] = f(i) = (i % 1000) * 0.5 over n = 1e7 elements, then the sum, with
# NumPy (array workload; NumPy runs it on one core).
import sys
import time

import numpy as np


def kernel(a, n):
    np.multiply(np.arange(n) % 1000, 0.5, out=a)
    return a.sum()


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 10_000_000
    a = np.zeros(n)
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = kernel(a, n)
    while time.perf_counter() - w0 < warm_s:
        r = kernel(a, n)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        t0 = time.perf_counter()
        r = kernel(a, n)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={float(r)!r}")


main()
