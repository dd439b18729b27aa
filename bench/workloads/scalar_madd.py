# scalar_madd: a scalar loop of n = 5e6 double multiply-adds over two lists,
# acc = acc + a[i] * b[i]. Plain Python (scalar workload).
import sys
import time


def kernel(a, b, n):
    acc = 0.0
    for i in range(n):
        acc = acc + a[i] * b[i]
    return acc


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5_000_000
    a = [(i % 7) * 0.5 for i in range(n)]
    b = [(i % 5) * 0.25 for i in range(n)]
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = kernel(a, b, n)
    while time.perf_counter() - w0 < warm_s:
        r = kernel(a, b, n)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        t0 = time.perf_counter()
        r = kernel(a, b, n)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={r!r}")


main()
