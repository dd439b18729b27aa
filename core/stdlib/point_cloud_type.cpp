// The `pointCloud` and `curveNetwork` types and the "geometry/pointcloud" and
// "geometry/curve" modules: bindings of geom::PointCloud, geom::CurveNetwork and their
// kernels. positionsArray() (and a network's edgesArray()) are views of the object's
// memory (copy-on-write); every other array is a fresh result.
#include "stdlib/point_cloud_type.h"

#include "geom/curve_intersections.h"
#include "geom/curve_ops.h"
#include "geom/point_cloud_io.h"
#include "geom/point_cloud_normals.h"
#include "geom/point_generators.h"
#include "geom/surface_sampling.h"
#include "geom/voxel_downsample.h"
#include "stdlib/geom_util.h"
#include "stdlib/stdlib.h"
#include "stdlib/surface_mesh_type.h"

namespace tg {

const NativeType PointCloudObject::kType{"pointCloud"};
const NativeType CurveNetworkObject::kType{"curveNetwork"};

namespace {
size_t propertyBytes(const geom::PropertyTable& t) {
  size_t n = 0;
  for (const auto& [name, p] : t.all()) n += p.values.capacity() * sizeof(double);
  return n;
}
}  // namespace

size_t PointCloudObject::byteSize() const {
  // The positions, the properties and (when built) a kD-tree of about 2 ints per point.
  return cloud.positions().capacity() * sizeof(double) + propertyBytes(cloud.properties()) +
         static_cast<size_t>(cloud.size()) * 16;
}

Value PointCloudObject::iterItem(int64_t i) const {
  const geom::Point3 p = cloud.point(i);
  return geomb::doubleArray({p[0], p[1], p[2]}, {3});
}

size_t CurveNetworkObject::byteSize() const {
  return net.positions().capacity() * sizeof(double) + net.edges().capacity() * sizeof(int64_t) +
         static_cast<size_t>(net.nodeCount()) * 16;
}

Value pointCloudValue(geom::PointCloud&& c) { return geomb::nativeHolding(&PointCloudObject::cloud, std::move(c)); }
Value curveNetworkValue(geom::CurveNetwork&& n) { return geomb::nativeHolding(&CurveNetworkObject::net, std::move(n)); }

namespace {

using geomb::doubleArray;
using geomb::guarded;
using geomb::intArray;
using native::Args;

Value none() { return Value(); }
Value vec3(const geom::Point3& p) { return doubleArray({p[0], p[1], p[2]}, {3}); }
Value box(const geom::Box3& b) {
  return doubleArray({b.min[0], b.min[1], b.min[2], b.max[0], b.max[1], b.max[2]}, {2, 3});
}

template <class T>
using On = geomb::MethodCall<T>;

template <class T, class F>
Value call(Value* a, int n, const char* what, F&& f) {
  return geomb::methodCall<On<T>>(a, n, what, std::forward<F>(f));
}

std::vector<double> pointsArg(const Args& g, int k, const char* what) {
  ArrayObject* a = g.array(k);
  if (a->rank() != 2 || a->shape[1] != 3 || a->dtype == DType::Bool) {
    throwError(errc::Value, std::string(what) + ": expected a numeric [N,3] array of points, got shape " + shapeString(a->shape));
  }
  return geomb::rowsArg(g, k, a->shape[0], 3, what);
}

Value property(const geom::Property& p, int64_t rows) {
  std::vector<double> v = p.values;
  return p.width == 1 ? doubleArray(std::move(v), {rows}) : doubleArray(std::move(v), {rows, p.width});
}

// (name, values [N] or [N,w]) as a width and a flat vector.
std::vector<double> propertyArg(const Args& g, int k, int64_t rows, int* width, const char* what) {
  ArrayObject* a = g.array(k);
  *width = a->rank() == 2 ? static_cast<int>(a->shape[1]) : 1;
  return geomb::rowsArg(g, k, rows, *width, what);
}

// ---------------------------------------------------------------- pointCloud

#define PC_METHOD(fn, what, ...) \
  Value fn(NativeContext&, Value* a, int n) { return call<PointCloudObject>(a, n, "pointCloud." what, [&](On<PointCloudObject>& c) -> Value { __VA_ARGS__; }); }

PC_METHOD(pSize, "size", return Value::integer(c.obj->cloud.size()))
PC_METHOD(pAddPoint, "addPoint",
          geom::Point3 p;
          if (c.g.count() == 2) p = geomb::vec3Arg(c.g, 1, "pointCloud.addPoint");
          else p = {c.g.number(1), c.g.number(2), c.g.number(3)};
          return Value::integer(c.edit().cloud.addPoint(p)))
PC_METHOD(pGetPoint, "getPoint", return vec3(c.obj->cloud.point(c.g.integer(1))))
PC_METHOD(pSetPoint, "setPoint",
          const auto p = geomb::vec3Arg(c.g, 2, "pointCloud.setPoint");
          c.edit().cloud.setPoint(c.g.integer(1), p); return none())
PC_METHOD(pBounds, "getBounds", return box(c.obj->cloud.bounds()))
PC_METHOD(pPositions, "positionsArray",
          const auto& cl = c.obj->cloud;
          return makeArrayView(cl.positionsData(), {cl.size(), 3}, c.self, c.obj).value())
PC_METHOD(pKnn, "knn",
          const auto q = geomb::vec3Arg(c.g, 1, "pointCloud.knn");
          return intArray(c.obj->cloud.knn(q, c.g.integer(2)).indices))
PC_METHOD(pKnnDistances, "knnDistances",
          const auto q = geomb::vec3Arg(c.g, 1, "pointCloud.knnDistances");
          auto r = c.obj->cloud.knn(q, c.g.integer(2));
          const auto k = static_cast<int64_t>(r.distances.size());
          return doubleArray(std::move(r.distances), {k}))
PC_METHOD(pKnnAll, "knnAll",
          geomb::reserveBudget(static_cast<double>(c.obj->cloud.size()) * static_cast<double>(c.g.integer(1)) * 16.0);
          auto t = c.obj->cloud.knnAll(c.g.integer(1), false, 1);
          return intArray(std::move(t.indices), {t.rows, t.k}))
PC_METHOD(pRadius, "radiusSearch",
          const auto q = geomb::vec3Arg(c.g, 1, "pointCloud.radiusSearch");
          return intArray(c.obj->cloud.radiusSearch(q, c.g.number(2)).indices))
PC_METHOD(pNormals, "estimateNormals",
          const auto& cl = c.obj->cloud;
          const bool orient = c.g.count() < 3 || c.g.boolean(2);
          return doubleArray(geom::computeNormals(cl, c.g.integer(1), orient, 1), {cl.size(), 3}))
PC_METHOD(pVoxel, "voxelDownsample", return pointCloudValue(geom::voxelDownsample(c.obj->cloud, c.g.number(1))))
PC_METHOD(pSetProperty, "setProperty",
          int width = 1;
          auto v = propertyArg(c.g, 2, c.obj->cloud.size(), &width, "pointCloud.setProperty");
          c.edit().cloud.setProperty(c.g.str(1), width, std::move(v)); return none())
PC_METHOD(pGetProperty, "getProperty", return property(c.obj->cloud.property(c.g.str(1)), c.obj->cloud.size()))
PC_METHOD(pSave, "save", geom::writePointCloud(c.obj->cloud, c.g.str(1)); return Value::boolean(true))
PC_METHOD(pCopy, "copy", return pointCloudValue(geom::PointCloud(c.obj->cloud)))
PC_METHOD(pToString, "toString", return makeString(c.obj->describe()))
#undef PC_METHOD

Value pcNew(NativeContext&, Value*, int) { return pointCloudValue(geom::PointCloud()); }
Value pcFromArray(NativeContext&, Value* a, int n) {
  Args g(a, n, "pointCloud");
  return guarded("pointCloud", [&] { return pointCloudValue(geom::PointCloud(pointsArg(g, 0, "pointCloud"))); });
}
Value pcLoad(NativeContext&, Value* a, int n) {
  Args g(a, n, "load");
  return guarded("load", [&] { return pointCloudValue(geom::readPointCloud(g.str(0))); });
}
Value pcGenerateSphere(NativeContext&, Value* a, int n) {
  Args g(a, n, "generateSphere");
  return guarded("generateSphere", [&] {
    const geom::Point3 center = g.count() > 2 ? geomb::vec3Arg(g, 2, "generateSphere") : geom::Point3{0, 0, 0};
    geomb::reserveBudget(static_cast<double>(g.integer(0)) * 48.0);
    return pointCloudValue(geom::generateSphere(g.integer(0), g.number(1), center));
  });
}

// Triangles of a mesh as the flat arrays the samplers take.
void meshTriangles(const geom::SurfaceMesh& m, std::vector<double>* V, std::vector<int64_t>* F, const char* what) {
  if (!m.isTriangleMesh()) throwError(errc::Value, std::string(what) + ": the mesh has polygons: triangulate() first");
  geom::PolygonSoup s = m.toSoup();
  *V = std::move(s.positions);
  *F = std::move(s.faceIndices);
}

Value pcSampleSurface(NativeContext&, Value* a, int n) {
  Args g(a, n, "sampleSurface");
  return guarded("sampleSurface", [&] {
    std::vector<double> V;
    std::vector<int64_t> F;
    meshTriangles(g.native<MeshObject>(0)->mesh, &V, &F, "sampleSurface");
    const uint64_t seed = g.count() > 2 ? static_cast<uint64_t>(g.integer(2)) : 0;
    geomb::reserveBudget(static_cast<double>(g.integer(1)) * 64.0);
    return pointCloudValue(geom::PointCloud(geom::sampleSurface(V, F, g.integer(1), seed).positions));
  });
}
Value pcPoissonDisk(NativeContext&, Value* a, int n) {
  Args g(a, n, "poissonDiskSample");
  return guarded("poissonDiskSample", [&] {
    std::vector<double> V;
    std::vector<int64_t> F;
    meshTriangles(g.native<MeshObject>(0)->mesh, &V, &F, "poissonDiskSample");
    const uint64_t seed = g.count() > 2 ? static_cast<uint64_t>(g.integer(2)) : 0;
    const double r = g.number(1);
    if (r > 0) geomb::reserveBudget(30.0 * g.native<MeshObject>(0)->mesh.area() / (r * r) * 64.0);
    return pointCloudValue(geom::PointCloud(geom::poissonDiskSample(V, F, r, seed).positions));
  });
}

// ---------------------------------------------------------------- curveNetwork

#define CN_METHOD(fn, what, ...) \
  Value fn(NativeContext&, Value* a, int n) { return call<CurveNetworkObject>(a, n, "curveNetwork." what, [&](On<CurveNetworkObject>& c) -> Value { __VA_ARGS__; }); }

CN_METHOD(cAddNode, "addNode",
          geom::Point3 p;
          if (c.g.count() == 2) p = geomb::vec3Arg(c.g, 1, "curveNetwork.addNode");
          else p = {c.g.number(1), c.g.number(2), c.g.number(3)};
          return Value::integer(c.edit().net.addNode(p)))
CN_METHOD(cAddEdge, "addEdge", return Value::integer(c.edit().net.addEdge(c.g.integer(1), c.g.integer(2))))
CN_METHOD(cBuildFromArrays, "buildFromArrays",
          std::vector<double> P = pointsArg(c.g, 1, "curveNetwork.buildFromArrays");
          ArrayObject* E = c.g.array(2);
          if (E->dtype != DType::Int || E->rank() != 2 || E->shape[1] != 2) {
            throwError(errc::Value, "curveNetwork.buildFromArrays: edges must be an int [E,2] array, got " +
                                        std::string(dtypeName(E->dtype)) + " of shape " + shapeString(E->shape));
          }
          std::vector<int64_t> ev(E->i.cdata(), E->i.cdata() + E->size());
          c.edit().net.buildFromArrays(std::move(P), std::move(ev)); return none())
CN_METHOD(cBuildConnectivity, "buildConnectivity", c.obj->net.buildConnectivity(); return none())
CN_METHOD(cSplit, "splitIntersections",
          const double tol = c.g.count() > 1 ? c.g.number(1) : 0.0;
          return Value::integer(geom::splitIntersections(c.edit().net, tol)))
CN_METHOD(cLabels, "componentLabels", return intArray(c.obj->net.componentLabels()))
CN_METHOD(cComponents, "componentCount", return Value::integer(c.obj->net.componentCount()))
CN_METHOD(cNodeCount, "nodeCount", return Value::integer(c.obj->net.nodeCount()))
CN_METHOD(cEdgeCount, "edgeCount", return Value::integer(c.obj->net.edgeCount()))
CN_METHOD(cGetNode, "getNode", return vec3(c.obj->net.node(c.g.integer(1))))
CN_METHOD(cSetNode, "setNode",
          const auto p = geomb::vec3Arg(c.g, 2, "curveNetwork.setNode");
          c.edit().net.setNode(c.g.integer(1), p); return none())
CN_METHOD(cEdge, "edgeNodes", const auto e = c.obj->net.edge(c.g.integer(1)); return intArray({e[0], e[1]}))
CN_METHOD(cEdgeLength, "edgeLength", return Value::number(c.obj->net.edgeLength(c.g.integer(1))))
CN_METHOD(cPositions, "positionsArray",
          const auto& net = c.obj->net;
          return makeArrayView(net.positionsData(), {net.nodeCount(), 3}, c.self, c.obj).value())
CN_METHOD(cEdges, "edgesArray",
          const auto& net = c.obj->net;
          return makeArrayView(net.edgesData(), {net.edgeCount(), 2}, c.self, c.obj).value())
CN_METHOD(cSetProp, "setVertexProperty",
          int width = 1;
          auto v = propertyArg(c.g, 2, c.obj->net.nodeCount(), &width, "curveNetwork.setVertexProperty");
          c.edit().net.setNodeProperty(c.g.str(1), width, std::move(v)); return none())
CN_METHOD(cGetProp, "getVertexProperty", return property(c.obj->net.getNodeProperty(c.g.str(1)), c.obj->net.nodeCount()))
CN_METHOD(cAabb, "aabb", return box(c.obj->net.aabb()))
CN_METHOD(cLength, "length", return Value::number(c.obj->net.length()))
CN_METHOD(cCopy, "copy", return curveNetworkValue(geom::CurveNetwork(c.obj->net)))
CN_METHOD(cToString, "toString", return makeString(c.obj->describe()))
#undef CN_METHOD

Value cnNew(NativeContext&, Value*, int) { return curveNetworkValue(geom::CurveNetwork()); }

// A polyline given as a collection of points ([x, y] or [x, y, z] arrays or collections):
// the flat 3-D positions (z = 0 for 2-D) and the dimension the points had.
std::vector<double> polylineArg(const Args& g, int k, int* dim, const char* what) {
  const CollectionObject* c = g.collection(k);
  std::vector<double> out;
  out.reserve(3 * c->items.size());
  *dim = 0;
  for (size_t i = 0; i < c->items.size(); ++i) {
    const Value& p = c->items[i];
    double x[3] = {0, 0, 0};
    int d = -1;
    if (p.isKind(ObjKind::Array) && p.as<ArrayObject>()->dtype != DType::Bool && p.as<ArrayObject>()->rank() == 1) {
      const ArrayObject* a = p.as<ArrayObject>();
      d = static_cast<int>(a->size());
      if (d == 2 || d == 3)
        for (int j = 0; j < d; ++j) x[j] = a->getDouble(j);
    } else if (p.isKind(ObjKind::Collection)) {
      const auto& items = p.as<CollectionObject>()->items;
      d = static_cast<int>(items.size());
      for (int j = 0; j < d && j < 3; ++j) {
        if (!items[static_cast<size_t>(j)].isNumber()) d = -1;
        else x[j] = items[static_cast<size_t>(j)].toDouble();
      }
    }
    if ((d != 2 && d != 3) || (*dim && d != *dim)) {
      throwError(errc::Value, std::string(what) + ": point " + std::to_string(i) + " is not a " +
                                  (*dim ? std::to_string(*dim) + "-D" : std::string("2-D or 3-D")) + " point like the others");
    }
    *dim = d;
    out.insert(out.end(), x, x + 3);
  }
  return out;
}

Value polylineValue(const std::vector<double>& flat, int dim) {
  auto c = makeCollection();
  c->items.reserve(flat.size() / 3);
  for (size_t i = 0; i + 2 < flat.size(); i += 3) {
    std::vector<double> p(flat.begin() + static_cast<std::ptrdiff_t>(i), flat.begin() + static_cast<std::ptrdiff_t>(i) + dim);
    c->items.push_back(doubleArray(std::move(p), {dim}));
  }
  return c.value();
}

Value fTaubinPolyline(NativeContext&, Value* a, int n) {
  Args g(a, n, "taubinSmooth");
  return guarded("taubinSmooth", [&] {
    int dim = 0;
    std::vector<double> pts = polylineArg(g, 0, &dim, "taubinSmooth");
    if (pts.size() < 6) return polylineValue(pts, dim ? dim : 2);
    geom::CurveNetwork net = geom::buildPolyline(pts, false);
    const double lambda = g.count() > 2 ? g.number(2) : 0.5, mu = g.count() > 3 ? g.number(3) : -0.53;
    geom::taubinSmooth(net, g.integer(1), lambda, mu);
    return polylineValue(net.positions(), dim);
  });
}

Value fResamplePolyline(NativeContext&, Value* a, int n) {
  Args g(a, n, "resampleUniformCurve");
  return guarded("resampleUniformCurve", [&] {
    int dim = 0;
    std::vector<double> pts = polylineArg(g, 0, &dim, "resampleUniformCurve");
    const bool closed = g.count() > 2 && g.boolean(2);
    geomb::reserveBudget(static_cast<double>(g.integer(1)) * 96.0);
    return polylineValue(geom::resampleUniformCurve(pts, g.integer(1), closed), dim ? dim : 2);
  });
}

Value fPolylineFromPoints(NativeContext&, Value* a, int n) {
  Args g(a, n, "buildPolyline");
  return guarded("buildPolyline", [&] {
    int dim = 0;
    std::vector<double> pts = polylineArg(g, 0, &dim, "buildPolyline");
    return curveNetworkValue(geom::buildPolyline(pts, g.count() > 1 && g.boolean(1)));
  });
}

Value fTaubin(NativeContext&, Value* a, int n) {
  Args g(a, n, "taubinSmooth");
  return guarded("taubinSmooth", [&] {
    auto* o = g.native<CurveNetworkObject>(0);
    o->detachViews();
    const double lambda = g.count() > 2 ? g.number(2) : 0.5, mu = g.count() > 3 ? g.number(3) : -0.53;
    geom::taubinSmooth(o->net, g.integer(1), lambda, mu);
    return none();
  });
}
Value fResample(NativeContext&, Value* a, int n) {
  Args g(a, n, "resampleUniformCurve");
  return guarded("resampleUniformCurve", [&] {
    std::vector<double> pts = pointsArg(g, 0, "resampleUniformCurve");
    const int64_t count = g.integer(1);
    geomb::reserveBudget(static_cast<double>(count) * 24.0);
    const bool closed = g.count() > 2 && g.boolean(2);
    std::vector<double> out = geom::resampleUniformCurve(pts, count, closed);
    const auto rows = static_cast<int64_t>(out.size() / 3);
    return doubleArray(std::move(out), {rows, 3});
  });
}
Value fPolyline(NativeContext&, Value* a, int n) {
  Args g(a, n, "buildPolyline");
  return guarded("buildPolyline", [&] {
    return curveNetworkValue(geom::buildPolyline(pointsArg(g, 0, "buildPolyline"), g.count() > 1 && g.boolean(1)));
  });
}

}  // namespace

void registerPointCloud(Registry& r) {
  const char* M = "geometry/pointcloud";
  r.addModule(M, "Point clouds: generators, loading (.xyz, .pts, .ply), sampling of surface meshes.");
  native::addFunctions(r, M, {
      {"generateSphere", "(int, double) -> pointCloud", pcGenerateSphere, "generateSphere(n, radius): n points on a sphere about the origin (Fibonacci lattice, deterministic)."},
      {"generateSphere", "(int, double, array) -> pointCloud", pcGenerateSphere, "generateSphere(n, radius, center)."},
      {"load", "(string) -> pointCloud", pcLoad, "load(path): points from .xyz, .pts or .ply."},
      {"fromArray", "(array) -> pointCloud", pcFromArray, "fromArray(points [N,3])."},
      {"sampleSurface", "(surfaceMesh, int) -> pointCloud", pcSampleSurface, "sampleSurface(mesh, n): n area-weighted random points on a triangle mesh (seed 0)."},
      {"sampleSurface", "(surfaceMesh, int, int) -> pointCloud", pcSampleSurface, "sampleSurface(mesh, n, seed)."},
      {"poissonDiskSample", "(surfaceMesh, double) -> pointCloud", pcPoissonDisk, "poissonDiskSample(mesh, r): points on a triangle mesh at least r apart (seed 0)."},
      {"poissonDiskSample", "(surfaceMesh, double, int) -> pointCloud", pcPoissonDisk, "poissonDiskSample(mesh, r, seed)."},
  });
  r.type({"pointCloud", {}, "array<double,{3}>", "Points in 3-D with named per-point properties; kD-tree (nanoflann) built on the first query."})
      .constructor("() -> pointCloud", "An empty cloud.", pcNew)
      .constructor("(array) -> pointCloud", "pointCloud pc(points [N,3]).", pcFromArray)
      .method<pSize>("size", "() -> int", "Number of points.")
      .method<pAddPoint>("addPoint", "(array) -> int", "Appends [x, y, z]; returns its index.")
      .method<pAddPoint>("addPoint", "(double, double, double) -> int", "Appends (x, y, z); returns its index.")
      .method<pGetPoint>("getPoint", "(int) -> array<double,1>", "Point i as [x, y, z].")
      .method<pSetPoint>("setPoint", "(int, array) -> none", "Moves point i.")
      .method<pBounds>("getBounds", "() -> array<double,2>", "[[minx, miny, minz], [maxx, maxy, maxz]].")
      .method<pPositions>("positionsArray", "() -> array<double,2>", "All points [N,3]: a view of the cloud's memory, copy-on-write.")
      .method<pKnn>("knn", "(array, int) -> array<int,1>", "knn(q, k): indices of the k nearest points, nearest first (ties by index).")
      .method<pKnnDistances>("knnDistances", "(array, int) -> array<double,1>", "The distances that knn(q, k) finds.")
      .method<pKnnAll>("knnAll", "(int) -> array<int,2>", "knnAll(k): [N,k] nearest other points of every point.")
      .method<pRadius>("radiusSearch", "(array, double) -> array<int,1>", "Indices of the points within distance r of q, nearest first.")
      .method<pNormals>("estimateNormals", "(int) -> array<double,2>", "Unit normals [N,3] by PCA over k neighbours, consistently oriented (Hoppe et al. 1992).")
      .method<pNormals>("estimateNormals", "(int, bool) -> array<double,2>", "estimateNormals(k, orient): orient = false skips the orientation (each normal's sign is arbitrary).")
      .method<pVoxel>("voxelDownsample", "(double) -> pointCloud", "Centroid of the points in each voxel of the given size (voxels from the bounds' minimum, ordered by voxel index).")
      .method<pSetProperty>("setProperty", "(string, array) -> none", "Named per-point values [N] or [N,w].")
      .method<pGetProperty>("getProperty", "(string) -> array", "A named per-point property.")
      .method<pSave>("save", "(string) -> bool", "Writes .xyz, .pts or .ply by extension; true, or tgIOError.")
      .method<pCopy>("copy", "() -> pointCloud", "A deep copy.")
      .method<pToString>("toString", "() -> string", "\"pointCloud(N points)\".");
}

void registerCurveNetwork(Registry& r) {
  const char* M = "geometry/curve";
  r.addModule(M, "Curve networks: smoothing, resampling, polylines.");
  native::addFunctions(r, M, {
      {"taubinSmooth", "(curveNetwork, int) -> none", fTaubin, "taubinSmooth(net, iterations): lambda 0.5, mu -0.53; nodes of degree != 2 stay fixed."},
      {"taubinSmooth", "(curveNetwork, int, double, double) -> none", fTaubin, "taubinSmooth(net, iterations, lambda, mu)."},
      {"taubinSmooth", "(collection, int) -> collection", fTaubinPolyline, "taubinSmooth(points, iterations): a smoothed copy of an open polyline of [x, y] or [x, y, z] points (ends fixed; lambda 0.5, mu -0.53)."},
      {"taubinSmooth", "(collection, int, double, double) -> collection", fTaubinPolyline, "taubinSmooth(points, iterations, lambda, mu)."},
      {"resampleUniformCurve", "(collection, int) -> collection", fResamplePolyline, "resampleUniformCurve(points, count): count points evenly spaced by arc length along an open polyline of [x, y] or [x, y, z] points."},
      {"resampleUniformCurve", "(collection, int, bool) -> collection", fResamplePolyline, "resampleUniformCurve(points, count, closed)."},
      {"buildPolyline", "(collection) -> curveNetwork", fPolylineFromPoints, "buildPolyline(points): an open polyline through [x, y] (z = 0) or [x, y, z] points."},
      {"buildPolyline", "(collection, bool) -> curveNetwork", fPolylineFromPoints, "buildPolyline(points, closed)."},
      {"resampleUniformCurve", "(array, int) -> array<double,2>", fResample, "resampleUniformCurve(points [N,3], count): count points evenly spaced by arc length along the open polyline."},
      {"resampleUniformCurve", "(array, int, bool) -> array<double,2>", fResample, "resampleUniformCurve(points, count, closed)."},
      {"buildPolyline", "(array) -> curveNetwork", fPolyline, "buildPolyline(points [N,3]): an open polyline."},
      {"buildPolyline", "(array, bool) -> curveNetwork", fPolyline, "buildPolyline(points, closed)."},
  });
  r.type({"curveNetwork", {}, "", "Nodes in 3-D joined by edges, with named per-node properties."})
      .constructor("() -> curveNetwork", "An empty network.", cnNew)
      .method<cAddNode>("addNode", "(double, double, double) -> int", "Adds a node; returns its id.")
      .method<cAddNode>("addNode", "(array) -> int", "Adds a node at [x, y, z]; returns its id.")
      .method<cAddEdge>("addEdge", "(int, int) -> int", "Joins two nodes; returns the edge id.")
      .method<cBuildFromArrays>("buildFromArrays", "(array, array) -> none", "Replaces the network: positions [N,3], edges int [E,2].")
      .method<cBuildConnectivity>("buildConnectivity", "() -> none", "Builds the node-to-edge adjacency now (queries build it when needed).")
      .method<cSplit>("splitIntersections", "() -> int", "Inserts a node where edges cross in the XY plane (exact predicates); returns the number of nodes inserted.")
      .method<cSplit>("splitIntersections", "(double) -> int", "splitIntersections(tolerance): crossings within tolerance of an end become T-junctions.")
      .method<cLabels>("componentLabels", "() -> array<int,1>", "Connected component of each node, numbered in order of first node.")
      .method<cComponents>("componentCount", "() -> int", "Number of connected components.")
      .method<cNodeCount>("nodeCount", "() -> int", "Number of nodes.")
      .method<cEdgeCount>("edgeCount", "() -> int", "Number of edges.")
      .method<cGetNode>("getNode", "(int) -> array<double,1>", "Position of node i.")
      .method<cSetNode>("setNode", "(int, array) -> none", "Moves node i.")
      .method<cEdge>("edgeNodes", "(int) -> array<int,1>", "The two nodes of edge e.")
      .method<cEdgeLength>("edgeLength", "(int) -> double", "Length of edge e.")
      .method<cPositions>("positionsArray", "() -> array<double,2>", "Node positions [N,3]: a view, copy-on-write.")
      .method<cEdges>("edgesArray", "() -> array<int,2>", "Edges [E,2]: a view, copy-on-write.")
      .method<cSetProp>("setVertexProperty", "(string, array) -> none", "Named per-node values [N] or [N,3].")
      .method<cGetProp>("getVertexProperty", "(string) -> array", "A named per-node property.")
      .method<cAabb>("aabb", "() -> array<double,2>", "Bounding box [[min], [max]].")
      .method<cLength>("length", "() -> double", "Total length of the edges.")
      .method<cCopy>("copy", "() -> curveNetwork", "A deep copy.")
      .method<cToString>("toString", "() -> string", "\"curveNetwork(N nodes, E edges)\".");
}

}  // namespace tg
