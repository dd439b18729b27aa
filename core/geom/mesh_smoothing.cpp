// Taubin lambda|mu smoothing of a SurfaceMesh (G. Taubin, "A signal processing approach
// to fair surface design", SIGGRAPH 1995).
#include "geom/surface_mesh_impl.h"

namespace tg::geom {

namespace {

// Vertex neighbours as CSR (offsets V + 1, then ids), built once: the uniform Laplacian's
// steps then run over plain arrays instead of OpenMesh circulators.
struct Neighbours {
  std::vector<int64_t> offsets, ids;
};

Neighbours neighboursOf(const OMesh& om) {
  Neighbours n;
  n.offsets.assign(om.n_vertices() + 1, 0);
  for (auto e : om.edges()) {
    ++n.offsets[static_cast<size_t>(om.from_vertex_handle(om.halfedge_handle(e, 0)).idx()) + 1];
    ++n.offsets[static_cast<size_t>(om.to_vertex_handle(om.halfedge_handle(e, 0)).idx()) + 1];
  }
  for (size_t i = 1; i < n.offsets.size(); ++i) n.offsets[i] += n.offsets[i - 1];
  n.ids.resize(static_cast<size_t>(n.offsets.back()));
  std::vector<int64_t> fill(n.offsets.begin(), n.offsets.end() - 1);
  for (auto e : om.edges()) {
    const int a = om.from_vertex_handle(om.halfedge_handle(e, 0)).idx();
    const int b = om.to_vertex_handle(om.halfedge_handle(e, 0)).idx();
    n.ids[static_cast<size_t>(fill[static_cast<size_t>(a)]++)] = b;
    n.ids[static_cast<size_t>(fill[static_cast<size_t>(b)]++)] = a;
  }
  return n;
}

}  // namespace

void SurfaceMesh::taubinSmooth(int iterations, double lambda, double mu, bool cotan) {
  if (iterations < 0) fail(ErrorKind::Value, "taubinSmooth: iterations must be >= 0, got " + std::to_string(iterations));
  if (!std::isfinite(lambda) || !std::isfinite(mu))
    fail(ErrorKind::Value, "taubinSmooth: lambda and mu must be finite numbers");
  if (cotan) m_->requireTriangles("taubinSmooth with cotangent weights");
  OMesh& om = m_->om;
  const size_t V = om.n_vertices();
  std::vector<char> fixed(V, 0);
  for (auto v : om.vertices()) fixed[static_cast<size_t>(v.idx())] = om.is_boundary(v) || om.status(v).deleted();
  auto point = [&](size_t i) -> P3& { return om.point(OMesh::VertexHandle(static_cast<int>(i))); };
  if (cotan) {
    for (int it = 0; it < iterations; ++it)
      for (double step : {lambda, mu}) {
        const std::vector<double> L = laplaceCotan();  // 0 at the boundary
        for (size_t i = 0; i < V; ++i)
          if (!fixed[i]) point(i) += step * P3(L[3 * i], L[3 * i + 1], L[3 * i + 2]);
      }
    return;
  }
  const Neighbours nb = neighboursOf(om);
  std::vector<P3> cur(V), next(V);
  for (size_t i = 0; i < V; ++i) cur[i] = next[i] = point(i);
  for (int it = 0; it < iterations; ++it)
    for (double step : {lambda, mu}) {
      for (size_t i = 0; i < V; ++i) {
        const int64_t b = nb.offsets[i], e = nb.offsets[i + 1];
        if (fixed[i] || b == e) continue;
        P3 mean(0, 0, 0);
        for (int64_t j = b; j < e; ++j) mean += cur[static_cast<size_t>(nb.ids[static_cast<size_t>(j)])];
        mean /= static_cast<double>(e - b);
        next[i] = cur[i] + step * (mean - cur[i]);
      }
      cur.swap(next);
    }
  for (size_t i = 0; i < V; ++i) point(i) = cur[i];
}

}  // namespace tg::geom
