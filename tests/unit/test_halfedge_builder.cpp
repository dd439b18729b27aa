// The one-pass half-edge builder against OpenMesh's add_face, face by face: every id and
// link must be the same, on clean meshes and on soups built to hit add_face's rejections
// (complex vertices and edges, patch re-linking, flipped neighbours).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "geom/mesh_io.h"
#include "geom/surface_mesh_impl.h"

namespace {

using namespace tg::geom;

// What SurfaceMesh::fromSoup did before the builder: add_face for each acceptable face.
FaceBuildCounts referenceBuild(OMesh& om, const PolygonSoup& soup) {
  omerr().disable();
  FaceBuildCounts counts;
  const int64_t nv = soup.vertexCount();
  for (int64_t v = 0; v < nv; ++v) {
    const double* p = &soup.positions[static_cast<size_t>(3 * v)];
    om.add_vertex(P3(p[0], p[1], p[2]));
  }
  std::vector<OMesh::VertexHandle> corners;
  for (int64_t f = 0; f < soup.faceCount(); ++f) {
    if (soup.faceSize(f) < 3) {
      ++counts.degenerate;
      continue;
    }
    corners.clear();
    bool inRange = true;
    for (int64_t k = soup.faceStart[f]; k < soup.faceStart[f + 1]; ++k) {
      const int64_t v = soup.faceIndices[static_cast<size_t>(k)];
      if (v < 0 || v >= nv) inRange = false;
      corners.emplace_back(static_cast<int>(v));
    }
    if (!inRange) {
      ++counts.badIndex;
      continue;
    }
    bool repeated = false;
    for (size_t i = 0; i < corners.size(); ++i)
      for (size_t j = i + 1; j < corners.size(); ++j) repeated |= corners[i] == corners[j];
    if (repeated) {
      ++counts.degenerate;
      continue;
    }
    if (!om.add_face(corners).is_valid()) ++counts.nonManifold;
  }
  return counts;
}

void expectSameMesh(const PolygonSoup& soup, const std::string& what) {
  OMesh a, b;
  const FaceBuildCounts ca = referenceBuild(a, soup);
  const FaceBuildCounts cb = buildConnectivity(b, soup);
  EXPECT_EQ(ca.badIndex, cb.badIndex) << what;
  EXPECT_EQ(ca.degenerate, cb.degenerate) << what;
  EXPECT_EQ(ca.nonManifold, cb.nonManifold) << what;
  ASSERT_EQ(a.n_vertices(), b.n_vertices()) << what;
  ASSERT_EQ(a.n_edges(), b.n_edges()) << what;
  ASSERT_EQ(a.n_faces(), b.n_faces()) << what;
  int mismatches = 0;
  for (auto h : a.halfedges()) {
    const OMesh::HalfedgeHandle hb(h.idx());
    mismatches += a.to_vertex_handle(h) != b.to_vertex_handle(hb);
    mismatches += a.next_halfedge_handle(h) != b.next_halfedge_handle(hb);
    mismatches += a.prev_halfedge_handle(h) != b.prev_halfedge_handle(hb);
    mismatches += a.face_handle(h) != b.face_handle(hb);
  }
  for (auto v : a.vertices()) {
    const OMesh::VertexHandle vb(v.idx());
    mismatches += a.halfedge_handle(v) != b.halfedge_handle(vb);
    mismatches += a.point(v) != b.point(vb);
  }
  for (auto f : a.faces()) mismatches += a.halfedge_handle(f) != b.halfedge_handle(OMesh::FaceHandle(f.idx()));
  EXPECT_EQ(mismatches, 0) << what;
}

std::vector<PolygonSoup> cleanMeshes() {
  std::vector<PolygonSoup> soups;
  for (const SurfaceMesh& m : {makeBox({1, 2, 3}), makeIcosphere(1.0, 3), makeTorus(2.0, 0.5, 24, 12),
                               makeCylinder(1.0, 2.0, 12, false), makePlaneGrid(2.0, 3.0, 7, 5)})
    soups.push_back(m.toSoup());
  for (const char* f : {"3torus.off", "double-torus-3-holes.off", "torus_quad.off", "pipe.off", "joint.off",
                        "bunny.obj"})
    soups.push_back(readMesh(std::string(TG_SOURCE_DIR) + "/examples/data/" + f));
  return soups;
}

TEST(HalfedgeBuilder, SameAsAddFaceOnCleanMeshes) {
  int i = 0;
  for (const PolygonSoup& s : cleanMeshes()) expectSameMesh(s, "clean mesh " + std::to_string(i++));
}

// Faces of a clean mesh in a shuffled order, a random part of them, some flipped, some
// repeated: add_face meets non-manifold vertices, patches to re-link and faces to reject.
TEST(HalfedgeBuilder, SameAsAddFaceOnShuffledPartialAndFlippedSoups) {
  std::mt19937 rng(12345);
  int i = 0;
  for (const PolygonSoup& clean : cleanMeshes()) {
    for (int trial = 0; trial < 6; ++trial) {
      std::vector<int64_t> order(static_cast<size_t>(clean.faceCount()));
      for (size_t f = 0; f < order.size(); ++f) order[f] = static_cast<int64_t>(f);
      std::shuffle(order.begin(), order.end(), rng);
      const double keep = trial < 2 ? 1.0 : 0.3 + 0.1 * trial;
      PolygonSoup s;
      s.positions = clean.positions;
      std::vector<int64_t> ids;
      for (int64_t f : order) {
        if (std::uniform_real_distribution<double>(0, 1)(rng) > keep) continue;
        ids.assign(clean.faceIndices.begin() + clean.faceStart[f], clean.faceIndices.begin() + clean.faceStart[f + 1]);
        if (trial % 2 == 1 && rng() % 20 == 0) std::reverse(ids.begin(), ids.end());
        s.addFace(ids.data(), static_cast<int64_t>(ids.size()));
        if (rng() % 50 == 0) s.addFace(ids.data(), static_cast<int64_t>(ids.size()));
      }
      expectSameMesh(s, "soup " + std::to_string(i) + " trial " + std::to_string(trial));
    }
    ++i;
  }
}

// Random triangles and quads over a handful of vertices: mostly rejected faces, plus bad
// indices and repeated corners.
TEST(HalfedgeBuilder, SameAsAddFaceOnRandomSoups) {
  std::mt19937 rng(777);
  for (int trial = 0; trial < 200; ++trial) {
    PolygonSoup s;
    const int nv = 4 + static_cast<int>(rng() % 12);
    for (int v = 0; v < nv; ++v) s.addVertex(v, v * v, 1);
    const int nf = 1 + static_cast<int>(rng() % 40);
    for (int f = 0; f < nf; ++f) {
      const int n = 2 + static_cast<int>(rng() % 4);
      std::vector<int64_t> ids;
      for (int k = 0; k < n; ++k) ids.push_back(static_cast<int64_t>(rng() % (nv + (trial % 7 == 0 ? 1 : 0))));
      s.addFace(ids.data(), n);
    }
    expectSameMesh(s, "random soup " + std::to_string(trial));
  }
}

}  // namespace
