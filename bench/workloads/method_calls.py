# method_calls: n = 1e6 method calls on a class instance, s += p.add(i). Plain Python.
import sys
import time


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
    # warm-up (untimed): the kernel runs for at least warm_ms (argument 2, default 250 ms) and
    # at least once, so that tiered JITs reach their steady state first (as in the .tg and .lua)
    warm_s = (float(sys.argv[2]) if len(sys.argv) > 2 else 250.0) / 1e3
    w0 = time.perf_counter()
    r = kernel(p, n)
    while time.perf_counter() - w0 < warm_s:
        r = kernel(p, n)
    # timed: argument 3 runs (default 1), each printed; the runner takes their median
    runs = int(sys.argv[3]) if len(sys.argv) > 3 else 1
    for _ in range(runs):
        t0 = time.perf_counter()
        r = kernel(p, n)
        t1 = time.perf_counter()
        print(f"time_ms={(t1 - t0) * 1e3:.3f}")
    print(f"result={r}")


main()
