// The `lineGrid`, `squareGrid` and `cubeGrid` types and the "grid/line", "grid/square" and
// "grid/cube" modules: bindings of geom::CellGrid in 1, 2 and 3 dimensions (one template,
// three registrations with the same methods). Cell ids are ints, per-cell values arrays
// [cellCount()]; every array returned is a fresh one.
#include "stdlib/cell_grid_type.h"

#include <algorithm>
#include <cstring>

#include "stdlib/geom_util.h"
#include "stdlib/stdlib.h"

namespace tg {

template <int D>
const NativeType CellGridObject<D>::kType{D == 1 ? "lineGrid" : D == 2 ? "squareGrid" : "cubeGrid"};

template struct CellGridObject<1>;
template struct CellGridObject<2>;
template struct CellGridObject<3>;

namespace {

using geomb::doubleArray;
using geomb::guarded;
using geomb::intArray;
using native::Args;

constexpr double kBytesPerCell = 160;  // a leaf, its tree node and its stencil faces

// The cells the heap limit still has room for.
int64_t cellBudget() {
  const size_t limit = heap::limit();
  if (limit == 0) return int64_t{1} << 40;
  const size_t used = heap::bytesInUse();
  return used >= limit ? 0 : static_cast<int64_t>(static_cast<double>(limit - used) / kBytesPerCell);
}

const char* const kSides[6] = {"xmin", "xmax", "ymin", "ymax", "zmin", "zmax"};

template <int D>
int sideArg(const Args& g, int k, const char* what) {
  const std::string& s = g.str(k);
  for (int i = 0; i < 2 * D; ++i)
    if (s == kSides[i]) return i;
  std::string names;
  for (int i = 0; i < 2 * D; ++i) names += (i ? ", " : "") + std::string(kSides[i]);
  throwError(errc::Value, std::string(what) + ": unknown side \"" + s + "\" (sides: " + names + ")");
}

// A point of D coordinates: a numeric array of D elements (a lineGrid also takes a number).
template <int D>
geom::Point3 pointArg(const Args& g, int k, const char* what, const char* noun = "coordinates") {
  geom::Point3 p{0, 0, 0};
  if (D == 1 && g[k].isNumber()) {
    p[0] = g[k].toDouble();
    return p;
  }
  ArrayObject* a = g.array(k);
  if (a->size() != D || a->dtype == DType::Bool) {
    throwError(errc::Value, std::string(what) + ": expected " + std::to_string(D) + " " + noun + ", got " +
                                std::string(dtypeName(a->dtype)) + " array of shape " + shapeString(a->shape));
  }
  for (int i = 0; i < D; ++i) p[static_cast<size_t>(i)] = a->getDouble(i);
  return p;
}

// A length per axis: one number for all, or an array of D.
template <int D>
geom::Point3 lengthsArg(const Args& g, int k, const char* what) {
  if (g[k].isNumber()) {
    const double L = g[k].toDouble();
    return {L, L, L};
  }
  return pointArg<D>(g, k, what, "lengths");
}

std::vector<int64_t> idsArg(const Args& g, int k, const char* what) {
  if (g[k].isInt()) return {g[k].asInt()};
  ArrayObject* a = g.array(k);
  if (a->dtype != DType::Int || a->rank() != 1)
    throwError(errc::Value, std::string(what) + ": expected an int array of cell ids, got " + std::string(dtypeName(a->dtype)) +
                                " array of shape " + shapeString(a->shape));
  return std::vector<int64_t>(a->i.cdata(), a->i.cdata() + a->size());
}

template <int D>
struct GridCall {
  GridCall(Value* a, int n, const char* what) : g(a, n, what, true), obj(g.template native<CellGridObject<D>>(0)), what(what) {}
  // The grid, which must have been initialized (every method but initializeUniform needs it).
  geom::CellGrid& grid() {
    if (!obj->grid.initialized())
      throwError(errc::Value, std::string(what) + ": the grid has no cells yet (call initializeUniform first)");
    return obj->grid;
  }
  Args g;
  CellGridObject<D>* obj;
  const char* what;
};

template <int D, class F>
Value gridCall(Value* a, int n, const char* what, F&& f) {
  GridCall<D> c(a, n, what);
  return guarded(what, [&] { return f(c); });
}

template <int D>
Value gridValue(geom::CellGrid&& grid) {
  return geomb::nativeHolding(&CellGridObject<D>::grid, std::move(grid));
}

// The methods, one function template each; M is the method's name for messages.
#define GRID_METHOD(fn, name, ...)                                                                   \
  template <int D>                                                                                   \
  Value fn(NativeContext&, Value* a, int n) {                                                       \
    static const std::string what = std::string(CellGridObject<D>::kType.family) + "." name;         \
    return gridCall<D>(a, n, what.c_str(), [&](GridCall<D>& c) -> Value { __VA_ARGS__; });           \
  }

GRID_METHOD(mInitialize, "initializeUniform",
            const geom::Point3 origin = pointArg<D>(c.g, 1, c.what);
            const geom::Point3 lengths = lengthsArg<D>(c.g, 2, c.what);
            c.obj->grid.initializeUniform(origin, lengths, c.g.number(3), cellBudget());
            return Value())
GRID_METHOD(mCellCount, "cellCount", return Value::integer(c.grid().cellCount()))
GRID_METHOD(mDimension, "dimension", return Value::integer(D))
GRID_METHOD(mSpacing, "spacing", return Value::number(c.grid().baseSize()))
GRID_METHOD(mBaseCounts, "baseCounts",
            const auto& nb = c.grid().baseCounts();
            return intArray(std::vector<int64_t>(nb.begin(), nb.begin() + D)))
GRID_METHOD(mOrigin, "origin",
            const auto& o = c.grid().origin();
            return doubleArray(std::vector<double>(o.begin(), o.begin() + D), {D}))
GRID_METHOD(mBounds, "bounds",
            const geom::Box3 b = c.grid().bounds();
            std::vector<double> v(b.min.begin(), b.min.begin() + D);
            v.insert(v.end(), b.max.begin(), b.max.begin() + D);
            return doubleArray(std::move(v), {2, D}))
GRID_METHOD(mLocate, "locatePoint", return Value::integer(c.grid().locate(pointArg<D>(c.g, 1, c.what))))
GRID_METHOD(mCellCenter, "cellCenter",
            const geom::Point3 p = c.grid().center(c.g.integer(1));
            return doubleArray(std::vector<double>(p.begin(), p.begin() + D), {D}))
GRID_METHOD(mCellSize, "cellSize", return Value::number(c.grid().size(c.g.integer(1))))
GRID_METHOD(mCellLevel, "cellLevel", return Value::integer(c.grid().level(c.g.integer(1))))
GRID_METHOD(mCellCenters, "cellCenters",
            const geom::CellGrid& gr = c.grid();
            const int64_t N = gr.cellCount();
            std::vector<double> v(static_cast<size_t>(N * D));
            for (int64_t i = 0; i < N; ++i) {
              const geom::Point3 p = gr.center(i);
              std::copy(p.begin(), p.begin() + D, v.begin() + i * D);
            }
            return doubleArray(std::move(v), {N, D}))
GRID_METHOD(mCellSizes, "cellSizes",
            const geom::CellGrid& gr = c.grid();
            std::vector<double> v(static_cast<size_t>(gr.cellCount()));
            for (int64_t i = 0; i < gr.cellCount(); ++i) v[static_cast<size_t>(i)] = gr.size(i);
            return doubleArray(std::move(v), {gr.cellCount()}))
GRID_METHOD(mCellLevels, "cellLevels",
            const geom::CellGrid& gr = c.grid();
            std::vector<int64_t> v(static_cast<size_t>(gr.cellCount()));
            for (int64_t i = 0; i < gr.cellCount(); ++i) v[static_cast<size_t>(i)] = gr.level(i);
            return intArray(std::move(v)))
GRID_METHOD(mFaceNeighbors, "faceNeighbors", return intArray(c.grid().faceNeighbors(c.g.integer(1))))
GRID_METHOD(mIsBoundaryCell, "isBoundaryCell", return Value::boolean(c.grid().isBoundaryCell(c.g.integer(1))))
GRID_METHOD(mMaxLevel, "maxLevel", return Value::integer(c.grid().maxLevel()))
GRID_METHOD(mCellsPerLevel, "cellsPerLevel", return intArray(c.grid().cellsPerLevel()))
GRID_METHOD(mRefine, "refine", return Value::integer(c.grid().refine(idsArg(c.g, 1, c.what), cellBudget())))
GRID_METHOD(mCoarsen, "coarsen", return Value::integer(c.grid().coarsen(idsArg(c.g, 1, c.what))))
GRID_METHOD(mClearBC, "clearBC", c.grid().clearBoundaryConditions(); return Value())
GRID_METHOD(mDirichletAll, "setDirichletAll",
            c.grid().setBoundaryConditionAll({geom::BoundaryKind::Dirichlet, c.g.number(1)}); return Value())
GRID_METHOD(mNeumannAll, "setNeumannAll",
            c.grid().setBoundaryConditionAll({geom::BoundaryKind::Neumann, c.g.number(1)}); return Value())
GRID_METHOD(mDirichlet, "setDirichlet",
            c.grid().setBoundaryCondition(sideArg<D>(c.g, 1, c.what), {geom::BoundaryKind::Dirichlet, c.g.number(2)}); return Value())
GRID_METHOD(mNeumann, "setNeumann",
            c.grid().setBoundaryCondition(sideArg<D>(c.g, 1, c.what), {geom::BoundaryKind::Neumann, c.g.number(2)}); return Value())
GRID_METHOD(mZeroFlux, "setZeroFlux",
            c.grid().setBoundaryCondition(sideArg<D>(c.g, 1, c.what), {}); return Value())
GRID_METHOD(mApplyFaceSum, "applyFaceSum",
            const geom::CellGrid& gr = c.grid();
            ArrayObject* T = c.g.array(1);
            if (T->dtype == DType::Bool || T->rank() != 1) {
              throwError(errc::Value, std::string(c.what) + ": expected a numeric array [" + std::to_string(gr.cellCount()) +
                                          "] of cell values, got " + std::string(dtypeName(T->dtype)) + " array of shape " +
                                          shapeString(T->shape));
            }
            geomb::reserveBudget(static_cast<double>(gr.cellCount()) * 16.0);
            std::vector<double> ints;  // an int array's values as doubles
            if (T->dtype == DType::Int) ints.assign(T->i.cdata(), T->i.cdata() + T->size());
            const double* values = T->dtype == DType::Int ? ints.data() : T->d.cdata();
            std::vector<double> S = gr.applyFaceSum(values, T->size(), c.g.number(2));
            return doubleArray(std::move(S), {gr.cellCount()}))
GRID_METHOD(mCopy, "copy", return gridValue<D>(geom::CellGrid(c.obj->grid)))
GRID_METHOD(mToString, "toString", return makeString(c.obj->grid.describe()))
#undef GRID_METHOD

template <int D>
Value gridNew(NativeContext&, Value*, int) {
  return gridValue<D>(geom::CellGrid(D));
}

// grid/line::uniform(origin, length, h) and its 2-D and 3-D namesakes.
template <int D>
Value gridUniform(NativeContext&, Value* a, int n) {
  static const std::string what = std::string(D == 1 ? "grid/line" : D == 2 ? "grid/square" : "grid/cube") + "::uniform";
  Args g(a, n, what.c_str());
  return guarded(what.c_str(), [&] {
    geom::CellGrid grid(D);
    grid.initializeUniform(pointArg<D>(g, 0, what.c_str()), lengthsArg<D>(g, 1, what.c_str()), g.number(2), cellBudget());
    return gridValue<D>(std::move(grid));
  });
}

template <int D>
void registerCellGrid(Registry& r, const char* module, const char* moduleDoc, const char* typeDoc) {
  const std::string T = CellGridObject<D>::kType.family;
  const std::string P = D == 1 ? "double" : "array";  // how a point is written most often
  r.addModule(module, moduleDoc);
  native::addFunctions(r, module, {
      {"uniform", D == 1 ? "(double, double, double) -> lineGrid" : D == 2 ? "(array, double, double) -> squareGrid" : "(array, double, double) -> cubeGrid",
       gridUniform<D>, "uniform(origin, length, h): cells of size h covering the cube [origin, origin + length] (length / h rounded up)."},
      {"uniform", D == 1 ? "(array, double, double) -> lineGrid" : D == 2 ? "(array, array, double) -> squareGrid" : "(array, array, double) -> cubeGrid",
       gridUniform<D>, D == 1 ? "uniform([x0], length, h)." : "uniform(origin, lengths per axis, h): a box of cells."},
  });
  auto b = r.type({T, {}, "int", typeDoc});
  b.constructor("() -> " + T, "A grid without cells: initializeUniform(origin, length, h) makes them.", gridNew<D>)
      .template method<mInitialize<D>>("initializeUniform", "(" + P + ", double, double) -> none",
                                       "initializeUniform(origin, length, h): uniform cells of size h covering [origin, origin + length] on every axis (length / h rounded up).")
      .template method<mInitialize<D>>("initializeUniform", "(array, array, double) -> none", "initializeUniform(origin, lengths per axis, h).")
      .template query<mCellCount<D>>("cellCount", "() -> int", "Number of cells (leaves).")
      .template query<mDimension<D>>("dimension", "() -> int", "1, 2 or 3.")
      .template query<mSpacing<D>>("spacing", "() -> double", "h, the size of the base cells.")
      .template query<mBaseCounts<D>>("baseCounts", "() -> array<int,1>", "Base cells per axis.")
      .template query<mOrigin<D>>("origin", "() -> array<double,1>", "The low corner.")
      .template query<mBounds<D>>("bounds", "() -> array<double,2>", "[[low corner], [high corner]].")
      .template query<mLocate<D>>("locatePoint", "(" + P + ") -> int", "The id of the cell containing p (cells are half-open, the grid's upper sides belong to the last cells); -1 outside.")
      .template query<mCellCenter<D>>("cellCenter", "(int) -> array<double,1>", "The centre of a cell.")
      .template query<mCellSize<D>>("cellSize", "(int) -> double", "The edge length of a cell: h / 2^level.")
      .template query<mCellLevel<D>>("cellLevel", "(int) -> int", "A cell's refinement level (0: a base cell).")
      .template query<mCellCenters<D>>("cellCenters", "() -> array<double,2>", "All cell centres [N," + std::to_string(D) + "].")
      .template query<mCellSizes<D>>("cellSizes", "() -> array<double,1>", "All cell sizes [N].")
      .template query<mCellLevels<D>>("cellLevels", "() -> array<int,1>", "All cell levels [N].")
      .template query<mFaceNeighbors<D>>("faceNeighbors", "(int) -> array<int,1>", "The cells sharing a face with a cell, across levels (-x, +x, -y, ... order).")
      .template query<mIsBoundaryCell<D>>("isBoundaryCell", "(int) -> bool", "Whether a cell touches a side of the grid.")
      .template query<mMaxLevel<D>>("maxLevel", "() -> int", "The finest level present.")
      .template query<mCellsPerLevel<D>>("cellsPerLevel", "() -> array<int,1>", "Cell counts by level [maxLevel() + 1].")
      .template method<mRefine<D>>("refine", "(array) -> int", "refine(ids): splits those cells into 2^dim children, and others as 2:1 face balance needs; returns the number split. Renumbers the cells.")
      .template method<mRefine<D>>("refine", "(int) -> int", "refine(id): one cell.")
      .template method<mCoarsen<D>>("coarsen", "(array) -> int", "coarsen(ids): merges each family of siblings that are all listed, when balance allows; returns the families merged. Renumbers the cells.")
      .template query<mClearBC<D>>("clearBC", "() -> none", "Every side zero-flux (insulated).")
      .template query<mDirichletAll<D>>("setDirichletAll", "(double) -> none", "The value g on every side.")
      .template query<mNeumannAll<D>>("setNeumannAll", "(double) -> none", "The outward normal derivative q on every side.")
      .template query<mDirichlet<D>>("setDirichlet", "(string, double) -> none", "setDirichlet(side, g); sides: xmin, xmax, ymin, ymax, zmin, zmax.")
      .template query<mNeumann<D>>("setNeumann", "(string, double) -> none", "setNeumann(side, q): dT/dn = q outward.")
      .template query<mZeroFlux<D>>("setZeroFlux", "(string) -> none", "setZeroFlux(side): insulated.")
      .template query<mApplyFaceSum<D>>("applyFaceSum", "(array, double) -> array<double,1>",
                                        "applyFaceSum(T, h): h^2 times the finite-volume Laplacian of the cell values T with the boundary conditions (docs/grids.md); on a uniform grid of spacing h, the sum over neighbours of T_j - T_i.")
      .template query<mCopy<D>>("copy", "() -> " + T, "A deep copy.")
      .template query<mToString<D>>("toString", "() -> string", "\"" + T + "(N cells, base, h, levels)\".");
}

}  // namespace

void registerCellGrids(Registry& r) {
  registerCellGrid<1>(r, "grid/line", "One-dimensional cell grids (lineGrid).",
                      "Cells along a line, adaptively refinable (binary trees over a uniform base); for x : g gives cell ids.");
  registerCellGrid<2>(r, "grid/square", "Two-dimensional cell grids (squareGrid).",
                      "Square cells, adaptively refinable (quadtrees over a uniform base, 2:1 balanced); for x : g gives cell ids.");
  registerCellGrid<3>(r, "grid/cube", "Three-dimensional cell grids (cubeGrid: octrees).",
                      "Cube cells of an adaptive octree over a uniform base (2:1 face balance); finite-volume face sums across levels; for x : g gives cell ids.");
}

}  // namespace tg
