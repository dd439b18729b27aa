#include "geom/surface_sampling.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "geom/geom_error.h"
#include "geom/point3.h"
#include "geom/random.h"

namespace tg::geom {

namespace {

// The triangle soup, validated, with running area sums.
class AreaSampler {
 public:
  AreaSampler(const std::vector<double>& positions, const std::vector<int64_t>& triangles)
      : pos_(positions), tri_(triangles) {
    validate();
    cumulative_.reserve(tri_.size() / 3);
    double sum = 0;
    for (size_t f = 0; f < tri_.size() / 3; ++f) {
      const double a = area(static_cast<int64_t>(f));
      if (a > 0) lastPositive_ = static_cast<int64_t>(f);
      sum += a;
      cumulative_.push_back(sum);
    }
    if (!(sum > 0)) fail(ErrorKind::Value, "cannot sample a surface of zero area");
    if (!std::isfinite(sum)) fail(ErrorKind::Value, "surface area is not finite");
  }

  double totalArea() const { return cumulative_.back(); }

  // Three draws: triangle, then the point on it.
  void sample(Rng& rng, Point3& p, int64_t& face) const {
    const double target = rng.uniform01() * totalArea();
    auto it = std::upper_bound(cumulative_.begin(), cumulative_.end(), target);
    face = it == cumulative_.end() ? lastPositive_ : static_cast<int64_t>(it - cumulative_.begin());
    const double s = std::sqrt(rng.uniform01());
    const double u2 = rng.uniform01();
    const double wa = 1 - s, wb = s * (1 - u2), wc = s * u2;
    const Point3 a = vertex(tri_[3 * face]), b = vertex(tri_[3 * face + 1]), c = vertex(tri_[3 * face + 2]);
    for (int d = 0; d < 3; ++d) p[d] = wa * a[d] + wb * b[d] + wc * c[d];
  }

 private:
  Point3 vertex(int64_t v) const { return {pos_[3 * v], pos_[3 * v + 1], pos_[3 * v + 2]}; }

  double area(int64_t f) const {
    const Point3 a = vertex(tri_[3 * f]);
    const Point3 u = sub(vertex(tri_[3 * f + 1]), a), v = sub(vertex(tri_[3 * f + 2]), a);
    const Point3 n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    return 0.5 * std::sqrt(dot(n, n));
  }

  void validate() const {
    if (pos_.size() % 3 != 0)
      fail(ErrorKind::Value, "positions must be [V, 3] (got " + std::to_string(pos_.size()) + " values)");
    if (tri_.size() % 3 != 0)
      fail(ErrorKind::Value, "triangles must be [F, 3] (got " + std::to_string(tri_.size()) + " values)");
    if (tri_.empty()) fail(ErrorKind::Value, "cannot sample a surface without triangles");
    for (double v : pos_)
      if (!std::isfinite(v)) fail(ErrorKind::Value, "vertex positions must be finite");
    const auto V = static_cast<int64_t>(pos_.size() / 3);
    for (int64_t id : tri_)
      if (id < 0 || id >= V) failIndex("vertex", id, V, "triangle soup");
  }

  const std::vector<double>& pos_;
  const std::vector<int64_t>& tri_;
  std::vector<double> cumulative_;
  int64_t lastPositive_ = 0;
};

// Hash grid of kept points, cell size r.
class DiskGrid {
 public:
  explicit DiskGrid(double r) : r_(r), r2_(r * r) {}

  bool isFree(const Point3& p, const std::vector<double>& kept) const {
    const Key c = cell(p);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          auto it = cells_.find(Key{c[0] + dx, c[1] + dy, c[2] + dz});
          if (it == cells_.end()) continue;
          for (int64_t i : it->second)
            if (distance2(p, Point3{kept[3 * i], kept[3 * i + 1], kept[3 * i + 2]}) < r2_) return false;
        }
    return true;
  }
  void add(const Point3& p, int64_t i) { cells_[cell(p)].push_back(i); }

 private:
  using Key = std::array<int64_t, 3>;
  struct KeyHash {
    size_t operator()(const Key& k) const {
      uint64_t h = static_cast<uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull;
      h ^= static_cast<uint64_t>(k[1]) * 0xC2B2AE3D27D4EB4Full + (h << 6) + (h >> 2);
      h ^= static_cast<uint64_t>(k[2]) * 0x165667B19E3779F9ull + (h << 6) + (h >> 2);
      return static_cast<size_t>(h);
    }
  };
  Key cell(const Point3& p) const {
    return {static_cast<int64_t>(std::floor(p[0] / r_)), static_cast<int64_t>(std::floor(p[1] / r_)),
            static_cast<int64_t>(std::floor(p[2] / r_))};
  }
  double r_, r2_;
  std::unordered_map<Key, std::vector<int64_t>, KeyHash> cells_;  // only looked up, never iterated
};

}  // namespace

SurfaceSamples sampleSurface(const std::vector<double>& positions, const std::vector<int64_t>& triangles,
                             int64_t count, uint64_t seed) {
  if (count < 0) fail(ErrorKind::Value, "sample count must be >= 0 (got " + std::to_string(count) + ")");
  const AreaSampler sampler(positions, triangles);
  Rng rng(seed);
  SurfaceSamples out;
  out.positions.resize(static_cast<size_t>(3 * count));
  out.faces.resize(static_cast<size_t>(count));
  for (int64_t i = 0; i < count; ++i) {
    Point3 p;
    sampler.sample(rng, p, out.faces[i]);
    std::copy(p.begin(), p.end(), out.positions.begin() + 3 * i);
  }
  return out;
}

SurfaceSamples poissonDiskSample(const std::vector<double>& positions, const std::vector<int64_t>& triangles,
                                 double radius, uint64_t seed) {
  if (!(radius > 0) || !std::isfinite(radius))
    fail(ErrorKind::Value, "Poisson-disk radius must be finite and > 0 (got " + formatNumber(radius) + ")");
  const AreaSampler sampler(positions, triangles);
  const double packing = std::ceil(sampler.totalArea() / (std::sqrt(3.0) / 2 * radius * radius));
  const double budget = 30 * packing;
  if (!(budget <= 67108864.0))
    fail(ErrorKind::Value, "Poisson-disk radius " + formatNumber(radius) +
                               " is too small for the surface area (more than 2^26 candidates)");
  Rng rng(seed);
  DiskGrid grid(radius);
  SurfaceSamples out;
  for (int64_t c = 0; c < static_cast<int64_t>(budget); ++c) {
    Point3 p;
    int64_t face;
    sampler.sample(rng, p, face);
    if (!grid.isFree(p, out.positions)) continue;
    grid.add(p, static_cast<int64_t>(out.faces.size()));
    out.positions.insert(out.positions.end(), p.begin(), p.end());
    out.faces.push_back(face);
  }
  return out;
}

}  // namespace tg::geom
