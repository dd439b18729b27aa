// The `surfaceMesh` type and the "geometry/surface_mesh" module: bindings of
// geom::SurfaceMesh (geom/surface_mesh.h has the semantics: ids, deleted elements,
// polygons). Geometry values are heap objects with reference semantics; copy() is deep.
// positionsArray() is a view of the mesh's own memory (copy-on-write, see
// object/array_buffer.h); every other array is a fresh result.
#include "stdlib/surface_mesh_type.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "geom/mesh_io.h"
#include "stdlib/geom_util.h"
#include "stdlib/point_cloud_type.h"
#include "stdlib/stdlib.h"

namespace tg {

const NativeType MeshObject::kType{"surfaceMesh"};

namespace {

using geom::MeshElement;
using geom::SurfaceMesh;
using geomb::doubleArray;
using geomb::guarded;
using geomb::intArray;
using native::Args;

// A method call on a mesh: the mesh to read, or to edit (views copied first).
struct Call : geomb::MethodCall<MeshObject> {
  using MethodCall::MethodCall;
  const SurfaceMesh& mesh() const { return obj->mesh; }
  SurfaceMesh& edit() { return MethodCall::edit().mesh; }
  int64_t id(int k) const { return g.integer(k); }
};

template <class F>
Value call(Value* a, int n, const char* what, F&& f) {
  return geomb::methodCall<Call>(a, n, what, std::forward<F>(f));
}

Value none() { return Value(); }
Value num(double x) { return Value::number(x); }
Value integer(int64_t x) { return Value::integer(x); }
Value boolean(bool x) { return Value::boolean(x); }
Value vec3(const geom::Vec3& p) {  // made at its size: no vectors built and moved in
  auto a = makeArray(DType::Double, {3});
  for (size_t k = 0; k < 3; ++k) a->d[k] = p[k];
  return a.value();
}

int64_t V(const SurfaceMesh& m) { return m.vertexCount(); }
int64_t E(const SurfaceMesh& m) { return m.edgeCount(); }
int64_t F(const SurfaceMesh& m) { return m.faceCount(); }

Value meshValue(SurfaceMesh&& m) { return geomb::nativeHolding(&MeshObject::mesh, std::move(m)); }

// ---------------------------------------------------------------- counts and ids

// A method whose body (the macro's tail) sees `c`, the Call.
#define MESH_METHOD(fn, what, ...) \
  Value fn(NativeContext&, Value* a, int n) { return call(a, n, "surfaceMesh." what, [&](Call& c) -> Value { __VA_ARGS__; }); }

MESH_METHOD(mVertexCount, "vertexCount", return integer(c.mesh().vertexCount()))
MESH_METHOD(mEdgeCount, "edgeCount", return integer(c.mesh().edgeCount()))
MESH_METHOD(mFaceCount, "faceCount", return integer(c.mesh().faceCount()))
MESH_METHOD(mBoundaryEdgeCount, "boundaryEdgeCount", return integer(c.mesh().boundaryEdgeCount()))
MESH_METHOD(mIsBoundaryEdge, "isBoundaryEdge", return boolean(c.mesh().isBoundaryEdge(c.id(1))))
MESH_METHOD(mIsBoundaryVertex, "isBoundaryVertex", return boolean(c.mesh().isBoundaryVertex(c.id(1))))
MESH_METHOD(mIsTriangleMesh, "isTriangleMesh", return boolean(c.mesh().isTriangleMesh()))
MESH_METHOD(mIsVertexDeleted, "isVertexDeleted", return boolean(c.mesh().isDeleted(MeshElement::Vertex, c.id(1))))
MESH_METHOD(mIsEdgeDeleted, "isEdgeDeleted", return boolean(c.mesh().isDeleted(MeshElement::Edge, c.id(1))))
MESH_METHOD(mIsFaceDeleted, "isFaceDeleted", return boolean(c.mesh().isDeleted(MeshElement::Face, c.id(1))))
MESH_METHOD(mToString, "toString", return makeString(c.mesh().describe()))

// ---------------------------------------------------------------- positions

MESH_METHOD(mGetPosition, "getPosition", return vec3(c.mesh().position(c.id(1))))
MESH_METHOD(mSetPosition, "setPosition",
            const auto p = geomb::vec3Arg(c.g, 2, "surfaceMesh.setPosition");
            c.edit().setPosition(c.id(1), p); return none())
MESH_METHOD(mPositionsArray, "positionsArray",
            const SurfaceMesh& m = c.mesh();
            return makeArrayView(m.positionData(), {V(m), 3}, c.self, c.obj).value())
MESH_METHOD(mFacesArray, "facesArray",
            const SurfaceMesh& m = c.mesh();
            if (!m.isTriangleMesh()) {
              throwError(errc::Value, "surfaceMesh.facesArray: the mesh has polygons; use facesFlat() and faceSizes(), or triangulate() first");
            }
            std::vector<int64_t> out;
            out.reserve(static_cast<size_t>(3 * F(m)));
            for (int64_t f = 0; f < F(m); ++f) {
              if (m.isDeleted(MeshElement::Face, f)) { out.insert(out.end(), {-1, -1, -1}); continue; }
              for (int64_t v : m.faceVertices(f)) out.push_back(v);
            }
            return intArray(std::move(out), {F(m), 3}))
MESH_METHOD(mFaceSizes, "faceSizes",
            const SurfaceMesh& m = c.mesh();
            std::vector<int64_t> out(static_cast<size_t>(F(m)), 0);
            for (int64_t f = 0; f < F(m); ++f) if (!m.isDeleted(MeshElement::Face, f)) out[static_cast<size_t>(f)] = m.faceSize(f);
            return intArray(std::move(out)))
MESH_METHOD(mFacesFlat, "facesFlat",
            const SurfaceMesh& m = c.mesh();
            std::vector<int64_t> out;
            for (int64_t f = 0; f < F(m); ++f) if (!m.isDeleted(MeshElement::Face, f)) for (int64_t v : m.faceVertices(f)) out.push_back(v);
            return intArray(std::move(out)))

// ---------------------------------------------------------------- per element

MESH_METHOD(mEdgeLength, "edgeLength", return num(c.mesh().edgeLength(c.id(1))))
MESH_METHOD(mEdgeDihedralDeg, "edgeDihedralDeg", return num(c.mesh().edgeDihedralDeg(c.id(1))))
MESH_METHOD(mEdgeVerticesArray, "edgeVerticesArray",
            const SurfaceMesh& m = c.mesh(); return intArray(m.edgeVerticesAll(), {E(m), 2}))
MESH_METHOD(mEdgeVertices, "edgeVertices",
            const auto ev = c.mesh().edgeVertices(c.id(1)); return intArray({ev[0], ev[1]}))
MESH_METHOD(mVertexNeighbors, "vertexNeighbors", return intArray(c.mesh().vertexNeighbors(c.id(1))))
MESH_METHOD(mVertexFaces, "vertexFaces", return intArray(c.mesh().vertexFaces(c.id(1))))
MESH_METHOD(mFaceVertices, "faceVertices", return intArray(c.mesh().faceVertices(c.id(1))))
MESH_METHOD(mEdgeFaces, "edgeFaces", const auto ef = c.mesh().edgeFaces(c.id(1)); return intArray({ef[0], ef[1]}))
MESH_METHOD(mFaceNeighbors, "faceNeighbors", return intArray(c.mesh().faceNeighbors(c.id(1))))

// ---------------------------------------------------------------- per-element arrays

MESH_METHOD(mVertexNormals, "vertexNormals", const SurfaceMesh& m = c.mesh(); return doubleArray(m.vertexNormals(), {V(m), 3}))
MESH_METHOD(mVertexAreas, "vertexAreas", const SurfaceMesh& m = c.mesh(); return doubleArray(m.vertexAreas(), {V(m)}))
MESH_METHOD(mGaussianCurvature, "gaussianCurvature", const SurfaceMesh& m = c.mesh(); return doubleArray(m.gaussianCurvature(), {V(m)}))
MESH_METHOD(mAngleDefects, "angleDefects", const SurfaceMesh& m = c.mesh(); return doubleArray(m.angleDefects(), {V(m)}))
MESH_METHOD(mMeanCurvature, "meanCurvature", const SurfaceMesh& m = c.mesh(); return doubleArray(m.meanCurvature(), {V(m)}))
MESH_METHOD(mLaplaceCotan, "laplaceCotan", const SurfaceMesh& m = c.mesh(); return doubleArray(m.laplaceCotan(), {V(m), 3}))
MESH_METHOD(mFaceNormals, "faceNormals", const SurfaceMesh& m = c.mesh(); return doubleArray(m.faceNormals(), {F(m), 3}))
MESH_METHOD(mFaceAreas, "faceAreas", const SurfaceMesh& m = c.mesh(); return doubleArray(m.faceAreas(), {F(m)}))
MESH_METHOD(mEdgeDihedrals, "edgeDihedralsDeg", const SurfaceMesh& m = c.mesh(); return doubleArray(m.edgeDihedralsDeg(), {E(m)}))
MESH_METHOD(mEdgeLengths, "edgeLengths", const SurfaceMesh& m = c.mesh(); return doubleArray(m.edgeLengths(), {E(m)}))

// ---------------------------------------------------------------- whole-mesh measures

MESH_METHOD(mAverageEdgeLength, "averageEdgeLength", return num(c.mesh().averageEdgeLength()))
MESH_METHOD(mArea, "area", return num(c.mesh().area()))
MESH_METHOD(mVolume, "volume", return num(c.mesh().volume()))
MESH_METHOD(mBounds, "bounds",
            const auto b = c.mesh().bounds();
            return doubleArray({b[0][0], b[0][1], b[0][2], b[1][0], b[1][1], b[1][2]}, {2, 3}))
MESH_METHOD(mCentroid, "centroid", return vec3(c.mesh().centroid()))

// ---------------------------------------------------------------- topology

MESH_METHOD(mComponentCount, "componentCount", return integer(c.mesh().componentCount()))
MESH_METHOD(mComponentLabels, "componentLabels", return intArray(c.mesh().componentLabels()))
MESH_METHOD(mBoundaryLoopCount, "boundaryLoopCount", return integer(static_cast<int64_t>(c.mesh().boundaryLoops().size())))
MESH_METHOD(mBoundaryLoopIndices, "boundaryLoopIndices",
            auto loops = c.mesh().boundaryLoops();
            auto out = makeCollection();
            for (auto& l : loops) out->items.push_back(intArray(std::move(l)));
            return out.value())
MESH_METHOD(mBoundaryLoops, "boundaryLoops",
            const SurfaceMesh& m = c.mesh();
            auto out = makeCollection();
            for (const auto& loop : m.boundaryLoops()) {
              geom::CurveNetwork net;
              for (int64_t v : loop) net.addNode(m.position(v));
              const auto n = static_cast<int64_t>(loop.size());
              for (int64_t k = 0; k < n; ++k) net.addEdge(k, (k + 1) % n);
              std::vector<double> ids(loop.begin(), loop.end());
              net.setNodeProperty("vertex", 1, std::move(ids));
              out->items.push_back(curveNetworkValue(std::move(net)));
            }
            return out.value())
MESH_METHOD(mEuler, "eulerCharacteristic", return integer(c.mesh().eulerCharacteristic()))
MESH_METHOD(mGenus, "genus", return integer(c.mesh().genus()))
MESH_METHOD(mIsClosed, "isClosed", return boolean(c.mesh().isClosed()))
MESH_METHOD(mIsManifold, "isManifold", return boolean(c.mesh().isManifold()))

// ---------------------------------------------------------------- edits

// Edits check their own legality (an illegal one changes nothing); views are copied
// first either way, which a read of them cannot tell apart.
MESH_METHOD(mEdgeSplit, "edgeSplit", return integer(c.edit().edgeSplit(c.id(1))))
MESH_METHOD(mEdgeCollapse, "edgeCollapse", return boolean(c.edit().edgeCollapse(c.id(1))))
MESH_METHOD(mEdgeFlip, "edgeFlip",
            const bool force = c.g.count() > 2 && c.g.boolean(2);
            return boolean(c.edit().edgeFlip(c.id(1), force)))
MESH_METHOD(mIsCollapseOk, "isCollapseOk", return boolean(c.mesh().isCollapseOk(c.id(1))))
MESH_METHOD(mIsFlipOk, "isFlipOk", return boolean(c.mesh().isFlipOk(c.id(1))))
MESH_METHOD(mCompact, "compact", c.edit().compact(); return none())
MESH_METHOD(mTriangulate, "triangulate", c.edit().triangulate(); return none())
MESH_METHOD(mLoopSubdivide, "subdivideLoop",
            const int64_t it = c.id(1);
            if (it < 0 || it > 12) throwError(errc::Value, "surfaceMesh.subdivideLoop: iterations must be in 0..12, got " + std::to_string(it));
            // Each step multiplies the faces by 4: refuse up front what the heap limit would refuse after.
            const double faces = static_cast<double>(c.mesh().faceCount()) * std::pow(4.0, static_cast<double>(it));
            if (faces > 1e8) throwError(errc::Runtime, "out of memory: subdivideLoop(" + std::to_string(it) + ") would make " + std::to_string(static_cast<int64_t>(faces)) + " faces");
            geomb::reserveBudget(faces * geomb::kBytesPerMeshFace);
            c.edit().loopSubdivide(static_cast<int>(it)); return none())
MESH_METHOD(mTaubinSmooth, "taubinSmooth",
            bool cotan = false;
            if (c.g.count() > 4) {
              const std::string w = c.g.str(4);
              if (w != "uniform" && w != "cotan") throwError(errc::Value, "surfaceMesh.taubinSmooth: weights must be \"uniform\" or \"cotan\", got \"" + w + "\"");
              cotan = w == "cotan";
            }
            const int64_t it = c.id(1);
            if (it > 100000) throwError(errc::Value, "surfaceMesh.taubinSmooth: iterations must be in 0..100000, got " + std::to_string(it));
            c.edit().taubinSmooth(static_cast<int>(it), c.g.number(2), c.g.number(3), cotan); return none())
MESH_METHOD(mTranslate, "translate", const auto t = geomb::vec3Arg(c.g, 1, "surfaceMesh.translate"); c.edit().translate(t); return none())
MESH_METHOD(mScale, "scale",
            geom::Vec3 s;
            if (c.g[1].isNumber()) { const double k = c.g.number(1); s = {k, k, k}; }
            else s = geomb::vec3Arg(c.g, 1, "surfaceMesh.scale");
            const geom::Vec3 center = c.g.count() > 2 ? geomb::vec3Arg(c.g, 2, "surfaceMesh.scale") : geom::Vec3{0, 0, 0};
            c.edit().scale(s, center); return none())
MESH_METHOD(mRotate, "rotate",
            const auto axis = geomb::vec3Arg(c.g, 1, "surfaceMesh.rotate");
            const double deg = c.g.number(2);
            const geom::Vec3 center = c.g.count() > 3 ? geomb::vec3Arg(c.g, 3, "surfaceMesh.rotate") : geom::Vec3{0, 0, 0};
            c.edit().rotate(axis, deg, center); return none())
MESH_METHOD(mTransform, "transform",
            const std::vector<double> m = geomb::rowsArg(c.g, 1, 4, 4, "surfaceMesh.transform");
            std::array<double, 16> t;
            std::copy(m.begin(), m.end(), t.begin());
            c.edit().transform(t); return none())
MESH_METHOD(mCopy, "copy", return meshValue(SurfaceMesh(c.mesh())))
Value mMerge(NativeContext&, Value* a, int n) {
  return call(a, n, "surfaceMesh.merge", [&](Call& c) -> Value {
    const SurfaceMesh other = c.g.native<MeshObject>(1)->mesh;  // a copy: merging a mesh into itself
    c.edit().merge(other);
    return none();
  });
}

// ---------------------------------------------------------------- properties

constexpr const char* kSetName[] = {"surfaceMesh.setVertexProperty", "surfaceMesh.setEdgeProperty", "surfaceMesh.setFaceProperty"};
constexpr const char* kGetName[] = {"surfaceMesh.getVertexProperty", "surfaceMesh.getEdgeProperty", "surfaceMesh.getFaceProperty"};

template <MeshElement K>
Value setProp(NativeContext&, Value* a, int n) {
  const char* what = kSetName[static_cast<int>(K)];
  return call(a, n, what, [&](Call& c) -> Value {
    const std::string& name = c.g.str(1);
    ArrayObject* arr = c.g.array(2);
    const int width = arr->rank() == 2 ? static_cast<int>(arr->shape[1]) : 1;
    const SurfaceMesh& m = c.mesh();
    const int64_t count = K == MeshElement::Vertex ? V(m) : K == MeshElement::Edge ? E(m) : F(m);
    std::vector<double> v = geomb::rowsArg(c.g, 2, count, width, what);
    c.edit().setProperty(K, name, width, v);
    return none();
  });
}

template <MeshElement K>
Value getProp(NativeContext&, Value* a, int n) {
  return call(a, n, kGetName[static_cast<int>(K)], [&](Call& c) -> Value {
    int width = 1;
    std::vector<double> v = c.mesh().property(K, c.g.str(1), &width);
    const int64_t rows = static_cast<int64_t>(v.size()) / width;
    return width == 1 ? doubleArray(std::move(v), {rows}) : doubleArray(std::move(v), {rows, width});
  });
}

MESH_METHOD(mPropertyNames, "propertyNames",
            auto out = makeCollection();
            for (auto k : {MeshElement::Vertex, MeshElement::Edge, MeshElement::Face})
              for (auto& s : c.mesh().propertyNames(k))
                out->items.push_back(makeString(std::string(k == MeshElement::Vertex ? "vertex:" : k == MeshElement::Edge ? "edge:" : "face:") + s));
            return out.value())

// ---------------------------------------------------------------- I/O

MESH_METHOD(mSave, "save",
            geom::writeMesh(c.g.str(1), c.mesh().toSoup()); return boolean(true))

MESH_METHOD(mLoadReport, "loadReport",
            const geom::LoadReport& r = c.mesh().loadReport();
            auto t = makeTable();
            t->put(makeString("file"), makeString(r.file));
            t->put(makeString("format"), makeString(r.format));
            t->put(makeString("verticesMerged"), integer(r.verticesMerged));
            t->put(makeString("facesDropped"), integer(r.facesDropped));
            t->put(makeString("nonFiniteVertices"), integer(r.nonFiniteVertices));
            auto notes = makeCollection();
            for (const auto& s : r.notes) notes->items.push_back(makeString(s));
            t->put(makeString("notes"), notes.value());
            return t.value())

#undef MESH_METHOD

Value loadMesh(NativeContext& ctx, const std::string& path, const char* what) {
  return guarded(what, [&] {
    geom::LoadReport report;
    geom::PolygonSoup soup = geom::readMesh(path, &report);
    report.file = path;
    SurfaceMesh m = SurfaceMesh::fromSoup(std::move(soup), &report);
    if (report.facesDropped || report.nonFiniteVertices) {  // welding STL corners is normal: no warning
      std::string msg = "warning: " + path + ":";
      for (const auto& s : report.notes) msg += " " + s + ";";
      msg.back() = '\n';
      ctx.warn(msg);
    }
    return meshValue(std::move(m));
  });
}

Value fLoad(NativeContext& ctx, Value* a, int n) {
  Args g(a, n, "geometry/surface_mesh::load");
  return loadMesh(ctx, g.str(0), "load");
}
Value cNew(NativeContext&, Value*, int) { return meshValue(SurfaceMesh()); }
Value cLoad(NativeContext& ctx, Value* a, int n) {
  Args g(a, n, "surfaceMesh");
  return loadMesh(ctx, g.str(0), "surfaceMesh");
}

Value fFromArrays(NativeContext&, Value* a, int n) {
  Args g(a, n, "geometry/surface_mesh::fromArrays");
  return guarded("fromArrays", [&] {
    ArrayObject* P = g.array(0);
    ArrayObject* T = g.array(1);
    if (P->rank() != 2 || P->shape[1] != 3 || P->dtype == DType::Bool) {
      throwError(errc::Value, "fromArrays: positions must be a numeric [V,3] array, got shape " + shapeString(P->shape));
    }
    if (T->rank() != 2 || T->shape[1] < 3 || T->dtype != DType::Int) {
      throwError(errc::Value, "fromArrays: faces must be an int [F,k] array with k >= 3, got " +
                                  std::string(dtypeName(T->dtype)) + " of shape " + shapeString(T->shape));
    }
    geom::PolygonSoup s;
    s.positions.resize(static_cast<size_t>(P->size()));
    for (int64_t i = 0; i < P->size(); ++i) {
      const double x = P->getDouble(i);
      if (!std::isfinite(x)) throwError(errc::Value, "fromArrays: position " + std::to_string(i / 3) + " is not finite");
      s.positions[static_cast<size_t>(i)] = x;
    }
    const int64_t k = T->shape[1];
    const int64_t nv = s.vertexCount();
    for (int64_t f = 0; f < T->shape[0]; ++f) {
      const int64_t* ids = T->i.cdata() + f * k;
      for (int64_t j = 0; j < k; ++j)
        if (ids[j] < 0 || ids[j] >= nv) {
          throwError(errc::Bounds, "fromArrays: face " + std::to_string(f) + " uses vertex " + std::to_string(ids[j]) +
                                       " (there are " + std::to_string(nv) + ")");
        }
      s.addFace(ids, k);
    }
    geom::LoadReport r;
    r.format = "arrays";
    SurfaceMesh m = SurfaceMesh::fromSoup(std::move(s), &r);
    if (r.facesDropped) {
      throwError(errc::Value, "fromArrays: " + std::to_string(r.facesDropped) + " faces cannot form a manifold mesh (" +
                                  r.notes.front() + ")");
    }
    return meshValue(std::move(m));
  });
}

template <class Make>
Value generated(const char* what, double faces, Make&& make) {
  geomb::reserveBudget(faces * geomb::kBytesPerMeshFace);
  return guarded(what, [&] { return meshValue(make()); });
}

int intIn(const Args& g, int k, const char* what) {
  const int64_t x = g.integer(k);
  if (x < -1000000 || x > 100000000) throwError(errc::Value, std::string(what) + ": " + std::to_string(x) + " is out of range");
  return static_cast<int>(x);
}

Value fBox(NativeContext&, Value* a, int n) {
  Args g(a, n, "box");
  return generated("box", 12, [&] { return geom::makeBox({g.number(0), g.number(1), g.number(2)}); });
}
Value fIcosphere(NativeContext&, Value* a, int n) {
  Args g(a, n, "icosphere");
  const int64_t s = g.integer(1);
  return generated("icosphere", 20.0 * std::pow(4.0, static_cast<double>(std::min<int64_t>(s, 20))), [&] { return geom::makeIcosphere(g.number(0), intIn(g, 1, "icosphere")); });
}
Value fUVSphere(NativeContext&, Value* a, int n) {
  Args g(a, n, "uvSphere");
  return generated("uvSphere", 2.0 * static_cast<double>(g.integer(1)) * static_cast<double>(g.integer(2)), [&] { return geom::makeUVSphere(g.number(0), intIn(g, 1, "uvSphere"), intIn(g, 2, "uvSphere")); });
}
Value fCylinder(NativeContext&, Value* a, int n) {
  Args g(a, n, "cylinder");
  return generated("cylinder", 2.0 * static_cast<double>(g.integer(2)), [&] { return geom::makeCylinder(g.number(0), g.number(1), intIn(g, 2, "cylinder"), true); });
}
Value fTorus(NativeContext&, Value* a, int n) {
  Args g(a, n, "torus");
  return generated("torus", static_cast<double>(g.integer(2)) * static_cast<double>(g.integer(3)), [&] {
    return geom::makeTorus(g.number(0), g.number(1), intIn(g, 2, "torus"), intIn(g, 3, "torus"));
  });
}
Value fPlaneGrid(NativeContext&, Value* a, int n) {
  Args g(a, n, "planeGrid");
  return generated("planeGrid", static_cast<double>(g.integer(2)) * static_cast<double>(g.integer(3)), [&] {
    return geom::makePlaneGrid(g.number(0), g.number(1), intIn(g, 2, "planeGrid"), intIn(g, 3, "planeGrid"));
  });
}
Value fAverageEdgeLength(NativeContext&, Value* a, int n) {
  Args g(a, n, "averageEdgeLength");
  return num(g.native<MeshObject>(0)->mesh.averageEdgeLength());
}

}  // namespace

void registerSurfaceMesh(Registry& r) {
  const char* M = "geometry/surface_mesh";
  r.addModule(M, "Surface meshes: loading (STL, OBJ, OFF, PLY), construction from arrays, generators.");
  native::addFunctions(r, M, {
      {"load", "(string) -> surfaceMesh", fLoad, "load(path): a mesh from .stl (ASCII or binary), .obj, .off or .ply; repairs (welded STL corners, dropped faces) are reported on stderr and by loadReport()."},
      {"fromArrays", "(array, array) -> surfaceMesh", fFromArrays, "fromArrays(positions [V,3], faces int [F,k]): a mesh of k-gons (k >= 3)."},
      {"box", "(double, double, double) -> surfaceMesh", fBox, "box(sx, sy, sz): 12 triangles centred at the origin."},
      {"icosphere", "(double, int) -> surfaceMesh", fIcosphere, "icosphere(radius, subdivisions): 20 * 4^s triangles."},
      {"uvSphere", "(double, int, int) -> surfaceMesh", fUVSphere, "uvSphere(radius, slices, stacks): quads with triangle caps."},
      {"cylinder", "(double, double, int) -> surfaceMesh", fCylinder, "cylinder(radius, height, segments): quads around, polygon caps, axis z."},
      {"torus", "(double, double, int, int) -> surfaceMesh", fTorus, "torus(R, r, majorSegments, minorSegments): quads, genus 1."},
      {"planeGrid", "(double, double, int, int) -> surfaceMesh", fPlaneGrid, "planeGrid(width, height, nx, ny): an open grid of quads in z = 0."},
      {"averageEdgeLength", "(surfaceMesh) -> double", fAverageEdgeLength, "Mean length of the mesh's edges."},
  });

  r.type({"surfaceMesh", {}, "", "A polygonal surface mesh (OpenMesh half-edge structure, double precision)."})
      .constructor("() -> surfaceMesh", "An empty mesh.", cNew)
      .constructor("(string) -> surfaceMesh", "surfaceMesh m(path): loads a mesh file (as load).", cLoad)
      .query<mVertexCount>("vertexCount", "() -> int", "Vertex slots (deleted ones count until compact()).")
      .query<mEdgeCount>("edgeCount", "() -> int", "Edge slots (deleted ones count until compact()).")
      .query<mFaceCount>("faceCount", "() -> int", "Face slots (deleted ones count until compact()).")
      .query<mBoundaryEdgeCount>("boundaryEdgeCount", "() -> int", "Edges with a face on one side only.")
      .query<mIsBoundaryEdge>("isBoundaryEdge", "(int) -> bool", "Whether edge e lies on the boundary.")
      .query<mIsBoundaryVertex>("isBoundaryVertex", "(int) -> bool", "Whether vertex v lies on the boundary.")
      .method<mIsTriangleMesh>("isTriangleMesh", "() -> bool", "Whether every face is a triangle.")
      .query<mIsVertexDeleted>("isVertexDeleted", "(int) -> bool", "Whether vertex v was removed by an edit (until compact()).")
      .query<mIsEdgeDeleted>("isEdgeDeleted", "(int) -> bool", "Whether edge e was removed by an edit (until compact()).")
      .query<mIsFaceDeleted>("isFaceDeleted", "(int) -> bool", "Whether face f was removed by an edit (until compact()).")
      .method<mToString>("toString", "() -> string", "\"surfaceMesh(V=.., E=.., F=..)\".")
      .query<mGetPosition>("getPosition", "(int) -> array<double,1>", "Position of vertex v as [x, y, z] (a copy).")
      .method<mSetPosition>("setPosition", "(int, array) -> none", "Moves vertex v to [x, y, z].")
      .method<mPositionsArray>("positionsArray", "() -> array<double,2>", "All positions [V,3]: a view of the mesh's memory, copy-on-write.")
      .method<mFacesArray>("facesArray", "() -> array<int,2>", "Triangles [F,3] (triangle meshes; deleted faces are -1 rows).")
      .method<mFaceSizes>("faceSizes", "() -> array<int,1>", "Vertices per face [F] (0 for deleted faces).")
      .method<mFacesFlat>("facesFlat", "() -> array<int,1>", "The live faces' vertex ids one after another (split with faceSizes()).")
      .query<mEdgeLength>("edgeLength", "(int) -> double", "Length of edge e.")
      .query<mEdgeDihedralDeg>("edgeDihedralDeg", "(int) -> double", "Angle between the normals of the faces at edge e, in degrees: 0 flat, 90 at a right-angled crease; 0 on the boundary.")
      .method<mEdgeVerticesArray>("edgeVerticesArray", "() -> array<int,2>", "Both end vertices of every edge [E,2] (a fresh array).")
      .query<mEdgeVertices>("edgeVertices", "(int) -> array<int,1>", "The two end vertices of edge e.")
      .query<mVertexNeighbors>("vertexNeighbors", "(int) -> array<int,1>", "Vertices joined to v by an edge.")
      .query<mVertexFaces>("vertexFaces", "(int) -> array<int,1>", "Faces around vertex v.")
      .query<mFaceVertices>("faceVertices", "(int) -> array<int,1>", "Corners of face f, counter-clockwise.")
      .query<mEdgeFaces>("edgeFaces", "(int) -> array<int,1>", "The two faces at edge e (-1 on the boundary side).")
      .query<mFaceNeighbors>("faceNeighbors", "(int) -> array<int,1>", "The face across each edge of f (-1 at the boundary).")
      .method<mVertexNormals>("vertexNormals", "() -> array<double,2>", "Unit vertex normals [V,3]: the normalised sum of the incident faces' unit normals (as OpenMesh computes them).")
      .method<mVertexAreas>("vertexAreas", "() -> array<double,1>", "Mixed Voronoi vertex areas [V] (1/k of each k-gon on polygons).")
      .method<mGaussianCurvature>("gaussianCurvature", "() -> array<double,1>", "Angle defect over vertex area [V]; K * A sums to 2 pi chi.")
      .method<mAngleDefects>("angleDefects", "() -> array<double,1>", "2 pi (pi at the boundary) minus the corner angles at each vertex [V].")
      .method<mMeanCurvature>("meanCurvature", "() -> array<double,1>", "Signed mean curvature [V] (triangles; 1/r on a sphere of radius r).")
      .method<mLaplaceCotan>("laplaceCotan", "() -> array<double,2>", "Normalised cotangent Laplacian [V,3]: cotan-weighted mean of the neighbours minus the vertex (0 at the boundary); p + lambda L is a stable smoothing step for 0 < lambda <= 1. Triangles.")
      .method<mFaceNormals>("faceNormals", "() -> array<double,2>", "Unit face normals [F,3].")
      .method<mFaceAreas>("faceAreas", "() -> array<double,1>", "Face areas [F].")
      .method<mEdgeDihedrals>("edgeDihedralsDeg", "() -> array<double,1>", "edgeDihedralDeg of every edge [E].")
      .method<mEdgeLengths>("edgeLengths", "() -> array<double,1>", "Length of every edge [E].")
      .method<mAverageEdgeLength>("averageEdgeLength", "() -> double", "Mean edge length.")
      .method<mArea>("area", "() -> double", "Total surface area.")
      .method<mVolume>("volume", "() -> double", "Enclosed volume of a closed mesh (tgValueError otherwise).")
      .method<mBounds>("bounds", "() -> array<double,2>", "[[minx, miny, minz], [maxx, maxy, maxz]].")
      .method<mCentroid>("centroid", "() -> array<double,1>", "Area-weighted centroid of the surface.")
      .method<mComponentCount>("componentCount", "() -> int", "Connected components (isolated vertices count).")
      .method<mComponentLabels>("componentLabels", "() -> array<int,1>", "Component of each vertex [V], numbered in order of first vertex.")
      .method<mBoundaryLoopCount>("boundaryLoopCount", "() -> int", "Closed loops of boundary edges.")
      .method<mBoundaryLoopIndices>("boundaryLoopIndices", "() -> collection", "Each boundary loop as an int array of vertex ids.")
      .method<mBoundaryLoops>("boundaryLoops", "() -> collection", "Each boundary loop as a closed curveNetwork (node property \"vertex\": the mesh vertex id).")
      .method<mEuler>("eulerCharacteristic", "() -> int", "V - E + F.")
      .method<mGenus>("genus", "() -> int", "(2C - chi - b) / 2 for C components and b boundary loops.")
      .method<mIsClosed>("isClosed", "() -> bool", "No boundary edges.")
      .method<mIsManifold>("isManifold", "() -> bool", "Every vertex has a single fan of faces.")
      .method<mEdgeSplit>("edgeSplit", "(int) -> int", "Splits edge e at its midpoint (triangles); returns the new vertex id (-1 for a deleted edge).")
      .method<mEdgeCollapse>("edgeCollapse", "(int) -> bool", "Merges the ends of e at its midpoint (at the boundary end if one is on the boundary); false, mesh unchanged, when illegal. Elements are marked deleted until compact().")
      .method<mEdgeFlip>("edgeFlip", "(int) -> bool", "Turns edge e to the other diagonal of its two triangles (ids kept) when that is legal (isFlipOk) and brings the four vertices' valences closer to 6 (4 on the boundary), as isotropic remeshing wants; false otherwise, mesh unchanged.")
      .method<mEdgeFlip>("edgeFlip", "(int, bool) -> bool", "edgeFlip(e, true): any legal flip.")
      .query<mIsCollapseOk>("isCollapseOk", "(int) -> bool", "Whether edgeCollapse(e) would succeed.")
      .query<mIsFlipOk>("isFlipOk", "(int) -> bool", "Whether edgeFlip(e) would succeed.")
      .method<mCompact>("compact", "() -> none", "Drops deleted elements and renumbers densely (properties follow).")
      .method<mTriangulate>("triangulate", "() -> none", "Splits every polygon into a fan of triangles.")
      .method<mLoopSubdivide>("subdivideLoop", "(int) -> none", "Loop subdivision, n times (triangles).")
      .method<mTaubinSmooth>("taubinSmooth", "(int, double, double) -> none", "taubinSmooth(iterations, lambda, mu): Taubin lambda|mu smoothing with the uniform Laplacian (e.g. 10, 0.5, -0.53); boundary vertices stay.")
      .method<mTaubinSmooth>("taubinSmooth", "(int, double, double, string) -> none", "taubinSmooth(iterations, lambda, mu, weights): weights \"uniform\" or \"cotan\" (the normalised cotangent Laplacian of laplaceCotan, triangles).")
      .method<mTranslate>("translate", "(array) -> none", "Moves every vertex by [dx, dy, dz].")
      .method<mScale>("scale", "(double) -> none", "Scales about the origin.")
      .method<mScale>("scale", "(array) -> none", "Scales each axis about the origin.")
      .method<mScale>("scale", "(array, array) -> none", "scale(factors, center).")
      .method<mRotate>("rotate", "(array, double) -> none", "rotate(axis, degrees) about the origin (right-handed).")
      .method<mRotate>("rotate", "(array, double, array) -> none", "rotate(axis, degrees, center).")
      .method<mTransform>("transform", "(array) -> none", "Applies a 4x4 affine matrix (row-major) to every vertex.")
      .method<mCopy>("copy", "() -> surfaceMesh", "A deep copy.")
      .method<mMerge>("merge", "(surfaceMesh) -> none", "Appends the other mesh's vertices and faces.")
      .method<setProp<MeshElement::Vertex>>("setVertexProperty", "(string, array) -> none", "Named per-vertex values: [V] or [V,3].")
      .method<getProp<MeshElement::Vertex>>("getVertexProperty", "(string) -> array", "A named per-vertex property.")
      .method<setProp<MeshElement::Face>>("setFaceProperty", "(string, array) -> none", "Named per-face values: [F] or [F,3].")
      .method<getProp<MeshElement::Face>>("getFaceProperty", "(string) -> array", "A named per-face property.")
      .method<setProp<MeshElement::Edge>>("setEdgeProperty", "(string, array) -> none", "Named per-edge values: [E] or [E,3].")
      .method<getProp<MeshElement::Edge>>("getEdgeProperty", "(string) -> array", "A named per-edge property.")
      .method<mPropertyNames>("propertyNames", "() -> collection", "\"vertex:name\", \"edge:name\", \"face:name\" of every property.")
      .method<mSave>("save", "(string) -> bool", "Writes the live elements to .stl (binary), .obj, .off or .ply by extension; true, or tgIOError.")
      .method<mLoadReport>("loadReport", "() -> table", "What loading repaired: file, format, verticesMerged, facesDropped, nonFiniteVertices, notes.");
}

}  // namespace tg
