#include "geom/point_cloud.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nanoflann.hpp>
#include <utility>

#include "geom/geom_error.h"
#include "geom/parallel.h"

namespace tg::geom {

namespace {

// nanoflann's dataset interface over the flat positions.
struct CloudAdaptor {
  const double* data;
  size_t count;
  size_t kdtree_get_point_count() const { return count; }
  double kdtree_get_pt(size_t i, size_t dim) const { return data[3 * i + dim]; }
  template <class Box>
  bool kdtree_get_bbox(Box&) const { return false; }  // let the tree compute it
};

using Metric = nanoflann::L2_Simple_Adaptor<double, CloudAdaptor, double, uint32_t>;
using Tree = nanoflann::KDTreeSingleIndexAdaptor<Metric, CloudAdaptor, 3, uint32_t>;

struct Item {
  double d2;
  uint32_t index;
};
inline bool before(double d2, uint32_t i, const Item& b) { return d2 < b.d2 || (d2 == b.d2 && i < b.index); }
inline bool itemLess(const Item& a, const Item& b) { return before(a.d2, a.index, b); }

// The bound handed to nanoflann for a current worst squared distance w. nanoflann visits
// a point only if its distance is < the bound (strict) and prunes a subtree whose lower
// bound exceeds it; both are computed in floating point. Widening w by a relative 1e-12
// (far above the few ulps of rounding in nanoflann's incremental bounds, which only add
// non-negative squared terms) and the smallest denormal (for w == 0) makes every point
// that ties with w by (distance, index) reach addPoint, which compares exactly. So the
// result is the exact lexicographic k smallest, as brute force computes them.
inline double widened(double w) {
  return w + w * 1e-12 + std::numeric_limits<double>::denorm_min();
}

// nanoflann result set keeping the k smallest (d2, index) pairs, sorted.
class KnnCollector {
 public:
  using DistanceType = double;
  using IndexType = uint32_t;
  KnnCollector(size_t k, Item* out) : k_(k), items_(out) {}
  size_t size() const { return count_; }
  bool full() const { return count_ == k_; }
  double worstDist() const {
    return count_ < k_ ? std::numeric_limits<double>::max() : widened(items_[k_ - 1].d2);
  }
  bool addPoint(double d2, uint32_t index) {
    if (count_ == k_ && !before(d2, index, items_[k_ - 1])) return true;
    size_t i = count_ < k_ ? count_++ : k_ - 1;
    while (i > 0 && before(d2, index, items_[i - 1])) {
      items_[i] = items_[i - 1];
      --i;
    }
    items_[i] = Item{d2, index};
    return true;
  }

 private:
  size_t k_;
  size_t count_ = 0;
  Item* items_;
};

// nanoflann result set collecting every point with d2 <= r2.
class RadiusCollector {
 public:
  using DistanceType = double;
  using IndexType = uint32_t;
  RadiusCollector(double r2, std::vector<Item>& out) : r2_(r2), bound_(widened(r2)), items_(out) {}
  size_t size() const { return items_.size(); }
  bool full() const { return true; }
  double worstDist() const { return bound_; }
  bool addPoint(double d2, uint32_t index) {
    if (d2 <= r2_) items_.push_back(Item{d2, index});
    return true;
  }

 private:
  double r2_, bound_;
  std::vector<Item>& items_;
};

void checkQuery(const Point3& q) {
  if (!isFinite(q)) fail(ErrorKind::Value, "query point must have finite coordinates");
}

}  // namespace

struct PointCloud::KdIndex {
  CloudAdaptor adaptor;
  Tree tree;
  KdIndex(const double* data, size_t count)
      : adaptor{data, count}, tree(3, adaptor, nanoflann::KDTreeSingleIndexAdaptorParams(16)) {}

  // The min(k, count) nearest to q into out[0 .. returned).
  size_t knn(const double* q, size_t k, Item* out) const {
    KnnCollector c(k, out);
    tree.findNeighbors(c, q, nanoflann::SearchParams());
    return c.size();
  }
};

// ---------------------------------------------------------------- construction

PointCloud::PointCloud() = default;

PointCloud::PointCloud(std::vector<double> positions) {
  validate(positions);
  positions_ = std::move(positions);
}

PointCloud::PointCloud(const PointCloud& other) : positions_(other.positions_), props_(other.props_) {}

PointCloud::PointCloud(PointCloud&& other) noexcept
    : positions_(std::move(other.positions_)), props_(std::move(other.props_)) {
  other.edited();
}

PointCloud& PointCloud::operator=(const PointCloud& other) {
  if (this != &other) {
    positions_ = other.positions_;
    props_ = other.props_;
    edited();
  }
  return *this;
}

PointCloud& PointCloud::operator=(PointCloud&& other) noexcept {
  if (this != &other) {
    positions_ = std::move(other.positions_);
    props_ = std::move(other.props_);
    edited();
    other.edited();
  }
  return *this;
}

PointCloud::~PointCloud() = default;

void PointCloud::validate(const std::vector<double>& positions) const {
  if (positions.size() % 3 != 0)
    fail(ErrorKind::Value, "point positions must have 3 columns (got " + std::to_string(positions.size()) +
                               " values, not a multiple of 3)");
  for (size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i]))
      fail(ErrorKind::Value, "point " + std::to_string(i / 3) + " has a coordinate that is not finite");
}

void PointCloud::edited() {
  tree_.reset();
  treeReady_.store(false, std::memory_order_release);
}

// ---------------------------------------------------------------- points

int64_t PointCloud::addPoint(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    fail(ErrorKind::Value, "point coordinates must be finite");
  positions_.insert(positions_.end(), {x, y, z});
  props_.appendElement();
  edited();
  return size() - 1;
}

void PointCloud::reserve(int64_t n) {
  if (n < 0) fail(ErrorKind::Value, "cannot reserve a negative number of points");
  positions_.reserve(static_cast<size_t>(n) * 3);
  props_.reserve(n);
}

void PointCloud::setPositions(std::vector<double> positions) {
  validate(positions);
  positions_ = std::move(positions);
  std::vector<std::string> stale;
  for (const auto& [name, p] : props_.all())
    if (p.values.size() != static_cast<size_t>(p.width) * static_cast<size_t>(size())) stale.push_back(name);
  for (const auto& name : stale) props_.remove(name);
  edited();
}

void PointCloud::setPoint(int64_t i, const Point3& p) {
  if (i < 0 || i >= size()) failIndex("point", i, size(), "point cloud");
  if (!isFinite(p)) fail(ErrorKind::Value, "point coordinates must be finite");
  std::copy(p.begin(), p.end(), positions_.begin() + 3 * i);
  edited();
}

Point3 PointCloud::point(int64_t i) const {
  if (i < 0 || i >= size()) failIndex("point", i, size(), "point cloud");
  const double* p = positions_.data() + 3 * i;
  return {p[0], p[1], p[2]};
}

Box3 PointCloud::bounds() const {
  if (empty()) fail(ErrorKind::Value, "an empty point cloud has no bounds");
  Box3 b{point(0), point(0)};
  for (int64_t i = 1; i < size(); ++i)
    for (int d = 0; d < 3; ++d) {
      const double v = positions_[3 * i + d];
      b.min[d] = std::min(b.min[d], v);
      b.max[d] = std::max(b.max[d], v);
    }
  return b;
}

void PointCloud::setProperty(const std::string& name, int width, std::vector<double> values) {
  props_.set(name, width, std::move(values), size());
}

// ---------------------------------------------------------------- queries

const PointCloud::KdIndex& PointCloud::index() const {
  if (!treeReady_.load(std::memory_order_acquire)) {
    std::lock_guard<std::mutex> lock(treeMutex_);
    if (!tree_) {
      if (positions_.size() / 3 > std::numeric_limits<uint32_t>::max())
        fail(ErrorKind::Value, "point cloud too large for the kD-tree (more than 2^32 - 1 points)");
      tree_ = std::make_unique<KdIndex>(positions_.data(), positions_.size() / 3);
    }
    treeReady_.store(true, std::memory_order_release);
  }
  return *tree_;
}

Neighbors PointCloud::knn(const Point3& q, int64_t k) const {
  if (k < 1) fail(ErrorKind::Value, "knn needs k >= 1 (got " + std::to_string(k) + ")");
  checkQuery(q);
  Neighbors out;
  if (empty()) return out;
  const size_t kk = static_cast<size_t>(std::min<int64_t>(k, size()));
  std::vector<Item> items(kk);
  const size_t found = index().knn(q.data(), kk, items.data());
  out.indices.resize(found);
  out.distances.resize(found);
  for (size_t i = 0; i < found; ++i) {
    out.indices[i] = items[i].index;
    out.distances[i] = std::sqrt(items[i].d2);
  }
  return out;
}

Neighbors PointCloud::radiusSearch(const Point3& q, double r) const {
  if (!(r >= 0) || !std::isfinite(r))
    fail(ErrorKind::Value, "search radius must be finite and >= 0 (got " + std::to_string(r) + ")");
  checkQuery(q);
  Neighbors out;
  if (empty()) return out;
  std::vector<Item> items;
  RadiusCollector c(r * r, items);
  index().tree.findNeighbors(c, q.data(), nanoflann::SearchParams());
  std::sort(items.begin(), items.end(), itemLess);
  out.indices.resize(items.size());
  out.distances.resize(items.size());
  for (size_t i = 0; i < items.size(); ++i) {
    out.indices[i] = items[i].index;
    out.distances[i] = std::sqrt(items[i].d2);
  }
  return out;
}

NeighborTable PointCloud::knnAll(int64_t k, bool includeSelf, int threads) const {
  const int64_t available = includeSelf ? size() : size() - 1;
  if (k < 1 || k > available)
    fail(ErrorKind::Value, "knnAll needs 1 <= k <= " + std::to_string(std::max<int64_t>(available, 0)) + " (got k = " +
                               std::to_string(k) + " for " + std::to_string(size()) + " points" +
                               (includeSelf ? "" : ", self excluded") + ")");
  NeighborTable t;
  t.rows = size();
  t.k = k;
  t.indices.resize(static_cast<size_t>(t.rows * k));
  t.distances.resize(static_cast<size_t>(t.rows * k));
  const KdIndex& tree = index();
  const size_t query = static_cast<size_t>(includeSelf ? k : k + 1);
  // Queries in the tree's leaf order (nanoflann's permutation of the points): consecutive
  // queries then visit the same nodes and points, which stay in cache. Each row's answer
  // does not depend on the order.
  const auto& leafOrder = tree.tree.vAcc;
  parallelFor(t.rows, threads, [&](int64_t begin, int64_t end) {
    std::vector<Item> items(query);
    for (int64_t j = begin; j < end; ++j) {
      const int64_t i = static_cast<int64_t>(leafOrder[static_cast<size_t>(j)]);
      const size_t found = tree.knn(positions_.data() + 3 * i, query, items.data());
      int64_t* rowI = t.indices.data() + i * k;
      double* rowD = t.distances.data() + i * k;
      int64_t col = 0;
      for (size_t j = 0; j < found && col < k; ++j) {
        if (!includeSelf && items[j].index == static_cast<uint32_t>(i)) continue;
        rowI[col] = items[j].index;
        rowD[col] = std::sqrt(items[j].d2);
        ++col;
      }
    }
  });
  return t;
}

}  // namespace tg::geom
