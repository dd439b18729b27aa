// An adaptive Cartesian grid of cells in 1, 2 or 3 dimensions: tgLang's `lineGrid`,
// `squareGrid` and `cubeGrid` (docs/grids.md).
//
// The base is a uniform block of n[0] x n[1] x n[2] cubes of size h from `origin`; each
// base cell is the root of a binary tree (1-D), quadtree (2-D) or octree (3-D), so any
// cell can be refined into 2^dim children and families of children coarsened back. The
// leaves are the cells: ids 0..cellCount()-1, base cells in x-fastest order and the
// leaves inside each in depth-first Morton order (children: x bit lowest). On a grid
// never refined, the cell at (i, j, k) therefore has id i + n0 * (j + n1 * k). Refining or
// coarsening renumbers the cells (arrays of per-cell values must be rebuilt).
//
// Face balance (2:1) holds at all times: two cells sharing a face differ by at most one
// level. refine() refines further cells to keep it; coarsen() skips families that would
// break it.
//
// applyFaceSum is the finite-volume sum of face fluxes, scaled by h^2:
//   S_i = h^2 / V_i * ( sum over faces f between i and j of A_f (T_j - T_i) / d_f
//                       + Dirichlet faces: A_f (g - T_i) / (s_i / 2)
//                       + Neumann faces:   A_f q )
// with A_f the face's area (the smaller cell's face where levels differ), d_f the
// distance between the two centres along the face normal ((s_i + s_j) / 2), V_i = s_i^dim,
// g the Dirichlet value and q the outward normal derivative dT/dn of a Neumann side; a
// zero-flux side (the default) adds nothing. So S / h^2 is the finite-volume Laplacian, and
// on a uniform grid of spacing h, S_i = sum over the neighbours of (T_j - T_i), plus
// 2 (g - T_i) per Dirichlet face and h q per Neumann face. Interior fluxes cancel in
// sum_i V_i S_i: the scheme conserves heat but for what the sides let through.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "geom/point3.h"

namespace tg::geom {

enum class BoundaryKind { ZeroFlux, Dirichlet, Neumann };

struct BoundaryCondition {
  BoundaryKind kind = BoundaryKind::ZeroFlux;
  double value = 0;  // Dirichlet: the value g on the side; Neumann: dT/dn outward
};

class CellGrid {
 public:
  static constexpr int kMaxLevel = 16;

  explicit CellGrid(int dim = 3);
  CellGrid(const CellGrid& other);
  CellGrid& operator=(const CellGrid& other);
  CellGrid(CellGrid&&) noexcept;
  CellGrid& operator=(CellGrid&&) noexcept;
  ~CellGrid();

  // Cells of size h covering [origin, origin + lengths] (the first dim entries count):
  // n[a] = lengths[a] / h rounded up (down when within 1e-9 of a whole number). Throws
  // GeomError(Value) for sizes that are not finite and positive and for more than
  // maxCells cells (the caller's memory budget).
  void initializeUniform(const Point3& origin, const Point3& lengths, double h, int64_t maxCells);

  int dimension() const { return dim_; }
  int64_t cellCount() const { return static_cast<int64_t>(cells_.size()); }
  const Point3& origin() const { return origin_; }
  double baseSize() const { return h_; }
  const std::array<int64_t, 3>& baseCounts() const { return n_; }
  Box3 bounds() const;
  bool initialized() const { return h_ > 0; }

  // ---- cells (ids are checked: GeomError(Bounds))
  int level(int64_t cell) const;
  double size(int64_t cell) const;
  Point3 center(int64_t cell) const;
  // The cell containing p (cells are half-open [lo, hi), the grid's upper sides belong to
  // the last cells); -1 when p is outside the grid or not finite.
  int64_t locate(const Point3& p) const;
  // The cells sharing a face with `cell`, face by face (-x, +x, -y, +y, -z, +z; the finer
  // cells across a face in Morton order).
  std::vector<int64_t> faceNeighbors(int64_t cell) const;
  // The cells across one side of `cell` (none at the grid's side).
  std::vector<int64_t> faceNeighbors(int64_t cell, int side) const;
  bool isBoundaryCell(int64_t cell) const;  // touches a side of the grid
  int maxLevel() const;
  std::vector<int64_t> cellsPerLevel() const;  // [maxLevel() + 1]

  // ---- adaptation: both return how many cells were split / families merged
  // Splits the given cells (and any others 2:1 balance then needs) into 2^dim children.
  // Cells at kMaxLevel (or the deepest level the grid's coordinates address) stay;
  // duplicate ids are ignored; GeomError(Memory) before any change when the listed cells'
  // children alone would pass maxCells.
  int64_t refine(const std::vector<int64_t>& cells, int64_t maxCells);
  // Merges every family of 2^dim sibling cells that are all listed, when the parent keeps
  // 2:1 balance with its neighbours (one level per call: a merged parent is a new cell).
  int64_t coarsen(const std::vector<int64_t>& cells);

  // ---- boundary conditions; side = 2 * axis + (0 for the low side, 1 for the high side)
  void clearBoundaryConditions();  // every side zero-flux
  void setBoundaryCondition(int side, BoundaryCondition bc);
  void setBoundaryConditionAll(BoundaryCondition bc);
  const BoundaryCondition& boundaryCondition(int side) const;

  // S (above) for per-cell values T (cellCount() of them); h must be finite and positive.
  std::vector<double> applyFaceSum(const double* T, int64_t count, double h) const;

  size_t byteSize() const;
  std::string describe() const;  // "cubeGrid(4096 cells, 16x16x16 base, h=0.0625, levels 0..0)"

 private:
  struct Cell {
    int level;
    std::array<int64_t, 3> c;  // integer coordinates at its level
  };
  // Node key -> leaf id or -1 (refined): open addressing with linear probing (the grid's
  // lookups were most of a refinement's time in std::unordered_map).
  class NodeTable {
   public:
    static constexpr uint64_t kEmpty = ~uint64_t{0};
    int64_t get(uint64_t key) const;  // -2 if absent
    void set(uint64_t key, int64_t value);
    void erase(uint64_t key);
    void clear();
    void reserve(size_t entries);  // room for that many without growing
    size_t size() const { return count_; }
    size_t capacity() const { return keys_.size(); }

   private:
    size_t home(uint64_t key) const { return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> shift_); }
    void grow();
    std::vector<uint64_t> keys_;
    std::vector<int64_t> values_;
    size_t count_ = 0;
    int shift_ = 64;
  };
  struct Stencil;  // the faces' geometry per cell, built on first use after a change
  struct StencilCache {
    StencilCache() = default;
    StencilCache(const StencilCache&) {}
    StencilCache& operator=(const StencilCache&) { return *this; }
    std::mutex mutex;
    std::shared_ptr<const Stencil> stencil;
  };

  uint64_t key(int level, const std::array<int64_t, 3>& c) const;
  // The leaf id at (level, c), -1 for a refined (internal) node, -2 when there is no
  // node there (a finer coordinate inside a leaf, or outside the grid).
  int64_t find(int level, const std::array<int64_t, 3>& c) const;
  bool inside(int level, const std::array<int64_t, 3>& c) const;
  // Leaf ids touching the face of node (level, c) on `side`, from inside the node.
  void leavesOnFace(int level, const std::array<int64_t, 3>& c, int side, std::vector<int64_t>& out) const;
  // The leaves across `side` of cell id: where the neighbour is coarser, the one leaf that
  // contains the neighbouring coordinate; where finer, those touching the shared face.
  void neighborsAcross(int64_t cell, int side, std::vector<int64_t>& out) const;
  void split(int64_t cell);
  void renumber();  // rebuilds cells_ in id order from the tree and invalidates the stencil
  // The same after refine()'s splits alone, from firstChild_ (no tree lookups): the cells
  // before `firstChanged` keep their ids; oldLeaves is the leaf count before the splits.
  void renumberSplits(size_t firstChanged, size_t oldLeaves);
  void undoSplits(const std::vector<int64_t>& splitOrder, size_t oldLeaves);
  std::shared_ptr<const Stencil> stencil() const;
  void requireCell(int64_t cell, const char* what) const;

  int dim_;
  Point3 origin_{0, 0, 0};
  double h_ = 0;
  std::array<int64_t, 3> n_{0, 1, 1};
  std::vector<Cell> cells_;
  std::vector<int64_t> baseLeaf_;                 // per base cell: its leaf id, -1 if refined
  NodeTable nodes_;                               // level >= 1: leaf id or -1 (refined)
  std::vector<int64_t> firstChild_;               // during refine(): a split cell's first child
  std::array<BoundaryCondition, 6> bc_{};
  mutable StencilCache cache_;
};

}  // namespace tg::geom
