// Geomview OFF: a header keyword ([ST][C][N]OFF; the counts may follow on its line, or even
// be glued to it as some exporters write "OFF8 6 0"), the counts "vertices faces [edges]",
// then one vertex per line (x y z, further columns such as COFF colours or NOFF normals
// ignored) and one face per line (n i1 .. in, a colour after them ignored). Comments run
// from '#' to the line end. 4OFF / nOFF (other dimensions) and binary OFF are errors.
#include "geom/mesh_io_detail.h"

namespace tg::geom::meshio {

namespace {

bool allDigits(std::string_view s) {
  for (char ch : s)
    if (ch < '0' || ch > '9') return false;
  return true;
}

// Finds "OFF" (any case) in the header token; false if the token is not an OFF keyword.
bool splitHeader(std::string_view h, std::string_view& prefix, std::string_view& glued) {
  for (size_t k = 0; k + 3 <= h.size(); ++k) {
    if (!equalsIgnoreCase(h.substr(k, 3), "OFF")) continue;
    prefix = h.substr(0, k);
    glued = h.substr(k + 3);
    return allDigits(glued);
  }
  return false;
}

}  // namespace

PolygonSoup readOff(std::string_view bytes, const std::string& name, LoadReport& report) {
  report.format = "off";
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);  // UTF-8 byte order mark
  TextCursor c(bytes, name, '#');
  const std::string_view h = c.anyToken();
  if (h.empty()) c.fail("expected an OFF header, found the end of the file");
  std::string_view prefix, glued;
  if (!splitHeader(h, prefix, glued))
    c.fail("expected an OFF header (OFF, COFF, NOFF, STOFF, ...), found " + quoted(h));
  {
    std::string_view p = prefix;  // [ST][C][N][4][n] (case matters: N normals, n dimension)
    if (p.substr(0, 2) == "ST") p.remove_prefix(2);
    if (p.substr(0, 1) == "C") p.remove_prefix(1);
    if (p.substr(0, 1) == "N") p.remove_prefix(1);
    if (p == "4" || p == "n" || p == "4n")
      c.fail(quoted(h) + ": OFF in other dimensions than 3 is not supported");
    if (!p.empty())
      c.fail("expected an OFF header (OFF, COFF, NOFF, STOFF, ...), found " + quoted(h));
  }
  int64_t nv, nf;
  {
    std::string_view t = glued;
    if (t.empty()) {
      t = c.anyToken();
      if (equalsIgnoreCase(t, "BINARY")) c.fail("binary OFF is not supported");
      if (t.empty()) c.fail("truncated: the file ends before the vertex and face counts");
    }
    if (!parseInt(t, nv)) c.fail("expected the vertex count, found " + quoted(t));
    nf = c.integer("the face count");
    if (nv < 0 || nf < 0)
      c.fail("negative count in the header (" + std::to_string(nv) + " vertices, " +
             std::to_string(nf) + " faces)");
  }
  // Each vertex line holds at least "0 0 0" and a line end, each face "3 0 1 2" and one.
  const size_t left = c.remaining();
  if (static_cast<uint64_t>(nv) > left / 6 || static_cast<uint64_t>(nf) > left / 8 ||
      6 * static_cast<uint64_t>(nv) + 8 * static_cast<uint64_t>(nf) > left)
    c.fail("truncated: the header says " + std::to_string(nv) + " vertices and " +
           std::to_string(nf) + " faces, more than the " + std::to_string(left) +
           " bytes after it can hold");
  c.nextLine();  // the edge count (unused) and anything after it
  PolygonSoup soup;
  soup.positions.reserve(3 * static_cast<size_t>(nv));
  soup.faceStart.reserve(static_cast<size_t>(nf) + 1);
  soup.faceIndices.reserve(3 * static_cast<size_t>(nf));
  for (int64_t v = 0; v < nv; ++v) {
    const std::string_view t = c.anyToken();
    if (t.empty())
      c.fail("truncated: the file ends after " + std::to_string(v) + " of " + std::to_string(nv) +
             " vertices");
    double x;
    if (!parseDouble(t, x)) c.fail("expected a vertex coordinate, found " + quoted(t));
    const double y = c.number("a vertex coordinate");
    const double z = c.number("a vertex coordinate");
    soup.addVertex(x, y, z);
    c.nextLine();
  }
  for (int64_t f = 0; f < nf; ++f) {
    const std::string_view t = c.anyToken();
    if (t.empty())
      c.fail("truncated: the file ends after " + std::to_string(f) + " of " + std::to_string(nf) +
             " faces");
    int64_t n;
    if (!parseInt(t, n)) c.fail("expected a face's vertex count, found " + quoted(t));
    if (n < 3) c.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " vertices (at least 3 needed)");
    for (int64_t k = 0; k < n; ++k) {
      const std::string_view it = c.token();
      if (it.empty())
        c.fail("face " + std::to_string(f) + ": expected " + std::to_string(n) +
               " vertex indices, found " + std::to_string(k));
      int64_t id;
      if (!parseInt(it, id)) c.fail("expected a vertex index, found " + quoted(it));
      if (id < 0 || id >= nv)
        c.fail("face vertex index " + std::to_string(id) + " out of range (the file has " +
               std::to_string(nv) + " vertices)");
      soup.faceIndices.push_back(id);
    }
    soup.faceStart.push_back(static_cast<int64_t>(soup.faceIndices.size()));
    c.nextLine();
  }
  return soup;
}

std::string writeOff(const PolygonSoup& soup) {
  std::string out;
  out.reserve(static_cast<size_t>(soup.vertexCount()) * 40 +
              static_cast<size_t>(soup.faceIndices.size()) * 8 + 64);
  out += "OFF\n";
  appendInt(out, soup.vertexCount());
  out += ' ';
  appendInt(out, soup.faceCount());
  out += " 0\n";
  appendPositionRows(out, soup, "");
  appendFaceRows(out, soup, "", 0);
  return out;
}

}  // namespace tg::geom::meshio
