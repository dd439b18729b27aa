// Edits of a SurfaceMesh: edge split, collapse and flip (with their legality checks),
// compaction, triangulation, rigid and affine transforms, merging.
#include <cmath>

#include "util/trig.h"
#include "geom/surface_mesh_impl.h"

namespace tg::geom {

namespace {

bool isTriangle(const OMesh& m, OMesh::FaceHandle f) { return !f.is_valid() || m.valence(f) == 3; }

P3 triNormal(const P3& a, const P3& b, const P3& c) { return OpenMesh::cross(b - a, c - a); }

// Would moving vertex `moved` to `target` (with the faces in `skip` removed) flip or
// flatten any face around it?
bool foldsAround(const OMesh& m, OMesh::VertexHandle moved, const P3& target, OMesh::FaceHandle skip0,
                 OMesh::FaceHandle skip1) {
  for (auto f : m.vf_range(moved)) {
    if (f == skip0 || f == skip1) continue;
    P3 before[3], after[3];
    int k = 0;
    for (auto v : m.fv_range(f)) {
      if (k == 3) return false;  // polygons: checked by the caller
      before[k] = m.point(v);
      after[k] = v == moved ? target : m.point(v);
      ++k;
    }
    const P3 n0 = triNormal(before[0], before[1], before[2]);
    const P3 n1 = triNormal(after[0], after[1], after[2]);
    if (OpenMesh::dot(n0, n1) <= 0 || n1.norm() <= 1e-12 * n0.norm()) return true;
  }
  return false;
}

// The collapse of edge e: the halfedge to collapse (its from-vertex goes away) and where
// the surviving vertex ends up; invalid when the boundary would move.
struct CollapsePlan {
  OMesh::HalfedgeHandle h;
  P3 target;
};

bool planCollapse(const OMesh& m, OMesh::EdgeHandle e, CollapsePlan* plan) {
  auto h = m.halfedge_handle(e, 0);
  const auto va = m.from_vertex_handle(h), vb = m.to_vertex_handle(h);
  const bool ba = m.is_boundary(va), bb = m.is_boundary(vb);
  if (ba && bb) return false;  // would move or pinch the boundary
  P3 target = 0.5 * (m.point(va) + m.point(vb));
  if (ba) {  // keep the boundary vertex where it is: it survives
    h = m.opposite_halfedge_handle(h);
    target = m.point(va);
  } else if (bb) {
    target = m.point(vb);
  }
  plan->h = h;
  plan->target = target;
  return true;
}

}  // namespace

int64_t SurfaceMesh::edgeSplit(int64_t e) {
  OMesh& om = m_->om;
  const auto eh = m_->edge(e, "edgeSplit");
  if (om.status(eh).deleted()) return -1;
  const auto f0 = om.face_handle(om.halfedge_handle(eh, 0));
  const auto f1 = om.face_handle(om.halfedge_handle(eh, 1));
  if (!isTriangle(om, f0) || !isTriangle(om, f1)) {
    fail(ErrorKind::Value, "edgeSplit needs triangles on both sides of edge " + std::to_string(e) +
                               ": call triangulate() first");
  }
  const auto h = om.halfedge_handle(eh, 0);
  const auto va = om.from_vertex_handle(h), vb = om.to_vertex_handle(h);
  const auto vm = om.add_vertex(0.5 * (om.point(va) + om.point(vb)));
  // Vertex properties of the new vertex: the mean of the endpoints'.
  for (auto& [name, p] : m_->props[static_cast<int>(MeshElement::Vertex)]) {
    if (p.width == 1) om.property(p.v1, vm) = 0.5 * (om.property(p.v1, va) + om.property(p.v1, vb));
    else om.property(p.v3, vm) = 0.5 * (om.property(p.v3, va) + om.property(p.v3, vb));
  }
  om.split_edge(eh, vm);
  // Each neighbouring face is now a quad (a, vm, b, c): cut it along vm-c.
  std::vector<OMesh::HalfedgeHandle> incoming;
  for (auto hin : om.vih_range(vm))
    if (!om.is_boundary(hin)) incoming.push_back(hin);
  for (auto hin : incoming) om.insert_edge(hin, om.prev_halfedge_handle(hin));
  return vm.idx();
}

bool SurfaceMesh::isCollapseOk(int64_t e) const {
  const OMesh& om = m_->om;
  const auto eh = m_->edge(e, "isCollapseOk");
  if (om.status(eh).deleted()) return false;
  const auto f0 = om.face_handle(om.halfedge_handle(eh, 0));
  const auto f1 = om.face_handle(om.halfedge_handle(eh, 1));
  if (!isTriangle(om, f0) || !isTriangle(om, f1)) return false;
  CollapsePlan plan;
  if (!planCollapse(om, eh, &plan)) return false;
  for (auto v : {om.from_vertex_handle(plan.h), om.to_vertex_handle(plan.h)})
    for (auto f : om.vf_range(v))
      if (om.valence(f) != 3) return false;
  if (!const_cast<OMesh&>(om).is_collapse_ok(plan.h)) return false;  // link condition
  return !foldsAround(om, om.from_vertex_handle(plan.h), plan.target, f0, f1) &&
         !foldsAround(om, om.to_vertex_handle(plan.h), plan.target, f0, f1);
}

bool SurfaceMesh::edgeCollapse(int64_t e) {
  if (!isCollapseOk(e)) return false;
  OMesh& om = m_->om;
  CollapsePlan plan;
  planCollapse(om, OMesh::EdgeHandle(static_cast<int>(e)), &plan);
  const auto survivor = om.to_vertex_handle(plan.h);
  om.collapse(plan.h);
  om.set_point(survivor, plan.target);
  return true;
}

bool SurfaceMesh::isFlipOk(int64_t e) const {
  const OMesh& om = m_->om;
  const auto eh = m_->edge(e, "isFlipOk");
  if (om.status(eh).deleted() || om.is_boundary(eh)) return false;
  const auto a0 = om.halfedge_handle(eh, 0), b0 = om.halfedge_handle(eh, 1);
  if (om.valence(om.face_handle(a0)) != 3 || om.valence(om.face_handle(b0)) != 3) return false;
  const auto va = om.from_vertex_handle(a0), vb = om.to_vertex_handle(a0);
  const auto vc = om.to_vertex_handle(om.next_halfedge_handle(a0));
  const auto vd = om.to_vertex_handle(om.next_halfedge_handle(b0));
  if (vc == vd || om.find_halfedge(vc, vd).is_valid()) return false;
  // An interior vertex must keep 3 edges, a boundary vertex 2.
  for (auto v : {va, vb})
    if (om.valence(v) <= (om.is_boundary(v) ? 2u : 3u)) return false;
  // No fold-over: both new triangles face the way the old pair did.
  const P3 &pa = om.point(va), &pb = om.point(vb), &pc = om.point(vc), &pd = om.point(vd);
  const P3 before = triNormal(pa, pb, pc) + triNormal(pb, pa, pd);
  const P3 n1 = triNormal(pc, pa, pd), n2 = triNormal(pd, pb, pc);
  const double eps = 1e-12 * before.norm();
  return OpenMesh::dot(n1, before) > eps && OpenMesh::dot(n2, before) > eps;
}

bool SurfaceMesh::flipImprovesValence(int64_t e) const {
  const OMesh& om = m_->om;
  const auto eh = m_->edge(e, "flipImprovesValence");
  if (om.is_boundary(eh) || om.status(eh).deleted()) return false;
  const auto a0 = om.halfedge_handle(eh, 0), b0 = om.halfedge_handle(eh, 1);
  const OMesh::VertexHandle v[4] = {om.from_vertex_handle(a0), om.to_vertex_handle(a0),
                                    om.to_vertex_handle(om.next_halfedge_handle(a0)),
                                    om.to_vertex_handle(om.next_halfedge_handle(b0))};
  const int change[4] = {-1, -1, +1, +1};  // the edge's ends lose it, the opposite corners gain it
  long before = 0, after = 0;
  for (int k = 0; k < 4; ++k) {
    const long target = om.is_boundary(v[k]) ? 4 : 6;
    const long val = static_cast<long>(om.valence(v[k]));
    before += (val - target) * (val - target);
    after += (val + change[k] - target) * (val + change[k] - target);
  }
  return after < before;
}

bool SurfaceMesh::edgeFlip(int64_t e, bool force) {
  if (!isFlipOk(e) || (!force && !flipImprovesValence(e))) return false;
  // Re-links the edge's own halfedges (ids of the edge and both faces stay): faces
  // (va, vb, vc) and (vb, va, vd) become (vc, va, vd) and (vd, vb, vc).
  OMesh& om = m_->om;
  const auto eh = OMesh::EdgeHandle(static_cast<int>(e));
  const auto a0 = om.halfedge_handle(eh, 0), b0 = om.halfedge_handle(eh, 1);
  const auto a1 = om.next_halfedge_handle(a0), a2 = om.next_halfedge_handle(a1);
  const auto b1 = om.next_halfedge_handle(b0), b2 = om.next_halfedge_handle(b1);
  const auto va = om.from_vertex_handle(a0), vb = om.to_vertex_handle(a0);
  const auto vc = om.to_vertex_handle(a1), vd = om.to_vertex_handle(b1);
  const auto fa = om.face_handle(a0), fb = om.face_handle(b0);
  om.set_vertex_handle(a0, vc);
  om.set_vertex_handle(b0, vd);
  om.set_next_halfedge_handle(a0, a2);
  om.set_next_halfedge_handle(a2, b1);
  om.set_next_halfedge_handle(b1, a0);
  om.set_next_halfedge_handle(b0, b2);
  om.set_next_halfedge_handle(b2, a1);
  om.set_next_halfedge_handle(a1, b0);
  om.set_face_handle(b1, fa);
  om.set_face_handle(a1, fb);
  om.set_halfedge_handle(fa, a0);
  om.set_halfedge_handle(fb, b0);
  if (om.halfedge_handle(va) == a0) om.set_halfedge_handle(va, b1);
  if (om.halfedge_handle(vb) == b0) om.set_halfedge_handle(vb, a1);
  return true;
}

void SurfaceMesh::compact() { m_->om.garbage_collection(); }

void SurfaceMesh::triangulate() { m_->om.triangulate(); }

void SurfaceMesh::translate(const Vec3& t) {
  for (auto v : m_->om.vertices()) m_->om.point(v) += toP3(t);
}

void SurfaceMesh::scale(const Vec3& s, const Vec3& center) {
  const P3 c = toP3(center);
  for (auto v : m_->om.vertices()) {
    P3& p = m_->om.point(v);
    for (int k = 0; k < 3; ++k) p[k] = c[k] + s[k] * (p[k] - c[k]);
  }
}

void SurfaceMesh::rotate(const Vec3& axis, double angleDeg, const Vec3& center) {
  const P3 u = unit(toP3(axis));
  if (u.norm() == 0) fail(ErrorKind::Value, "rotate: the axis must not be zero");
  const double a = angleDeg * M_PI / 180.0, c = trig::cos(a), s = trig::sin(a);
  const P3 o = toP3(center);
  for (auto v : m_->om.vertices()) {  // Rodrigues' formula
    P3& p = m_->om.point(v);
    const P3 x = p - o;
    p = o + x * c + OpenMesh::cross(u, x) * s + u * (OpenMesh::dot(u, x) * (1 - c));
  }
}

// A mirroring matrix turns the faces inside out (volume() then comes out negative).
void SurfaceMesh::transform(const std::array<double, 16>& m) {
  for (int k = 0; k < 16; ++k)
    if (!std::isfinite(m[static_cast<size_t>(k)])) fail(ErrorKind::Value, "transform: the matrix has a non-finite entry");
  for (auto v : m_->om.vertices()) {
    P3& p = m_->om.point(v);
    const P3 x = p;
    for (int r = 0; r < 3; ++r)
      p[r] = m[4 * r] * x[0] + m[4 * r + 1] * x[1] + m[4 * r + 2] * x[2] + m[4 * r + 3];
  }
}

void SurfaceMesh::merge(const SurfaceMesh& other) {
  OMesh& om = m_->om;
  const OMesh& src = other.m_->om;
  std::vector<OMesh::VertexHandle> map(src.n_vertices());
  for (auto v : src.vertices()) map[static_cast<size_t>(v.idx())] = om.add_vertex(src.point(v));
  std::vector<OMesh::VertexHandle> corners;
  for (auto f : src.faces()) {
    corners.clear();
    for (auto v : src.fv_range(f)) corners.push_back(map[static_cast<size_t>(v.idx())]);
    om.add_face(corners);
  }
}

}  // namespace tg::geom
