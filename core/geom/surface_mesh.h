// A polygonal surface mesh over OpenMesh's half-edge structure (PolyMesh, double
// precision), with the kernels the tgLang `surfaceMesh` type offers.
//
// Ids: vertices, edges and faces are numbered 0..n-1 as OpenMesh stores them. Edits that
// add elements append them (edgeSplit's new vertex gets the next id); edits that remove
// elements (edgeCollapse) only mark them deleted, so ids stay valid and counts still
// include the deleted slots, until compact() renumbers everything densely. Queries on a
// deleted element answer from its last state; edits of one return false.
//
// Faces keep the size they were loaded with (an OFF of quads stays quads); kernels that
// need triangles (cotangent weights, split, flip, collapse, Loop subdivision) say so with a
// GeomError naming the call when the mesh has polygons: triangulate() first.
//
// The OpenMesh types stay inside geom/*.cpp (surface_mesh_impl.h): this header is plain C++.
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geom/polygon_soup.h"

namespace tg::geom {

using Vec3 = std::array<double, 3>;

enum class MeshElement { Vertex, Edge, Face };
struct FaceBuildCounts;

class SurfaceMesh {
 public:
  SurfaceMesh();
  ~SurfaceMesh();
  SurfaceMesh(const SurfaceMesh& other);  // deep copy
  SurfaceMesh& operator=(const SurfaceMesh& other);
  SurfaceMesh(SurfaceMesh&&) noexcept;
  SurfaceMesh& operator=(SurfaceMesh&&) noexcept;

  // Faces that cannot join a manifold half-edge structure (a third face on an edge, a
  // flipped neighbour, repeated or out-of-range vertices) are dropped and counted in
  // report->facesDropped with a note.
  static SurfaceMesh fromSoup(const PolygonSoup& soup, LoadReport* report = nullptr);
  // The same, freeing the soup's arrays as soon as they are read (a loaded file's peak memory).
  static SurfaceMesh fromSoup(PolygonSoup&& soup, LoadReport* report = nullptr);
  PolygonSoup toSoup() const;  // live elements only, renumbered densely

  // ---- counts (slots: deleted elements count until compact())
  int64_t vertexCount() const;
  int64_t edgeCount() const;
  int64_t faceCount() const;
  bool hasDeletedElements() const;
  bool isDeleted(MeshElement kind, int64_t id) const;
  bool isTriangleMesh() const;  // every live face is a triangle
  int64_t faceSize(int64_t f) const;

  // ---- positions
  Vec3 position(int64_t v) const;
  void setPosition(int64_t v, const Vec3& p);  // NaN/Inf is a Value error
  // V x 3 doubles, contiguous (OpenMesh's point array): for zero-copy array views. Valid
  // until the next edit that adds vertices or compact().
  const double* positionData() const;

  // ---- per-element queries (ids checked: GeomError Bounds)
  std::array<int64_t, 2> edgeVertices(int64_t e) const;
  double edgeLength(int64_t e) const;
  // The angle between the normals of the two faces at edge e, in degrees: 0 where the
  // surface is flat, 90 at a right-angled crease (convex or concave); 0 on a boundary edge.
  double edgeDihedralDeg(int64_t e) const;
  bool isBoundaryEdge(int64_t e) const;
  bool isBoundaryVertex(int64_t v) const;
  int64_t boundaryEdgeCount() const;

  // ---- adjacency by id
  std::vector<int64_t> vertexNeighbors(int64_t v) const;  // ccw order around v
  std::vector<int64_t> vertexFaces(int64_t v) const;
  std::vector<int64_t> faceVertices(int64_t f) const;
  std::array<int64_t, 2> edgeFaces(int64_t e) const;  // -1 on the boundary side
  std::vector<int64_t> faceNeighbors(int64_t f) const;  // across each edge; -1 at boundary
  std::vector<int64_t> edgeVerticesAll() const;        // E x 2

  // ---- geometry, one value per element (flat, row-major)
  std::vector<double> faceNormals() const;    // F x 3, unit (Newell's method: any polygon)
  std::vector<double> faceAreas() const;      // F
  std::vector<double> vertexNormals() const;  // V x 3, unit; the mean of the incident unit face normals
  // Mixed Voronoi vertex areas (Meyer et al. 2003) on triangles, 1/k of a k-gon on
  // polygons; they sum to the mesh's area.
  std::vector<double> vertexAreas() const;
  // Angle defect over vertex area: (2*pi - sum of corner angles) / area; pi instead of
  // 2*pi at boundary vertices. The defects alone (K * A) sum to 2*pi*chi on any mesh.
  std::vector<double> gaussianCurvature() const;
  std::vector<double> angleDefects() const;
  // Triangles only. Per vertex, the cotangent-weighted mean of its neighbours minus the
  // vertex: sum_j w_ij (p_j - p_i) / sum_j w_ij with w_ij = (cot a_ij + cot b_ij) / 2
  // clamped at 0 (obtuse triangles), uniform weights where all clamp; V x 3. Normalised so
  // that p + lambda * L(p) with 0 < lambda <= 1 is a stable smoothing step (Taubin's
  // lambda/mu). Boundary vertices get 0.
  std::vector<double> laplaceCotan() const;
  // Triangles only: signed mean curvature H = (L_cot p . n) / (2 A) with the unnormalised
  // cotan Laplacian; positive on a sphere with outward normals. Boundary vertices: 0.
  std::vector<double> meanCurvature() const;
  std::vector<double> edgeDihedralsDeg() const;  // E
  std::vector<double> edgeLengths() const;       // E
  double averageEdgeLength() const;              // over live edges; 0 with none
  double area() const;
  double volume() const;  // closed meshes (Value error otherwise); positive for outward faces
  std::array<Vec3, 2> bounds() const;  // min, max over live vertices (Value error if none)
  Vec3 centroid() const;               // area-weighted surface centroid

  // ---- topology
  int64_t componentCount() const;
  std::vector<int64_t> componentLabels() const;  // per vertex, 0.. in order of first vertex; -1 deleted
  std::vector<std::vector<int64_t>> boundaryLoops() const;  // vertex ids, following the boundary
  int64_t eulerCharacteristic() const;  // V - E + F over live elements
  int64_t genus() const;  // (2C - chi - b) / 2, orientable surfaces with b boundary loops
  bool isClosed() const;
  bool isManifold() const;

  // ---- edits
  // Triangles on both sides: splits e at its midpoint, connecting the new vertex to the
  // opposite corners; returns the new vertex id, or -1 when e is deleted.
  int64_t edgeSplit(int64_t e);
  bool isCollapseOk(int64_t e) const;
  // Merges e's endpoints: at the midpoint, or at the boundary endpoint when only one is on
  // the boundary; false (mesh unchanged) when the link condition fails or it would move the
  // boundary.
  bool edgeCollapse(int64_t e);
  bool isFlipOk(int64_t e) const;  // interior, two triangles, no duplicate edge, no fold-over
  // Whether flipping e brings the valences of its four vertices closer to 6 (4 on the
  // boundary): sum of squared deviations strictly decreases (Botsch & Kobbelt 2004).
  bool flipImprovesValence(int64_t e) const;
  // Turns e to the other diagonal of its two triangles, keeping the ids of the edge and
  // both faces. Flips only when isFlipOk and, unless `force`, flipImprovesValence: the
  // step of isotropic remeshing; false otherwise, mesh unchanged.
  bool edgeFlip(int64_t e, bool force = false);
  void compact();  // drops deleted elements, renumbers densely (properties follow)
  void triangulate();
  void loopSubdivide(int iterations);  // triangles only
  // Taubin's lambda|mu smoothing (1995): `iterations` times, p += lambda L(p), then
  // p += mu L(p) (mu < -lambda < 0 keeps the volume), where L is the uniform Laplacian
  // (mean of the neighbours minus the vertex; any polygons) or, with cotan = true, the
  // normalised cotangent one of laplaceCotan() (triangles), recomputed at every step.
  // Boundary vertices stay where they are.
  void taubinSmooth(int iterations, double lambda, double mu, bool cotan = false);
  void translate(const Vec3& t);
  void scale(const Vec3& s, const Vec3& center);
  void rotate(const Vec3& axis, double angleDeg, const Vec3& center);
  void transform(const std::array<double, 16>& rowMajor4x4);  // affine part (w = 1)
  void merge(const SurfaceMesh& other);  // appends other's vertices and faces

  // ---- named properties: one value (width 1) or three (width 3) per element. New
  // elements get 0 (edgeSplit's vertex: the mean of the two endpoints); compact() keeps
  // them with their elements.
  void setProperty(MeshElement kind, const std::string& name, int width, const std::vector<double>& values);
  bool hasProperty(MeshElement kind, const std::string& name) const;
  std::vector<double> property(MeshElement kind, const std::string& name, int* width) const;
  std::vector<std::string> propertyNames(MeshElement kind) const;
  void removeProperty(MeshElement kind, const std::string& name);

  size_t byteSize() const;  // heap bytes held (connectivity, positions, properties)
  std::string describe() const;  // "surfaceMesh(V=8, E=18, F=12)"
  const LoadReport& loadReport() const;
  void setLoadReport(LoadReport r);

  struct Impl;
  Impl& impl() { return *m_; }
  const Impl& impl() const { return *m_; }

 private:
  // The report's notes for the faces the builder dropped (fromSoup).
  void finishBuild(const FaceBuildCounts& counts, LoadReport* report);
  std::unique_ptr<Impl> m_;
};

// Generators (closed unless said otherwise, faces oriented outward).
SurfaceMesh makeBox(const Vec3& size);  // 12 triangles centred at the origin
SurfaceMesh makeIcosphere(double radius, int subdivisions);
SurfaceMesh makeUVSphere(double radius, int slices, int stacks);
SurfaceMesh makeCylinder(double radius, double height, int segments, bool capped);
SurfaceMesh makeTorus(double majorRadius, double minorRadius, int majorSegments, int minorSegments);
SurfaceMesh makePlaneGrid(double width, double height, int nx, int ny);  // open, z = 0, quads

}  // namespace tg::geom
