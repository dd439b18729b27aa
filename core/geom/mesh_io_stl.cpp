// STL, ASCII and binary: reading (with corner welding) and writing (fan-triangulated).
//
// Binary: 80-byte header, uint32 triangle count, then per triangle a float32 normal, three
// float32 corners and a uint16 attribute (50 bytes), little-endian. A file is binary when its
// size is exactly 84 + 50 n for the count n in it, even if its header starts with "solid"
// (many exporters write that); otherwise it is ASCII if it starts with "solid" and holds no
// NUL byte (ASCII STL never does; binary triangles nearly always do), and binary otherwise.
#include <cmath>
#include <limits>

#include "geom/corner_welder.h"
#include "geom/geom_error.h"
#include "geom/mesh_io_detail.h"

namespace tg::geom::meshio {

// ---------------------------------------------------------------- reading

namespace {

template <class T>
void noteWelding(LoadReport& report, const CornerWelder<T>& w, const PolygonSoup& soup) {
  report.verticesMerged += w.corners() - soup.vertexCount();
  if (w.corners() > soup.vertexCount()) {
    report.notes.push_back(std::to_string(w.corners()) + " triangle corners welded into " +
                           std::to_string(soup.vertexCount()) + " shared vertices (" +
                           std::to_string(w.corners() - soup.vertexCount()) + " merged)");
  }
}

PolygonSoup readBinary(std::string_view bytes, const std::string& name, LoadReport& report) {
  const size_t size = bytes.size();
  if (size < 84)
    failByte(name, size,
             "truncated binary STL: the 80-byte header and the triangle count need 84 bytes, the file has " +
                 std::to_string(size));
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const uint64_t n = loadLE<uint32_t>(data + 80);
  const uint64_t have = (size - 84) / 50;
  if (n > have)
    failByte(name, size,
             "truncated binary STL: the header says " + std::to_string(n) + " triangles (" +
                 std::to_string(84 + 50 * n) + " bytes), the file ends after " +
                 std::to_string(have) + " of them (" + std::to_string(size) + " bytes)");
  report.format = "stl-binary";
  PolygonSoup soup;
  soup.positions.reserve(3 * (n / 2 + n / 16 + 64));  // closed: n / 2 + 2 - 2 genus vertices
  soup.faceIndices.reserve(3 * n);  // reserved, not resized: no pass zeroing them first
  soup.faceStart.reserve(n + 1);
  CornerWelder<float> weld(soup.positions, 3 * n);
  const unsigned char* p = data + 84;
  constexpr uint64_t kAhead = 4;  // triangles between a slot's prefetch and its probe
  for (uint64_t t = 0; t < n; ++t, p += 50) {
    if (t + kAhead < n) {
      const unsigned char* a = p + 50 * kAhead + 12;
      for (int c = 0; c < 3; ++c, a += 12) weld.prefetch(loadLE<float>(a), loadLE<float>(a + 4), loadLE<float>(a + 8));
    }
    for (int c = 0; c < 3; ++c) {
      const unsigned char* q = p + 12 + 12 * c;
      soup.faceIndices.push_back(weld.add(loadLE<float>(q), loadLE<float>(q + 4), loadLE<float>(q + 8)));
    }
    soup.faceStart.push_back(static_cast<int64_t>(3 * (t + 1)));
  }
  noteWelding(report, weld, soup);
  const uint64_t extra = size - 84 - 50 * n;
  if (extra)
    report.notes.push_back(std::to_string(extra) + " bytes after the last triangle ignored");
  return soup;
}

bool keyword(std::string_view token, const char* word) { return equalsIgnoreCase(token, word); }

PolygonSoup readAscii(std::string_view bytes, const std::string& name, LoadReport& report) {
  report.format = "stl-ascii";
  PolygonSoup soup;
  CornerWelder<double> weld(soup.positions, bytes.size() / 64);
  TextCursor c(bytes, name);
  std::vector<int64_t> face;  // one facet's corners (reused)
  std::string_view t = c.anyToken();
  if (t.size() >= 3 && static_cast<unsigned char>(t[0]) == 0xEF &&
      static_cast<unsigned char>(t[1]) == 0xBB && static_cast<unsigned char>(t[2]) == 0xBF)
    t.remove_prefix(3);  // UTF-8 byte order mark
  auto expect = [&](std::string_view got, const char* want, const char* where) {
    if (got.empty() && c.eof())
      c.fail(std::string("truncated: the file ends ") + where + " (expected \"" + want + "\")");
    if (!keyword(got, want))
      c.fail(std::string("expected \"") + want + "\" " + where + ", found " + quoted(got));
  };
  for (;;) {
    expect(t, "solid", "at the start of a solid");
    c.nextLine();  // the solid's name
    for (;;) {
      t = c.anyToken();
      if (keyword(t, "endsolid")) break;
      if (t.empty() && c.eof()) c.fail("truncated: the file ends inside a solid (no \"endsolid\")");
      if (!keyword(t, "facet"))
        c.fail("expected \"facet\" or \"endsolid\", found " + quoted(t));
      t = c.token();
      if (keyword(t, "normal")) {
        for (int i = 0; i < 3; ++i) (void)c.number("a normal coordinate");
        t = c.anyToken();
      } else if (t.empty()) {
        t = c.anyToken();
      }
      expect(t, "outer", "in a facet");
      expect(c.anyToken(), "loop", "after \"outer\"");
      face.clear();
      for (;;) {
        t = c.anyToken();
        if (keyword(t, "endloop")) break;
        expect(t, "vertex", "in a facet's loop");
        const double x = c.number("a vertex coordinate");
        const double y = c.number("a vertex coordinate");
        const double z = c.number("a vertex coordinate");
        face.push_back(weld.add(x, y, z));
      }
      if (face.size() < 3)
        c.fail("facet has " + std::to_string(face.size()) + " vertices (at least 3 needed)");
      soup.addFace(face.data(), static_cast<int64_t>(face.size()));
      expect(c.anyToken(), "endfacet", "after \"endloop\"");
    }
    c.nextLine();  // the name after endsolid
    t = c.anyToken();
    if (t.empty()) break;  // end of the file; another solid may follow
  }
  noteWelding(report, weld, soup);
  return soup;
}

bool looksAscii(std::string_view bytes) {
  size_t i = 0;
  if (bytes.size() >= 3 && bytes.compare(0, 3, "\xEF\xBB\xBF") == 0) i = 3;
  while (i < bytes.size() && isSpace(bytes[i])) ++i;
  if (bytes.size() - i < 5 || !equalsIgnoreCase(bytes.substr(i, 5), "solid")) return false;
  return std::memchr(bytes.data(), 0, bytes.size()) == nullptr;
}

}  // namespace

PolygonSoup readStl(std::string_view bytes, const std::string& name, LoadReport& report) {
  if (bytes.size() >= 84) {
    const uint64_t n = loadLE<uint32_t>(reinterpret_cast<const unsigned char*>(bytes.data()) + 80);
    if (84 + 50 * n == bytes.size()) return readBinary(bytes, name, report);
  }
  if (looksAscii(bytes)) return readAscii(bytes, name, report);
  return readBinary(bytes, name, report);
}

// ---------------------------------------------------------------- writing

namespace {

// The unit normal of triangle (a, b, c) (0 for a degenerate one).
void triangleNormal(const double* a, const double* b, const double* c, double n[3]) {
  const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
  const double v[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
  const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (len > 0 && std::isfinite(len)) {
    for (int i = 0; i < 3; ++i) n[i] /= len;
  } else {
    n[0] = n[1] = n[2] = 0;
  }
}

// Calls f(a, b, c) for each triangle of the faces' fans (v0 vi vi+1).
template <class F>
void forEachTriangle(const PolygonSoup& soup, F&& f) {
  for (int64_t face = 0; face < soup.faceCount(); ++face) {
    const int64_t b = soup.faceStart[face], e = soup.faceStart[face + 1];
    const int64_t* ids = soup.faceIndices.data();
    for (int64_t i = b + 1; i + 1 < e; ++i) f(ids[b], ids[i], ids[i + 1]);
  }
}

}  // namespace

std::string writeStl(const PolygonSoup& soup, bool ascii) {
  uint64_t triangles = 0;
  for (int64_t f = 0; f < soup.faceCount(); ++f) triangles += static_cast<uint64_t>(soup.faceSize(f) - 2);
  const double* pos = soup.positions.data();
  std::string out;
  if (ascii) {
    out.reserve(static_cast<size_t>(triangles) * 200 + 64);
    out += "solid tgLang\n";
    forEachTriangle(soup, [&](int64_t a, int64_t b, int64_t c) {
      const double* v[3] = {pos + 3 * a, pos + 3 * b, pos + 3 * c};
      double n[3];
      triangleNormal(v[0], v[1], v[2], n);
      out += "  facet normal ";
      for (int i = 0; i < 3; ++i) {
        if (i) out += ' ';
        appendDouble(out, n[i]);
      }
      out += "\n    outer loop\n";
      for (int k = 0; k < 3; ++k) {
        out += "      vertex ";
        for (int i = 0; i < 3; ++i) {
          if (i) out += ' ';
          appendDouble(out, v[k][i]);
        }
        out += '\n';
      }
      out += "    endloop\n  endfacet\n";
    });
    out += "endsolid tgLang\n";
    return out;
  }
  if (triangles > std::numeric_limits<uint32_t>::max())
    fail(ErrorKind::Value, "binary STL holds at most 2^32-1 triangles, the mesh has " +
                               std::to_string(triangles));
  out.reserve(84 + 50 * static_cast<size_t>(triangles));
  std::string header = "binary STL written by tgLang";  // never "solid...": that means ASCII
  header.resize(80, ' ');
  out += header;
  appendLE<uint32_t>(out, static_cast<uint32_t>(triangles));
  forEachTriangle(soup, [&](int64_t a, int64_t b, int64_t c) {
    const double* v[3] = {pos + 3 * a, pos + 3 * b, pos + 3 * c};
    double n[3];
    triangleNormal(v[0], v[1], v[2], n);
    for (int i = 0; i < 3; ++i) appendLE<float>(out, static_cast<float>(n[i]));
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) appendLE<float>(out, static_cast<float>(v[k][i]));
    appendLE<uint16_t>(out, 0);
  });
  return out;
}

}  // namespace tg::geom::meshio
