// Topology of a SurfaceMesh: components, boundary loops, Euler characteristic, genus,
// closedness and manifoldness.
#include "geom/surface_mesh_impl.h"

namespace tg::geom {

std::vector<int64_t> SurfaceMesh::componentLabels() const {
  const OMesh& om = m_->om;
  std::vector<int64_t> label(om.n_vertices(), -1);
  std::vector<OMesh::VertexHandle> stack;
  int64_t next = 0;
  for (auto seed : om.vertices()) {
    if (label[static_cast<size_t>(seed.idx())] >= 0) continue;
    label[static_cast<size_t>(seed.idx())] = next;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const auto v = stack.back();
      stack.pop_back();
      for (auto w : om.vv_range(v)) {
        int64_t& l = label[static_cast<size_t>(w.idx())];
        if (l < 0) {
          l = next;
          stack.push_back(w);
        }
      }
    }
    ++next;
  }
  return label;
}

int64_t SurfaceMesh::componentCount() const {
  int64_t n = 0;
  for (int64_t l : componentLabels()) n = std::max(n, l + 1);
  return n;
}

std::vector<std::vector<int64_t>> SurfaceMesh::boundaryLoops() const {
  const OMesh& om = m_->om;
  std::vector<char> seen(om.n_halfedges(), 0);
  std::vector<std::vector<int64_t>> loops;
  for (auto h0 : om.halfedges()) {
    if (!om.is_boundary(h0) || seen[static_cast<size_t>(h0.idx())]) continue;
    std::vector<int64_t> loop;
    auto h = h0;
    // A boundary loop is closed by construction; the bound guards against a corrupt
    // structure turning this into an endless walk.
    for (size_t steps = 0; steps <= om.n_halfedges(); ++steps) {
      seen[static_cast<size_t>(h.idx())] = 1;
      loop.push_back(om.from_vertex_handle(h).idx());
      h = om.next_halfedge_handle(h);
      if (h == h0) break;
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

int64_t SurfaceMesh::eulerCharacteristic() const {
  const OMesh& om = m_->om;
  int64_t v = 0, e = 0, f = 0;
  for (auto x : om.vertices()) { (void)x; ++v; }
  for (auto x : om.edges()) { (void)x; ++e; }
  for (auto x : om.faces()) { (void)x; ++f; }
  return v - e + f;
}

int64_t SurfaceMesh::genus() const {
  const int64_t c = componentCount();
  const int64_t b = static_cast<int64_t>(boundaryLoops().size());
  return (2 * c - eulerCharacteristic() - b) / 2;
}

bool SurfaceMesh::isClosed() const { return boundaryEdgeCount() == 0; }

bool SurfaceMesh::isManifold() const {
  const OMesh& om = m_->om;
  for (auto v : om.vertices())
    if (!om.is_manifold(v)) return false;
  return true;
}

}  // namespace tg::geom
