// The `fdmGrid<2>` type and the "grid/fdm" module (geom::FdmGrid), and the "shape/2d/curve"
// module's NACA generators (geom/naca.h), which give the closed curves fdm grids take.
#include "stdlib/fdm_grid_type.h"

#include "geom/naca.h"
#include "stdlib/geom_util.h"
#include "stdlib/point_cloud_type.h"
#include "stdlib/stdlib.h"

namespace tg {

const NativeType FdmGridObject::kType{"fdmGrid", 2};

size_t FdmGridObject::byteSize() const {
  size_t n = grid.byteSize();
  for (const auto& [name, f] : fields) n += f.capacity() * sizeof(double) + name.size();
  return n;
}

namespace {

using geomb::doubleArray;
using geomb::guarded;
using geomb::intArray;
using native::Args;

int64_t nodeBudget() {
  const size_t limit = heap::limit();
  if (limit == 0) return int64_t{1} << 40;
  const size_t used = heap::bytesInUse();
  // a node costs its mask bytes and, in use, a few fields and the marching's work arrays
  return used >= limit ? 0 : static_cast<int64_t>(static_cast<double>(limit - used) / 48.0);
}

struct FdmCall {
  FdmCall(Value* a, int n, const char* what) : g(a, n, what, true), self(a[0]), obj(g.native<FdmGridObject>(0)), what(what) {}
  geom::FdmGrid& grid() {
    if (!obj->grid.initialized())
      throwError(errc::Value, std::string(what) + ": the grid has no nodes yet (fdm::uniform2d makes one)");
    return obj->grid;
  }
  // The shape of a field as an array: [nx, ny] (or [nx, ny, nz]).
  std::vector<int64_t> fieldShape() {
    const auto& d = grid().dims();
    std::vector<int64_t> s{d[0], d[1]};
    if (grid().dimension() == 3) s.push_back(d[2]);
    return s;
  }
  // Stores a field under `name` and returns a view of it.
  Value putField(const std::string& name, std::vector<double>&& values) {
    obj->detachViews();  // views of the field being replaced keep their copy
    auto& slot = obj->fields[name];
    slot = std::move(values);
    obj->recharge();
    return makeArrayView(slot.data(), fieldShape(), self, obj).value();
  }
  Args g;
  Value self;
  FdmGridObject* obj;
  const char* what;
};

template <class F>
Value fdmCall(Value* a, int n, const char* what, F&& f) {
  FdmCall c(a, n, what);
  return guarded(what, [&] { return f(c); });
}

#define FDM_METHOD(fn, name, ...) \
  Value fn(NativeContext&, Value* a, int n) { return fdmCall(a, n, "fdmGrid." name, [&](FdmCall& c) -> Value { __VA_ARGS__; }); }

FDM_METHOD(mDims, "dims",
           const auto& d = c.grid().dims();
           return intArray(std::vector<int64_t>(d.begin(), d.begin() + c.grid().dimension())))
FDM_METHOD(mSpacing, "spacing",
           const int D = c.grid().dimension();
           return doubleArray(std::vector<double>(static_cast<size_t>(D), c.grid().spacing()), {D}))
FDM_METHOD(mOrigin, "origin",
           const int D = c.grid().dimension();
           const auto& o = c.grid().origin();
           return doubleArray(std::vector<double>(o.begin(), o.begin() + D), {D}))
FDM_METHOD(mNodeCount, "nodeCount", return Value::integer(c.grid().nodeCount()))
FDM_METHOD(mNodePosition, "nodePosition",
           const auto& d = c.grid().dims();
           const int64_t i = c.g.integer(1), j = c.g.integer(2);
           if (i < 0 || i >= d[0] || j < 0 || j >= d[1])
             throwError(errc::Bounds, std::string(c.what) + ": node (" + std::to_string(i) + ", " + std::to_string(j) +
                                          ") is outside the " + std::to_string(d[0]) + "x" + std::to_string(d[1]) + " grid");
           const geom::Point3 p = c.grid().node(i, j);
           return doubleArray({p[0], p[1]}, {2}))
FDM_METHOD(mAddShape, "addShape",
           const geom::CurveNetwork& net = c.g.native<CurveNetworkObject>(1)->net;
           c.grid().addCurve(net.positions(), net.edges());
           return Value())
FDM_METHOD(mShapeCount, "shapeCount", return Value::integer(c.grid().shapeCount()))
FDM_METHOD(mInsideMask, "insideMask",
           const auto& m = c.grid().insideMask();
           auto arr = makeArray(DType::Bool, c.fieldShape());
           for (size_t k = 0; k < m.size(); ++k) arr->b.data()[k] = m[k];
           return arr.value())
FDM_METHOD(mDistance, "distanceField",
           geom::DistanceMethod method = geom::DistanceMethod::FastMarching;
           if (c.g.count() > 2) {
             const std::string& m = c.g.str(2);
             if (m == "heat") method = geom::DistanceMethod::Heat;
             else if (m != "fmm" && m != "fastMarching")
               throwError(errc::Value, std::string(c.what) + ": unknown method \"" + m + "\" (fmm or heat)");
           }
           geomb::reserveBudget(static_cast<double>(c.grid().nodeCount()) * 40.0);
           return c.putField(c.g.str(1), c.grid().distanceField(method)))
FDM_METHOD(mField, "field",
           c.grid();
           const auto it = c.obj->fields.find(c.g.str(1));
           if (it == c.obj->fields.end()) {
             std::string names;
             for (const auto& [k, v] : c.obj->fields) names += (names.empty() ? "" : ", ") + k;
             throwError(errc::Value, std::string(c.what) + ": no field '" + c.g.str(1) + "' (the grid has " +
                                         (names.empty() ? std::string("none") : names) + ")");
           }
           return makeArrayView(it->second.data(), c.fieldShape(), c.self, c.obj).value())
FDM_METHOD(mSetField, "setField",
           ArrayObject* v = c.g.array(2);
           if (v->dtype == DType::Bool || v->size() != c.grid().nodeCount())
             throwError(errc::Value, std::string(c.what) + ": expected " + std::to_string(c.grid().nodeCount()) +
                                         " numbers (one per node), got " + std::string(dtypeName(v->dtype)) + " array of shape " + shapeString(v->shape));
           std::vector<double> f(static_cast<size_t>(v->size()));
           for (int64_t k = 0; k < v->size(); ++k) f[static_cast<size_t>(k)] = v->getDouble(k);
           return c.putField(c.g.str(1), std::move(f)))
FDM_METHOD(mGradient, "gradient",
           ArrayObject* v = c.g.array(1);
           if (v->dtype == DType::Bool || v->size() != c.grid().nodeCount())
             throwError(errc::Value, std::string(c.what) + ": expected a field of " + std::to_string(c.grid().nodeCount()) +
                                         " numbers, got " + std::string(dtypeName(v->dtype)) + " array of shape " + shapeString(v->shape));
           std::vector<double> f(static_cast<size_t>(v->size()));
           for (int64_t k = 0; k < v->size(); ++k) f[static_cast<size_t>(k)] = v->getDouble(k);
           std::vector<int64_t> shape = c.fieldShape();
           shape.push_back(c.grid().dimension());
           return doubleArray(c.grid().gradient(f), shape))
FDM_METHOD(mToString, "toString", return makeString(c.obj->grid.describe()))
#undef FDM_METHOD

Value fdmNew2(NativeContext&, Value*, int) { return makeNative<FdmGridObject>(FdmGridObject::kType, 2).value(); }

Value fdmUniform2d(NativeContext&, Value* a, int n) {
  Args g(a, n, "grid/fdm::uniform2d");
  return guarded("grid/fdm::uniform2d", [&] {
    ArrayObject* o = g.array(0);
    if (o->size() != 2 || o->dtype == DType::Bool)
      throwError(errc::Value, "grid/fdm::uniform2d: expected an origin of 2 numbers, got " + std::string(dtypeName(o->dtype)) +
                                  " array of shape " + shapeString(o->shape));
    auto obj = makeNative<FdmGridObject>(FdmGridObject::kType, 2);
    obj->grid.initializeUniform({o->getDouble(0), o->getDouble(1), 0.0}, g.number(1), g.integer(2), nodeBudget());
    obj->recharge();
    return obj.value();
  });
}

// ---------------------------------------------------------------- shape/2d/curve

template <geom::Airfoil (*Gen)(const std::string&, const geom::AirfoilOptions&)>
Value airfoil(NativeContext&, Value* a, int n) {
  static const char* names[] = {"shape/2d/curve::naca4", "shape/2d/curve::naca5", "shape/2d/curve::naca6"};
  const char* what = Gen == &geom::naca4 ? names[0] : Gen == &geom::naca5 ? names[1] : names[2];
  Args g(a, n, what);
  return guarded(what, [&] {
    geom::AirfoilOptions o;
    o.pointsPerSide = g.integer(1);
    if (g.count() > 2) o.closedTrailingEdge = g.boolean(2);
    geomb::reserveBudget(static_cast<double>(o.pointsPerSide) * 100.0);
    geom::Airfoil af = Gen(g.str(0), o);
    geom::CurveNetwork net;
    net.buildFromArrays(std::move(af.positions), std::move(af.edges));
    return curveNetworkValue(std::move(net));
  });
}

Value meanLine(NativeContext&, Value* a, int n) {
  Args g(a, n, "shape/2d/curve::nacaMeanLine");
  return guarded("shape/2d/curve::nacaMeanLine", [&] {
    const geom::MeanLinePoint p = geom::nacaMeanLine(g.str(0), g.str(1), g.number(2));
    return Value::number(p.y);
  });
}

}  // namespace

void registerFdmGrids(Registry& r) {
  r.addModule("grid/fdm", "Finite-difference node grids (fdmGrid<2>): shapes, signed distance fields, gradients.");
  native::addFunctions(r, "grid/fdm", {
      {"uniform2d", "(array, double, int) -> fdmGrid<2>", fdmUniform2d,
       "uniform2d(origin, length, n): n x n nodes spaced length / (n - 1) over the square [origin, origin + length]."},
  });
  r.type({"fdmGrid", {2}, "", "A uniform node grid for finite differences: closed shapes, their inside mask and signed distance fields (negative inside)."})
      .constructor("() -> fdmGrid<2>", "A grid without nodes (grid/fdm::uniform2d makes one with nodes).", fdmNew2)
      .query<mDims>("dims", "() -> array<int,1>", "Nodes per axis [nx, ny].")
      .query<mSpacing>("spacing", "() -> array<double,1>", "Node spacing per axis [hx, hy] (equal).")
      .query<mOrigin>("origin", "() -> array<double,1>", "The position of node (0, 0).")
      .query<mNodeCount>("nodeCount", "() -> int", "nx * ny.")
      .query<mNodePosition>("nodePosition", "(int, int) -> array<double,1>", "nodePosition(i, j): origin + (i, j) * h.")
      .method<mAddShape>("addShape", "(curveNetwork) -> none",
                         "Adds a closed curve (every node on two edges; several loops allowed): inside is what an odd number of curves enclose; nodes on a curve count as inside (exact predicates).")
      .query<mShapeCount>("shapeCount", "() -> int", "Shapes added.")
      .query<mInsideMask>("insideMask", "() -> array<bool,2>", "[nx, ny]: inside a shape or on its boundary.")
      .method<mDistance>("distanceField", "(string) -> array<double,2>",
                         "distanceField(name): the signed distance to the shapes' boundary [nx, ny] (negative inside) by fast marching, stored as field `name`; phi[i, j] is node (i, j).")
      .method<mDistance>("distanceField", "(string, string) -> array<double,2>", "distanceField(name, method): \"fmm\" (fast marching, the default) or \"heat\" (the heat method; its factorisations are kept for later calls on the grid).")
      .query<mField>("field", "(string) -> array<double,2>", "A stored field [nx, ny].")
      .method<mSetField>("setField", "(string, array) -> array<double,2>", "Stores nx * ny values as a field; returns it.")
      .query<mGradient>("gradient", "(array) -> array<double,3>", "gradient(field): [nx, ny, 2] central differences (one-sided at the sides).")
      .query<mToString>("toString", "() -> string", "\"fdmGrid<2>(NxN nodes, h, shapes)\".");

  r.addModule("shape/2d/curve", "Closed 2-D curves of standard shapes: NACA 4-, 5- and 6-series airfoils (docs/naca.md).");
  native::addFunctions(r, "shape/2d/curve", {
      {"naca4", "(string, int) -> curveNetwork", airfoil<&geom::naca4>,
       "naca4(\"2412\", n): a closed airfoil of unit chord, leading edge at the origin, n cosine-spaced stations per side, closed trailing edge."},
      {"naca4", "(string, int, bool) -> curveNetwork", airfoil<&geom::naca4>, "naca4(code, n, closedTrailingEdge)."},
      {"naca5", "(string, int) -> curveNetwork", airfoil<&geom::naca5>, "naca5(\"23012\", n): the 5-digit series (Q = 1: reflexed)."},
      {"naca5", "(string, int, bool) -> curveNetwork", airfoil<&geom::naca5>, "naca5(code, n, closedTrailingEdge)."},
      {"naca6", "(string, int) -> curveNetwork", airfoil<&geom::naca6>,
       "naca6(\"63A012\", n): 6- and 6A-series codes; exact a-series mean lines, an approximate thickness form (docs/naca.md)."},
      {"naca6", "(string, int, bool) -> curveNetwork", airfoil<&geom::naca6>, "naca6(code, n, closedTrailingEdge)."},
      {"nacaMeanLine", "(string, string, double) -> double", meanLine,
       "nacaMeanLine(series, code, x): the analytic mean line y_c(x) of a naca4 / naca5 / naca6 code (x in [0, 1])."},
  });
}

}  // namespace tg
