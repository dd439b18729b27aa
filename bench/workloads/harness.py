"""The timing protocol of every Python workload (bench/README.md, "How programs are timed"):
argv[2] ms of untimed warm-up (at least one run), then argv[3] timed runs, each printed as
time_ms=."""
import sys
import time


def run(kernel):
    """Runs kernel() as above and returns the last run's result."""
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = kernel()
    while time.perf_counter() - w0 < warm_s:
        r = kernel()
    for _ in range(int(sys.argv[3]) if len(sys.argv) > 3 else 1):
        r = None  # frees the last run's result before the clock starts
        t0 = time.perf_counter()
        r = kernel()
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    return r
