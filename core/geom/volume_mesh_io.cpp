// Volume mesh files: Medit .mesh (ASCII) and legacy VTK (ASCII UNSTRUCTURED_GRID). Both are
// untrusted input: every count is checked against the bytes left before anything is
// reserved, and every error names the file and line (GeomError(IO)).
#include <algorithm>
#include <cmath>

#include "geom/geom_error.h"
#include "geom/mesh_io_detail.h"
#include "geom/volume_mesh.h"

namespace tg::geom {

using meshio::TextCursor;

namespace {

enum class Format { Medit, Vtk, Unknown };

Format formatNamed(std::string f) {
  if (!f.empty() && f[0] == '.') f.erase(0, 1);
  std::transform(f.begin(), f.end(), f.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (f == "mesh") return Format::Medit;
  if (f == "vtk") return Format::Vtk;
  return Format::Unknown;
}

Format formatOfPath(const std::string& path, const char* verb) {
  const size_t dot = path.rfind('.');
  const Format f = dot == std::string::npos ? Format::Unknown : formatNamed(path.substr(dot));
  if (f == Format::Unknown)
    fail(ErrorKind::IO, std::string("cannot ") + verb + " \"" + path + "\": unknown volume mesh format (expected .mesh or .vtk)");
  return f;
}

// A count that the rest of the file could hold, at minBytes bytes per item.
int64_t countOf(TextCursor& t, const char* what, size_t minBytes) {
  const int64_t n = t.integer(what);
  if (n < 0) t.fail(std::string(what) + " must not be negative, got " + std::to_string(n));
  if (static_cast<double>(n) * static_cast<double>(minBytes) > static_cast<double>(t.remaining()) + 1)
    t.fail(std::to_string(n) + " " + what + " cannot fit in the " + std::to_string(t.remaining()) + " bytes left");
  return n;
}

// The next token anywhere, as an integer / a double (crossing lines).
int64_t nextInt(TextCursor& t, const char* what) {
  if (!t.skipSpace()) t.fail(std::string("the file ends where ") + what + " was expected");
  return t.integer(what);
}
double nextNumber(TextCursor& t, const char* what) {
  if (!t.skipSpace()) t.fail(std::string("the file ends where ") + what + " was expected");
  return t.number(what);
}

void addCellChecked(VolumeMesh& m, TextCursor& t, VolumeCellKind kind, const int64_t* ids) {
  const int n = static_cast<int>(kind);
  for (int k = 0; k < n; ++k)
    if (ids[k] < 0 || ids[k] >= m.vertexCount())
      t.fail("vertex " + std::to_string(ids[k]) + " out of range (the file has " + std::to_string(m.vertexCount()) + " vertices)");
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < k; ++j)
      if (ids[j] == ids[k]) t.fail("a cell repeats vertex " + std::to_string(ids[k]));
  m.addCell(kind, ids);
}

void addVertexChecked(VolumeMesh& m, TextCursor& t, const Point3& p) {
  if (!isFinite(p)) t.fail("a vertex coordinate is not finite");
  m.addVertex(p);
}

// ---------------------------------------------------------------- Medit

VolumeMesh readMedit(std::string_view bytes, const std::string& name) {
  TextCursor t(bytes, name, '#');
  VolumeMesh m;
  std::vector<double> refs;
  bool sawDimension = false;
  for (;;) {
    const std::string_view key = t.anyToken();
    if (key.empty() || meshio::equalsIgnoreCase(key, "End")) break;
    if (meshio::equalsIgnoreCase(key, "MeshVersionFormatted")) {
      nextInt(t, "the version");
    } else if (meshio::equalsIgnoreCase(key, "Dimension")) {
      const int64_t d = nextInt(t, "the dimension");
      if (d != 3) t.fail("Dimension " + std::to_string(d) + ": a volume mesh is 3-D");
      sawDimension = true;
    } else if (meshio::equalsIgnoreCase(key, "Vertices")) {
      if (m.vertexCount()) t.fail("a second Vertices section");
      t.skipSpace();
      const int64_t n = countOf(t, "vertices", 8);
      for (int64_t v = 0; v < n; ++v) {
        Point3 p{nextNumber(t, "x"), nextNumber(t, "y"), nextNumber(t, "z")};
        nextInt(t, "a vertex reference");
        addVertexChecked(m, t, p);
      }
    } else if (meshio::equalsIgnoreCase(key, "Tetrahedra") || meshio::equalsIgnoreCase(key, "Hexahedra")) {
      const bool tets = meshio::equalsIgnoreCase(key, "Tetrahedra");
      const int k = tets ? 4 : 8;
      t.skipSpace();
      const int64_t n = countOf(t, tets ? "tetrahedra" : "hexahedra", static_cast<size_t>(2 * (k + 1)));
      for (int64_t c = 0; c < n; ++c) {
        int64_t ids[8];
        for (int j = 0; j < k; ++j) {
          ids[j] = nextInt(t, "a vertex id");
          if (ids[j] < 1 || ids[j] > m.vertexCount())
            t.fail("vertex id " + std::to_string(ids[j]) + " out of range (Medit ids run from 1 to the " + std::to_string(m.vertexCount()) + " vertices)");
          --ids[j];
        }
        refs.push_back(static_cast<double>(nextInt(t, "a cell reference")));
        addCellChecked(m, t, tets ? VolumeCellKind::Tetrahedron : VolumeCellKind::Hexahedron, ids);
      }
    } else {
      // sections a volume mesh does not keep (Triangles, Quadrilaterals, Edges, Corners,
      // RequiredVertices, Ridges, ...): their entries have a known width
      int width = 0;
      if (meshio::equalsIgnoreCase(key, "Triangles")) width = 4;
      else if (meshio::equalsIgnoreCase(key, "Quadrilaterals")) width = 5;
      else if (meshio::equalsIgnoreCase(key, "Edges")) width = 3;
      else if (meshio::equalsIgnoreCase(key, "Corners") || meshio::equalsIgnoreCase(key, "RequiredVertices") ||
               meshio::equalsIgnoreCase(key, "Ridges") || meshio::equalsIgnoreCase(key, "RequiredEdges"))
        width = 1;
      else t.fail("unknown section " + meshio::quoted(key));
      t.skipSpace();
      const int64_t n = countOf(t, "entries", static_cast<size_t>(2 * width));
      for (int64_t e = 0; e < n * width; ++e) nextNumber(t, "an entry");
    }
  }
  if (!sawDimension && m.vertexCount() == 0) t.fail("not a Medit mesh (no Dimension, no Vertices)");
  if (m.cellCount() > 0) m.cellProperties().set("ref", 1, std::move(refs), m.cellCount());
  return m;
}

std::string writeMedit(const VolumeMesh& m) {
  std::string out = "MeshVersionFormatted 2\nDimension 3\n\nVertices\n" + std::to_string(m.vertexCount()) + "\n";
  const auto& P = m.positions();
  for (int64_t v = 0; v < m.vertexCount(); ++v) {
    for (int a = 0; a < 3; ++a) {
      meshio::appendDouble(out, P[static_cast<size_t>(3 * v + a)]);
      out += ' ';
    }
    out += "0\n";
  }
  const std::vector<double>* refs = m.cellProperties().has("ref") && m.cellProperties().get("ref").width == 1
                                        ? &m.cellProperties().get("ref").values : nullptr;
  for (VolumeCellKind kind : {VolumeCellKind::Tetrahedron, VolumeCellKind::Hexahedron}) {
    const int64_t n = m.countOf(kind);
    if (!n) continue;
    out += kind == VolumeCellKind::Tetrahedron ? "\nTetrahedra\n" : "\nHexahedra\n";
    out += std::to_string(n) + "\n";
    for (int64_t c = 0; c < m.cellCount(); ++c) {
      if (m.kind(c) != kind) continue;
      for (int64_t id : m.cellVertices(c)) {
        meshio::appendInt(out, id + 1);
        out += ' ';
      }
      meshio::appendInt(out, refs ? static_cast<int64_t>((*refs)[static_cast<size_t>(c)]) : 0);
      out += '\n';
    }
  }
  return out + "\nEnd\n";
}

// ---------------------------------------------------------------- VTK (legacy, ASCII)

VolumeMesh readVtk(std::string_view bytes, const std::string& name) {
  TextCursor t(bytes, name);
  const std::string_view head = t.restOfLine();
  if (head.substr(0, 14) != "# vtk DataFile") t.fail("not a legacy VTK file (it must start with \"# vtk DataFile\")");
  t.nextLine();
  t.nextLine();  // the title
  if (!meshio::equalsIgnoreCase(t.anyToken(), "ASCII")) t.fail("only ASCII VTK files are read (BINARY is not)");
  if (!meshio::equalsIgnoreCase(t.anyToken(), "DATASET") || !meshio::equalsIgnoreCase(t.token(), "UNSTRUCTURED_GRID"))
    t.fail("expected DATASET UNSTRUCTURED_GRID");
  VolumeMesh m;
  std::vector<std::vector<int64_t>> cells;
  bool sawTypes = false;
  for (;;) {
    const std::string_view key = t.anyToken();
    if (key.empty()) break;
    if (meshio::equalsIgnoreCase(key, "POINTS")) {
      const int64_t n = countOf(t, "points", 6);
      t.token();  // the type (float, double)
      for (int64_t v = 0; v < n; ++v) addVertexChecked(m, t, {nextNumber(t, "x"), nextNumber(t, "y"), nextNumber(t, "z")});
    } else if (meshio::equalsIgnoreCase(key, "CELLS")) {
      const int64_t n = countOf(t, "cells", 4);
      const int64_t size = countOf(t, "cell list entries", 2);
      int64_t used = 0;
      for (int64_t c = 0; c < n; ++c) {
        const int64_t k = nextInt(t, "a cell's vertex count");
        if (k != 4 && k != 8) t.fail("a cell of " + std::to_string(k) + " vertices (tetrahedra have 4, hexahedra 8)");
        used += k + 1;
        if (used > size) t.fail("the cells list more entries than the " + std::to_string(size) + " CELLS announced");
        std::vector<int64_t> ids(static_cast<size_t>(k));
        for (int64_t& id : ids) id = nextInt(t, "a vertex id");
        cells.push_back(std::move(ids));
      }
    } else if (meshio::equalsIgnoreCase(key, "CELL_TYPES")) {
      const int64_t n = countOf(t, "cell types", 2);
      if (n != static_cast<int64_t>(cells.size())) t.fail(std::to_string(n) + " cell types for " + std::to_string(cells.size()) + " cells");
      for (int64_t c = 0; c < n; ++c) {
        const int64_t type = nextInt(t, "a cell type");
        const auto& ids = cells[static_cast<size_t>(c)];
        if ((type == 10 && ids.size() != 4) || (type == 12 && ids.size() != 8) || (type != 10 && type != 12))
          t.fail("cell " + std::to_string(c) + ": type " + std::to_string(type) + " with " + std::to_string(ids.size()) +
                 " vertices (volume meshes take 10, tetrahedra, and 12, hexahedra)");
        addCellChecked(m, t, type == 10 ? VolumeCellKind::Tetrahedron : VolumeCellKind::Hexahedron, ids.data());
      }
      sawTypes = true;
    } else if (meshio::equalsIgnoreCase(key, "CELL_DATA")) {
      const int64_t n = countOf(t, "cell values", 2);
      if (!sawTypes || n != m.cellCount()) t.fail("CELL_DATA " + std::to_string(n) + " for " + std::to_string(m.cellCount()) + " cells");
      while (meshio::equalsIgnoreCase(t.anyToken(), "SCALARS")) {
        const std::string field(t.token());
        t.token();  // the type
        const std::string_view comps = t.token();
        if (!comps.empty() && comps != "1") t.fail("only one-component SCALARS are read");
        if (!meshio::equalsIgnoreCase(t.anyToken(), "LOOKUP_TABLE")) t.fail("expected LOOKUP_TABLE after SCALARS");
        t.token();
        std::vector<double> values(static_cast<size_t>(n));
        for (double& v : values) v = nextNumber(t, "a cell value");
        if (field.empty()) t.fail("SCALARS without a name");
        m.cellProperties().set(field, 1, std::move(values), m.cellCount());
      }
      break;  // (POINT_DATA and the rest: not kept)
    } else if (meshio::equalsIgnoreCase(key, "POINT_DATA")) {
      break;
    } else {
      t.fail("unknown section " + meshio::quoted(key));
    }
  }
  if (!cells.empty() && !sawTypes) t.fail("CELLS without CELL_TYPES");
  return m;
}

std::string writeVtk(const VolumeMesh& m) {
  std::string out = "# vtk DataFile Version 3.0\nvolumeMesh (tgLang)\nASCII\nDATASET UNSTRUCTURED_GRID\nPOINTS " +
                    std::to_string(m.vertexCount()) + " double\n";
  const auto& P = m.positions();
  for (int64_t v = 0; v < m.vertexCount(); ++v) {
    for (int a = 0; a < 3; ++a) {
      meshio::appendDouble(out, P[static_cast<size_t>(3 * v + a)]);
      out += a < 2 ? ' ' : '\n';
    }
  }
  int64_t size = 0;
  for (int64_t c = 0; c < m.cellCount(); ++c) size += 1 + static_cast<int64_t>(m.kind(c));
  out += "CELLS " + std::to_string(m.cellCount()) + " " + std::to_string(size) + "\n";
  for (int64_t c = 0; c < m.cellCount(); ++c) {
    const auto ids = m.cellVertices(c);
    out += std::to_string(ids.size());
    for (int64_t id : ids) {
      out += ' ';
      meshio::appendInt(out, id);
    }
    out += '\n';
  }
  out += "CELL_TYPES " + std::to_string(m.cellCount()) + "\n";
  for (int64_t c = 0; c < m.cellCount(); ++c) out += m.kind(c) == VolumeCellKind::Tetrahedron ? "10\n" : "12\n";
  bool header = false;
  for (const auto& [name, p] : m.cellProperties().all()) {
    if (p.width != 1) continue;
    if (!header) out += "CELL_DATA " + std::to_string(m.cellCount()) + "\n";
    header = true;
    std::string field = name;
    std::replace(field.begin(), field.end(), ' ', '_');
    out += "SCALARS " + field + " double 1\nLOOKUP_TABLE default\n";
    for (double v : p.values) {
      meshio::appendDouble(out, v);
      out += '\n';
    }
  }
  return out;
}

VolumeMesh readAs(Format f, std::string_view bytes, const std::string& name) {
  return f == Format::Medit ? readMedit(bytes, name) : readVtk(bytes, name);
}

}  // namespace

VolumeMesh readVolumeMesh(const std::string& path) {
  const Format f = formatOfPath(path, "read");
  VolumeMesh m;
  meshio::withFileBytes(path, [&](std::string_view bytes) { m = readAs(f, bytes, path); });
  return m;
}

VolumeMesh readVolumeMeshBytes(std::string_view bytes, const std::string& format, const std::string& name) {
  const Format f = formatNamed(format);
  if (f == Format::Unknown)
    fail(ErrorKind::IO, "cannot read \"" + name + "\": unknown volume mesh format \"" + format + "\" (expected mesh or vtk)");
  return readAs(f, bytes, name);
}

void writeVolumeMesh(const VolumeMesh& mesh, const std::string& path) {
  const Format f = formatOfPath(path, "write");
  meshio::writeFileBytes(path, f == Format::Medit ? writeMedit(mesh) : writeVtk(mesh));
}

std::string writeVolumeMeshBytes(const VolumeMesh& mesh, const std::string& format) {
  const Format f = formatNamed(format);
  if (f == Format::Unknown) fail(ErrorKind::IO, "cannot write volume mesh: unknown format \"" + format + "\" (expected mesh or vtk)");
  return f == Format::Medit ? writeMedit(mesh) : writeVtk(mesh);
}

}  // namespace tg::geom
