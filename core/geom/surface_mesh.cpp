// SurfaceMesh: construction, ids, positions, adjacency and named properties. The kernels
// are in mesh_geometry.cpp, mesh_topology.cpp, mesh_edits.cpp and mesh_generators.cpp.
#include "util/trig.h"
#include "geom/surface_mesh.h"

#include <cmath>

#include "geom/surface_mesh_impl.h"

namespace tg::geom {

// ---------------------------------------------------------------- Impl helpers

OMesh::VertexHandle SurfaceMesh::Impl::vertex(int64_t v, const char* /*what*/) const {
  const auto n = static_cast<int64_t>(om.n_vertices());
  if (v < 0 || v >= n) failIndex("vertex", v, n, "mesh");
  return OMesh::VertexHandle(static_cast<int>(v));
}

OMesh::EdgeHandle SurfaceMesh::Impl::edge(int64_t e, const char* /*what*/) const {
  const auto n = static_cast<int64_t>(om.n_edges());
  if (e < 0 || e >= n) failIndex("edge", e, n, "mesh");
  return OMesh::EdgeHandle(static_cast<int>(e));
}

OMesh::FaceHandle SurfaceMesh::Impl::face(int64_t f, const char* /*what*/) const {
  const auto n = static_cast<int64_t>(om.n_faces());
  if (f < 0 || f >= n) failIndex("face", f, n, "mesh");
  return OMesh::FaceHandle(static_cast<int>(f));
}

void SurfaceMesh::Impl::requireTriangles(const char* what) const {
  int64_t polygons = 0;
  for (auto f : om.faces())
    if (om.valence(f) != 3) ++polygons;
  if (polygons > 0) {
    fail(ErrorKind::Value, std::string(what) + " needs a triangle mesh, and this one has " +
                               std::to_string(polygons) +
                               " faces with more than 3 vertices: call triangulate() first");
  }
}

void SurfaceMesh::Impl::copyPropertiesFrom(const Impl& other) {
  // OpenMesh's copy assignment copies the property data; the handles stay valid by index.
  for (int k = 0; k < 3; ++k) props[k] = other.props[k];
}

// ---------------------------------------------------------------- construction

SurfaceMesh::SurfaceMesh() : m_(std::make_unique<Impl>()) {}
SurfaceMesh::~SurfaceMesh() = default;
SurfaceMesh::SurfaceMesh(SurfaceMesh&&) noexcept = default;
SurfaceMesh& SurfaceMesh::operator=(SurfaceMesh&&) noexcept = default;

SurfaceMesh::SurfaceMesh(const SurfaceMesh& other) : m_(std::make_unique<Impl>()) { *this = other; }

SurfaceMesh& SurfaceMesh::operator=(const SurfaceMesh& other) {
  if (this == &other) return *this;
  m_->om = other.m_->om;
  m_->copyPropertiesFrom(*other.m_);
  m_->report = other.m_->report;
  return *this;
}

SurfaceMesh SurfaceMesh::fromSoup(const PolygonSoup& soup, LoadReport* report) {
  SurfaceMesh mesh;
  mesh.finishBuild(buildConnectivity(mesh.m_->om, soup), report);
  return mesh;
}

SurfaceMesh SurfaceMesh::fromSoup(PolygonSoup&& soup, LoadReport* report) {
  SurfaceMesh mesh;
  mesh.finishBuild(buildConnectivity(mesh.m_->om, std::move(soup)), report);
  return mesh;
}

void SurfaceMesh::finishBuild(const FaceBuildCounts& counts, LoadReport* report) {
  // OpenMesh prints its complaints (a face add_face rejects, as merge may meet) to its
  // error stream; the library reports through its own errors and load reports instead.
  static const bool quiet = (omerr().disable(), true);
  (void)quiet;
  const auto [badIndex, degenerate, nonManifold] = counts;
  if (report) {
    const int64_t dropped = badIndex + degenerate + nonManifold;
    report->facesDropped += dropped;
    if (badIndex) report->notes.push_back(std::to_string(badIndex) + " faces with out-of-range vertex indices dropped");
    if (degenerate) report->notes.push_back(std::to_string(degenerate) + " degenerate faces (repeated vertices) dropped");
    if (nonManifold) {
      report->notes.push_back(std::to_string(nonManifold) +
                              " faces dropped to keep the mesh manifold (a third face on an edge, or a flipped neighbour)");
    }
    m_->report = *report;
  }
}

PolygonSoup SurfaceMesh::toSoup() const {
  const OMesh& om = m_->om;
  PolygonSoup soup;
  std::vector<int64_t> newId(om.n_vertices(), -1);
  for (auto v : om.vertices()) {
    newId[static_cast<size_t>(v.idx())] = soup.vertexCount();
    const P3& p = om.point(v);
    soup.addVertex(p[0], p[1], p[2]);
  }
  std::vector<int64_t> ids;
  for (auto f : om.faces()) {
    ids.clear();
    for (auto v : om.fv_range(f)) ids.push_back(newId[static_cast<size_t>(v.idx())]);
    soup.addFace(ids.data(), static_cast<int64_t>(ids.size()));
  }
  return soup;
}

// ---------------------------------------------------------------- counts and ids

int64_t SurfaceMesh::vertexCount() const { return static_cast<int64_t>(m_->om.n_vertices()); }
int64_t SurfaceMesh::edgeCount() const { return static_cast<int64_t>(m_->om.n_edges()); }
int64_t SurfaceMesh::faceCount() const { return static_cast<int64_t>(m_->om.n_faces()); }

bool SurfaceMesh::hasDeletedElements() const {
  const OMesh& om = m_->om;
  return om.n_vertices() != static_cast<size_t>(std::distance(om.vertices_sbegin(), om.vertices_end())) ||
         om.n_edges() != static_cast<size_t>(std::distance(om.edges_sbegin(), om.edges_end())) ||
         om.n_faces() != static_cast<size_t>(std::distance(om.faces_sbegin(), om.faces_end()));
}

bool SurfaceMesh::isDeleted(MeshElement kind, int64_t id) const {
  const OMesh& om = m_->om;
  switch (kind) {
    case MeshElement::Vertex: return om.status(m_->vertex(id, "isDeleted")).deleted();
    case MeshElement::Edge: return om.status(m_->edge(id, "isDeleted")).deleted();
    case MeshElement::Face: return om.status(m_->face(id, "isDeleted")).deleted();
  }
  return false;
}

bool SurfaceMesh::isTriangleMesh() const {
  for (auto f : m_->om.faces())
    if (m_->om.valence(f) != 3) return false;
  return true;
}

int64_t SurfaceMesh::faceSize(int64_t f) const {
  return static_cast<int64_t>(m_->om.valence(m_->face(f, "faceSize")));
}

// ---------------------------------------------------------------- positions

Vec3 SurfaceMesh::position(int64_t v) const { return toVec(m_->om.point(m_->vertex(v, "getPosition"))); }

void SurfaceMesh::setPosition(int64_t v, const Vec3& p) {
  const auto vh = m_->vertex(v, "setPosition");
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2])) {
    fail(ErrorKind::Value, "setPosition: vertex " + std::to_string(v) + " cannot move to a non-finite position");
  }
  m_->om.set_point(vh, toP3(p));
}

const double* SurfaceMesh::positionData() const {
  return m_->om.n_vertices() ? &m_->om.points()[0][0] : nullptr;
}

// ---------------------------------------------------------------- per-element queries

std::array<int64_t, 2> SurfaceMesh::edgeVertices(int64_t e) const {
  const OMesh& om = m_->om;
  const auto h = om.halfedge_handle(m_->edge(e, "edgeVertices"), 0);
  return {om.from_vertex_handle(h).idx(), om.to_vertex_handle(h).idx()};
}

double SurfaceMesh::edgeLength(int64_t e) const {
  return m_->om.calc_edge_length(m_->edge(e, "edgeLength"));
}

double SurfaceMesh::edgeDihedralDeg(int64_t e) const {
  const OMesh& om = m_->om;
  const auto eh = m_->edge(e, "edgeDihedralDeg");
  const auto h0 = om.halfedge_handle(eh, 0), h1 = om.halfedge_handle(eh, 1);
  const auto f0 = om.face_handle(h0), f1 = om.face_handle(h1);
  if (!f0.is_valid() || !f1.is_valid()) return 0.0;
  const P3 n0 = newellNormal(om, f0), n1 = newellNormal(om, f1);
  const double c = OpenMesh::cross(n0, n1).norm(), d = OpenMesh::dot(n0, n1);
  return trig::atan2(c, d) * (180.0 / M_PI);
}

bool SurfaceMesh::isBoundaryEdge(int64_t e) const { return m_->om.is_boundary(m_->edge(e, "isBoundaryEdge")); }
bool SurfaceMesh::isBoundaryVertex(int64_t v) const {
  return m_->om.is_boundary(m_->vertex(v, "isBoundaryVertex"));
}

int64_t SurfaceMesh::boundaryEdgeCount() const {
  int64_t n = 0;
  for (auto e : m_->om.edges())
    if (m_->om.is_boundary(e)) ++n;
  return n;
}

// ---------------------------------------------------------------- adjacency

std::vector<int64_t> SurfaceMesh::vertexNeighbors(int64_t v) const {
  std::vector<int64_t> out;
  for (auto w : m_->om.vv_range(m_->vertex(v, "vertexNeighbors"))) out.push_back(w.idx());
  return out;
}

std::vector<int64_t> SurfaceMesh::vertexFaces(int64_t v) const {
  std::vector<int64_t> out;
  for (auto f : m_->om.vf_range(m_->vertex(v, "vertexFaces"))) out.push_back(f.idx());
  return out;
}

std::vector<int64_t> SurfaceMesh::faceVertices(int64_t f) const {
  std::vector<int64_t> out;
  for (auto v : m_->om.fv_range(m_->face(f, "faceVertices"))) out.push_back(v.idx());
  return out;
}

std::array<int64_t, 2> SurfaceMesh::edgeFaces(int64_t e) const {
  const OMesh& om = m_->om;
  const auto eh = m_->edge(e, "edgeFaces");
  const auto f0 = om.face_handle(om.halfedge_handle(eh, 0));
  const auto f1 = om.face_handle(om.halfedge_handle(eh, 1));
  return {f0.is_valid() ? f0.idx() : -1, f1.is_valid() ? f1.idx() : -1};
}

std::vector<int64_t> SurfaceMesh::faceNeighbors(int64_t f) const {
  const OMesh& om = m_->om;
  std::vector<int64_t> out;
  for (auto h : om.fh_range(m_->face(f, "faceNeighbors"))) {
    const auto g = om.opposite_face_handle(h);
    out.push_back(g.is_valid() ? g.idx() : -1);
  }
  return out;
}

std::vector<int64_t> SurfaceMesh::edgeVerticesAll() const {
  const OMesh& om = m_->om;
  std::vector<int64_t> out;
  out.reserve(2 * om.n_edges());
  for (size_t e = 0; e < om.n_edges(); ++e) {
    const auto h = om.halfedge_handle(OMesh::EdgeHandle(static_cast<int>(e)), 0);
    out.push_back(om.from_vertex_handle(h).idx());
    out.push_back(om.to_vertex_handle(h).idx());
  }
  return out;
}

// ---------------------------------------------------------------- named properties

namespace {

size_t elementCount(const OMesh& om, MeshElement k) {
  return k == MeshElement::Vertex ? om.n_vertices() : k == MeshElement::Edge ? om.n_edges() : om.n_faces();
}
const char* elementName(MeshElement k) {
  return k == MeshElement::Vertex ? "vertex" : k == MeshElement::Edge ? "edge" : "face";
}

template <class H1, class H3>
void addHandles(OMesh& om, NamedProperty& p, H1& h1, H3& h3, const std::string& name) {
  if (p.width == 1) om.add_property(h1, "tg:" + name);
  else om.add_property(h3, "tg:" + name);
}

}  // namespace

void SurfaceMesh::setProperty(MeshElement kind, const std::string& name, int width,
                              const std::vector<double>& values) {
  OMesh& om = m_->om;
  if (width != 1 && width != 3) fail(ErrorKind::Value, "property '" + name + "': 1 or 3 values per element, not " + std::to_string(width));
  const size_t n = elementCount(om, kind);
  if (values.size() != n * static_cast<size_t>(width)) {
    fail(ErrorKind::Value, "property '" + name + "' needs " + std::to_string(n) + (width == 3 ? " x 3" : "") +
                               " values (one per " + elementName(kind) + "), got " +
                               std::to_string(values.size() / static_cast<size_t>(width)) +
                               (width == 3 ? " x 3" : ""));
  }
  auto& table = m_->props[static_cast<int>(kind)];
  auto it = table.find(name);
  if (it != table.end() && it->second.width != width) {
    removeProperty(kind, name);
    it = table.end();
  }
  if (it == table.end()) {
    NamedProperty p;
    p.width = width;
    switch (kind) {
      case MeshElement::Vertex: addHandles(om, p, p.v1, p.v3, name); break;
      case MeshElement::Edge: addHandles(om, p, p.e1, p.e3, name); break;
      case MeshElement::Face: addHandles(om, p, p.f1, p.f3, name); break;
    }
    it = table.emplace(name, p).first;
  }
  const NamedProperty& p = it->second;
  for (size_t i = 0; i < n; ++i) {
    const int id = static_cast<int>(i);
    const double* x = &values[i * static_cast<size_t>(width)];
    switch (kind) {
      case MeshElement::Vertex:
        if (width == 1) om.property(p.v1, OMesh::VertexHandle(id)) = x[0];
        else om.property(p.v3, OMesh::VertexHandle(id)) = P3(x[0], x[1], x[2]);
        break;
      case MeshElement::Edge:
        if (width == 1) om.property(p.e1, OMesh::EdgeHandle(id)) = x[0];
        else om.property(p.e3, OMesh::EdgeHandle(id)) = P3(x[0], x[1], x[2]);
        break;
      case MeshElement::Face:
        if (width == 1) om.property(p.f1, OMesh::FaceHandle(id)) = x[0];
        else om.property(p.f3, OMesh::FaceHandle(id)) = P3(x[0], x[1], x[2]);
        break;
    }
  }
}

bool SurfaceMesh::hasProperty(MeshElement kind, const std::string& name) const {
  return m_->props[static_cast<int>(kind)].count(name) != 0;
}

std::vector<double> SurfaceMesh::property(MeshElement kind, const std::string& name, int* width) const {
  const OMesh& om = m_->om;
  const auto& table = m_->props[static_cast<int>(kind)];
  auto it = table.find(name);
  if (it == table.end()) {
    std::string known;
    for (const auto& [k, v] : table) known += (known.empty() ? "" : ", ") + k;
    fail(ErrorKind::Value, std::string("no ") + elementName(kind) + " property '" + name + "'" +
                               (known.empty() ? " (the mesh has none)" : " (it has: " + known + ")"));
  }
  const NamedProperty& p = it->second;
  const size_t n = elementCount(om, kind);
  std::vector<double> out;
  out.reserve(n * static_cast<size_t>(p.width));
  for (size_t i = 0; i < n; ++i) {
    const int id = static_cast<int>(i);
    P3 x(0, 0, 0);
    double s = 0;
    switch (kind) {
      case MeshElement::Vertex:
        if (p.width == 1) s = om.property(p.v1, OMesh::VertexHandle(id)); else x = om.property(p.v3, OMesh::VertexHandle(id));
        break;
      case MeshElement::Edge:
        if (p.width == 1) s = om.property(p.e1, OMesh::EdgeHandle(id)); else x = om.property(p.e3, OMesh::EdgeHandle(id));
        break;
      case MeshElement::Face:
        if (p.width == 1) s = om.property(p.f1, OMesh::FaceHandle(id)); else x = om.property(p.f3, OMesh::FaceHandle(id));
        break;
    }
    if (p.width == 1) out.push_back(s);
    else out.insert(out.end(), {x[0], x[1], x[2]});
  }
  if (width) *width = p.width;
  return out;
}

std::vector<std::string> SurfaceMesh::propertyNames(MeshElement kind) const {
  std::vector<std::string> out;
  for (const auto& [k, v] : m_->props[static_cast<int>(kind)]) out.push_back(k);
  return out;
}

void SurfaceMesh::removeProperty(MeshElement kind, const std::string& name) {
  auto& table = m_->props[static_cast<int>(kind)];
  auto it = table.find(name);
  if (it == table.end()) return;
  NamedProperty& p = it->second;
  OMesh& om = m_->om;
  switch (kind) {
    case MeshElement::Vertex: if (p.width == 1) om.remove_property(p.v1); else om.remove_property(p.v3); break;
    case MeshElement::Edge: if (p.width == 1) om.remove_property(p.e1); else om.remove_property(p.e3); break;
    case MeshElement::Face: if (p.width == 1) om.remove_property(p.f1); else om.remove_property(p.f3); break;
  }
  table.erase(it);
}

// ---------------------------------------------------------------- size and text

size_t SurfaceMesh::byteSize() const {
  const OMesh& om = m_->om;
  // Per element as OpenMesh stores it: vertex (point, halfedge, status), halfedge (next,
  // prev, vertex, face, status), edge status, face (halfedge, status), and properties.
  size_t props = 0;
  for (int k = 0; k < 3; ++k)
    for (const auto& [name, p] : m_->props[k])
      props += elementCount(om, static_cast<MeshElement>(k)) * (p.width == 1 ? 8u : 24u);
  return om.n_vertices() * (24 + 4 + 1) + om.n_halfedges() * (4 * 4 + 1) + om.n_edges() * 1 +
         om.n_faces() * (4 + 1) + props;
}

std::string SurfaceMesh::describe() const {
  return "surfaceMesh(V=" + std::to_string(vertexCount()) + ", E=" + std::to_string(edgeCount()) +
         ", F=" + std::to_string(faceCount()) + ")";
}

const LoadReport& SurfaceMesh::loadReport() const { return m_->report; }
void SurfaceMesh::setLoadReport(LoadReport r) { m_->report = std::move(r); }

}  // namespace tg::geom
