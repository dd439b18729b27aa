// The `volumeMesh` type and the "geometry/volume_mesh" module: bindings of geom::VolumeMesh
// (tetrahedra and hexahedra; Medit .mesh and legacy VTK files; from a cubeGrid's cells).
#include "stdlib/volume_mesh_type.h"

#include "geom/volume_mesh.h"
#include "stdlib/cell_grid_type.h"
#include "stdlib/geom_util.h"
#include "stdlib/stdlib.h"
#include "stdlib/surface_mesh_type.h"

namespace tg {

const NativeType VolumeMeshObject::kType{"volumeMesh"};

Value volumeMeshValue(geom::VolumeMesh&& m) { return geomb::nativeHolding(&VolumeMeshObject::mesh, std::move(m)); }

namespace {

using geomb::doubleArray;
using geomb::guarded;
using geomb::intArray;
using native::Args;

std::vector<int64_t> idList(const Args& g, int k, const char* what) {
  ArrayObject* a = g.array(k);
  if (a->dtype != DType::Int || a->rank() != 1)
    throwError(errc::Value, std::string(what) + ": expected an int array of cell ids, got " + std::string(dtypeName(a->dtype)) +
                                " array of shape " + shapeString(a->shape));
  return std::vector<int64_t>(a->i.cdata(), a->i.cdata() + a->size());
}

#define VM_METHOD(fn, name, ...)                                                                       \
  Value fn(NativeContext&, Value* a, int n) {                                                          \
    const char* what = "volumeMesh." name;                                                             \
    Args g(a, n, what, true);                                                                          \
    VolumeMeshObject* o = g.native<VolumeMeshObject>(0);                                               \
    return guarded(what, [&]() -> Value { __VA_ARGS__; });                                             \
  }

VM_METHOD(mVertexCount, "vertexCount", return Value::integer(o->mesh.vertexCount()))
VM_METHOD(mCellCount, "cellCount", return Value::integer(o->mesh.cellCount()))
VM_METHOD(mTetCount, "tetCount", return Value::integer(o->mesh.countOf(geom::VolumeCellKind::Tetrahedron)))
VM_METHOD(mHexCount, "hexCount", return Value::integer(o->mesh.countOf(geom::VolumeCellKind::Hexahedron)))
VM_METHOD(mVolume, "volume", return Value::number(o->mesh.volume()))
VM_METHOD(mCellVolumes, "cellVolumes", return doubleArray(o->mesh.cellVolumes(), {o->mesh.cellCount()}))
VM_METHOD(mCellQuality, "cellQuality", return doubleArray(o->mesh.cellQuality(), {o->mesh.cellCount()}))
VM_METHOD(mQualityStats, "qualityStats",
          const std::string& k = g.str(1);
          geom::VolumeCellKind kind = geom::VolumeCellKind::Tetrahedron;
          if (k == "hex" || k == "hexahedra") kind = geom::VolumeCellKind::Hexahedron;
          else if (k != "tet" && k != "tetrahedra") throwError(errc::Value, std::string(what) + ": kind is \"tet\" or \"hex\", not \"" + k + "\"");
          const geom::QualityStats s = o->mesh.qualityStats(kind);
          return doubleArray({static_cast<double>(s.count), s.min, s.mean, s.max}, {4}))
VM_METHOD(mCellVertices, "cellVertices", return intArray(o->mesh.cellVertices(g.integer(1))))
VM_METHOD(mPositions, "positionsArray",
          std::vector<double> p = o->mesh.positions();
          return doubleArray(std::move(p), {o->mesh.vertexCount(), 3}))
VM_METHOD(mBoundary, "boundary", return geomb::nativeHolding(&MeshObject::mesh, o->mesh.boundary()))
VM_METHOD(mSetCellProperty, "setCellProperty",
          const int64_t N = o->mesh.cellCount();
          std::vector<double> v = geomb::rowsArg(g, 2, N, 1, what);
          o->mesh.cellProperties().set(g.str(1), 1, std::move(v), N);
          return Value())
VM_METHOD(mGetCellProperty, "getCellProperty",
          const geom::Property& p = o->mesh.cellProperties().get(g.str(1));
          std::vector<double> v = p.values;
          return doubleArray(std::move(v), {o->mesh.cellCount()}))
VM_METHOD(mSave, "save", geom::writeVolumeMesh(o->mesh, g.str(1)); return Value::boolean(true))
VM_METHOD(mCopy, "copy", return volumeMeshValue(geom::VolumeMesh(o->mesh)))
VM_METHOD(mToString, "toString", return makeString(o->mesh.describe()))
#undef VM_METHOD

Value vmNew(NativeContext&, Value*, int) { return volumeMeshValue(geom::VolumeMesh()); }

Value vmLoad(NativeContext&, Value* a, int n) {
  Args g(a, n, "load");
  return guarded("load", [&] { return volumeMeshValue(geom::readVolumeMesh(g.str(0))); });
}

Value vmFromCubeGrid(NativeContext&, Value* a, int n) {
  const char* what = "geometry/volume_mesh::fromCubeGrid";
  Args g(a, n, what);
  return guarded(what, [&] {
    const geom::CellGrid& grid = g.native<CellGridObject<3>>(0)->grid;
    std::vector<int64_t> cells;
    if (g.count() > 1) cells = idList(g, 1, what);
    geomb::reserveBudget(static_cast<double>(g.count() > 1 ? static_cast<int64_t>(cells.size()) : grid.cellCount()) * 200.0);
    return volumeMeshValue(geom::VolumeMesh::fromCellGrid(grid, g.count() > 1 ? &cells : nullptr));
  });
}

}  // namespace

void registerVolumeMesh(Registry& r) {
  const char* M = "geometry/volume_mesh";
  r.addModule(M, "Volume meshes of tetrahedra and hexahedra: Medit .mesh and legacy VTK files, hexahedra from cubeGrid cells.");
  native::addFunctions(r, M, {
      {"load", "(string) -> volumeMesh", vmLoad, "load(path): a .mesh (Medit, ASCII) or .vtk (legacy ASCII unstructured grid) file."},
      {"fromCubeGrid", "(cubeGrid) -> volumeMesh", vmFromCubeGrid, "fromCubeGrid(g): one hexahedron per cell, corners shared."},
      {"fromCubeGrid", "(cubeGrid, array) -> volumeMesh", vmFromCubeGrid, "fromCubeGrid(g, ids): the hexahedra of the cells listed."},
  });
  r.type({"volumeMesh", {}, "", "Tetrahedra and hexahedra (VTK vertex order) with named per-cell properties."})
      .constructor("() -> volumeMesh", "An empty volume mesh.", vmNew)
      .query<mVertexCount>("vertexCount", "() -> int", "Number of vertices.")
      .query<mCellCount>("cellCount", "() -> int", "Number of cells.")
      .query<mTetCount>("tetCount", "() -> int", "Number of tetrahedra.")
      .query<mHexCount>("hexCount", "() -> int", "Number of hexahedra.")
      .query<mVolume>("volume", "() -> double", "The sum of the cells' signed volumes.")
      .query<mCellVolumes>("cellVolumes", "() -> array<double,1>", "Signed volume per cell [N].")
      .query<mCellQuality>("cellQuality", "() -> array<double,1>", "Quality per cell in [-1, 1], 1 ideal: tetrahedra the mean ratio, hexahedra the smallest scaled Jacobian.")
      .query<mQualityStats>("qualityStats", "(string) -> array<double,1>", "qualityStats(\"tet\" | \"hex\"): [count, min, mean, max] of cellQuality() over that kind.")
      .query<mCellVertices>("cellVertices", "(int) -> array<int,1>", "A cell's vertex ids (4 or 8, VTK order).")
      .query<mPositions>("positionsArray", "() -> array<double,2>", "Vertex positions [V,3].")
      .query<mBoundary>("boundary", "() -> surfaceMesh", "The faces on no other cell, outward (triangles and quads).")
      .method<mSetCellProperty>("setCellProperty", "(string, array) -> none", "Named per-cell values [N] (saved to VTK as CELL_DATA, plotted on the boundary).")
      .query<mGetCellProperty>("getCellProperty", "(string) -> array<double,1>", "A named per-cell property.")
      .query<mSave>("save", "(string) -> bool", "Writes .mesh or .vtk by extension.")
      .query<mCopy>("copy", "() -> volumeMesh", "A deep copy.")
      .query<mToString>("toString", "() -> string", "\"volumeMesh(V=..., tets=..., hexes=...)\".");
}

}  // namespace tg
