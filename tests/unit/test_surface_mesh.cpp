// SurfaceMesh kernels checked against geometric invariants (plain C++, no VM).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "geom/geom_error.h"
#include "geom/surface_mesh.h"

namespace {

using namespace tg::geom;

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

TEST(SurfaceMesh, EulerCharacteristicAndGenusOfGenerators) {
  struct Case {
    SurfaceMesh m;
    int64_t chi, genus;
  };
  std::vector<Case> cases;
  cases.push_back({makeBox({1, 2, 3}), 2, 0});
  cases.push_back({makeIcosphere(1.0, 2), 2, 0});
  cases.push_back({makeUVSphere(1.0, 16, 8), 2, 0});
  cases.push_back({makeTorus(2.0, 0.5, 24, 12), 0, 1});
  cases.push_back({makeCylinder(1.0, 2.0, 12, true), 2, 0});
  for (auto& c : cases) {
    EXPECT_EQ(c.m.vertexCount() - c.m.edgeCount() + c.m.faceCount(), c.chi) << c.m.describe();
    EXPECT_EQ(c.m.eulerCharacteristic(), c.chi);
    EXPECT_EQ(c.m.genus(), c.genus);
    EXPECT_TRUE(c.m.isClosed());
    EXPECT_TRUE(c.m.isManifold());
    EXPECT_EQ(c.m.componentCount(), 1);
    // Gauss-Bonnet, discrete: the angle defects sum to 2 pi chi exactly (up to round-off).
    EXPECT_NEAR(sum(c.m.angleDefects()), 2 * M_PI * c.chi, 1e-9);
    EXPECT_GT(c.m.volume(), 0.0);
  }
}

TEST(SurfaceMesh, OpenGridHasOneBoundaryLoop) {
  SurfaceMesh g = makePlaneGrid(2.0, 1.0, 4, 2);
  EXPECT_FALSE(g.isTriangleMesh());  // quads stay quads
  EXPECT_EQ(g.faceCount(), 8);
  EXPECT_EQ(g.boundaryEdgeCount(), 12);
  auto loops = g.boundaryLoops();
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].size(), 12u);
  EXPECT_EQ(g.eulerCharacteristic(), 1);
  EXPECT_EQ(g.genus(), 0);
  EXPECT_NEAR(g.area(), 2.0, 1e-12);
  EXPECT_THROW(g.volume(), GeomError);
  EXPECT_THROW(g.laplaceCotan(), GeomError);
  EXPECT_NEAR(sum(g.angleDefects()), 2 * M_PI * 1, 1e-9);
  g.triangulate();
  EXPECT_TRUE(g.isTriangleMesh());
  EXPECT_EQ(g.faceCount(), 16);
}

TEST(SurfaceMesh, AreaAndVolumeOfBoxAndSphere) {
  SurfaceMesh b = makeBox({1, 2, 3});
  EXPECT_NEAR(b.area(), 2 * (2 + 3 + 6), 1e-12);
  EXPECT_NEAR(b.volume(), 6.0, 1e-12);
  SurfaceMesh s = makeIcosphere(2.0, 4);
  EXPECT_NEAR(s.area(), 4 * M_PI * 4, 0.02 * 4 * M_PI * 4);
  EXPECT_NEAR(s.volume(), 4.0 / 3 * M_PI * 8, 0.02 * 4.0 / 3 * M_PI * 8);
  const Vec3 c = s.centroid();
  EXPECT_NEAR(c[0], 0, 1e-9);
  EXPECT_NEAR(c[2], 0, 1e-9);
  const auto bb = s.bounds();
  EXPECT_NEAR(bb[1][0], 2.0, 1e-9);
}

TEST(SurfaceMesh, NormalsAndCurvatureOfASphere) {
  SurfaceMesh s = makeIcosphere(1.5, 3);
  const auto n = s.vertexNormals();
  const auto H = s.meanCurvature();
  const auto K = s.gaussianCurvature();
  EXPECT_NEAR(sum(s.vertexAreas()), s.area(), 1e-9);
  for (int64_t v = 0; v < s.vertexCount(); ++v) {
    const Vec3 p = s.position(v);
    const double dot = (p[0] * n[3 * v] + p[1] * n[3 * v + 1] + p[2] * n[3 * v + 2]) / 1.5;
    EXPECT_GT(dot, 0.99);
    EXPECT_NEAR(H[v], 1 / 1.5, 0.05);
    EXPECT_NEAR(K[v], 1 / (1.5 * 1.5), 0.05);
  }
  // The normalised cotan Laplacian points inward on a sphere and vanishes on a plane.
  const auto L = s.laplaceCotan();
  const Vec3 p = s.position(0);
  EXPECT_LT(p[0] * L[0] + p[1] * L[1] + p[2] * L[2], 0);
  SurfaceMesh flat = makePlaneGrid(1, 1, 4, 4);
  flat.triangulate();
  for (double x : flat.laplaceCotan()) EXPECT_NEAR(x, 0.0, 1e-12);
}

TEST(SurfaceMesh, DihedralAnglesOfABox) {
  SurfaceMesh b = makeBox({1, 1, 1});
  int creases = 0, flat = 0;
  for (int64_t e = 0; e < b.edgeCount(); ++e) {
    const double a = b.edgeDihedralDeg(e);
    if (std::abs(a - 90) < 1e-9) ++creases;
    else if (std::abs(a) < 1e-9) ++flat;
  }
  EXPECT_EQ(creases, 12);
  EXPECT_EQ(flat, 6);  // the diagonals of the six square sides
}

TEST(SurfaceMesh, SplitCollapseFlipKeepTheMeshValid) {
  SurfaceMesh s = makeIcosphere(1.0, 1);
  const int64_t V = s.vertexCount(), E = s.edgeCount(), F = s.faceCount();
  const int64_t nv = s.edgeSplit(0);
  EXPECT_EQ(nv, V);
  EXPECT_EQ(s.vertexCount(), V + 1);
  EXPECT_EQ(s.edgeCount(), E + 3);
  EXPECT_EQ(s.faceCount(), F + 2);
  EXPECT_EQ(s.eulerCharacteristic(), 2);
  EXPECT_TRUE(s.isTriangleMesh());
  // Flip keeps ids: same counts, still closed and chi = 2.
  int flips = 0;
  for (int64_t e = 0; e < s.edgeCount(); ++e) flips += s.edgeFlip(e, true) ? 1 : 0;
  EXPECT_GT(flips, 0);
  EXPECT_EQ(s.edgeCount(), E + 3);
  EXPECT_EQ(s.eulerCharacteristic(), 2);
  EXPECT_TRUE(s.isClosed());
  // Collapse marks elements deleted; compact renumbers.
  int collapses = 0;
  for (int64_t e = 0; e < s.edgeCount() && collapses < 5; ++e) collapses += s.edgeCollapse(e) ? 1 : 0;
  EXPECT_EQ(collapses, 5);
  EXPECT_TRUE(s.hasDeletedElements());
  EXPECT_EQ(s.eulerCharacteristic(), 2);
  s.compact();
  EXPECT_FALSE(s.hasDeletedElements());
  EXPECT_EQ(s.vertexCount(), V + 1 - 5);
  EXPECT_EQ(s.vertexCount() - s.edgeCount() + s.faceCount(), 2);
  EXPECT_TRUE(s.isManifold());
  EXPECT_GT(s.volume(), 0);
}

TEST(SurfaceMesh, IllegalEditsReturnFalse) {
  SurfaceMesh t = makePlaneGrid(1, 1, 1, 1);
  t.triangulate();  // two triangles: every vertex on the boundary
  for (int64_t e = 0; e < t.edgeCount(); ++e) {
    EXPECT_FALSE(t.edgeFlip(e) && t.isBoundaryEdge(e));
    EXPECT_FALSE(t.edgeCollapse(e));  // both ends on the boundary
  }
  EXPECT_THROW(t.edgeLength(99), GeomError);
  EXPECT_THROW(t.position(-1), GeomError);
  SurfaceMesh q = makePlaneGrid(1, 1, 2, 2);
  EXPECT_THROW(q.edgeSplit(0), GeomError);  // quads
}

TEST(SurfaceMesh, PropertiesFollowTheirElementsThroughCompact) {
  SurfaceMesh s = makeIcosphere(1.0, 1);
  std::vector<double> ids(static_cast<size_t>(s.vertexCount()));
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = static_cast<double>(i);
  s.setProperty(MeshElement::Vertex, "id", 1, ids);
  std::vector<Vec3> before;
  for (int64_t v = 0; v < s.vertexCount(); ++v) before.push_back(s.position(v));
  ASSERT_TRUE(s.edgeCollapse(3));
  s.compact();
  const auto after = s.property(MeshElement::Vertex, "id", nullptr);
  ASSERT_EQ(static_cast<int64_t>(after.size()), s.vertexCount());
  int kept = 0;
  for (int64_t v = 0; v < s.vertexCount(); ++v) {
    const Vec3 p = s.position(v);
    const Vec3 q = before[static_cast<size_t>(after[static_cast<size_t>(v)])];
    if (p == q) ++kept;  // the survivor moved to the midpoint; every other vertex kept its place
  }
  EXPECT_EQ(kept, s.vertexCount() - 1);
  EXPECT_THROW(s.setProperty(MeshElement::Vertex, "bad", 1, {1.0}), GeomError);
  EXPECT_THROW(s.property(MeshElement::Face, "id", nullptr), GeomError);
}

TEST(SurfaceMesh, LoopSubdivisionQuadruplesFacesAndShrinksTowardsTheLimit) {
  SurfaceMesh s = makeIcosphere(1.0, 0);
  s.loopSubdivide(2);
  EXPECT_EQ(s.faceCount(), 20 * 16);
  EXPECT_EQ(s.eulerCharacteristic(), 2);
  for (int64_t v = 0; v < s.vertexCount(); ++v) {
    const Vec3 p = s.position(v);
    const double r = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    EXPECT_LT(r, 1.0 + 1e-12);
    EXPECT_GT(r, 0.7);  // the limit surface lies inside the icosahedron
  }
}

TEST(SurfaceMesh, MergeAndComponents) {
  SurfaceMesh a = makeBox({1, 1, 1});
  SurfaceMesh b = makeBox({1, 1, 1});
  b.translate({3, 0, 0});
  a.merge(b);
  EXPECT_EQ(a.componentCount(), 2);
  EXPECT_EQ(a.eulerCharacteristic(), 4);
  EXPECT_EQ(a.genus(), 0);
  EXPECT_NEAR(a.volume(), 2.0, 1e-12);
  SurfaceMesh c = a;  // deep copy
  c.scale({2, 2, 2}, {0, 0, 0});
  EXPECT_NEAR(a.volume(), 2.0, 1e-12);
  EXPECT_NEAR(c.volume(), 16.0, 1e-9);
}

TEST(SurfaceMesh, NonManifoldInputIsDroppedAndReported) {
  PolygonSoup s;
  for (int i = 0; i < 5; ++i) s.addVertex(i, i * i, 0.5 * i);
  s.addTriangle(0, 1, 2);
  s.addTriangle(1, 0, 3);
  s.addTriangle(0, 1, 4);  // a third face on edge 0-1
  s.addTriangle(0, 0, 2);  // degenerate
  s.addTriangle(0, 1, 9);  // out of range
  LoadReport r;
  SurfaceMesh m = SurfaceMesh::fromSoup(s, &r);
  EXPECT_EQ(m.faceCount(), 2);
  EXPECT_EQ(r.facesDropped, 3);
  EXPECT_EQ(r.notes.size(), 3u);
}

}  // namespace
