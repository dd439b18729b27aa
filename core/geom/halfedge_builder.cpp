// Building a SurfaceMesh's half-edge connectivity from a soup's faces in one pass.
//
// The result is exactly what OpenMesh's add_face gives when called for each face in order:
// the same vertex, edge, halfedge and face ids, the same next/prev links and outgoing
// halfedges, the same faces rejected (a complex vertex or edge, a patch that cannot be
// re-linked). The steps below are add_face's, on plain int arrays; the kernel's arrays
// (and every property array) are sized once at the end instead of per element, which is
// where add_face spent most of a mesh load.
// tests/unit/test_halfedge_builder.cpp checks the equality against add_face.
#include <cstdint>
#include <utility>
#include <vector>

#include "geom/surface_mesh_impl.h"

namespace tg::geom {

namespace {

constexpr int kNone = -1;

// Halfedge h belongs to edge h / 2; its opposite is h ^ 1 (OpenMesh's layout).
class HalfedgeBuilder {
 public:
  HalfedgeBuilder(int vertexCount, size_t faceCount, size_t cornerCount)
      : outgoing_(static_cast<size_t>(vertexCount), kNone) {
    to_.reserve(cornerCount + 64);
    next_.reserve(cornerCount + 64);
    prev_.reserve(cornerCount + 64);
    face_.reserve(cornerCount + 64);
    faceHalfedge_.reserve(faceCount);
  }

  bool addFace(const int* v, size_t n);
  // Fills the empty `om` (positions: x y z per vertex, freed once read when `consumed`
  // points to them) and empties the builder.
  void writeTo(OMesh& om, const std::vector<double>& positions, std::vector<double>* consumed);

 private:
  struct Corner {
    int h;
    bool isNew, needsAdjust;
  };

  bool isBoundaryHalfedge(int h) const { return face_[static_cast<size_t>(h)] == kNone; }
  bool isBoundaryVertex(int v) const {
    const int h = outgoing_[static_cast<size_t>(v)];
    return h == kNone || isBoundaryHalfedge(h);
  }
  int next(int h) const { return next_[static_cast<size_t>(h)]; }
  int prev(int h) const { return prev_[static_cast<size_t>(h)]; }
  static void release(std::vector<int>& v) { std::vector<int>().swap(v); }
  void setNext(int h, int n) {
    next_[static_cast<size_t>(h)] = n;
    prev_[static_cast<size_t>(n)] = h;
  }
  // The halfedge a -> b, or kNone: a's outgoing halfedges circulated clockwise, as
  // find_halfedge does (a hash of edges was slower: its probes miss the cache).
  int findHalfedge(int a, int b) const {
    const int h0 = outgoing_[static_cast<size_t>(a)];
    if (h0 == kNone) return kNone;
    int h = h0;
    do {
      if (to_[static_cast<size_t>(h)] == b) return h;
      h = next(h ^ 1);
    } while (h != kNone && h != h0);
    return kNone;
  }
  int newEdge(int a, int b) {
    const int e = static_cast<int>(to_.size() / 2);
    to_.push_back(b);
    to_.push_back(a);
    for (auto* links : {&next_, &prev_, &face_}) {
      links->push_back(kNone);
      links->push_back(kNone);
    }
    return 2 * e;
  }
  // add_face's adjust_outgoing_halfedge: the first boundary halfedge met circulating
  // clockwise (OpenMesh's default outgoing-halfedge circulator) becomes v's outgoing one.
  void adjustOutgoing(int v) {
    const int h0 = outgoing_[static_cast<size_t>(v)];
    if (h0 == kNone) return;
    int h = h0;
    do {
      if (isBoundaryHalfedge(h)) {
        outgoing_[static_cast<size_t>(v)] = h;
        return;
      }
      h = next(h ^ 1);
    } while (h != kNone && h != h0);
  }

  std::vector<int> to_, next_, prev_, face_;  // per halfedge
  std::vector<int> outgoing_;                 // per vertex
  std::vector<int> faceHalfedge_;             // per face
  std::vector<Corner> corners_;
  std::vector<std::pair<int, int>> nextCache_;
};

bool HalfedgeBuilder::addFace(const int* v, size_t n) {
  corners_.resize(n);
  nextCache_.clear();
  // Topological errors: a vertex inside the mesh already, an edge with two faces.
  for (size_t i = 0; i < n; ++i) {
    if (!isBoundaryVertex(v[i])) return false;
    Corner& c = corners_[i];
    c.h = findHalfedge(v[i], v[(i + 1) % n]);
    c.isNew = c.h == kNone;
    c.needsAdjust = false;
    if (!c.isNew && !isBoundaryHalfedge(c.h)) return false;
  }
  // Two consecutive existing edges that are not consecutive on their boundary: move the
  // patch between them into another gap at the vertex.
  for (size_t i = 0; i < n; ++i) {
    const Corner &ci = corners_[i], &cii = corners_[(i + 1) % n];
    if (ci.isNew || cii.isNew) continue;
    const int innerPrev = ci.h, innerNext = cii.h;
    if (next(innerPrev) == innerNext) continue;
    int boundaryPrev = innerNext ^ 1;
    do boundaryPrev = next(boundaryPrev) ^ 1;
    while (!isBoundaryHalfedge(boundaryPrev));
    const int boundaryNext = next(boundaryPrev);
    if (boundaryPrev == innerPrev) return false;  // no free gap
    nextCache_.emplace_back(boundaryPrev, next(innerPrev));
    nextCache_.emplace_back(prev(innerNext), boundaryNext);
    nextCache_.emplace_back(innerPrev, innerNext);
  }
  for (size_t i = 0; i < n; ++i)
    if (corners_[i].isNew) corners_[i].h = newEdge(v[i], v[(i + 1) % n]);

  const int f = static_cast<int>(faceHalfedge_.size());
  faceHalfedge_.push_back(corners_[n - 1].h);
  for (size_t i = 0; i < n; ++i) {
    const size_t ii = (i + 1) % n;
    const int vh = v[ii];
    const int innerPrev = corners_[i].h, innerNext = corners_[ii].h;
    const int id = (corners_[i].isNew ? 1 : 0) | (corners_[ii].isNew ? 2 : 0);
    if (id) {
      const int outerPrev = innerNext ^ 1, outerNext = innerPrev ^ 1;
      int& out = outgoing_[static_cast<size_t>(vh)];
      switch (id) {
        case 1:  // prev is new, next is old
          nextCache_.emplace_back(prev(innerNext), outerNext);
          out = outerNext;
          break;
        case 2:  // next is new, prev is old
          nextCache_.emplace_back(outerPrev, next(innerPrev));
          out = next(innerPrev);
          break;
        case 3:  // both are new
          if (out == kNone) {
            out = outerNext;
            nextCache_.emplace_back(outerPrev, outerNext);
          } else {
            const int boundaryNext = out, boundaryPrev = prev(boundaryNext);
            nextCache_.emplace_back(boundaryPrev, outerNext);
            nextCache_.emplace_back(outerPrev, boundaryNext);
          }
          break;
      }
      nextCache_.emplace_back(innerPrev, innerNext);
    } else {
      corners_[ii].needsAdjust = outgoing_[static_cast<size_t>(vh)] == innerNext;
    }
    face_[static_cast<size_t>(innerPrev)] = f;
  }
  for (const auto& [h, nx] : nextCache_) setNext(h, nx);
  for (size_t i = 0; i < n; ++i)
    if (corners_[i].needsAdjust) adjustOutgoing(v[i]);
  return true;
}

void HalfedgeBuilder::writeTo(OMesh& om, const std::vector<double>& positions, std::vector<double>* consumed) {
  using VH = OMesh::VertexHandle;
  using HH = OMesh::HalfedgeHandle;
  using FH = OMesh::FaceHandle;
  // Each array (the builder's, the soup's positions when consumed) is freed once written,
  // and the kernel's edges (its largest arrays) are added last: a loaded mesh's peak memory
  // is the kernel's arrays plus three of the builder's (the load's bytes per triangle).
  release(prev_);  // set_next_halfedge_handle sets the prev links
  om.resize(outgoing_.size(), 0, faceHalfedge_.size());
  for (size_t v = 0; v < outgoing_.size(); ++v) {
    const double* p = &positions[3 * v];
    om.set_point(VH(static_cast<int>(v)), P3(p[0], p[1], p[2]));
  }
  if (consumed) std::vector<double>().swap(*consumed);
  om.resize(outgoing_.size(), to_.size() / 2, faceHalfedge_.size());
  for (size_t v = 0; v < outgoing_.size(); ++v)
    if (outgoing_[v] != kNone) om.set_halfedge_handle(VH(static_cast<int>(v)), HH(outgoing_[v]));
  release(outgoing_);
  for (size_t f = 0; f < faceHalfedge_.size(); ++f)
    om.set_halfedge_handle(FH(static_cast<int>(f)), HH(faceHalfedge_[f]));
  release(faceHalfedge_);
  for (size_t h = 0; h < to_.size(); ++h) om.set_vertex_handle(HH(static_cast<int>(h)), VH(to_[h]));
  release(to_);
  for (size_t h = 0; h < face_.size(); ++h)
    if (face_[h] != kNone) om.set_face_handle(HH(static_cast<int>(h)), FH(face_[h]));
  release(face_);
  for (size_t h = 0; h < next_.size(); ++h)
    if (next_[h] != kNone) om.set_next_halfedge_handle(HH(static_cast<int>(h)), HH(next_[h]));
  release(next_);
}

}  // namespace

namespace {

// The faces into the builder, then (faces released first when the soup is the caller's
// to consume) the builder into `om`.
FaceBuildCounts build(OMesh& om, const PolygonSoup& soup, PolygonSoup* consumed) {
  FaceBuildCounts counts;
  const int64_t nv = soup.vertexCount();
  HalfedgeBuilder builder(static_cast<int>(nv), static_cast<size_t>(soup.faceCount()),
                          soup.faceIndices.size());
  std::vector<int> corners;
  for (int64_t f = 0; f < soup.faceCount(); ++f) {
    const int64_t start = soup.faceStart[static_cast<size_t>(f)];
    const int64_t end = soup.faceStart[static_cast<size_t>(f + 1)];
    if (end - start < 3) {
      ++counts.degenerate;
      continue;
    }
    corners.clear();
    bool inRange = true;
    for (int64_t k = start; k < end; ++k) {
      const int64_t v = soup.faceIndices[static_cast<size_t>(k)];
      if (v < 0 || v >= nv) {
        inRange = false;
        break;
      }
      corners.push_back(static_cast<int>(v));
    }
    if (!inRange) {
      ++counts.badIndex;
      continue;
    }
    bool repeated = false;
    for (size_t i = 0; i < corners.size() && !repeated; ++i)
      for (size_t j = i + 1; j < corners.size() && !repeated; ++j) repeated = corners[i] == corners[j];
    if (repeated) {
      ++counts.degenerate;
      continue;
    }
    if (!builder.addFace(corners.data(), corners.size())) ++counts.nonManifold;
  }
  if (consumed) {
    std::vector<int64_t>().swap(consumed->faceIndices);
    std::vector<int64_t>().swap(consumed->faceStart);
  }
  builder.writeTo(om, soup.positions, consumed ? &consumed->positions : nullptr);
  return counts;
}

}  // namespace

FaceBuildCounts buildConnectivity(OMesh& om, const PolygonSoup& soup) { return build(om, soup, nullptr); }
FaceBuildCounts buildConnectivity(OMesh& om, PolygonSoup&& soup) { return build(om, soup, &soup); }

}  // namespace tg::geom
