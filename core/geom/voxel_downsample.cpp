#include "geom/voxel_downsample.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>

#include "geom/geom_error.h"

namespace tg::geom {

namespace {

using VoxelKey = std::array<int64_t, 3>;

std::vector<VoxelKey> voxelKeys(const PointCloud& cloud, double size) {
  const Point3 origin = cloud.bounds().min;
  const double limit = 9007199254740992.0;  // 2^53
  std::vector<VoxelKey> keys(static_cast<size_t>(cloud.size()));
  const double* p = cloud.positionsData();
  for (int64_t i = 0; i < cloud.size(); ++i)
    for (int d = 0; d < 3; ++d) {
      const double k = std::floor((p[3 * i + d] - origin[d]) / size);
      if (!(k < limit))
        fail(ErrorKind::Value, "voxel size " + formatNumber(size) + " is too small for the cloud's extent");
      keys[i][d] = static_cast<int64_t>(k);
    }
  return keys;
}

// The voxels in key order, each with its points in index order: voxelOf[i] is point i's
// voxel, in order of first appearance, then renumbered by key. An open-addressing table
// over the keys (the points' voxels are found in one pass) instead of sorting the points.
struct Voxels {
  std::vector<int64_t> voxelOf;  // per point
  size_t count = 0;
};

Voxels groupByVoxel(const std::vector<VoxelKey>& keys) {
  Voxels g;
  g.voxelOf.resize(keys.size());
  size_t cap = 16;
  while (cap < 2 * keys.size()) cap *= 2;
  std::vector<int64_t> slot(cap, -1);  // -> voxel id (first appearance)
  std::vector<size_t> first;           // per voxel: its first point
  for (size_t i = 0; i < keys.size(); ++i) {
    const VoxelKey& k = keys[i];
    uint64_t h = static_cast<uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull ^ static_cast<uint64_t>(k[1]) * 0xC2B2AE3D27D4EB4Full ^
                 static_cast<uint64_t>(k[2]) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    size_t at = static_cast<size_t>(h) & (cap - 1);
    while (slot[at] >= 0 && keys[first[static_cast<size_t>(slot[at])]] != k) at = (at + 1) & (cap - 1);
    if (slot[at] < 0) {
      slot[at] = static_cast<int64_t>(first.size());
      first.push_back(i);
    }
    g.voxelOf[i] = slot[at];
  }
  // renumber by key, so the output is ordered by voxel index whatever the input order
  std::vector<int64_t> byKey(first.size());
  std::iota(byKey.begin(), byKey.end(), int64_t{0});
  std::sort(byKey.begin(), byKey.end(), [&](int64_t a, int64_t b) { return keys[first[static_cast<size_t>(a)]] < keys[first[static_cast<size_t>(b)]]; });
  std::vector<int64_t> rank(first.size());
  for (size_t r = 0; r < byKey.size(); ++r) rank[static_cast<size_t>(byKey[r])] = static_cast<int64_t>(r);
  for (int64_t& v : g.voxelOf) v = rank[static_cast<size_t>(v)];
  g.count = first.size();
  return g;
}

// Per voxel, the mean of `width`-wide rows of values, summed in point order.
std::vector<double> voxelMeans(const double* values, int width, const Voxels& g) {
  std::vector<double> sum(g.count * static_cast<size_t>(width), 0.0);
  std::vector<int64_t> n(g.count, 0);
  for (size_t i = 0; i < g.voxelOf.size(); ++i) {
    const size_t v = static_cast<size_t>(g.voxelOf[i]);
    for (int c = 0; c < width; ++c) sum[v * static_cast<size_t>(width) + static_cast<size_t>(c)] += values[i * static_cast<size_t>(width) + static_cast<size_t>(c)];
    ++n[v];
  }
  for (size_t v = 0; v < g.count; ++v)
    for (int c = 0; c < width; ++c) sum[v * static_cast<size_t>(width) + static_cast<size_t>(c)] /= static_cast<double>(n[v]);
  return sum;
}

}  // namespace

PointCloud voxelDownsample(const PointCloud& cloud, double size) {
  if (!(size > 0) || !std::isfinite(size))
    fail(ErrorKind::Value, "voxel size must be finite and > 0 (got " + formatNumber(size) + ")");
  if (cloud.empty()) return PointCloud();
  const Voxels g = groupByVoxel(voxelKeys(cloud, size));
  PointCloud out(voxelMeans(cloud.positionsData(), 3, g));
  for (const auto& [name, prop] : cloud.properties().all())
    out.setProperty(name, prop.width, voxelMeans(prop.values.data(), prop.width, g));
  return out;
}

}  // namespace tg::geom
