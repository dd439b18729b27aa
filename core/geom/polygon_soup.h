// Vertices and polygons as flat arrays: what the mesh readers produce and the writers
// take, and the exchange format between geometry kernels (a SurfaceMesh is built from one
// and gives one back). No connectivity beyond the face lists.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace tg::geom {

struct PolygonSoup {
  std::vector<double> positions;     // x0 y0 z0 x1 y1 z1 ...  (3 per vertex)
  std::vector<int64_t> faceStart{0};  // CSR: face f is faceIndices[faceStart[f] .. faceStart[f+1])
  std::vector<int64_t> faceIndices;  // vertex ids, counter-clockwise seen from outside

  int64_t vertexCount() const { return static_cast<int64_t>(positions.size() / 3); }
  int64_t faceCount() const { return static_cast<int64_t>(faceStart.size()) - 1; }
  int64_t faceSize(int64_t f) const { return faceStart[f + 1] - faceStart[f]; }
  void addVertex(double x, double y, double z) { positions.insert(positions.end(), {x, y, z}); }
  void addFace(const int64_t* ids, int64_t n) {
    faceIndices.insert(faceIndices.end(), ids, ids + n);
    faceStart.push_back(static_cast<int64_t>(faceIndices.size()));
  }
  void addTriangle(int64_t a, int64_t b, int64_t c) {
    const int64_t t[3] = {a, b, c};
    addFace(t, 3);
  }
  bool allTriangles() const {
    for (int64_t f = 0; f < faceCount(); ++f)
      if (faceSize(f) != 3) return false;
    return true;
  }
};

// What loading had to repair or drop, for the mesh's load report and a warning on stderr.
struct LoadReport {
  std::string file;              // as given
  std::string format;            // "stl-binary", "stl-ascii", "obj", "off", "ply-ascii", "ply-binary-le", ...
  int64_t verticesMerged = 0;    // duplicates welded (STL stores corners per triangle)
  int64_t facesDropped = 0;      // degenerate, out of range, or not manifold
  int64_t nonFiniteVertices = 0; // NaN / Inf coordinates (their faces are dropped)
  std::vector<std::string> notes;  // one line per kind of repair, for messages
  bool clean() const { return verticesMerged == 0 && facesDropped == 0 && nonFiniteVertices == 0; }
};

}  // namespace tg::geom
