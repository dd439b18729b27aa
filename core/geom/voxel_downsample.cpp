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

// Point indices sorted by (key, index).
std::vector<int64_t> sortedByKey(const std::vector<VoxelKey>& keys) {
  std::vector<int64_t> order(keys.size());
  std::iota(order.begin(), order.end(), int64_t{0});
  std::stable_sort(order.begin(), order.end(), [&](int64_t a, int64_t b) { return keys[a] < keys[b]; });
  return order;
}

// Mean over order[begin, end) of `width`-wide rows of values, appended to out.
void appendMean(const double* values, int width, const std::vector<int64_t>& order, size_t begin, size_t end,
                std::vector<double>& out) {
  for (int c = 0; c < width; ++c) {
    double sum = 0;
    for (size_t j = begin; j < end; ++j) sum += values[order[j] * width + c];
    out.push_back(sum / static_cast<double>(end - begin));
  }
}

}  // namespace

PointCloud voxelDownsample(const PointCloud& cloud, double size) {
  if (!(size > 0) || !std::isfinite(size))
    fail(ErrorKind::Value, "voxel size must be finite and > 0 (got " + formatNumber(size) + ")");
  if (cloud.empty()) return PointCloud();
  const std::vector<VoxelKey> keys = voxelKeys(cloud, size);
  const std::vector<int64_t> order = sortedByKey(keys);
  // Voxel runs [starts[v], starts[v + 1]) in order.
  std::vector<size_t> starts{0};
  for (size_t j = 1; j < order.size(); ++j)
    if (keys[order[j]] != keys[order[j - 1]]) starts.push_back(j);
  starts.push_back(order.size());

  std::vector<double> positions;
  positions.reserve(3 * (starts.size() - 1));
  for (size_t v = 0; v + 1 < starts.size(); ++v)
    appendMean(cloud.positionsData(), 3, order, starts[v], starts[v + 1], positions);
  PointCloud out(std::move(positions));
  for (const auto& [name, prop] : cloud.properties().all()) {
    std::vector<double> values;
    values.reserve(static_cast<size_t>(prop.width) * (starts.size() - 1));
    for (size_t v = 0; v + 1 < starts.size(); ++v)
      appendMean(prop.values.data(), prop.width, order, starts[v], starts[v + 1], values);
    out.setProperty(name, prop.width, std::move(values));
  }
  return out;
}

}  // namespace tg::geom
