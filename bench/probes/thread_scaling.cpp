// thread_scaling: what two threads of plain arithmetic gain on this machine, the ceiling for
// parfor's speed-up (no VM, no shared data):
//   g++ -O2 -pthread thread_scaling.cpp -o /tmp/thread_scaling && /tmp/thread_scaling
// Measured 2026-12-14 (2-core EPYC VM, idle): 1.58-1.80x, not 2x: the two vCPUs share more
// than the guest shows (lscpu reports one thread per core).
#include <chrono>
#include <cstdio>
#include <thread>

namespace {

double work(long n, unsigned long seed) {  // an LCG and a sum: registers only
  double s = 0;
  unsigned long x = seed;
  for (long i = 0; i < n; ++i) {
    x = x * 6364136223846793005ul + 1442695040888963407ul;
    s += static_cast<double>((x >> 33) % 1000) * 0.5;
  }
  return s;
}

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

int main() {
  const long n = 200000000;
  for (int rep = 0; rep < 3; ++rep) {
    auto t0 = std::chrono::steady_clock::now();
    volatile double one = work(n, 1);
    const double ms1 = msSince(t0);
    t0 = std::chrono::steady_clock::now();
    double half = 0;
    std::thread other([&] { half = work(n / 2, 1); });
    volatile double mine = work(n / 2, 2);
    other.join();
    const double ms2 = msSince(t0);
    std::printf("1 thread %.0f ms, 2 threads %.0f ms: speed-up %.2fx\n", ms1, ms2, ms1 / ms2);
    (void)one;
    (void)mine;
  }
  return 0;
}
