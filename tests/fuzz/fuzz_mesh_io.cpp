// libFuzzer target for the mesh readers and writers (geom/mesh_io.h). The first input byte
// picks the format (its low two bits: stl, obj, off, ply) and the writer's ascii option (bit
// 2); the rest is the file. readMeshBytes must either throw GeomError(IO) naming the file, or
// return a soup that holds what the header promises: every face has >= 3 distinct vertex
// ids below the vertex count, the face offsets are consistent, every position is finite.
// The soup is then used (bounding box, face areas), made a half-edge mesh (the one-pass
// builder: every face kept or dropped, the mesh's counts and topology consistent, its kernels
// run) and written back in the same format:
// that must read again without error and give the same mesh (OBJ, OFF, PLY: the same bits;
// STL: the same triangle corners, when the write keeps them exactly). A crash, another
// exception, a sanitizer report, a leak or a hang is a bug. Allocations over 64 MB abort
// (the inputs are at most a few kB: a reader sizing a buffer from an unchecked count shows).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "geom/geom_error.h"
#include "geom/mesh_io.h"
#include "geom/polygon_soup.h"
#include "geom/surface_mesh.h"

using namespace tg::geom;

extern "C" const char* __asan_default_options() { return "max_allocation_size_mb=64"; }

namespace {

#define CHECK(cond)                                                         \
  do {                                                                      \
    if (!(cond)) {                                                          \
      __builtin_printf("fuzz_mesh_io: check failed: %s (line %d)\n", #cond, __LINE__); \
      std::abort();                                                         \
    }                                                                       \
  } while (0)

// What every loaded soup promises; uses it like a kernel would (bounds, areas).
void checkSoup(const PolygonSoup& s) {
  CHECK(s.positions.size() % 3 == 0);
  CHECK(!s.faceStart.empty() && s.faceStart[0] == 0);
  CHECK(s.faceStart.back() == static_cast<int64_t>(s.faceIndices.size()));
  const int64_t nv = s.vertexCount();
  double lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
  for (int64_t v = 0; v < nv; ++v)
    for (int a = 0; a < 3; ++a) {
      const double p = s.positions[3 * v + a];
      CHECK(std::isfinite(p));
      lo[a] = std::fmin(lo[a], p);
      hi[a] = std::fmax(hi[a], p);
    }
  std::vector<int64_t> seen(static_cast<size_t>(nv), -1);
  double area = 0;
  for (int64_t f = 0; f < s.faceCount(); ++f) {
    const int64_t b = s.faceStart[f], e = s.faceStart[f + 1];
    CHECK(e - b >= 3);
    for (int64_t i = b; i < e; ++i) {
      const int64_t v = s.faceIndices[i];
      CHECK(v >= 0 && v < nv);
      CHECK(seen[v] != f);  // degenerate faces are dropped
      seen[v] = f;
      for (int a = 0; a < 3; ++a) CHECK(s.positions[3 * v + a] >= lo[a] && s.positions[3 * v + a] <= hi[a]);
    }
    const double* p0 = &s.positions[3 * s.faceIndices[b]];
    for (int64_t i = b + 1; i + 1 < e; ++i) {  // fan area (may overflow to inf: fine)
      const double* p1 = &s.positions[3 * s.faceIndices[i]];
      const double* p2 = &s.positions[3 * s.faceIndices[i + 1]];
      const double u[3] = {p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]};
      const double w[3] = {p2[0] - p0[0], p2[1] - p0[1], p2[2] - p0[2]};
      const double c[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
      area += 0.5 * std::sqrt(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
  }
  (void)area;
}

bool sameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// STL: the triangles of s's fans, corner by corner, are t's triangles.
void checkSameTriangles(const PolygonSoup& s, const PolygonSoup& t) {
  int64_t k = 0;
  for (int64_t f = 0; f < s.faceCount(); ++f) {
    const int64_t b = s.faceStart[f], e = s.faceStart[f + 1];
    for (int64_t i = b + 1; i + 1 < e; ++i, ++k) {
      CHECK(k < t.faceCount() && t.faceSize(k) == 3);
      const int64_t mine[3] = {s.faceIndices[b], s.faceIndices[i], s.faceIndices[i + 1]};
      for (int c = 0; c < 3; ++c)
        for (int a = 0; a < 3; ++a)
          CHECK(sameBits(s.positions[3 * mine[c] + a], t.positions[3 * t.faceIndices[3 * k + c] + a]));
    }
  }
  CHECK(k == t.faceCount());
}

// The soup as a half-edge mesh: what loading a file into a surfaceMesh does, then the
// topology and geometry kernels a program would call on it.
void checkMesh(const PolygonSoup& s) {
  LoadReport report;
  const SurfaceMesh m = SurfaceMesh::fromSoup(s, &report);
  CHECK(m.vertexCount() == s.vertexCount());
  CHECK(m.faceCount() + report.facesDropped == s.faceCount());
  int64_t corners = 0;
  for (int64_t f = 0; f < m.faceCount(); ++f) corners += static_cast<int64_t>(m.faceVertices(f).size());
  CHECK(m.edgeCount() <= corners);
  CHECK(m.eulerCharacteristic() == m.vertexCount() - m.edgeCount() + m.faceCount());
  const auto loops = static_cast<int64_t>(m.boundaryLoops().size());
  const int64_t components = m.componentCount();
  CHECK(loops >= 0 && components >= 0 && components <= m.vertexCount());
  (void)m.isManifold();
  (void)m.genus();
  CHECK(m.vertexNormals().size() == static_cast<size_t>(3 * m.vertexCount()));
  CHECK(m.angleDefects().size() == static_cast<size_t>(m.vertexCount()));
  const PolygonSoup back = m.toSoup();
  CHECK(back.faceCount() == m.faceCount());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kFormats[4] = {"stl", "obj", "off", "ply"};
  const std::string format = kFormats[data[0] & 3];
  const std::string name = "fuzz." + format;
  const std::string_view bytes(reinterpret_cast<const char*>(data + 1), size - 1);
  LoadReport report;
  PolygonSoup soup;
  try {
    soup = readMeshBytes(bytes, format, name, &report);
  } catch (const GeomError& e) {
    CHECK(e.kind == ErrorKind::IO);
    CHECK(std::string_view(e.what()).substr(0, name.size()) == name);
    return 0;
  }
  CHECK(report.file == name && !report.format.empty());
  CHECK(report.facesDropped >= 0 && report.verticesMerged >= 0 && report.nonFiniteVertices >= 0);
  CHECK(report.clean() || !report.notes.empty());  // every repair has its note
  checkSoup(soup);
  checkMesh(soup);

  MeshWriteOptions options;
  options.ascii = (data[0] & 4) != 0;
  const std::string written = writeMeshBytes(soup, format, options);
  LoadReport again;
  PolygonSoup back;
  try {
    back = readMeshBytes(written, format, "again." + format, &again);
  } catch (const GeomError& e) {
    __builtin_printf("fuzz_mesh_io: the written %s does not read back: %s\n", format.c_str(), e.what());
    std::abort();
  }
  checkSoup(back);
  if (format == "stl") {
    // binary STL stores floats: exact only for what came from floats
    if (options.ascii || report.format == "stl-binary") checkSameTriangles(soup, back);
  } else {
    CHECK(again.clean());
    CHECK(back.positions.size() == soup.positions.size());
    for (size_t i = 0; i < soup.positions.size(); ++i) CHECK(sameBits(back.positions[i], soup.positions[i]));
    CHECK(back.faceStart == soup.faceStart);
    CHECK(back.faceIndices == soup.faceIndices);
  }
  return 0;
}
