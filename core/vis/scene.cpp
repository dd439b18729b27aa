#include "vis/scene.h"

#include <algorithm>
#include <utility>

namespace tg::vis {

size_t Structure::vertexCount() const {
  return kind == StructureKind::Heatmap ? 0 : positions.size() / 3;
}

size_t Structure::faceCount() const {
  if (kind != StructureKind::SurfaceMesh) return 0;
  if (faceKind == FaceKind::Triangles) return faceIndices.size() / 3;
  return faceOffsets.empty() ? 0 : faceOffsets.size() - 1;
}

size_t Structure::edgeCount() const {
  return kind == StructureKind::CurveNetwork ? edges.size() / 2 : 0;
}

size_t Structure::elementCount(Location on) const {
  if (!locationAllowed(kind, on)) return 0;
  switch (on) {
    case Location::Vertex:
    case Location::Point:
    case Location::Node: return vertexCount();
    case Location::Face: return faceCount();
    case Location::Edge: return edgeCount();
  }
  return 0;
}

Structure surfaceMesh(std::string name, std::vector<double> vertices, std::vector<uint32_t> triangles) {
  Structure s;
  s.kind = StructureKind::SurfaceMesh;
  s.name = std::move(name);
  s.positions = std::move(vertices);
  s.faceKind = FaceKind::Triangles;
  s.faceIndices = std::move(triangles);
  return s;
}

Structure polygonMesh(std::string name, std::vector<double> vertices, std::vector<uint32_t> offsets,
                      std::vector<uint32_t> indices) {
  Structure s;
  s.kind = StructureKind::SurfaceMesh;
  s.name = std::move(name);
  s.positions = std::move(vertices);
  s.faceKind = FaceKind::Polygons;
  s.faceOffsets = std::move(offsets);
  s.faceIndices = std::move(indices);
  return s;
}

Structure pointCloud(std::string name, std::vector<double> points) {
  Structure s;
  s.kind = StructureKind::PointCloud;
  s.name = std::move(name);
  s.positions = std::move(points);
  return s;
}

Structure curveNetwork(std::string name, std::vector<double> nodes, std::vector<uint32_t> edges) {
  Structure s;
  s.kind = StructureKind::CurveNetwork;
  s.name = std::move(name);
  s.positions = std::move(nodes);
  s.edges = std::move(edges);
  return s;
}

Structure heatmap(std::string name, size_t nx, size_t ny, std::vector<double> values,
                  std::array<double, 2> origin, std::array<double, 2> size) {
  Structure s;
  s.kind = StructureKind::Heatmap;
  s.name = std::move(name);
  s.heatmap.nx = nx;
  s.heatmap.ny = ny;
  s.heatmap.values = std::move(values);
  s.heatmap.origin = origin;
  s.heatmap.size = size;
  return s;
}

static Quantity quantity(QuantityKind k, std::string name, Location on, std::vector<double> values) {
  Quantity q;
  q.kind = k;
  q.name = std::move(name);
  q.on = on;
  q.values = std::move(values);
  return q;
}

Quantity scalarQuantity(std::string name, Location on, std::vector<double> values) {
  return quantity(QuantityKind::Scalar, std::move(name), on, std::move(values));
}
Quantity vectorQuantity(std::string name, Location on, std::vector<double> values) {
  return quantity(QuantityKind::Vector, std::move(name), on, std::move(values));
}
Quantity colorQuantity(std::string name, Location on, std::vector<double> values) {
  return quantity(QuantityKind::Color, std::move(name), on, std::move(values));
}

const char* toString(StructureKind k) {
  switch (k) {
    case StructureKind::SurfaceMesh: return "surfaceMesh";
    case StructureKind::PointCloud: return "pointCloud";
    case StructureKind::CurveNetwork: return "curveNetwork";
    case StructureKind::Heatmap: return "heatmap";
  }
  return "?";
}

const char* toString(QuantityKind k) {
  switch (k) {
    case QuantityKind::Scalar: return "scalar";
    case QuantityKind::Vector: return "vector";
    case QuantityKind::Color: return "color";
  }
  return "?";
}

const char* toString(Location l) {
  switch (l) {
    case Location::Vertex: return "vertex";
    case Location::Face: return "face";
    case Location::Point: return "point";
    case Location::Node: return "node";
    case Location::Edge: return "edge";
  }
  return "?";
}

const char* pluralName(Location l) {
  switch (l) {
    case Location::Vertex: return "vertices";
    case Location::Face: return "faces";
    case Location::Point: return "points";
    case Location::Node: return "nodes";
    case Location::Edge: return "edges";
  }
  return "?";
}

const char* toString(FaceKind k) { return k == FaceKind::Triangles ? "triangles" : "polygons"; }
const char* toString(Shading s) { return s == Shading::Smooth ? "smooth" : "flat"; }

std::optional<StructureKind> structureKindFromString(const std::string& s) {
  for (auto k : {StructureKind::SurfaceMesh, StructureKind::PointCloud, StructureKind::CurveNetwork,
                 StructureKind::Heatmap})
    if (s == toString(k)) return k;
  return std::nullopt;
}

std::optional<QuantityKind> quantityKindFromString(const std::string& s) {
  for (auto k : {QuantityKind::Scalar, QuantityKind::Vector, QuantityKind::Color})
    if (s == toString(k)) return k;
  return std::nullopt;
}

std::optional<Location> locationFromString(const std::string& s) {
  for (auto l : {Location::Vertex, Location::Face, Location::Point, Location::Node, Location::Edge})
    if (s == toString(l)) return l;
  return std::nullopt;
}

bool locationAllowed(StructureKind k, Location l) {
  switch (k) {
    case StructureKind::SurfaceMesh: return l == Location::Vertex || l == Location::Face;
    case StructureKind::PointCloud: return l == Location::Point;
    case StructureKind::CurveNetwork: return l == Location::Node || l == Location::Edge;
    case StructureKind::Heatmap: return false;
  }
  return false;
}

bool quantityAllowed(StructureKind k, QuantityKind q, Location l) {
  if (!locationAllowed(k, l)) return false;
  return !(q == QuantityKind::Vector && l == Location::Edge);
}

const std::vector<std::string>& knownColormaps() {
  static const std::vector<std::string> names = {"viridis", "plasma", "magma", "inferno",
                                                 "coolwarm", "blues", "reds", "greens",
                                                 "greys", "jet", "turbo"};
  return names;
}

bool isKnownColormap(const std::string& name) {
  const auto& n = knownColormaps();
  return std::find(n.begin(), n.end(), name) != n.end();
}

}  // namespace tg::vis
