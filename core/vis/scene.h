// The scene a .tgvis file holds (docs/tgvis.md): plain structs of std::vector data and
// drawing options. vis/ knows nothing of the VM: the plot bindings in stdlib/ fill a Scene
// and call writeTgvis (tgvis_writer.h).
//
// One Structure type serves every kind; the fields a kind does not use stay empty:
//   surfaceMesh   positions (x,y,z per vertex), faceKind + faceIndices (+ faceOffsets)
//   pointCloud    positions (x,y,z per point)
//   curveNetwork  positions (x,y,z per node), edges (two node indices per edge)
//   heatmap       heatmap (values [ny][nx], extent, plane, colormap, range)
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace tg::vis {

using Vec3 = std::array<double, 3>;
using Rgb = std::array<double, 3>;     // sRGB components in [0, 1]
using Range = std::array<double, 2>;   // [min, max], min <= max

enum class StructureKind { SurfaceMesh, PointCloud, CurveNetwork, Heatmap };
enum class QuantityKind { Scalar, Vector, Color };
// The elements a quantity belongs to: surfaceMesh Vertex/Face, pointCloud Point,
// curveNetwork Node/Edge.
enum class Location { Vertex, Face, Point, Node, Edge };
enum class FaceKind { Triangles, Polygons };
enum class Shading { Smooth, Flat };

struct Quantity {
  QuantityKind kind = QuantityKind::Scalar;
  std::string name;
  Location on = Location::Vertex;
  // Scalar: one value per element (NaN = no data). Vector: x,y,z per element. Color: r,g,b
  // per element (written as f32).
  std::vector<double> values;
  bool enabled = false;                // shown when the scene opens
  std::string colormap = "viridis";    // scalar
  std::optional<Range> range;          // scalar; absent: the data's min and max
  std::optional<double> lengthScale;   // vector: arrow length = scale * |v|; absent: auto
  std::optional<Rgb> color;            // vector: arrow colour
};

struct Options {
  bool visible = true;
  std::optional<Rgb> color;            // surfaceMesh, pointCloud, curveNetwork
  Shading shading = Shading::Smooth;   // surfaceMesh
  bool showEdges = false;              // surfaceMesh
  std::optional<Rgb> edgeColor;        // surfaceMesh
  std::optional<double> radius;        // pointCloud, curveNetwork: world units
};

// Plane point (s, t) is world point origin + s*u + t*v. The default is the z = 0 plane.
struct Plane {
  Vec3 origin{0, 0, 0};
  Vec3 u{1, 0, 0};
  Vec3 v{0, 1, 0};
};

struct Heatmap {
  size_t nx = 0, ny = 0;
  std::vector<double> values;          // row-major, values[j * nx + i]: column i, row j (row 0 at t0)
  std::array<double, 2> origin{0, 0};  // extent, in plane coordinates (world units)
  std::array<double, 2> size{1, 1};
  std::optional<Plane> plane;          // absent: the z = 0 plane
  std::string colormap = "viridis";
  std::optional<Range> range;
};

struct Structure {
  StructureKind kind = StructureKind::SurfaceMesh;
  std::string name;
  Options options;
  std::vector<double> positions;       // x,y,z per vertex / point / node
  FaceKind faceKind = FaceKind::Triangles;
  std::vector<uint32_t> faceIndices;   // triangles: 3 per face; polygons: the corners, face after face
  std::vector<uint32_t> faceOffsets;   // polygons: F + 1 entries, 0 first, faceIndices.size() last
  std::vector<uint32_t> edges;         // curveNetwork: 2 node indices per edge
  Heatmap heatmap;                     // heatmap
  std::vector<Quantity> quantities;

  // Element counts (0 for a location the kind does not have).
  size_t vertexCount() const;          // surfaceMesh V, pointCloud N, curveNetwork N
  size_t faceCount() const;
  size_t edgeCount() const;
  size_t elementCount(Location on) const;
};

struct Camera {
  Vec3 position{0, 0, 1};
  Vec3 target{0, 0, 0};
  Vec3 up{0, 0, 1};
  double fovDegrees = 45;              // vertical
};

struct Scene {
  std::string title;
  std::optional<Camera> camera;
  std::vector<Structure> structures;
};

// Builders for the common cases (each returns a Structure with kind and data set).
Structure surfaceMesh(std::string name, std::vector<double> vertices, std::vector<uint32_t> triangles);
Structure polygonMesh(std::string name, std::vector<double> vertices, std::vector<uint32_t> offsets,
                      std::vector<uint32_t> indices);
Structure pointCloud(std::string name, std::vector<double> points);
Structure curveNetwork(std::string name, std::vector<double> nodes, std::vector<uint32_t> edges);
Structure heatmap(std::string name, size_t nx, size_t ny, std::vector<double> values,
                  std::array<double, 2> origin, std::array<double, 2> size);
Quantity scalarQuantity(std::string name, Location on, std::vector<double> values);
Quantity vectorQuantity(std::string name, Location on, std::vector<double> values);
Quantity colorQuantity(std::string name, Location on, std::vector<double> values);

// The names the file uses: "surfaceMesh", "scalar", "vertex", "triangles", "smooth", ...
const char* toString(StructureKind k);
const char* toString(QuantityKind k);
const char* toString(Location l);
const char* toString(FaceKind k);
const char* toString(Shading s);
// "vertices", "faces", "points", "nodes", "edges" (for messages)
const char* pluralName(Location l);
std::optional<StructureKind> structureKindFromString(const std::string& s);
std::optional<QuantityKind> quantityKindFromString(const std::string& s);
std::optional<Location> locationFromString(const std::string& s);
// Whether a structure of kind k has elements at l, and whether quantity kind q may go there.
bool locationAllowed(StructureKind k, Location l);
bool quantityAllowed(StructureKind k, QuantityKind q, Location l);
// The colormaps of version 1.0: viridis, plasma, magma, inferno, coolwarm, blues, reds,
// greens, greys, jet, turbo.
const std::vector<std::string>& knownColormaps();
bool isKnownColormap(const std::string& name);

}  // namespace tg::vis
