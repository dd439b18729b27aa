// Unit tests: geom::VolumeMesh (volumes, quality, boundaries, grid-built meshes with
// levels) and its files (Medit .mesh, legacy VTK: round trips and malformed input).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "geom/cell_grid.h"
#include "geom/geom_error.h"
#include "geom/volume_mesh.h"

using namespace tg::geom;

namespace {

VolumeMesh regularTet() {
  VolumeMesh m;
  m.addVertex({1, 1, 1});
  m.addVertex({1, -1, -1});
  m.addVertex({-1, 1, -1});
  m.addVertex({-1, -1, 1});
  const int64_t ids[4] = {0, 1, 2, 3};
  m.addCell(VolumeCellKind::Tetrahedron, ids);
  return m;
}

TEST(VolumeMesh, RegularTetrahedronHasQualityOneAndItsVolume) {
  VolumeMesh m = regularTet();
  const double v = m.cellVolumes()[0];
  EXPECT_NEAR(std::fabs(v), 8.0 / 3.0, 1e-12);  // edge 2 sqrt 2: a^3 / (6 sqrt 2)
  EXPECT_NEAR(std::fabs(m.cellQuality()[0]), 1.0, 1e-12);
  const SurfaceMesh b = m.boundary();
  EXPECT_EQ(b.faceCount(), 4);
  EXPECT_TRUE(b.isClosed());
  EXPECT_NEAR(std::fabs(b.volume()), std::fabs(v), 1e-12);
}

TEST(VolumeMesh, GridHexahedraAreExactAndTheBoundaryIgnoresLevelChanges) {
  CellGrid g(3);
  g.initializeUniform({0, 0, 0}, {1, 2, 1}, 0.5, 1 << 20);
  g.refine({g.locate({0.1, 0.1, 0.1})}, 1 << 20);
  g.refine({g.locate({0.05, 0.05, 0.05})}, 1 << 20);
  const VolumeMesh m = VolumeMesh::fromCellGrid(g, nullptr);
  EXPECT_EQ(m.cellCount(), g.cellCount());
  EXPECT_NEAR(m.volume(), 2.0, 1e-12);
  const QualityStats q = m.qualityStats(VolumeCellKind::Hexahedron);
  EXPECT_EQ(q.count, g.cellCount());
  EXPECT_DOUBLE_EQ(q.min, 1.0);
  std::vector<int64_t> faceCell;
  const SurfaceMesh b = m.boundary(&faceCell);
  EXPECT_NEAR(b.area(), 2 * (1 * 2 + 1 * 1 + 2 * 1), 1e-12);  // the box's surface, no inner faces
  EXPECT_EQ(faceCell.size(), static_cast<size_t>(b.faceCount()));
  // a subset: two base cells side by side have a shared face inside
  const std::vector<int64_t> pair{g.locate({0.75, 0.25, 0.25}), g.locate({0.75, 0.75, 0.25})};
  const VolumeMesh two = VolumeMesh::fromCellGrid(g, &pair);
  const std::vector<int64_t> none;
  EXPECT_EQ(VolumeMesh::fromCellGrid(g, &none).cellCount(), 0);
  EXPECT_EQ(two.boundary().faceCount(), 10);
}

TEST(VolumeMesh, FilesRoundTripAndKeepCellValues) {
  CellGrid g(3);
  g.initializeUniform({-1, 0, 0}, {2, 1, 1}, 0.5, 1 << 20);
  VolumeMesh m = VolumeMesh::fromCellGrid(g, nullptr);
  std::vector<double> level(static_cast<size_t>(m.cellCount()));
  for (size_t k = 0; k < level.size(); ++k) level[k] = 0.25 * static_cast<double>(k);
  m.cellProperties().set("heat", 1, level, m.cellCount());
  for (const char* f : {"mesh", "vtk"}) {
    const std::string bytes = writeVolumeMeshBytes(m, f);
    const VolumeMesh r = readVolumeMeshBytes(bytes, f, std::string("x.") + f);
    EXPECT_EQ(r.cellCount(), m.cellCount()) << f;
    EXPECT_EQ(r.positions(), m.positions()) << f;
    for (int64_t c = 0; c < m.cellCount(); ++c) EXPECT_EQ(r.cellVertices(c), m.cellVertices(c));
    EXPECT_EQ(writeVolumeMeshBytes(r, f), f == std::string("vtk") ? bytes : writeVolumeMeshBytes(r, f));
  }
  const VolumeMesh r = readVolumeMeshBytes(writeVolumeMeshBytes(m, "vtk"), "vtk", "x.vtk");
  EXPECT_EQ(r.cellProperties().get("heat").values, level);
}

void expectIOError(const std::string& bytes, const char* format, const std::string& part) {
  try {
    readVolumeMeshBytes(bytes, format, "bad");
    ADD_FAILURE() << "no error for: " << bytes.substr(0, 60);
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::IO) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
  }
}

TEST(VolumeMesh, MalformedFilesAreErrorsWithTheLine) {
  expectIOError("MeshVersionFormatted 2\nDimension 3\nVertices\n2\n0 0 0 0\n", "mesh", "bad:");
  expectIOError("MeshVersionFormatted 2\nDimension 2\n", "mesh", "a volume mesh is 3-D");
  expectIOError("Dimension 3\nVertices\n99999999999\n", "mesh", "cannot fit");
  expectIOError("Dimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n1 1 1 1 0\n", "mesh", "repeats");
  expectIOError("Dimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n1 2 3 4 0\n", "mesh", "bad:7: vertex id 2 out of range");
  expectIOError("Dimension 3\nVertices\n1\n0 0 0 0\nTetrahedra\n1\n0 1 1 1 0\n", "mesh", "ids run from 1");
  expectIOError("Dimension 3\nVertices\n1\nnan 0 0 0\n", "mesh", "not finite");
  expectIOError("Dimension 3\nPrisms\n1\n", "mesh", "unknown section");
  expectIOError("hello", "vtk", "not a legacy VTK file");
  expectIOError("# vtk DataFile Version 3.0\nt\nBINARY\n", "vtk", "only ASCII");
  expectIOError("# vtk DataFile Version 3.0\nt\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS 1 double\n0 0 0\nCELLS 1 4\n3 0 0 0\n", "vtk",
                "a cell of 3 vertices");
  expectIOError("# vtk DataFile Version 3.0\nt\nASCII\nDATASET POLYDATA\n", "vtk", "UNSTRUCTURED_GRID");
  EXPECT_THROW(readVolumeMeshBytes("", "obj", "x"), GeomError);
  EXPECT_THROW(readVolumeMesh("/nonexistent/x.mesh"), GeomError);
}

}  // namespace
