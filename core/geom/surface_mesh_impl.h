// Private to geom/*.cpp: the OpenMesh types behind SurfaceMesh and small helpers the
// kernel files share.
#pragma once
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include <cmath>
#include <map>
#include <string>

#include "util/trig.h"
#include "geom/geom_error.h"
#include "geom/surface_mesh.h"

namespace tg::geom {

struct OMTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::PrevHalfedge);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using OMesh = OpenMesh::PolyMesh_ArrayKernelT<OMTraits>;
using P3 = OpenMesh::Vec3d;

// A named property: OpenMesh stores it per element, so edits and garbage collection keep
// it with its element.
struct NamedProperty {
  int width = 1;
  OpenMesh::VPropHandleT<P3> v3;
  OpenMesh::VPropHandleT<double> v1;
  OpenMesh::EPropHandleT<P3> e3;
  OpenMesh::EPropHandleT<double> e1;
  OpenMesh::FPropHandleT<P3> f3;
  OpenMesh::FPropHandleT<double> f1;
};

struct SurfaceMesh::Impl {
  OMesh om;
  std::map<std::string, NamedProperty> props[3];  // by MeshElement
  LoadReport report;

  OMesh::VertexHandle vertex(int64_t v, const char* what) const;
  OMesh::EdgeHandle edge(int64_t e, const char* what) const;
  OMesh::FaceHandle face(int64_t f, const char* what) const;
  void requireTriangles(const char* what) const;
  void copyPropertiesFrom(const Impl& other);
};

// The faces add_face would reject, by reason, when a soup becomes a mesh.
struct FaceBuildCounts {
  int64_t badIndex = 0, degenerate = 0, nonManifold = 0;
};
// Fills an empty `om` with the soup's vertices and the faces OpenMesh's add_face accepts,
// added in order: the same mesh as add_face gives, built in one pass (halfedge_builder.cpp).
FaceBuildCounts buildConnectivity(OMesh& om, const PolygonSoup& soup);
FaceBuildCounts buildConnectivity(OMesh& om, PolygonSoup&& soup);  // frees the soup as it goes

inline Vec3 toVec(const P3& p) { return {p[0], p[1], p[2]}; }
inline P3 toP3(const Vec3& v) { return P3(v[0], v[1], v[2]); }

// Calls fn(h) for the halfedges of face f in order, from halfedge_handle(f) (as OpenMesh's
// face circulators, without their bookkeeping: the kernels' inner loops).
template <class Fn>
inline void forEachFaceHalfedge(const OMesh& m, OMesh::FaceHandle f, Fn&& fn) {
  const OMesh::HalfedgeHandle h0 = m.halfedge_handle(f);
  OMesh::HalfedgeHandle h = h0;
  do {
    fn(h);
    h = m.next_halfedge_handle(h);
  } while (h != h0);
}

// Newell's normal (unnormalised: its length is twice the polygon's area).
inline P3 newellNormal(const OMesh& m, OMesh::FaceHandle f) {
  P3 n(0, 0, 0);
  forEachFaceHalfedge(m, f, [&](OMesh::HalfedgeHandle h) {
    const P3& a = m.point(m.from_vertex_handle(h));
    const P3& b = m.point(m.to_vertex_handle(h));
    n[0] += (a[1] - b[1]) * (a[2] + b[2]);
    n[1] += (a[2] - b[2]) * (a[0] + b[0]);
    n[2] += (a[0] - b[0]) * (a[1] + b[1]);
  });
  return n;
}

inline P3 unit(const P3& v) {
  const double l = v.norm();
  return l > 0 ? v / l : P3(0, 0, 0);
}

// The angle at the corner of halfedge h's face between h's target's two edges is
// atan2(y, x) of these two (|a x b| and a . b): kernels that need many corners batch them
// into trig's array atan2 (the same bits as one call each).
inline void cornerAngleArgs(const OMesh& m, OMesh::HalfedgeHandle hIn, double& y, double& x) {
  const auto hOut = m.next_halfedge_handle(hIn);
  const P3& c = m.point(m.to_vertex_handle(hIn));
  const P3 a = m.point(m.from_vertex_handle(hIn)) - c;
  const P3 b = m.point(m.to_vertex_handle(hOut)) - c;
  y = OpenMesh::cross(a, b).norm();
  x = OpenMesh::dot(a, b);
}

}  // namespace tg::geom
