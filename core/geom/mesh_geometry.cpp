// Differential and integral quantities of a SurfaceMesh: normals, areas, curvatures, the
// cotangent Laplacian, dihedral angles, area, volume, bounds, centroid.
#include <cmath>
#include <limits>

#include "geom/surface_mesh_impl.h"

namespace tg::geom {

namespace {

void put3(std::vector<double>& out, size_t i, const P3& v) {
  out[3 * i] = v[0];
  out[3 * i + 1] = v[1];
  out[3 * i + 2] = v[2];
}

double cot(const P3& a, const P3& b) {  // cotangent of the angle between a and b
  const double s = OpenMesh::cross(a, b).norm();
  return s > 1e-300 ? OpenMesh::dot(a, b) / s : 0.0;
}

// (cot alpha + cot beta) / 2 of the triangles on both sides of edge e (one side on the
// boundary). Needs triangles.
double cotanWeight(const OMesh& m, OMesh::EdgeHandle e) {
  double w = 0;
  for (int side = 0; side < 2; ++side) {
    const auto h = m.halfedge_handle(e, side);
    if (m.is_boundary(h)) continue;
    const P3& a = m.point(m.from_vertex_handle(h));
    const P3& b = m.point(m.to_vertex_handle(h));
    const P3& c = m.point(m.to_vertex_handle(m.next_halfedge_handle(h)));
    w += cot(a - c, b - c);
  }
  return 0.5 * w;
}

// The corners of every live face in face order, when all are triangles: ids[3k + i] is
// the target of the i-th halfedge from halfedge_handle(f), so the kernels below run on
// plain arrays in the order (and with the arithmetic) of their halfedge loops. Empty when
// a face is not a triangle: those kernels take the halfedge path.
std::vector<int> triangleCorners(const OMesh& om) {
  std::vector<int> ids;
  ids.reserve(3 * om.n_faces());
  for (auto f : om.faces()) {
    const auto h0 = om.halfedge_handle(f);
    const auto h1 = om.next_halfedge_handle(h0), h2 = om.next_halfedge_handle(h1);
    if (om.next_halfedge_handle(h2) != h0) return {};
    ids.push_back(om.to_vertex_handle(h0).idx());
    ids.push_back(om.to_vertex_handle(h1).idx());
    ids.push_back(om.to_vertex_handle(h2).idx());
  }
  return ids;
}

// newellNormal of the triangle with corners v (its halfedges run v2->v0, v0->v1, v1->v2).
P3 newellTriangle(const P3* pts, const int* v) {
  P3 n(0, 0, 0);
  for (int i = 0; i < 3; ++i) {
    const P3& a = pts[v[(i + 2) % 3]];
    const P3& b = pts[v[i]];
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  }
  return n;
}

}  // namespace

std::vector<double> SurfaceMesh::faceNormals() const {
  const OMesh& om = m_->om;
  std::vector<double> out(3 * om.n_faces(), 0.0);
  for (auto f : om.faces()) put3(out, static_cast<size_t>(f.idx()), unit(newellNormal(om, f)));
  return out;
}

std::vector<double> SurfaceMesh::faceAreas() const {
  const OMesh& om = m_->om;
  std::vector<double> out(om.n_faces(), 0.0);
  for (auto f : om.faces()) out[static_cast<size_t>(f.idx())] = 0.5 * newellNormal(om, f).norm();
  return out;
}

std::vector<double> SurfaceMesh::vertexNormals() const {
  const OMesh& om = m_->om;
  std::vector<P3> acc(om.n_vertices(), P3(0, 0, 0));
  // Unit face normals, unweighted (OpenMesh's calc_vertex_normal, which the thesis's
  // feature filters were tuned on: hole detection's loop score depends on it).
  const std::vector<int> corners = triangleCorners(om);
  if (!corners.empty()) {
    const P3* pts = om.points();
    for (size_t k = 0; k < corners.size(); k += 3) {
      const int* v = &corners[k];
      const P3 n = unit(newellTriangle(pts, v));
      for (int i = 0; i < 3; ++i) acc[static_cast<size_t>(v[i])] += n;
    }
  } else {
    for (auto f : om.faces()) {
      const P3 n = unit(newellNormal(om, f));
      forEachFaceHalfedge(om, f, [&](OMesh::HalfedgeHandle h) { acc[static_cast<size_t>(om.to_vertex_handle(h).idx())] += n; });
    }
  }
  std::vector<double> out(3 * om.n_vertices(), 0.0);
  for (size_t i = 0; i < acc.size(); ++i) put3(out, i, unit(acc[i]));
  return out;
}

namespace {

// The mixed Voronoi area of Meyer et al. 2003 (Voronoi cells where the triangle is not
// obtuse, else half / a quarter of it), so that curvature over area converges on irregular
// meshes too: adds each corner's share to out[v[i]].
void addMixedAreas(const P3* pts, const int* v, double area, std::vector<double>& out) {
  // corners P = p[i], Q = p[i+1], R = p[i+2]: edges e[i] = p[i+2] - p[i+1] (opposite p[i])
  double e[3][3], len2[3];
  for (int i = 0; i < 3; ++i) {
    const P3& a = pts[v[(i + 1) % 3]];
    const P3& b = pts[v[(i + 2) % 3]];
    for (int c = 0; c < 3; ++c) e[i][c] = b[c] - a[c];
    len2[i] = e[i][0] * e[i][0] + e[i][1] * e[i][1] + e[i][2] * e[i][2];
  }
  // the angle at p[i] is obtuse when the other two edges' squares sum below its opposite's
  double share[3];
  int obtuseAt = -1;
  for (int i = 0; i < 3; ++i)
    if (len2[(i + 1) % 3] + len2[(i + 2) % 3] < len2[i]) obtuseAt = i;
  if (obtuseAt >= 0) {
    for (int i = 0; i < 3; ++i) share[i] = i == obtuseAt ? area / 2 : area / 4;
  } else {
    // cot of the angle at p[i] = (u . w) / |u x w| with u, w the edges leaving p[i];
    // |u x w| = 2 * area for every corner
    double cotAt[3];
    const double twiceArea = 2.0 * area;
    for (int i = 0; i < 3; ++i) {
      const double* u = e[(i + 2) % 3];  // p[i+1] - p[i]
      const double* w = e[(i + 1) % 3];  // p[i+2] - p[i] reversed: p[i] - p[i+2]
      const double dot = -(u[0] * w[0] + u[1] * w[1] + u[2] * w[2]);
      cotAt[i] = twiceArea > 1e-300 ? dot / twiceArea : 0.0;
    }
    for (int i = 0; i < 3; ++i)  // |PR|^2 cot(Q) + |PQ|^2 cot(R), over 8
      share[i] = (len2[(i + 1) % 3] * cotAt[(i + 1) % 3] + len2[(i + 2) % 3] * cotAt[(i + 2) % 3]) / 8.0;
  }
  for (int i = 0; i < 3; ++i) out[static_cast<size_t>(v[i])] += share[i];
}

}  // namespace

std::vector<double> SurfaceMesh::vertexAreas() const {
  const OMesh& om = m_->om;
  std::vector<double> out(om.n_vertices(), 0.0);
  const P3* pts = om.points();
  const std::vector<int> corners = triangleCorners(om);
  if (!corners.empty()) {
    for (size_t k = 0; k < corners.size(); k += 3)
      addMixedAreas(pts, &corners[k], 0.5 * newellTriangle(pts, &corners[k]).norm(), out);
    return out;
  }
  for (auto f : om.faces()) {
    const double area = 0.5 * newellNormal(om, f).norm();
    const auto h0 = om.halfedge_handle(f);
    const auto h1 = om.next_halfedge_handle(h0), h2 = om.next_halfedge_handle(h1);
    if (om.next_halfedge_handle(h2) == h0) {
      const int v[3] = {om.to_vertex_handle(h0).idx(), om.to_vertex_handle(h1).idx(), om.to_vertex_handle(h2).idx()};
      addMixedAreas(pts, v, area, out);
      continue;
    }
    // polygons: an equal share per corner
    size_t k = 0;
    forEachFaceHalfedge(om, f, [&](OMesh::HalfedgeHandle) { ++k; });
    forEachFaceHalfedge(om, f, [&](OMesh::HalfedgeHandle h) {
      out[static_cast<size_t>(om.to_vertex_handle(h).idx())] += area / static_cast<double>(k);
    });
  }
  return out;
}

std::vector<double> SurfaceMesh::angleDefects() const {
  const OMesh& om = m_->om;
  // Face by face: each halfedge h of a face is the corner at h's target (one pass over the
  // faces instead of a circulator per vertex). Corners go through atan2 a block at a time
  // and are summed in face order, so the sums are those of one corner after another.
  constexpr size_t kBlock = 1024;
  std::vector<double> sum(om.n_vertices(), 0.0);
  std::vector<double> ys(kBlock), xs(kBlock), angles(kBlock);
  std::vector<int> at(kBlock);
  size_t n = 0;
  auto flush = [&] {
    trig::atan2(ys.data(), xs.data(), angles.data(), n);
    for (size_t i = 0; i < n; ++i) sum[static_cast<size_t>(at[i])] += angles[i];
    n = 0;
  };
  const std::vector<int> corners = triangleCorners(om);
  if (!corners.empty()) {
    const P3* pts = om.points();
    for (size_t k = 0; k < corners.size(); k += 3) {
      if (n + 3 > kBlock) flush();
      const int* v = &corners[k];
      for (int i = 0; i < 3; ++i) {  // as cornerAngleArgs: from v[i-1] into v[i], on to v[i+1]
        const P3& c = pts[v[i]];
        const P3 a = pts[v[(i + 2) % 3]] - c;
        const P3 b = pts[v[(i + 1) % 3]] - c;
        ys[n] = OpenMesh::cross(a, b).norm();
        xs[n] = OpenMesh::dot(a, b);
        at[n++] = v[i];
      }
    }
  } else {
    for (auto f : om.faces())
      forEachFaceHalfedge(om, f, [&](OMesh::HalfedgeHandle h) {
        if (n == kBlock) flush();
        cornerAngleArgs(om, h, ys[n], xs[n]);
        at[n++] = om.to_vertex_handle(h).idx();
      });
  }
  flush();
  for (auto v : om.vertices()) {
    double& s = sum[static_cast<size_t>(v.idx())];
    s = (om.is_boundary(v) ? M_PI : 2 * M_PI) - s;
  }
  return sum;
}

std::vector<double> SurfaceMesh::gaussianCurvature() const {
  std::vector<double> k = angleDefects();
  const std::vector<double> a = vertexAreas();
  for (size_t i = 0; i < k.size(); ++i) k[i] = a[i] > 0 ? k[i] / a[i] : 0.0;
  return k;
}

std::vector<double> SurfaceMesh::laplaceCotan() const {
  m_->requireTriangles("laplaceCotan");
  const OMesh& om = m_->om;
  std::vector<double> out(3 * om.n_vertices(), 0.0);
  for (auto v : om.vertices()) {
    if (om.is_boundary(v)) continue;
    const P3& p = om.point(v);
    P3 sum(0, 0, 0), uniform(0, 0, 0);
    double wsum = 0;
    int n = 0;
    for (auto h : om.voh_range(v)) {
      const P3 d = om.point(om.to_vertex_handle(h)) - p;
      const double w = std::max(cotanWeight(om, om.edge_handle(h)), 0.0);
      sum += w * d;
      wsum += w;
      uniform += d;
      ++n;
    }
    if (n == 0) continue;
    put3(out, static_cast<size_t>(v.idx()), wsum > 1e-12 ? sum / wsum : uniform / static_cast<double>(n));
  }
  return out;
}

std::vector<double> SurfaceMesh::meanCurvature() const {
  m_->requireTriangles("meanCurvature");
  const OMesh& om = m_->om;
  const std::vector<double> area = vertexAreas();
  const std::vector<double> normal = vertexNormals();
  std::vector<double> out(om.n_vertices(), 0.0);
  for (auto v : om.vertices()) {
    const auto i = static_cast<size_t>(v.idx());
    if (om.is_boundary(v) || area[i] <= 0) continue;
    const P3& p = om.point(v);
    P3 lap(0, 0, 0);  // sum_j (cot a + cot b)/2 (p_j - p_i) = -2 A H n
    for (auto h : om.voh_range(v))
      lap += cotanWeight(om, om.edge_handle(h)) * (om.point(om.to_vertex_handle(h)) - p);
    const P3 n(normal[3 * i], normal[3 * i + 1], normal[3 * i + 2]);
    out[i] = -OpenMesh::dot(lap, n) / (2.0 * area[i]);
  }
  return out;
}

std::vector<double> SurfaceMesh::edgeDihedralsDeg() const {
  std::vector<double> out(static_cast<size_t>(edgeCount()), 0.0);
  for (auto e : m_->om.edges()) out[static_cast<size_t>(e.idx())] = edgeDihedralDeg(e.idx());
  return out;
}

std::vector<double> SurfaceMesh::edgeLengths() const {
  const OMesh& om = m_->om;
  std::vector<double> out(om.n_edges(), 0.0);
  for (auto e : om.edges()) out[static_cast<size_t>(e.idx())] = om.calc_edge_length(e);
  return out;
}

double SurfaceMesh::averageEdgeLength() const {
  const OMesh& om = m_->om;
  double sum = 0;
  int64_t n = 0;
  for (auto e : om.edges()) {
    sum += om.calc_edge_length(e);
    ++n;
  }
  return n ? sum / static_cast<double>(n) : 0.0;
}

double SurfaceMesh::area() const {
  double a = 0;
  for (auto f : m_->om.faces()) a += 0.5 * newellNormal(m_->om, f).norm();
  return a;
}

double SurfaceMesh::volume() const {
  if (!isClosed()) {
    fail(ErrorKind::Value, "volume needs a closed mesh, and this one has " +
                               std::to_string(boundaryEdgeCount()) + " boundary edges");
  }
  const OMesh& om = m_->om;
  // Divergence theorem over a fan of each face from its first vertex: sum of signed
  // tetrahedra against the origin, shifted to the first vertex to keep round-off small.
  P3 origin(0, 0, 0);
  for (auto v : om.vertices()) {
    origin = om.point(v);
    break;
  }
  double six = 0;
  for (auto f : om.faces()) {
    auto it = om.cfv_begin(f);
    const P3 a = om.point(*it) - origin;
    ++it;
    P3 b = om.point(*it) - origin;
    for (++it; it.is_valid(); ++it) {
      const P3 c = om.point(*it) - origin;
      six += OpenMesh::dot(a, OpenMesh::cross(b, c));
      b = c;
    }
  }
  return six / 6.0;
}

std::array<Vec3, 2> SurfaceMesh::bounds() const {
  const OMesh& om = m_->om;
  const double inf = std::numeric_limits<double>::infinity();
  Vec3 lo{inf, inf, inf}, hi{-inf, -inf, -inf};
  bool any = false;
  for (auto v : om.vertices()) {
    const P3& p = om.point(v);
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
    any = true;
  }
  if (!any) fail(ErrorKind::Value, "bounds: the mesh is empty");
  return {lo, hi};
}

Vec3 SurfaceMesh::centroid() const {
  const OMesh& om = m_->om;
  P3 acc(0, 0, 0);
  double total = 0;
  for (auto f : om.faces()) {
    // Fan triangles: each contributes its area at its centroid.
    auto it = om.cfv_begin(f);
    const P3 a = om.point(*it);
    ++it;
    P3 b = om.point(*it);
    for (++it; it.is_valid(); ++it) {
      const P3 c = om.point(*it);
      const double w = 0.5 * OpenMesh::cross(b - a, c - a).norm();
      acc += w * (a + b + c) / 3.0;
      total += w;
      b = c;
    }
  }
  if (total <= 0) {  // no area: the mean of the vertices
    int64_t n = 0;
    for (auto v : om.vertices()) {
      acc += om.point(v);
      ++n;
    }
    if (n == 0) fail(ErrorKind::Value, "centroid: the mesh is empty");
    return toVec(acc / static_cast<double>(n));
  }
  return toVec(acc / total);
}

}  // namespace tg::geom
