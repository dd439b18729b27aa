#include "geom/cell_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <unordered_set>

#include "geom/geom_error.h"

namespace tg::geom {

namespace {

const char* const kSideNames[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};

int bitsPerAxis(int dim) { return 58 / dim; }

// s^k by multiplication (pow may differ in the last bit between libms; this does not)
double powInt(double s, int k) {
  double r = 1;
  for (int i = 0; i < k; ++i) r *= s;
  return r;
}

}  // namespace

// Per cell, its faces: interior ones as (neighbour, A / (d V)), boundary ones as
// (side, A / V, d) so that boundary conditions can change without a rebuild.
struct CellGrid::Stencil {
  std::vector<int64_t> offset;  // cells + 1
  std::vector<int64_t> neighbor;
  std::vector<double> weight;
  std::vector<int64_t> boundaryOffset;  // cells + 1
  std::vector<int> boundarySide;
  std::vector<double> boundaryAreaOverVolume;
  std::vector<double> boundaryDistance;
};

CellGrid::CellGrid(int dim) : dim_(dim) {
  if (dim < 1 || dim > 3) fail(ErrorKind::Value, "a cell grid has 1, 2 or 3 dimensions, not " + std::to_string(dim));
}
CellGrid::CellGrid(const CellGrid& other) = default;
CellGrid& CellGrid::operator=(const CellGrid& other) = default;
CellGrid::CellGrid(CellGrid&& other) noexcept
    : dim_(other.dim_), origin_(other.origin_), h_(other.h_), n_(other.n_), cells_(std::move(other.cells_)),
      baseLeaf_(std::move(other.baseLeaf_)), nodes_(std::move(other.nodes_)), bc_(other.bc_) {}
CellGrid& CellGrid::operator=(CellGrid&& other) noexcept {
  dim_ = other.dim_;
  origin_ = other.origin_;
  h_ = other.h_;
  n_ = other.n_;
  cells_ = std::move(other.cells_);
  baseLeaf_ = std::move(other.baseLeaf_);
  nodes_ = std::move(other.nodes_);
  bc_ = other.bc_;
  std::lock_guard<std::mutex> lock(cache_.mutex);
  cache_.stencil.reset();
  return *this;
}
CellGrid::~CellGrid() = default;

void CellGrid::initializeUniform(const Point3& origin, const Point3& lengths, double h, int64_t maxCells) {
  if (!(std::isfinite(h) && h >= std::numeric_limits<double>::min()))
    fail(ErrorKind::Value, "the cell size h must be finite and positive (and not subnormal), got " + formatNumber(h));
  std::array<int64_t, 3> n{1, 1, 1};
  double cells = 1;
  for (int a = 0; a < dim_; ++a) {
    if (!std::isfinite(origin[static_cast<size_t>(a)]))
      fail(ErrorKind::Value, "the origin must be finite, got " + formatNumber(origin[static_cast<size_t>(a)]));
    const double L = lengths[static_cast<size_t>(a)];
    if (!(std::isfinite(L) && L > 0)) fail(ErrorKind::Value, "the length must be finite and positive, got " + formatNumber(L));
    const double m = L / h;
    const double r = std::round(m);
    const double count = std::max(1.0, std::fabs(m - r) <= 1e-9 * std::max(1.0, m) ? r : std::ceil(m));
    if (count > static_cast<double>(int64_t{1} << (bitsPerAxis(dim_) - 1)))
      fail(ErrorKind::Value, "length / h = " + formatNumber(m) + " cells along an axis is more than a grid addresses");
    n[static_cast<size_t>(a)] = static_cast<int64_t>(count);
    cells *= count;
  }
  if (cells > static_cast<double>(maxCells))
    fail(ErrorKind::Memory, "out of memory: " + formatNumber(cells) + " cells would pass the heap limit");
  Point3 o{0, 0, 0};
  for (int a = 0; a < dim_; ++a) {
    o[static_cast<size_t>(a)] = origin[static_cast<size_t>(a)];
    if (!std::isfinite(o[static_cast<size_t>(a)] + static_cast<double>(n[static_cast<size_t>(a)]) * h))
      fail(ErrorKind::Value, "the grid would reach past the largest double (origin + length is not finite)");
  }
  // built aside, so a failed allocation leaves the grid as it was
  std::vector<int64_t> baseLeaf;
  std::vector<Cell> cellList;
  try {
    const auto total = static_cast<size_t>(n[0] * n[1] * n[2]);
    baseLeaf.resize(total);
    cellList.resize(total);
  } catch (const std::bad_alloc&) {
    fail(ErrorKind::Memory, "out of memory: " + formatNumber(cells) + " cells do not fit in memory");
  }
  for (int64_t k = 0, id = 0; k < n[2]; ++k)
    for (int64_t j = 0; j < n[1]; ++j)
      for (int64_t i = 0; i < n[0]; ++i, ++id) {
        baseLeaf[static_cast<size_t>(id)] = id;
        cellList[static_cast<size_t>(id)] = Cell{0, {i, j, k}};
      }
  origin_ = o;
  h_ = h;
  n_ = n;
  nodes_.clear();
  baseLeaf_ = std::move(baseLeaf);
  cells_ = std::move(cellList);
  std::lock_guard<std::mutex> lock(cache_.mutex);
  cache_.stencil.reset();
}

Box3 CellGrid::bounds() const {
  Box3 b;
  for (int a = 0; a < dim_; ++a) {
    b.min[static_cast<size_t>(a)] = origin_[static_cast<size_t>(a)];
    b.max[static_cast<size_t>(a)] = origin_[static_cast<size_t>(a)] + static_cast<double>(n_[static_cast<size_t>(a)]) * h_;
  }
  return b;
}

// ---------------------------------------------------------------- tree lookups

int64_t CellGrid::NodeTable::get(uint64_t key) const {
  if (keys_.empty()) return -2;
  const size_t mask = keys_.size() - 1;
  for (size_t i = home(key);; i = (i + 1) & mask) {
    if (keys_[i] == key) return values_[i];
    if (keys_[i] == kEmpty) return -2;
  }
}

void CellGrid::NodeTable::set(uint64_t key, int64_t value) {
  if (2 * (count_ + 1) > keys_.size()) grow();  // at most half full
  const size_t mask = keys_.size() - 1;
  for (size_t i = home(key);; i = (i + 1) & mask) {
    if (keys_[i] == key) {
      values_[i] = value;
      return;
    }
    if (keys_[i] == kEmpty) {
      keys_[i] = key;
      values_[i] = value;
      ++count_;
      return;
    }
  }
}

void CellGrid::NodeTable::erase(uint64_t key) {
  if (keys_.empty()) return;
  const size_t mask = keys_.size() - 1;
  size_t i = home(key);
  while (keys_[i] != key) {
    if (keys_[i] == kEmpty) return;
    i = (i + 1) & mask;
  }
  // backward-shift deletion: move later entries of the run into the hole when their home
  // does not lie (cyclically) between the hole and them
  for (size_t j = (i + 1) & mask;; j = (j + 1) & mask) {
    if (keys_[j] == kEmpty) break;
    const size_t h = home(keys_[j]);
    const bool stays = i <= j ? (h > i && h <= j) : (h > i || h <= j);
    if (stays) continue;
    keys_[i] = keys_[j];
    values_[i] = values_[j];
    i = j;
  }
  keys_[i] = kEmpty;
  --count_;
}

void CellGrid::NodeTable::clear() {
  keys_.clear();
  values_.clear();
  count_ = 0;
  shift_ = 64;
}

void CellGrid::NodeTable::reserve(size_t entries) {
  while (2 * entries > keys_.size()) grow();
}

void CellGrid::NodeTable::grow() {
  const size_t size = keys_.empty() ? 64 : 2 * keys_.size();
  std::vector<uint64_t> keys(size, kEmpty);  // (allocated before anything changes)
  std::vector<int64_t> values(size, 0);
  keys.swap(keys_);
  values.swap(values_);
  shift_ = 64;
  for (size_t s = size; s > 1; s >>= 1) --shift_;
  count_ = 0;
  for (size_t k = 0; k < keys.size(); ++k)
    if (keys[k] != kEmpty) set(keys[k], values[k]);
}

uint64_t CellGrid::key(int level, const std::array<int64_t, 3>& c) const {
  const int bits = bitsPerAxis(dim_);
  uint64_t k = static_cast<uint64_t>(level);
  for (int a = 0; a < dim_; ++a) k = (k << bits) | static_cast<uint64_t>(c[static_cast<size_t>(a)]);
  return k;
}

bool CellGrid::inside(int level, const std::array<int64_t, 3>& c) const {
  for (int a = 0; a < dim_; ++a) {
    const int64_t extent = n_[static_cast<size_t>(a)] << level;
    if (c[static_cast<size_t>(a)] < 0 || c[static_cast<size_t>(a)] >= extent) return false;
  }
  return true;
}

int64_t CellGrid::find(int level, const std::array<int64_t, 3>& c) const {
  if (!inside(level, c)) return -2;
  if (level == 0) return baseLeaf_[static_cast<size_t>(c[0] + n_[0] * (c[1] + n_[1] * c[2]))];
  return nodes_.get(key(level, c));
}

void CellGrid::requireCell(int64_t cell, const char* what) const {
  (void)what;
  if (cell < 0 || cell >= cellCount()) failIndex("cell", cell, cellCount(), "grid");
}

int CellGrid::level(int64_t cell) const {
  requireCell(cell, "the grid");
  return cells_[static_cast<size_t>(cell)].level;
}

double CellGrid::size(int64_t cell) const { return std::ldexp(h_, -level(cell)); }

Point3 CellGrid::center(int64_t cell) const {
  requireCell(cell, "the grid");
  const Cell& c = cells_[static_cast<size_t>(cell)];
  const double s = std::ldexp(h_, -c.level);
  Point3 p{0, 0, 0};
  for (int a = 0; a < dim_; ++a)
    p[static_cast<size_t>(a)] = origin_[static_cast<size_t>(a)] + (static_cast<double>(c.c[static_cast<size_t>(a)]) + 0.5) * s;
  return p;
}

int64_t CellGrid::locate(const Point3& p) const {
  if (cells_.empty()) return -1;
  std::array<int64_t, 3> c{0, 0, 0};
  std::array<double, 3> f{0, 0, 0};  // position in base cells
  for (int a = 0; a < dim_; ++a) {
    const auto s = static_cast<size_t>(a);
    f[s] = (p[s] - origin_[s]) / h_;
    if (!(f[s] >= 0 && f[s] <= static_cast<double>(n_[s]))) return -1;  // also nan
    c[s] = std::min(static_cast<int64_t>(std::floor(f[s])), n_[s] - 1);
  }
  for (int level = 0;; ++level) {
    const int64_t id = find(level, c);
    if (id >= 0) return id;
    if (id == -2) return -1;  // (cannot happen: refined nodes have all their children)
    // refined: the child on p's side of the node's middle, in the same base-cell units
    for (int a = 0; a < dim_; ++a) {
      const auto s = static_cast<size_t>(a);
      const double mid = std::ldexp(static_cast<double>(2 * c[s] + 1), -(level + 1));
      c[s] = 2 * c[s] + (f[s] >= mid ? 1 : 0);
    }
  }
}

void CellGrid::leavesOnFace(int level, const std::array<int64_t, 3>& c, int side, std::vector<int64_t>& out) const {
  const int64_t id = find(level, c);
  if (id >= 0) {
    out.push_back(id);
    return;
  }
  if (id == -2) return;
  const int axis = side / 2, high = side % 2;
  for (int child = 0; child < (1 << dim_); ++child) {
    if (((child >> axis) & 1) != high) continue;  // only the children on that face
    std::array<int64_t, 3> cc{0, 0, 0};
    for (int a = 0; a < dim_; ++a) cc[static_cast<size_t>(a)] = 2 * c[static_cast<size_t>(a)] + ((child >> a) & 1);
    leavesOnFace(level + 1, cc, side, out);
  }
}

void CellGrid::neighborsAcross(int64_t cell, int side, std::vector<int64_t>& out) const {
  const Cell& me = cells_[static_cast<size_t>(cell)];
  const int axis = side / 2;
  std::array<int64_t, 3> c = me.c;
  c[static_cast<size_t>(axis)] += side % 2 ? 1 : -1;
  if (!inside(me.level, c)) return;
  // the same level, or the coarser leaf containing it, or the finer leaves on its far face
  for (int level = me.level; level >= 0; --level) {
    const int64_t id = find(level, c);
    if (id >= 0) {
      out.push_back(id);
      return;
    }
    if (id == -1) {
      leavesOnFace(level, c, side ^ 1, out);  // the neighbour's face towards us
      return;
    }
    for (int a = 0; a < dim_; ++a) c[static_cast<size_t>(a)] >>= 1;
  }
}

std::vector<int64_t> CellGrid::faceNeighbors(int64_t cell) const {
  requireCell(cell, "faceNeighbors");
  std::vector<int64_t> out;
  for (int side = 0; side < 2 * dim_; ++side) neighborsAcross(cell, side, out);
  return out;
}

std::vector<int64_t> CellGrid::faceNeighbors(int64_t cell, int side) const {
  requireCell(cell, "faceNeighbors");
  if (side < 0 || side >= 2 * dim_) fail(ErrorKind::Value, "side " + std::to_string(side) + " does not exist on a " + std::to_string(dim_) + "-D grid");
  std::vector<int64_t> out;
  neighborsAcross(cell, side, out);
  return out;
}

bool CellGrid::isBoundaryCell(int64_t cell) const {
  requireCell(cell, "isBoundaryCell");
  const Cell& me = cells_[static_cast<size_t>(cell)];
  for (int a = 0; a < dim_; ++a) {
    const auto s = static_cast<size_t>(a);
    if (me.c[s] == 0 || me.c[s] == (n_[s] << me.level) - 1) return true;
  }
  return false;
}

int CellGrid::maxLevel() const {
  int m = 0;
  for (const Cell& c : cells_) m = std::max(m, c.level);
  return m;
}

std::vector<int64_t> CellGrid::cellsPerLevel() const {
  std::vector<int64_t> out(static_cast<size_t>(maxLevel() + 1), 0);
  for (const Cell& c : cells_) ++out[static_cast<size_t>(c.level)];
  return out;
}

// ---------------------------------------------------------------- adaptation

// Marks cell's node as refined and adds its children as leaves (ids fixed by renumber()).
void CellGrid::split(int64_t cell) {
  const Cell me = cells_[static_cast<size_t>(cell)];
  // every allocation first, so a split either happens whole or throws with nothing changed
  const size_t kids = size_t{1} << dim_;
  if (cells_.capacity() < cells_.size() + kids) cells_.reserve(std::max(2 * cells_.capacity(), cells_.size() + kids));
  if (firstChild_.capacity() < cells_.size() + kids) firstChild_.reserve(std::max(2 * firstChild_.capacity(), cells_.size() + kids));
  if (firstChild_.size() < cells_.size()) firstChild_.resize(cells_.size(), -1);
  nodes_.reserve(nodes_.size() + kids + 1);
  if (me.level == 0) baseLeaf_[static_cast<size_t>(me.c[0] + n_[0] * (me.c[1] + n_[1] * me.c[2]))] = -1;
  else nodes_.set(key(me.level, me.c), -1);
  firstChild_[static_cast<size_t>(cell)] = static_cast<int64_t>(cells_.size());
  for (int child = 0; child < (1 << dim_); ++child) {
    Cell cc{me.level + 1, {0, 0, 0}};
    for (int a = 0; a < dim_; ++a) cc.c[static_cast<size_t>(a)] = 2 * me.c[static_cast<size_t>(a)] + ((child >> a) & 1);
    nodes_.set(key(cc.level, cc.c), static_cast<int64_t>(cells_.size()));
    cells_.push_back(cc);
    firstChild_.push_back(-1);
  }
  cells_[static_cast<size_t>(cell)].level = -1;  // gone once renumbered
}

int64_t CellGrid::refine(const std::vector<int64_t>& cells, int64_t maxCells) {
  for (int64_t c : cells) requireCell(c, "refine");
  int cap = kMaxLevel;
  for (int a = 0; a < dim_; ++a) {
    int extentBits = 0;
    while ((int64_t{1} << extentBits) < n_[static_cast<size_t>(a)]) ++extentBits;
    cap = std::min(cap, bitsPerAxis(dim_) - 1 - extentBits);
  }
  std::vector<int64_t> work;
  for (int64_t c : cells)
    if (cells_[static_cast<size_t>(c)].level >= 0 && cells_[static_cast<size_t>(c)].level < cap) work.push_back(c);
  std::sort(work.begin(), work.end());
  work.erase(std::unique(work.begin(), work.end()), work.end());
  // The budget is checked for the listed cells before anything changes; the few more the
  // balance ripple adds (a bounded factor) the caller's heap account sees afterwards.
  if (static_cast<double>(cellCount()) + static_cast<double>(work.size()) * ((1 << dim_) - 1) > static_cast<double>(maxCells))
    fail(ErrorKind::Memory, "out of memory: refining " + std::to_string(work.size()) + " of " + std::to_string(cellCount()) +
                                " cells would pass the heap limit");
  int64_t splits = 0;
  const size_t before = cells_.size();
  firstChild_.assign(before, -1);
  std::vector<int64_t> splitOrder;
  try {
  // Split the listed cells, then (ripple) every leaf that a split left two levels coarser
  // than a neighbour.
  for (size_t w = 0; w < work.size(); ++w) {
    const int64_t c = work[w];
    if (cells_[static_cast<size_t>(c)].level < 0) continue;  // already split
    const Cell me = cells_[static_cast<size_t>(c)];
    splitOrder.push_back(c);
    split(c);
    ++splits;
    // The children (level L + 1) need every face neighbour at level L or finer: a leaf
    // across a side of the parent that is coarser than the parent must split too. (One
    // look per side of the parent, not per side of each child.)
    for (int side = 0; side < 2 * dim_; ++side) {
      std::array<int64_t, 3> nc = me.c;
      nc[static_cast<size_t>(side / 2)] += side % 2 ? 1 : -1;
      if (!inside(me.level, nc)) continue;
      for (int level = me.level; level >= 0; --level) {
        const int64_t id = find(level, nc);
        if (id >= 0) {
          if (level < me.level) work.push_back(id);
          break;
        }
        if (id == -1) break;  // refined there: the neighbours are at least as fine
        for (int a = 0; a < dim_; ++a) nc[static_cast<size_t>(a)] >>= 1;
      }
    }
  }
  } catch (const std::bad_alloc&) {
    undoSplits(splitOrder, before);
    fail(ErrorKind::Memory, "out of memory: refining past " + std::to_string(before) + " cells did not fit in memory (the grid is unchanged)");
  } catch (...) {
    undoSplits(splitOrder, before);
    throw;
  }
  if (splits) {
    size_t firstChanged = before;
    for (size_t k = 0; k < before; ++k)
      if (firstChild_[k] >= 0) {
        firstChanged = k;
        break;
      }
    renumberSplits(firstChanged, before);
  }
  firstChild_.clear();
  return splits;
}

// Puts back the cells refine() split, last first: their children leave the tree and they
// are leaves again at their ids (the ids before the refinement: nothing was renumbered).
void CellGrid::undoSplits(const std::vector<int64_t>& splitOrder, size_t oldLeaves) {
  for (auto it = splitOrder.rbegin(); it != splitOrder.rend(); ++it) {
    const int64_t c = *it;
    if (static_cast<size_t>(c) >= firstChild_.size() || firstChild_[static_cast<size_t>(c)] < 0) continue;  // its split did not happen
    const auto child = static_cast<size_t>(firstChild_[static_cast<size_t>(c)]);
    Cell& me = cells_[static_cast<size_t>(c)];
    me.level = cells_[child].level - 1;
    for (int k = 0; k < (1 << dim_) && child + static_cast<size_t>(k) < cells_.size(); ++k)
      nodes_.erase(key(cells_[child + static_cast<size_t>(k)].level, cells_[child + static_cast<size_t>(k)].c));
    if (me.level == 0) baseLeaf_[static_cast<size_t>(me.c[0] + n_[0] * (me.c[1] + n_[1] * me.c[2]))] = c;
    else nodes_.set(key(me.level, me.c), c);
  }
  cells_.resize(oldLeaves);
  firstChild_.clear();
}

void CellGrid::renumberSplits(size_t firstChanged, size_t oldLeaves) {
  // Depth first over the old leaves in id order, a split cell standing for its children in
  // Morton order (split() appends them in that order).
  std::vector<Cell> order(cells_.begin(), cells_.begin() + static_cast<std::ptrdiff_t>(firstChanged));
  order.reserve(cells_.size());
  std::vector<int64_t> stack;
  for (size_t k = firstChanged; k < oldLeaves; ++k) {
    stack.push_back(static_cast<int64_t>(k));
    while (!stack.empty()) {
      const int64_t i = stack.back();
      stack.pop_back();
      const int64_t child = firstChild_[static_cast<size_t>(i)];
      if (child < 0) {
        order.push_back(cells_[static_cast<size_t>(i)]);
        continue;
      }
      for (int64_t c = (int64_t{1} << dim_) - 1; c >= 0; --c) stack.push_back(child + c);
    }
  }
  cells_ = std::move(order);
  for (size_t id = firstChanged; id < cells_.size(); ++id) {
    const Cell& c = cells_[id];
    if (c.level == 0) baseLeaf_[static_cast<size_t>(c.c[0] + n_[0] * (c.c[1] + n_[1] * c.c[2]))] = static_cast<int64_t>(id);
    else nodes_.set(key(c.level, c.c), static_cast<int64_t>(id));
  }
  std::lock_guard<std::mutex> lock(cache_.mutex);
  cache_.stencil.reset();
}

int64_t CellGrid::coarsen(const std::vector<int64_t>& cells) {
  for (int64_t c : cells) requireCell(c, "coarsen");
  std::unordered_set<int64_t> listed(cells.begin(), cells.end());
  // Parents of listed cells, finest first; a merged parent is a new cell, so one call
  // coarsens by one level.
  std::vector<std::pair<int, std::array<int64_t, 3>>> parents;
  for (int64_t c : listed) {
    const Cell& me = cells_[static_cast<size_t>(c)];
    if (me.level == 0) continue;
    std::array<int64_t, 3> p = me.c;
    for (int a = 0; a < dim_; ++a) p[static_cast<size_t>(a)] >>= 1;
    parents.push_back({me.level - 1, p});
  }
  std::sort(parents.begin(), parents.end(), [](const auto& x, const auto& y) { return x.first != y.first ? x.first > y.first : x.second < y.second; });
  parents.erase(std::unique(parents.begin(), parents.end()), parents.end());
  int64_t merged = 0;
  std::vector<int64_t> kids, across;
  for (const auto& [level, p] : parents) {
    kids.clear();
    bool family = true;
    for (int child = 0; child < (1 << dim_) && family; ++child) {
      std::array<int64_t, 3> cc{0, 0, 0};
      for (int a = 0; a < dim_; ++a) cc[static_cast<size_t>(a)] = 2 * p[static_cast<size_t>(a)] + ((child >> a) & 1);
      const int64_t id = find(level + 1, cc);
      family = id >= 0 && listed.count(id) && cells_[static_cast<size_t>(id)].level == level + 1;
      kids.push_back(id);
    }
    if (!family) continue;
    // 2:1: no leaf across the children's outer faces may be finer than the children
    bool balanced = true;
    for (int64_t k : kids)
      for (int side = 0; side < 2 * dim_ && balanced; ++side) {
        across.clear();
        neighborsAcross(k, side, across);
        for (int64_t nb : across)
          if (cells_[static_cast<size_t>(nb)].level > level + 1) balanced = false;
      }
    if (!balanced) continue;
    for (int64_t k : kids) {
      nodes_.erase(key(level + 1, cells_[static_cast<size_t>(k)].c));
      cells_[static_cast<size_t>(k)].level = -1;
    }
    const auto parentId = static_cast<int64_t>(cells_.size());
    cells_.push_back(Cell{level, p});
    if (level == 0) baseLeaf_[static_cast<size_t>(p[0] + n_[0] * (p[1] + n_[1] * p[2]))] = parentId;
    else nodes_.set(key(level, p), parentId);
    ++merged;
  }
  if (merged) renumber();
  return merged;
}

void CellGrid::renumber() {
  std::vector<Cell> order;
  order.reserve(cells_.size());
  std::vector<std::pair<int, std::array<int64_t, 3>>> stack;
  for (int64_t k = 0; k < n_[2]; ++k)
    for (int64_t j = 0; j < n_[1]; ++j)
      for (int64_t i = 0; i < n_[0]; ++i) {
        stack.push_back({0, {i, j, k}});
        while (!stack.empty()) {
          const auto [level, c] = stack.back();
          stack.pop_back();
          const int64_t id = find(level, c);
          if (id >= 0) {
            order.push_back(Cell{level, c});
            continue;
          }
          for (int child = (1 << dim_) - 1; child >= 0; --child) {  // pushed in reverse: popped in Morton order
            std::array<int64_t, 3> cc{0, 0, 0};
            for (int a = 0; a < dim_; ++a) cc[static_cast<size_t>(a)] = 2 * c[static_cast<size_t>(a)] + ((child >> a) & 1);
            stack.push_back({level + 1, cc});
          }
        }
      }
  cells_ = std::move(order);
  for (size_t id = 0; id < cells_.size(); ++id) {
    const Cell& c = cells_[id];
    if (c.level == 0) baseLeaf_[static_cast<size_t>(c.c[0] + n_[0] * (c.c[1] + n_[1] * c.c[2]))] = static_cast<int64_t>(id);
    else nodes_.set(key(c.level, c.c), static_cast<int64_t>(id));
  }
  std::lock_guard<std::mutex> lock(cache_.mutex);
  cache_.stencil.reset();
}

// ---------------------------------------------------------------- boundary conditions

void CellGrid::clearBoundaryConditions() { bc_.fill(BoundaryCondition{}); }

void CellGrid::setBoundaryCondition(int side, BoundaryCondition bc) {
  if (side < 0 || side >= 2 * dim_)
    fail(ErrorKind::Value, "side " + std::to_string(side) + " does not exist on a " + std::to_string(dim_) + "-D grid");
  if (!std::isfinite(bc.value)) fail(ErrorKind::Value, std::string("the value on side ") + kSideNames[side] + " must be finite");
  bc_[static_cast<size_t>(side)] = bc;
}

void CellGrid::setBoundaryConditionAll(BoundaryCondition bc) {
  for (int side = 0; side < 2 * dim_; ++side) setBoundaryCondition(side, bc);
}

const BoundaryCondition& CellGrid::boundaryCondition(int side) const {
  if (side < 0 || side >= 2 * dim_)
    fail(ErrorKind::Value, "side " + std::to_string(side) + " does not exist on a " + std::to_string(dim_) + "-D grid");
  return bc_[static_cast<size_t>(side)];
}

// ---------------------------------------------------------------- face sums

std::shared_ptr<const CellGrid::Stencil> CellGrid::stencil() const {
  std::lock_guard<std::mutex> lock(cache_.mutex);
  if (cache_.stencil) return cache_.stencil;
  auto st = std::make_shared<Stencil>();
  const auto n = cells_.size();
  st->offset.reserve(n + 1);
  st->boundaryOffset.reserve(n + 1);
  st->offset.push_back(0);
  st->boundaryOffset.push_back(0);
  std::vector<int64_t> across;
  for (size_t i = 0; i < n; ++i) {
    const Cell& me = cells_[i];
    const double s = std::ldexp(h_, -me.level);
    const double volume = powInt(s, dim_);
    for (int side = 0; side < 2 * dim_; ++side) {
      across.clear();
      neighborsAcross(static_cast<int64_t>(i), side, across);
      if (across.empty()) {
        st->boundarySide.push_back(side);
        st->boundaryAreaOverVolume.push_back(powInt(s, dim_ - 1) / volume);
        st->boundaryDistance.push_back(0.5 * s);
        continue;
      }
      for (int64_t j : across) {
        const double sj = std::ldexp(h_, -cells_[static_cast<size_t>(j)].level);
        const double area = powInt(std::min(s, sj), dim_ - 1);
        st->neighbor.push_back(j);
        st->weight.push_back(area / (0.5 * (s + sj) * volume));
      }
    }
    st->offset.push_back(static_cast<int64_t>(st->neighbor.size()));
    st->boundaryOffset.push_back(static_cast<int64_t>(st->boundarySide.size()));
  }
  cache_.stencil = st;
  return st;
}

std::vector<double> CellGrid::applyFaceSum(const double* T, int64_t count, double h) const {
  if (count != cellCount())
    fail(ErrorKind::Value, "expected " + std::to_string(cellCount()) + " values (one per cell), got " + std::to_string(count));
  if (!(std::isfinite(h) && h > 0)) fail(ErrorKind::Value, "h must be finite and positive, got " + formatNumber(h));
  const auto st = stencil();
  const double h2 = h * h;
  std::vector<double> S(static_cast<size_t>(count));
  for (size_t i = 0; i < S.size(); ++i) {
    const double ti = T[i];
    double sum = 0;
    for (auto k = static_cast<size_t>(st->offset[i]); k < static_cast<size_t>(st->offset[i + 1]); ++k)
      sum += st->weight[k] * (T[static_cast<size_t>(st->neighbor[k])] - ti);
    for (auto k = static_cast<size_t>(st->boundaryOffset[i]); k < static_cast<size_t>(st->boundaryOffset[i + 1]); ++k) {
      const BoundaryCondition& bc = bc_[static_cast<size_t>(st->boundarySide[k])];
      if (bc.kind == BoundaryKind::Dirichlet) sum += st->boundaryAreaOverVolume[k] * (bc.value - ti) / st->boundaryDistance[k];
      else if (bc.kind == BoundaryKind::Neumann) sum += st->boundaryAreaOverVolume[k] * bc.value;
    }
    S[i] = h2 * sum;
  }
  return S;
}

size_t CellGrid::byteSize() const {
  size_t bytes = cells_.capacity() * sizeof(Cell) + baseLeaf_.capacity() * sizeof(int64_t) + nodes_.capacity() * 16;
  return bytes + cells_.size() * (2 * dim_) * 16;  // the stencil once built
}

std::string CellGrid::describe() const {
  static const char* const names[3] = {"lineGrid", "squareGrid", "cubeGrid"};
  std::string base;
  for (int a = 0; a < dim_; ++a) base += (a ? "x" : "") + std::to_string(n_[static_cast<size_t>(a)]);
  if (!initialized()) return std::string(names[dim_ - 1]) + "(uninitialized)";
  return std::string(names[dim_ - 1]) + "(" + std::to_string(cellCount()) + " cells, " + base + " base, h=" +
         formatNumber(h_) + ", levels 0.." + std::to_string(maxLevel()) + ")";
}

}  // namespace tg::geom
