// knn_wasm: how far wasm can get to native on a kD-tree walk, with nothing of tgLang in
// between: the same source (nanoflann, k = 16 nearest of every point, queries in the
// tree's leaf order, as PointCloud::knnAll does) built by the same LLVM for both targets:
//   clang++-14 -O3 -DNDEBUG knn_wasm.cpp -o /tmp/knn_native && /tmp/knn_native 1000000
//   em++ -O3 -DNDEBUG -I../../build/wasm/sysdeps -sALLOW_MEMORY_GROWTH=1 -sENVIRONMENT=node \
//     -sWASM_ASYNC_COMPILATION=0 knn_wasm.cpp -o /tmp/knn_wasm.js && node /tmp/knn_wasm.js 1000000
// (and with g++ -O3, the compiler of the native build). Each prints the median of 3 timed
// all-points queries after one untimed, and a checksum that must agree.
// Measured 2026-12-18 (2-core EPYC, load 2.6, Node 20): clang 1390 ms, g++ 1163 ms, wasm
// 1555-1576 ms: the walk itself runs at 1.13x of clang and 1.35x of g++ natively.
#include <nanoflann.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <vector>

struct Cloud {
  std::vector<double> xyz;
  size_t kdtree_get_point_count() const { return xyz.size() / 3; }
  double kdtree_get_pt(size_t i, size_t d) const { return xyz[3 * i + d]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }
};
using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud, double, uint32_t>,
                                                 Cloud, 3, uint32_t>;

int main(int argc, char** argv) {
  const size_t n = argc > 1 ? std::strtoull(argv[1], nullptr, 10) : 1000000;
  const size_t k = 16;
  Cloud c;
  c.xyz.resize(3 * n);
  uint64_t s = 0x9E3779B97F4A7C15ull;  // a surface-like cloud: points near a unit sphere
  auto next = [&] { s ^= s << 13; s ^= s >> 7; s ^= s << 17; return (s >> 11) * 0x1.0p-53; };
  for (size_t i = 0; i < n; ++i) {
    const double z = 2 * next() - 1, t = 2 * M_PI * next(), r = std::sqrt(1 - z * z), e = 1 + 0.01 * next();
    c.xyz[3 * i] = e * r * std::cos(t);
    c.xyz[3 * i + 1] = e * r * std::sin(t);
    c.xyz[3 * i + 2] = e * z;
  }
  Tree tree(3, c, nanoflann::KDTreeSingleIndexAdaptorParams(16));
  std::vector<uint32_t> idx(k);
  std::vector<double> d2(k);
  std::vector<double> times;
  uint64_t checksum = 0;
  for (int rep = 0; rep < 4; ++rep) {
    const auto t0 = std::chrono::steady_clock::now();
    checksum = 0;
    for (size_t j = 0; j < n; ++j) {
      const size_t q = tree.vAcc[j];  // leaf order
      nanoflann::KNNResultSet<double, uint32_t> rs(k);
      rs.init(idx.data(), d2.data());
      tree.findNeighbors(rs, &c.xyz[3 * q], nanoflann::SearchParams());
      checksum = checksum * 31 + idx[k - 1];
    }
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    if (rep > 0) times.push_back(ms);
  }
  std::sort(times.begin(), times.end());
  std::printf("knn k=%zu over %zu points: %.0f ms (median of 3; min %.0f) checksum %llu\n", k, n, times[1], times[0],
              static_cast<unsigned long long>(checksum));
}
