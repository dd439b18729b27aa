// The `fdmGrid<2>` type and the "grid/fdm" module (geom::FdmGrid), and the "shape/2d/curve"
// module's NACA generators (geom/naca.h), which give the closed curves fdm grids take.
#include "stdlib/fdm_grid_type.h"

#include "geom/naca.h"
#include "stdlib/geom_util.h"
#include "stdlib/point_cloud_type.h"
#include "stdlib/surface_mesh_type.h"
#include "stdlib/stdlib.h"

namespace tg {

const NativeType FdmGridObject::kType2{"fdmGrid", 2};
const NativeType FdmGridObject::kType3{"fdmGrid", 3};

FdmGridObject* fdmGridCast(const Value& v) {
  if (!v.isKind(ObjKind::Native)) return nullptr;
  auto* o = v.as<NativeObject>();
  return o->type == &FdmGridObject::kType2 || o->type == &FdmGridObject::kType3 ? static_cast<FdmGridObject*>(o) : nullptr;
}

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
  FdmCall(Value* a, int n, const char* what) : g(a, n, what, true), self(a[0]), obj(fdmGridCast(a[0])), what(what) {
    if (!obj) throwError(errc::Type, std::string(what) + ": the receiver is not an fdmGrid");
  }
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
  // One value per node from argument k (any numeric array of nodeCount() elements);
  // `expected` begins the message otherwise ("N numbers (one per node)").
  std::vector<double> nodeValues(int k, const std::string& expected) {
    ArrayObject* v = g.array(k);
    if (v->dtype == DType::Bool || v->size() != grid().nodeCount())
      throwError(errc::Value, std::string(what) + ": expected " + expected + ", got " + std::string(dtypeName(v->dtype)) +
                                  " array of shape " + shapeString(v->shape));
    std::vector<double> f(static_cast<size_t>(v->size()));
    for (int64_t i = 0; i < v->size(); ++i) f[static_cast<size_t>(i)] = v->getDouble(i);
    return f;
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
           const int D = c.grid().dimension();
           if (c.g.count() - 1 != D)
             throwError(errc::Value, std::string(c.what) + ": a " + std::to_string(D) + "-D grid's node has " + std::to_string(D) + " indices");
           int64_t ijk[3] = {0, 0, 0};
           bool ok = true;
           for (int a = 0; a < D; ++a) {
             ijk[a] = c.g.integer(a + 1);
             ok = ok && ijk[a] >= 0 && ijk[a] < d[static_cast<size_t>(a)];
           }
           if (!ok) {
             std::string at, size;
             for (int a = 0; a < D; ++a) {
               at += (a ? ", " : "") + std::to_string(ijk[a]);
               size += (a ? "x" : "") + std::to_string(d[static_cast<size_t>(a)]);
             }
             throwError(errc::Bounds, std::string(c.what) + ": node (" + at + ") is outside the " + size + " grid");
           }
           const geom::Point3 p = c.grid().node(ijk[0], ijk[1], ijk[2]);
           return doubleArray(std::vector<double>(p.begin(), p.begin() + D), {D}))
FDM_METHOD(mAddShape, "addShape",
           if (auto* net = nativeCast<CurveNetworkObject>(c.g[1])) {
             c.grid().addCurve(net->net.positions(), net->net.edges());
           } else {
             const geom::SurfaceMesh& m = c.g.native<MeshObject>(1)->mesh;
             geom::PolygonSoup soup = m.toSoup();
             std::vector<int64_t> tris;  // polygons fan-triangulated
             for (int64_t f = 0; f < soup.faceCount(); ++f)
               for (int64_t k = 1; k + 1 < soup.faceSize(f); ++k)
                 tris.insert(tris.end(), {soup.faceIndices[static_cast<size_t>(soup.faceStart[static_cast<size_t>(f)])],
                                          soup.faceIndices[static_cast<size_t>(soup.faceStart[static_cast<size_t>(f)] + k)],
                                          soup.faceIndices[static_cast<size_t>(soup.faceStart[static_cast<size_t>(f)] + k + 1)]});
             c.grid().addSurface(soup.positions, tris);
           }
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
           std::vector<double> f = c.nodeValues(2, std::to_string(c.grid().nodeCount()) + " numbers (one per node)");
           return c.putField(c.g.str(1), std::move(f)))
FDM_METHOD(mGradient, "gradient",
           const std::vector<double> f = c.nodeValues(1, "a field of " + std::to_string(c.grid().nodeCount()) + " numbers");
           std::vector<int64_t> shape = c.fieldShape();
           shape.push_back(c.grid().dimension());
           return doubleArray(c.grid().gradient(f), shape))
FDM_METHOD(mToString, "toString", return makeString(c.obj->grid.describe()))
#undef FDM_METHOD

template <int D>
Value fdmNew(NativeContext&, Value*, int) { return makeNative<FdmGridObject>(D).value(); }

template <int D>
Value fdmUniform(NativeContext&, Value* a, int n) {
  const char* what = D == 2 ? "grid/fdm::uniform2d" : "grid/fdm::uniform3d";
  Args g(a, n, what);
  return guarded(what, [&] {
    ArrayObject* o = g.array(0);
    if (o->size() != D || o->dtype == DType::Bool)
      throwError(errc::Value, std::string(what) + ": expected an origin of " + std::to_string(D) + " numbers, got " +
                                  std::string(dtypeName(o->dtype)) + " array of shape " + shapeString(o->shape));
    auto obj = makeNative<FdmGridObject>(D);
    obj->grid.initializeUniform({o->getDouble(0), o->getDouble(1), D == 3 ? o->getDouble(2) : 0.0}, g.number(1), g.integer(2), nodeBudget());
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
  r.addModule("grid/fdm", "Finite-difference node grids (fdmGrid<2>, fdmGrid<3>): shapes, signed distance fields, gradients.");
  native::addFunctions(r, "grid/fdm", {
      {"uniform2d", "(array, double, int) -> fdmGrid<2>", fdmUniform<2>,
       "uniform2d(origin, length, n): n x n nodes spaced length / (n - 1) over the square [origin, origin + length]."},
      {"uniform3d", "(array, double, int) -> fdmGrid<3>", fdmUniform<3>,
       "uniform3d(origin, length, n): n x n x n nodes spaced length / (n - 1) over the cube [origin, origin + length]."},
  });
  r.type({"fdmGrid", {2, 3}, "", "A uniform node grid for finite differences: closed shapes (curves in 2-D, surfaces in 3-D), their inside mask and signed distance fields (negative inside)."})
      .constructor("() -> fdmGrid<2>", "A 2-D grid without nodes (grid/fdm::uniform2d makes one with nodes).", fdmNew<2>)
      .constructor("() -> fdmGrid<3>", "A 3-D grid without nodes (grid/fdm::uniform3d makes one with nodes).", fdmNew<3>)
      .query<mDims>("dims", "() -> array<int,1>", "Nodes per axis [nx, ny(, nz)].")
      .query<mSpacing>("spacing", "() -> array<double,1>", "Node spacing per axis (equal).")
      .query<mOrigin>("origin", "() -> array<double,1>", "The position of node (0, 0(, 0)).")
      .query<mNodeCount>("nodeCount", "() -> int", "nx * ny (* nz).")
      .query<mNodePosition>("nodePosition", "(int, int) -> array<double,1>", "nodePosition(i, j): origin + (i, j) * h.")
      .query<mNodePosition>("nodePosition", "(int, int, int) -> array<double,1>", "nodePosition(i, j, k) (3-D).")
      .method<mAddShape>("addShape", "(curveNetwork) -> none",
                         "Adds a closed curve to a 2-D grid (every node on two edges; several loops allowed): inside is what an odd number of shapes enclose; nodes on a curve count as inside (exact predicates).")
      .method<mAddShape>("addShape", "(surfaceMesh) -> none",
                         "Adds a closed surface to a 3-D grid (every edge on two faces; polygons are fan-triangulated): inside as for curves; nodes on the surface count as inside.")
      .query<mShapeCount>("shapeCount", "() -> int", "Shapes added.")
      .query<mInsideMask>("insideMask", "() -> array", "[nx, ny(, nz)] bools: inside a shape or on its boundary.")
      .method<mDistance>("distanceField", "(string) -> array",
                         "distanceField(name): the signed distance to the shapes' boundary [nx, ny(, nz)] (negative inside) by fast marching, stored as field `name`; phi[i, j] is node (i, j).")
      .method<mDistance>("distanceField", "(string, string) -> array", "distanceField(name, method): \"fmm\" (fast marching, the default) or \"heat\" (the heat method; its factorisations are kept for later calls on the grid).")
      .query<mField>("field", "(string) -> array", "A stored field [nx, ny(, nz)].")
      .method<mSetField>("setField", "(string, array) -> array", "Stores one value per node as a field; returns it.")
      .query<mGradient>("gradient", "(array) -> array", "gradient(field): [nx, ny(, nz), dim] central differences (one-sided at the sides).")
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
       "nacaMeanLine(series, code, x): the analytic mean line y_c(x), series \"naca4\", \"naca5\" or \"naca6\", x in [0, 1] (nacaMeanLine(\"naca4\", \"2412\", 0.4) is 0.02)."},
  });
}

}  // namespace tg
