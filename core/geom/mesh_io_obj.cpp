// Wavefront OBJ: `v x y z` and `f` records (vertex references v, v/vt, v/vt/vn or v//vn,
// counted from 1, negative ones from the last vertex so far); every other record (vt, vn,
// g, o, s, usemtl, mtllib, l, ...) and comments are skipped. A line that does not start
// with a record keyword is an error (so garbage is not read as an empty mesh).
#include "geom/mesh_io_detail.h"

namespace tg::geom::meshio {

namespace {

bool isKeyword(std::string_view t) {
  if (t == "\x1a") return true;  // DOS end-of-file mark
  auto letter = [](char ch) { return (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || ch == '_'; };
  if (t.empty() || !letter(t[0])) return false;
  for (char ch : t)
    if (!letter(ch) && !(ch >= '0' && ch <= '9')) return false;
  return true;
}

// One face vertex: "v", "v/vt", "v/vt/vn" or "v//vn"; returns the vertex reference.
int64_t faceVertex(TextCursor& c, std::string_view t) {
  auto bad = [&]() -> int64_t {
    c.fail("bad face vertex " + quoted(t) + " (expected v, v/vt, v/vt/vn or v//vn)");
  };
  const size_t s1 = t.find('/');
  int64_t v, other;
  if (!parseInt(t.substr(0, s1), v)) return bad();
  if (s1 == std::string_view::npos) return v;
  const std::string_view rest = t.substr(s1 + 1);
  const size_t s2 = rest.find('/');
  const std::string_view vt = rest.substr(0, s2);
  if (s2 == std::string_view::npos) {
    if (!parseInt(vt, other)) return bad();
  } else {
    if (!vt.empty() && !parseInt(vt, other)) return bad();
    if (!parseInt(rest.substr(s2 + 1), other)) return bad();
  }
  return v;
}

struct ForwardRef {
  int64_t line, written, id;
};

}  // namespace

PolygonSoup readObj(std::string_view bytes, const std::string& name, LoadReport& report) {
  report.format = "obj";
  if (bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);  // UTF-8 byte order mark
  PolygonSoup soup;
  TextCursor c(bytes, name, '#');
  std::vector<int64_t> face;             // the current face's vertex ids (reused)
  std::vector<ForwardRef> forward;       // faces naming vertices defined after them
  while (!c.eof()) {
    const std::string_view kw = c.token();
    if (kw == "v") {
      const double x = c.number("a vertex coordinate");
      const double y = c.number("a vertex coordinate");
      const double z = c.number("a vertex coordinate");
      soup.addVertex(x, y, z);  // a w or a colour after them is ignored
    } else if (kw == "f") {
      face.clear();
      const int64_t count = soup.vertexCount();
      ForwardRef fwd{c.line(), 0, -1};
      for (std::string_view t = c.token(); !t.empty(); t = c.token()) {
        const int64_t v = faceVertex(c, t);
        int64_t id;
        if (v > 0) {
          id = v - 1;
          if (id >= count && id > fwd.id) fwd = {c.line(), v, id};
        } else if (v < 0) {
          id = count + v;  // count >= 0: cannot overflow
          if (id < 0)
            c.fail("face vertex index " + std::to_string(v) + " out of range (" +
                   std::to_string(count) + " vertices so far)");
        } else {
          c.fail("face vertex index 0 (OBJ counts vertices from 1)");
        }
        face.push_back(id);
      }
      if (face.size() < 3)
        c.fail("face has " + std::to_string(face.size()) + " vertices (at least 3 needed)");
      soup.addFace(face.data(), static_cast<int64_t>(face.size()));
      if (fwd.id >= 0) forward.push_back(fwd);
    } else if (!kw.empty() && !isKeyword(kw)) {
      c.fail("not an OBJ record: " + quoted(kw));
    }
    c.nextLine();
  }
  for (const ForwardRef& f : forward)
    if (f.id >= soup.vertexCount())
      failLine(name, f.line,
               "face vertex index " + std::to_string(f.written) + " out of range (the file has " +
                   std::to_string(soup.vertexCount()) + " vertices)");
  return soup;
}

std::string writeObj(const PolygonSoup& soup) {
  std::string out;
  out.reserve(static_cast<size_t>(soup.vertexCount()) * 40 +
              static_cast<size_t>(soup.faceIndices.size()) * 8 + 64);
  out += "# written by tgLang\n";
  appendPositionRows(out, soup, "v ");
  appendFaceRows(out, soup, "f", 1);
  return out;
}

}  // namespace tg::geom::meshio
