#include "util/trig.h"
#include "geom/point_generators.h"

#include <algorithm>
#include <cmath>

#include "geom/geom_error.h"
#include "geom/random.h"

namespace tg::geom {

PointCloud generateSphere(int64_t n, double radius, const Point3& center, uint64_t seed) {
  if (n < 0) fail(ErrorKind::Value, "point count must be >= 0 (got " + std::to_string(n) + ")");
  if (!(radius > 0) || !std::isfinite(radius))
    fail(ErrorKind::Value, "sphere radius must be finite and > 0 (got " + std::to_string(radius) + ")");
  if (!isFinite(center)) fail(ErrorKind::Value, "sphere center must be finite");
  const double pi = 3.14159265358979323846;
  const double golden = pi * (3.0 - std::sqrt(5.0));
  const double offset = seed == 0 ? 0.0 : 2 * pi * Rng(seed).uniform01();
  std::vector<double> positions(static_cast<size_t>(3 * n));
  for (int64_t i = 0; i < n; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(n);
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = static_cast<double>(i) * golden + offset;
    positions[3 * i] = center[0] + radius * r * trig::cos(phi);
    positions[3 * i + 1] = center[1] + radius * r * trig::sin(phi);
    positions[3 * i + 2] = center[2] + radius * z;
  }
  return PointCloud(std::move(positions));
}

}  // namespace tg::geom
