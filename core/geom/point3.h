// A point (or vector) of three doubles and an axis-aligned box: the small value types the
// point-cloud and curve-network kernels pass around. Plain aggregates, no behaviour beyond
// a few inline helpers.
#pragma once
#include <array>
#include <cmath>

namespace tg::geom {

using Point3 = std::array<double, 3>;

// Axis-aligned box; min[i] <= max[i] for a box of at least one point.
struct Box3 {
  Point3 min{0, 0, 0};
  Point3 max{0, 0, 0};
};

inline Point3 sub(const Point3& a, const Point3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
inline double dot(const Point3& a, const Point3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
// Squared Euclidean distance, summed x, y, z in that order (the kD-tree sums the same way,
// so a distance computed here and one computed by a query are the same double).
inline double distance2(const Point3& a, const Point3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return dx * dx + dy * dy + dz * dz;
}
inline double distance(const Point3& a, const Point3& b) { return std::sqrt(distance2(a, b)); }
inline bool isFinite(const Point3& p) {
  return std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]);
}

}  // namespace tg::geom
