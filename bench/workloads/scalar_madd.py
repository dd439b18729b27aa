# scalar_madd: a scalar loop of n = 5e6 double multiply-adds over two lists,
# acc = acc + a[i] * b[i]. Plain Python (scalar workload).
import sys

import harness  # the timing protocol (harness.py)


def kernel(a, b, n):
    acc = 0.0
    for i in range(n):
        acc = acc + a[i] * b[i]
    return acc


def main():
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 5_000_000
    a = [(i % 7) * 0.5 for i in range(n)]
    b = [(i % 5) * 0.25 for i in range(n)]
    r = harness.run(lambda: kernel(a, b, n))
    print(f"result={r!r}")


main()
