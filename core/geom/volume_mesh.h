// A volume mesh of tetrahedra and hexahedra: tgLang's `volumeMesh` (docs/volume_mesh.md).
//
// Cells list their vertex ids in VTK order: a tetrahedron (0, 1, 2, 3) with (1 - 0) x
// (2 - 0) . (3 - 0) > 0; a hexahedron (VTK_HEXAHEDRON) its bottom face 0-3 counter-
// clockwise seen from above, then 4-7 above them. Named per-cell properties travel with
// the cells (files, plots).
#pragma once
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "geom/cell_grid.h"
#include "geom/property_table.h"
#include "geom/surface_mesh.h"

namespace tg::geom {

enum class VolumeCellKind : uint8_t { Tetrahedron = 4, Hexahedron = 8 };

struct QualityStats {
  int64_t count = 0;
  double min = 0, mean = 0, max = 0;
};

class VolumeMesh {
 public:
  // Appends; GeomError(Value) for non-finite coordinates, (Bounds) for bad ids, (Value) for
  // a cell with a repeated vertex.
  int64_t addVertex(const Point3& p);
  int64_t addCell(VolumeCellKind kind, const int64_t* ids);

  // The hexahedra of a cube grid's cells (all when `cells` is null, else those listed,
  // possibly none): corners shared where
  // cells meet. A 2:1 grid has hanging corners where levels meet; those faces are matched
  // by the grid, not by vertex ids (boundary() knows).
  static VolumeMesh fromCellGrid(const CellGrid& grid, const std::vector<int64_t>* cells);

  int64_t vertexCount() const { return static_cast<int64_t>(positions_.size() / 3); }
  int64_t cellCount() const { return static_cast<int64_t>(kinds_.size()); }
  int64_t countOf(VolumeCellKind kind) const;
  const std::vector<double>& positions() const { return positions_; }
  VolumeCellKind kind(int64_t cell) const;
  std::vector<int64_t> cellVertices(int64_t cell) const;

  // Volumes: a tetrahedron's signed volume; a hexahedron's as six tetrahedra around its
  // 0-6 diagonal (exact for parallelepipeds). volume() sums them.
  std::vector<double> cellVolumes() const;
  double volume() const;
  // Quality in [0, 1] per cell, 1 for the ideal shape: tetrahedra the mean ratio
  // 12 (3 |V|)^(2/3) / sum of squared edge lengths; hexahedra the smallest scaled Jacobian
  // of the eight corners (negative for an inverted corner, clamped to -1).
  std::vector<double> cellQuality() const;
  QualityStats qualityStats(VolumeCellKind kind) const;

  // The faces on no other cell (triangles of tetrahedra, quads of hexahedra), oriented
  // outward; faceCell(f) names the cell each came from. Faces inside a grid-built mesh
  // whose other side is finer cells are interior, not boundary.
  SurfaceMesh boundary(std::vector<int64_t>* faceCell = nullptr) const;

  PropertyTable& cellProperties() { return cellProps_; }
  const PropertyTable& cellProperties() const { return cellProps_; }

  size_t byteSize() const;
  std::string describe() const;  // "volumeMesh(V=27, tets=0, hexes=8)"

 private:
  std::vector<double> positions_;
  std::vector<uint8_t> kinds_;     // 4 or 8 per cell
  std::vector<int64_t> start_{0};  // CSR into ids_
  std::vector<int64_t> ids_;
  // Faces known to be interior although no other cell lists the same ids (grid-built
  // meshes: a coarse face against four finer cells), as cell * 6 + face.
  std::vector<int64_t> coveredFaces_;
  PropertyTable cellProps_{"volume mesh", "cell"};
};

// Medit .mesh (ASCII; Vertices, Tetrahedra, Hexahedra, 1-based) and legacy VTK (ASCII
// UNSTRUCTURED_GRID with cell types 10 and 12, CELL_DATA SCALARS kept as properties), by
// extension. Untrusted input: GeomError(IO) naming the file and line for anything malformed.
VolumeMesh readVolumeMesh(const std::string& path);
VolumeMesh readVolumeMeshBytes(std::string_view bytes, const std::string& format, const std::string& name);
void writeVolumeMesh(const VolumeMesh& mesh, const std::string& path);
std::string writeVolumeMeshBytes(const VolumeMesh& mesh, const std::string& format);

}  // namespace tg::geom
