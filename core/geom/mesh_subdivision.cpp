// Loop subdivision (Loop 1987, with Warren's vertex weights): every triangle becomes four;
// new edge points are 3/8 of the edge's ends plus 1/8 of the opposite corners (boundary
// edges: midpoints); old vertices move to (1 - n*beta) p + beta * sum of neighbours with
// beta = 3/(8n) (3/16 for n = 3); boundary vertices to 3/4 p + 1/8 of their two boundary
// neighbours. Named properties are not carried over.
#include "geom/surface_mesh_impl.h"

namespace tg::geom {

namespace {

PolygonSoup loopOnce(const OMesh& m) {
  PolygonSoup out;
  std::vector<int64_t> vid(m.n_vertices(), -1), eid(m.n_edges(), -1);
  for (auto v : m.vertices()) {
    const P3& p = m.point(v);
    P3 q;
    if (m.is_boundary(v)) {
      P3 sum(0, 0, 0);
      int n = 0;
      for (auto h : m.voh_range(v)) {
        if (m.is_boundary(m.edge_handle(h))) {
          sum += m.point(m.to_vertex_handle(h));
          ++n;
        }
      }
      q = n == 2 ? 0.75 * p + 0.125 * sum : p;  // a pinched boundary vertex stays
    } else {
      P3 sum(0, 0, 0);
      int n = 0;
      for (auto w : m.vv_range(v)) {
        sum += m.point(w);
        ++n;
      }
      const double beta = n == 3 ? 3.0 / 16.0 : 3.0 / (8.0 * n);
      q = n ? (1 - n * beta) * p + beta * sum : p;
    }
    vid[static_cast<size_t>(v.idx())] = out.vertexCount();
    out.addVertex(q[0], q[1], q[2]);
  }
  for (auto e : m.edges()) {
    const auto h0 = m.halfedge_handle(e, 0), h1 = m.halfedge_handle(e, 1);
    const P3 a = m.point(m.to_vertex_handle(h0)), b = m.point(m.to_vertex_handle(h1));
    P3 q;
    if (m.is_boundary(e)) {
      q = 0.5 * (a + b);
    } else {
      const P3 c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h0)));
      const P3 d = m.point(m.to_vertex_handle(m.next_halfedge_handle(h1)));
      q = 0.375 * (a + b) + 0.125 * (c + d);
    }
    eid[static_cast<size_t>(e.idx())] = out.vertexCount();
    out.addVertex(q[0], q[1], q[2]);
  }
  for (auto f : m.faces()) {
    int64_t corner[3], mid[3];
    int k = 0;
    for (auto h : m.fh_range(f)) {  // h: corner[k] -> corner[k+1], mid[k] on it
      corner[k] = vid[static_cast<size_t>(m.from_vertex_handle(h).idx())];
      mid[k] = eid[static_cast<size_t>(m.edge_handle(h).idx())];
      ++k;
    }
    out.addTriangle(corner[0], mid[0], mid[2]);
    out.addTriangle(corner[1], mid[1], mid[0]);
    out.addTriangle(corner[2], mid[2], mid[1]);
    out.addTriangle(mid[0], mid[1], mid[2]);
  }
  return out;
}

}  // namespace

void SurfaceMesh::loopSubdivide(int iterations) {
  if (iterations < 0) fail(ErrorKind::Value, "loopSubdivide: iterations must be >= 0, got " + std::to_string(iterations));
  m_->requireTriangles("loopSubdivide");
  for (int i = 0; i < iterations; ++i) {
    LoadReport keep = m_->report;
    *this = fromSoup(loopOnce(m_->om));
    m_->report = std::move(keep);
  }
}

}  // namespace tg::geom
