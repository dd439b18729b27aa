// A point cloud: positions (3 doubles per point) plus named per-point properties, with
// nearest-neighbour queries on a kD-tree (nanoflann) that is built on the first query and
// dropped by every edit.
//
// Threads: the const members (queries included) may be called from several threads at
// once; the tree is built once under a mutex. Edits (non-const members) need exclusive
// access, as for a standard container.
//
// Neighbour order: every query result is sorted by squared Euclidean distance
// (dx*dx + dy*dy + dz*dz, summed in that order), ties by point index, and the k nearest
// are the first k of that order, exactly what a brute-force sort gives. Distances are
// returned as Euclidean distances (sqrt of the squared ones).
#pragma once
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "geom/point3.h"
#include "geom/property_table.h"

namespace tg::geom {

// The result of one query: indices and distances, nearest first.
struct Neighbors {
  std::vector<int64_t> indices;
  std::vector<double> distances;
};

// The result of knnAll: row i holds point i's k neighbours, nearest first ([N, k] each).
struct NeighborTable {
  int64_t rows = 0;
  int64_t k = 0;
  std::vector<int64_t> indices;
  std::vector<double> distances;
};

class PointCloud {
 public:
  PointCloud();
  // positions: x0 y0 z0 x1 y1 z1 ... (Value error unless a multiple of 3 and all finite).
  explicit PointCloud(std::vector<double> positions);
  PointCloud(const PointCloud& other);
  PointCloud(PointCloud&& other) noexcept;
  PointCloud& operator=(const PointCloud& other);
  PointCloud& operator=(PointCloud&& other) noexcept;
  ~PointCloud();

  // ---- points
  int64_t size() const { return static_cast<int64_t>(positions_.size() / 3); }
  bool empty() const { return positions_.empty(); }
  // Appends a point (Value error if a coordinate is not finite); every property grows by
  // one element of zeros. Returns the new point's index.
  int64_t addPoint(double x, double y, double z);
  int64_t addPoint(const Point3& p) { return addPoint(p[0], p[1], p[2]); }
  void reserve(int64_t n);
  // Replaces all positions (validated as in the constructor). Properties whose length no
  // longer matches are removed.
  void setPositions(std::vector<double> positions);
  void setPoint(int64_t i, const Point3& p);  // Bounds error for a bad index
  Point3 point(int64_t i) const;              // Bounds error for a bad index
  const std::vector<double>& positions() const { return positions_; }
  // For zero-copy array views ([size(), 3], row-major). Invalidated by any edit.
  const double* positionsData() const { return positions_.data(); }
  // Smallest box holding every point (Value error for an empty cloud).
  Box3 bounds() const;

  // ---- per-point properties (any width >= 1; values.size() == width * size())
  void setProperty(const std::string& name, int width, std::vector<double> values);
  bool hasProperty(const std::string& name) const { return props_.has(name); }
  const Property& property(const std::string& name) const { return props_.get(name); }
  bool removeProperty(const std::string& name) { return props_.remove(name); }
  std::vector<std::string> propertyNames() const { return props_.names(); }  // sorted
  const PropertyTable& properties() const { return props_; }

  // ---- queries (kD-tree built lazily; Value error for a non-finite query point)
  // The min(k, size()) nearest points (k >= 1, else Value error).
  Neighbors knn(const Point3& q, int64_t k) const;
  // Every point within distance r (inclusive: squared distance <= r*r), nearest first.
  // Value error for r < 0 or not finite.
  Neighbors radiusSearch(const Point3& q, double r) const;
  // The k nearest neighbours of every point, as [size(), k] tables. includeSelf = false
  // leaves out the query point's own index (not other points at distance 0, which are
  // genuine neighbours); includeSelf = true keeps it, so with distinct points column 0 is
  // the point itself. Value error unless 1 <= k <= size() (size() - 1 without self).
  // Rows are computed on up to `threads` threads; the result does not depend on it.
  NeighborTable knnAll(int64_t k, bool includeSelf = false, int threads = 1) const;

  struct KdIndex;  // (point_cloud.cpp)

 private:
  const KdIndex& index() const;
  void edited();  // drops the tree
  void validate(const std::vector<double>& positions) const;

  std::vector<double> positions_;
  PropertyTable props_{"point cloud", "point"};
  mutable std::mutex treeMutex_;
  mutable std::unique_ptr<KdIndex> tree_;
  mutable std::atomic<bool> treeReady_{false};
};

}  // namespace tg::geom
