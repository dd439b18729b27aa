// The `plot` type: a scene of structures (surface meshes, point clouds, curve networks,
// heatmaps) with quantities on their elements, saved as a .tgvis file (docs/tgvis.md) that
// tgLang Studio's viewer opens. Adding a structure copies its data as it is then (later
// edits of the mesh do not change the plot); named properties of a mesh, cloud or network
// come along as quantities (width 1: scalar, width 3: vector).
//
//   plot p("title");
//   p.addMesh("part", mesh);
//   p.addScalar("part", "curvature", "vertex", K);            // viridis, range from the data
//   p.addScalar("part", "K", "vertex", K, "coolwarm", -1.0, 1.0);
//   p.addVector("part", "normals", "vertex", N);
//   p.save("part.tgvis");
#include <cmath>

#include "stdlib/cell_grid_type.h"
#include "stdlib/fdm_grid_type.h"
#include "stdlib/geom_util.h"
#include "stdlib/point_cloud_type.h"
#include "stdlib/stdlib.h"
#include "stdlib/surface_mesh_type.h"
#include "stdlib/volume_mesh_type.h"
#include "vis/scene.h"
#include "vis/tgvis_error.h"
#include "vis/tgvis_writer.h"

namespace tg {

namespace {

using native::Args;

struct PlotObject : NativeObject {
  static const NativeType kType;
  PlotObject() : NativeObject(kType) {}
  vis::Scene scene;
  size_t byteSize() const override {
    size_t n = 0;
    for (const auto& s : scene.structures) {
      n += s.positions.capacity() * 8 + (s.faceIndices.capacity() + s.faceOffsets.capacity() + s.edges.capacity()) * 4 +
           s.heatmap.values.capacity() * 8;
      for (const auto& q : s.quantities) n += q.values.capacity() * 8;
    }
    return n;
  }
  std::string describe() const override {
    return "plot(\"" + scene.title + "\", " + std::to_string(scene.structures.size()) + " structures)";
  }
};
const NativeType PlotObject::kType{"plot"};

[[noreturn]] void plotFail(const char* what, const std::string& msg) {
  throwError(errc::Value, std::string("plot.") + what + ": " + msg);
}

std::vector<uint32_t> toU32(const std::vector<int64_t>& v, const char* what) {
  std::vector<uint32_t> out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    if (v[i] < 0 || v[i] > 0xffffffffll) plotFail(what, "index " + std::to_string(v[i]) + " does not fit the file's 32-bit indices");
    out[i] = static_cast<uint32_t>(v[i]);
  }
  return out;
}

// A structure of that name is replaced (re-adding after an edit updates the plot).
vis::Structure& put(PlotObject* p, vis::Structure s) {
  for (auto& old : p->scene.structures)
    if (old.name == s.name) return old = std::move(s);
  p->scene.structures.push_back(std::move(s));
  return p->scene.structures.back();
}

vis::Structure& find(PlotObject* p, const std::string& name, const char* what) {
  for (auto& s : p->scene.structures)
    if (s.name == name) return s;
  std::string known;
  for (const auto& s : p->scene.structures) known += (known.empty() ? "" : ", ") + ("'" + s.name + "'");
  plotFail(what, "no structure '" + name + "'" + (known.empty() ? " (add one first)" : " (it has " + known + ")"));
}

void addProperties(vis::Structure& s, vis::Location on, const std::string& name, int width, std::vector<double> values) {
  if (width == 1) s.quantities.push_back(vis::scalarQuantity(name, on, std::move(values)));
  else if (width == 3) s.quantities.push_back(vis::vectorQuantity(name, on, std::move(values)));
}

// A cloud's or network's properties, in name order as the table keeps them.
void addProperties(vis::Structure& s, vis::Location on, const geom::PropertyTable& table) {
  for (const auto& [name, prop] : table.all()) addProperties(s, on, name, prop.width, prop.values);
}

Value pNew(NativeContext&, Value* a, int n) {
  auto o = makeNative<PlotObject>();
  if (n > 0) o->scene.title = Args(a, n, "plot").str(0);
  return o.value();
}

Value pAddMesh(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.addMesh", true);
  PlotObject* p = g.native<PlotObject>(0);
  const geom::SurfaceMesh& m = g.native<MeshObject>(2)->mesh;
  // Deleted slots would leave holes in the ids quantities refer to: plot a compacted copy.
  const geom::SurfaceMesh* src = &m;
  geom::SurfaceMesh compacted;
  if (m.hasDeletedElements()) {
    compacted = m;
    compacted.compact();
    src = &compacted;
  }
  geom::PolygonSoup soup = src->toSoup();
  vis::Structure s;
  if (soup.allTriangles()) {
    s = vis::surfaceMesh(g.str(1), std::move(soup.positions), toU32(soup.faceIndices, "addMesh"));
  } else {
    s = vis::polygonMesh(g.str(1), std::move(soup.positions), toU32(soup.faceStart, "addMesh"), toU32(soup.faceIndices, "addMesh"));
  }
  for (auto kind : {geom::MeshElement::Vertex, geom::MeshElement::Face}) {
    for (const auto& name : src->propertyNames(kind)) {
      int width = 1;
      auto v = src->property(kind, name, &width);
      addProperties(s, kind == geom::MeshElement::Vertex ? vis::Location::Vertex : vis::Location::Face, name, width, std::move(v));
    }
  }
  put(p, std::move(s));
  return Value();
}

// A volume mesh is drawn as its boundary; its cell properties, with its cells' quality
// and volume, become face quantities (each face shows the cell it bounds).
Value pAddVolumeMesh(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.addVolumeMesh", true);
  PlotObject* p = g.native<PlotObject>(0);
  const geom::VolumeMesh& vm = g.native<VolumeMeshObject>(2)->mesh;
  std::vector<int64_t> faceCell;
  const geom::SurfaceMesh surface = geomb::guarded("plot.addVolumeMesh", [&] { return vm.boundary(&faceCell); });
  geom::PolygonSoup soup = surface.toSoup();
  vis::Structure s = soup.allTriangles()
                         ? vis::surfaceMesh(g.str(1), std::move(soup.positions), toU32(soup.faceIndices, "addVolumeMesh"))
                         : vis::polygonMesh(g.str(1), std::move(soup.positions), toU32(soup.faceStart, "addVolumeMesh"),
                                            toU32(soup.faceIndices, "addVolumeMesh"));
  auto perFace = [&](const std::vector<double>& perCell) {
    std::vector<double> v(faceCell.size());
    for (size_t f = 0; f < faceCell.size(); ++f) v[f] = perCell[static_cast<size_t>(faceCell[f])];
    return v;
  };
  addProperties(s, vis::Location::Face, "cell quality", 1, perFace(vm.cellQuality()));
  addProperties(s, vis::Location::Face, "cell volume", 1, perFace(vm.cellVolumes()));
  for (const auto& [name, prop] : vm.cellProperties().all())
    if (prop.width == 1) addProperties(s, vis::Location::Face, name, 1, perFace(prop.values));
  put(p, std::move(s));
  return Value();
}

Value pAddPointCloud(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.addPointCloud", true);
  PlotObject* p = g.native<PlotObject>(0);
  const geom::PointCloud& c = g.native<PointCloudObject>(2)->cloud;
  vis::Structure s = vis::pointCloud(g.str(1), c.positions());
  addProperties(s, vis::Location::Point, c.properties());
  put(p, std::move(s));
  return Value();
}

Value pAddCurveNetwork(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.addCurveNetwork", true);
  PlotObject* p = g.native<PlotObject>(0);
  const geom::CurveNetwork& c = g.native<CurveNetworkObject>(2)->net;
  vis::Structure s = vis::curveNetwork(g.str(1), c.positions(), toU32(c.edges(), "addCurveNetwork"));
  addProperties(s, vis::Location::Node, c.nodeProperties());
  put(p, std::move(s));
  return Value();
}

// A node field of an fdm grid, [nx, ny] x-major, as heatmap rows [ny][nx]: one pixel per
// node, centred on it, so the image spans [origin - h/2, origin + L + h/2].
vis::Structure fdmHeatmap(const std::string& name, const geom::FdmGrid& grid, const ArrayObject& v) {
  const auto nx = static_cast<size_t>(grid.dims()[0]), ny = static_cast<size_t>(grid.dims()[1]);
  std::vector<double> rows(nx * ny);
  for (size_t i = 0; i < nx; ++i)
    for (size_t j = 0; j < ny; ++j) rows[j * nx + i] = v.getDouble(static_cast<int64_t>(i * ny + j));
  const double h = grid.spacing();
  return vis::heatmap(name, nx, ny, std::move(rows), {grid.origin()[0] - h / 2, grid.origin()[1] - h / 2},
                      {h * static_cast<double>(nx), h * static_cast<double>(ny)});
}

// Cell values of a squareGrid [cellCount()] as an image at its finest level: each cell
// fills its 2^(finest - level) pixels square.
vis::Structure squareGridHeatmap(const std::string& name, const geom::CellGrid& grid, const ArrayObject& v) {
  if (v.size() != grid.cellCount() || v.dtype == DType::Bool)
    plotFail("addHeatmap", "expected " + std::to_string(grid.cellCount()) + " numbers (one per cell), got " +
                               std::string(dtypeName(v.dtype)) + " array of shape " + shapeString(v.shape));
  const int finest = grid.maxLevel();
  const auto nx = static_cast<size_t>(grid.baseCounts()[0] << finest), ny = static_cast<size_t>(grid.baseCounts()[1] << finest);
  if (static_cast<double>(nx) * static_cast<double>(ny) > 64e6) plotFail("addHeatmap", "the grid's finest level needs more than 64M pixels");
  std::vector<double> rows(nx * ny);
  const geom::Box3 b = grid.bounds();
  const double px = grid.baseSize() / static_cast<double>(int64_t{1} << finest);
  for (int64_t c = 0; c < grid.cellCount(); ++c) {
    const geom::Point3 ctr = grid.center(c);
    const auto span = static_cast<size_t>(int64_t{1} << (finest - grid.level(c)));
    const auto i0 = static_cast<size_t>(std::llround((ctr[0] - b.min[0]) / px - 0.5 * static_cast<double>(span)));
    const auto j0 = static_cast<size_t>(std::llround((ctr[1] - b.min[1]) / px - 0.5 * static_cast<double>(span)));
    for (size_t j = j0; j < j0 + span && j < ny; ++j)
      for (size_t i = i0; i < i0 + span && i < nx; ++i) rows[j * nx + i] = v.getDouble(c);
  }
  return vis::heatmap(name, nx, ny, std::move(rows), {b.min[0], b.min[1]}, {b.max[0] - b.min[0], b.max[1] - b.min[1]});
}

// addHeatmap(name, values [ny,nx]) over [0,nx] x [0,ny], or with origin and size [x, y];
// a field an fdm grid handed out (a view of its memory) is placed at the grid's extent.
Value pAddHeatmap(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.addHeatmap", true);
  PlotObject* p = g.native<PlotObject>(0);
  ArrayObject* v = g.array(2);
  if (v->rank() != 2 || v->dtype == DType::Bool) plotFail("addHeatmap", "expected a numeric 2-D array [ny,nx], got shape " + shapeString(v->shape));
  if (g.count() <= 3 && v->dtype == DType::Double && v->d.isView()) {
    const Value owner = v->d.viewOwner();
    if (FdmGridObject* f = fdmGridCast(owner);
        f && f->grid.dimension() == 2 && v->shape[0] == f->grid.dims()[0] && v->shape[1] == f->grid.dims()[1]) {
      put(p, fdmHeatmap(g.str(1), f->grid, *v));
      return Value();
    }
  }
  const auto ny = static_cast<size_t>(v->shape[0]), nx = static_cast<size_t>(v->shape[1]);
  std::vector<double> values(static_cast<size_t>(v->size()));
  for (int64_t i = 0; i < v->size(); ++i) values[static_cast<size_t>(i)] = v->getDouble(i);
  std::array<double, 2> origin{0, 0}, size{static_cast<double>(nx), static_cast<double>(ny)};
  if (g.count() > 3) {
    const auto o = geomb::rowsArg(g, 3, 2, 1, "plot.addHeatmap");
    const auto s = geomb::rowsArg(g, 4, 2, 1, "plot.addHeatmap");
    origin = {o[0], o[1]};
    size = {s[0], s[1]};
  }
  put(p, vis::heatmap(g.str(1), nx, ny, std::move(values), origin, size));
  return Value();
}

// addHeatmap(name, grid, values): a field of an fdm grid ([nx, ny]) or the cell values of a
// square grid ([cellCount()]) at the grid's extent.
Value pAddGridHeatmap(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.addHeatmap", true);
  PlotObject* p = g.native<PlotObject>(0);
  ArrayObject* v = g.array(3);
  if (FdmGridObject* f = fdmGridCast(g[2])) {
    if (!f->grid.initialized()) plotFail("addHeatmap", "the fdm grid has no nodes");
    if (v->size() != f->grid.nodeCount() || v->dtype == DType::Bool)
      plotFail("addHeatmap", "expected " + std::to_string(f->grid.nodeCount()) + " numbers (one per node), got " +
                                 std::string(dtypeName(v->dtype)) + " array of shape " + shapeString(v->shape));
    put(p, fdmHeatmap(g.str(1), f->grid, *v));
    return Value();
  }
  const geom::CellGrid& grid = g.native<CellGridObject<2>>(2)->grid;
  if (!grid.initialized()) plotFail("addHeatmap", "the square grid has no cells");
  put(p, squareGridHeatmap(g.str(1), grid, *v));
  return Value();
}

// A quantity on a structure: (structure, name, location, values [, colormap [, min, max]]).
template <vis::QuantityKind K>
Value pAddQuantity(NativeContext&, Value* a, int n) {
  const char* what = K == vis::QuantityKind::Scalar ? "addScalar" : K == vis::QuantityKind::Vector ? "addVector" : "addColor";
  Args g(a, n, what, true);
  PlotObject* p = g.native<PlotObject>(0);
  vis::Structure& s = find(p, g.str(1), what);
  const auto on = vis::locationFromString(g.str(3));
  if (!on || !vis::locationAllowed(s.kind, *on)) {
    plotFail(what, "'" + g.str(3) + "' is not an element of a " + vis::toString(s.kind) +
                       " (use " + (s.kind == vis::StructureKind::SurfaceMesh ? "\"vertex\" or \"face\"" :
                                   s.kind == vis::StructureKind::PointCloud ? "\"point\"" : "\"node\" or \"edge\"") + ")");
  }
  const auto rows = static_cast<int64_t>(s.elementCount(*on));
  const int width = K == vis::QuantityKind::Scalar ? 1 : 3;
  std::vector<double> values = geomb::rowsArg(g, 4, rows, width, (std::string("plot.") + what).c_str());
  vis::Quantity q = K == vis::QuantityKind::Scalar ? vis::scalarQuantity(g.str(2), *on, std::move(values))
                    : K == vis::QuantityKind::Vector ? vis::vectorQuantity(g.str(2), *on, std::move(values))
                                                     : vis::colorQuantity(g.str(2), *on, std::move(values));
  if (K == vis::QuantityKind::Scalar && g.count() > 5) {
    q.colormap = g.str(5);
    if (!vis::isKnownColormap(q.colormap)) {
      std::string known;
      for (const auto& c : vis::knownColormaps()) known += (known.empty() ? "" : ", ") + c;
      plotFail(what, "unknown colormap '" + q.colormap + "' (known: " + known + ")");
    }
    if (g.count() > 7) q.range = vis::Range{g.number(6), g.number(7)};
  }
  if (K == vis::QuantityKind::Vector && g.count() > 5) q.lengthScale = g.number(5);
  // A quantity the program adds is what it wants to see: shown when the scene opens. A
  // structure is coloured by one scalar or colour quantity, the last one added (properties
  // carried over from the mesh or cloud stay off until picked in the viewer).
  q.enabled = true;
  if (K != vis::QuantityKind::Vector)
    for (auto& other : s.quantities)
      if (other.kind != vis::QuantityKind::Vector) other.enabled = false;
  for (auto& old : s.quantities)
    if (old.name == q.name) {
      old = std::move(q);
      return Value();
    }
  s.quantities.push_back(std::move(q));
  return Value();
}

Value pSetColor(NativeContext&, Value* a, int n) {
  Args g(a, n, "setColor", true);
  const auto c = geomb::vec3Arg(g, 2, "plot.setColor");
  find(g.native<PlotObject>(0), g.str(1), "setColor").options.color = vis::Rgb{c[0], c[1], c[2]};
  return Value();
}
Value pSetVisible(NativeContext&, Value* a, int n) {
  Args g(a, n, "setVisible", true);
  find(g.native<PlotObject>(0), g.str(1), "setVisible").options.visible = g.boolean(2);
  return Value();
}
Value pShowEdges(NativeContext&, Value* a, int n) {
  Args g(a, n, "showEdges", true);
  find(g.native<PlotObject>(0), g.str(1), "showEdges").options.showEdges = g.boolean(2);
  return Value();
}
Value pSetShading(NativeContext&, Value* a, int n) {
  Args g(a, n, "setShading", true);
  const std::string& how = g.str(2);
  if (how != "smooth" && how != "flat") plotFail("setShading", "shading is \"smooth\" or \"flat\", not \"" + how + "\"");
  find(g.native<PlotObject>(0), g.str(1), "setShading").options.shading = how == "flat" ? vis::Shading::Flat : vis::Shading::Smooth;
  return Value();
}
Value pSetRadius(NativeContext&, Value* a, int n) {
  Args g(a, n, "setRadius", true);
  const double r = g.number(2);
  if (!(r > 0) || !std::isfinite(r)) plotFail("setRadius", "the radius must be positive");
  find(g.native<PlotObject>(0), g.str(1), "setRadius").options.radius = r;
  return Value();
}
Value pSetCamera(NativeContext&, Value* a, int n) {
  Args g(a, n, "setCamera", true);
  vis::Camera c;
  c.position = geomb::vec3Arg(g, 1, "plot.setCamera");
  c.target = geomb::vec3Arg(g, 2, "plot.setCamera");
  g.native<PlotObject>(0)->scene.camera = c;
  return Value();
}

Value pSave(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.save", true);
  PlotObject* p = g.native<PlotObject>(0);
  try {
    vis::writeTgvis(g.str(1), p->scene);
  } catch (const vis::TgvisError& e) {
    throwError(e.kind == vis::TgvisErrorKind::IO ? errc::IO : errc::Value, std::string("plot.save: ") + e.what());
  }
  return Value::boolean(true);
}

Value pStructureCount(NativeContext&, Value* a, int n) {
  Args g(a, n, "plot.structureCount", true);
  return Value::integer(static_cast<int64_t>(g.native<PlotObject>(0)->scene.structures.size()));
}

}  // namespace

void registerPlot(Registry& r) {
  using vis::QuantityKind;
  r.type({"plot", {}, "", "A scene for tgLang Studio's viewer, saved as .tgvis (docs/tgvis.md)."})
      .constructor("() -> plot", "An untitled scene.", pNew)
      .constructor("(string) -> plot", "plot p(\"title\").", pNew)
      .method<pAddMesh>("addMesh", "(string, surfaceMesh) -> none", "Adds a surface mesh (a copy as it is now; its properties become quantities).")
      .method<pAddPointCloud>("addPointCloud", "(string, pointCloud) -> none", "Adds a point cloud (with its properties).")
      .method<pAddVolumeMesh>("addVolumeMesh", "(string, volumeMesh) -> none", "Adds a volume mesh as its boundary, with cell quality, volume and properties as face quantities.")
      .method<pAddCurveNetwork>("addCurveNetwork", "(string, curveNetwork) -> none", "Adds a curve network (with its node properties).")
      .method<pAddHeatmap>("addHeatmap", "(string, array) -> none", "addHeatmap(name, values [ny,nx]) over [0,nx] x [0,ny].")
      .method<pAddHeatmap>("addHeatmap", "(string, array, array, array) -> none", "addHeatmap(name, values, origin [x,y], size [w,h]).")
      .method<pAddGridHeatmap>("addHeatmap", "(string, fdmGrid<2>, array) -> none", "addHeatmap(name, grid, field [nx,ny]): a node field at the grid's extent.")
      .method<pAddGridHeatmap>("addHeatmap", "(string, squareGrid, array) -> none", "addHeatmap(name, grid, values [cellCount()]): cell values at the grid's extent (refined cells drawn at the finest level).")
      .method<pAddQuantity<QuantityKind::Scalar>>("addScalar", "(string, string, string, array) -> none", "addScalar(structure, name, on, values): on is \"vertex\"/\"face\" (mesh), \"point\", \"node\"/\"edge\".")
      .method<pAddQuantity<QuantityKind::Scalar>>("addScalar", "(string, string, string, array, string) -> none", "... with a colormap (viridis, coolwarm, blues, reds, ...).")
      .method<pAddQuantity<QuantityKind::Scalar>>("addScalar", "(string, string, string, array, string, double, double) -> none", "... with a colormap and a fixed range [min, max].")
      .method<pAddQuantity<QuantityKind::Vector>>("addVector", "(string, string, string, array) -> none", "addVector(structure, name, on, values [N,3]).")
      .method<pAddQuantity<QuantityKind::Vector>>("addVector", "(string, string, string, array, double) -> none", "... drawn scaled by the given length.")
      .method<pAddQuantity<QuantityKind::Color>>("addColor", "(string, string, string, array) -> none", "addColor(structure, name, on, rgb [N,3] in [0,1]).")
      .method<pSetColor>("setColor", "(string, array) -> none", "Base colour [r, g, b] of a structure.")
      .method<pSetVisible>("setVisible", "(string, bool) -> none", "Shown or hidden when the file opens.")
      .method<pShowEdges>("showEdges", "(string, bool) -> none", "Draw a mesh's edges.")
      .method<pSetShading>("setShading", "(string, string) -> none", "\"smooth\" or \"flat\".")
      .method<pSetRadius>("setRadius", "(string, double) -> none", "Point or curve radius in world units.")
      .method<pSetCamera>("setCamera", "(array, array) -> none", "setCamera(position, target).")
      .method<pStructureCount>("structureCount", "() -> int", "Structures in the scene.")
      .method<pSave>("save", "(string) -> bool", "Writes the .tgvis file; true, or tgIOError.");
}

}  // namespace tg
