// PLY (Stanford): ascii, binary_little_endian and binary_big_endian. From the header's
// elements, `vertex` gives the positions (scalar properties x, y, z of any numeric type) and
// `face` the polygons (the list property vertex_indices, or vertex_index, with any count and
// index types); every other element and property is skipped, records with lists included.
// Element counts are checked against the bytes left before anything is reserved.
#include <algorithm>
#include <cmath>
#include <limits>

#include "geom/geom_error.h"
#include "geom/mesh_io_detail.h"

namespace tg::geom::meshio {

namespace {

enum class PlyType : uint8_t { I8, U8, I16, U16, I32, U32, I64, U64, F32, F64 };

size_t typeSize(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    default: return 8;
  }
}

bool typeNamed(std::string_view s, PlyType& t) {
  static const struct { const char* a; const char* b; PlyType t; } kTypes[] = {
      {"char", "int8", PlyType::I8},      {"uchar", "uint8", PlyType::U8},
      {"short", "int16", PlyType::I16},   {"ushort", "uint16", PlyType::U16},
      {"int", "int32", PlyType::I32},     {"uint", "uint32", PlyType::U32},
      {"int64", "long", PlyType::I64},    {"uint64", "ulong", PlyType::U64},
      {"float", "float32", PlyType::F32}, {"double", "float64", PlyType::F64}};
  for (const auto& k : kTypes)
    if (s == k.a || s == k.b) {
      t = k.t;
      return true;
    }
  return false;
}

// What a property is used for.
enum class Role : uint8_t { Skip, X, Y, Z, Indices };

struct Property {
  std::string name;
  bool list = false;
  PlyType type = PlyType::F32;       // a scalar's type, or a list's item type
  PlyType countType = PlyType::U8;   // a list's count type
  Role role = Role::Skip;
};

struct Element {
  std::string name;
  int64_t count = 0;
  int64_t line = 0;  // of its "element" header line
  std::vector<Property> props;
};

enum class Encoding { Ascii, LittleEndian, BigEndian };

template <class T>
double load(const unsigned char* p, bool big) {
  return static_cast<double>(big ? loadBE<T>(p) : loadLE<T>(p));
}

double loadValue(const unsigned char* p, PlyType t, bool big) {
  switch (t) {
    case PlyType::I8: return static_cast<double>(static_cast<int8_t>(p[0]));
    case PlyType::U8: return static_cast<double>(p[0]);
    case PlyType::I16: return load<int16_t>(p, big);
    case PlyType::U16: return load<uint16_t>(p, big);
    case PlyType::I32: return load<int32_t>(p, big);
    case PlyType::U32: return load<uint32_t>(p, big);
    case PlyType::I64: return load<int64_t>(p, big);
    case PlyType::U64: return load<uint64_t>(p, big);
    case PlyType::F32: return load<float>(p, big);
    case PlyType::F64: return load<double>(p, big);
  }
  return 0;
}

// A number from the file for a message: integers without ".000000".
std::string numberText(double v) {
  std::string s;
  if (v == std::floor(v) && std::fabs(v) < 9e18) appendInt(s, static_cast<int64_t>(v));
  else appendDouble(s, v);
  return s;
}

// A list count or vertex index: a whole number in [0, limit), or -1.
int64_t wholeBelow(double v, double limit) {
  if (!(v >= 0 && v < limit) || v != std::floor(v)) return -1;
  return static_cast<int64_t>(v);
}

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  int vertexElement = -1, faceElement = -1;
  int64_t vertexCount = 0;
};

Header readHeader(TextCursor& c, const std::string& name) {
  Header h;
  if (c.token() != "ply" || !c.token().empty()) failLine(name, 1, "not a PLY file (the first line is not \"ply\")");
  c.nextLine();
  bool haveFormat = false;
  for (;;) {
    if (c.eof()) c.fail("truncated: the header has no \"end_header\" line");
    const std::string_view kw = c.token();
    if (kw == "end_header") {
      if (!haveFormat) c.fail("the PLY header has no \"format\" line");
      c.nextLine();
      break;
    }
    if (kw == "format") {
      const std::string_view f = c.token();
      if (f == "ascii") h.encoding = Encoding::Ascii;
      else if (f == "binary_little_endian") h.encoding = Encoding::LittleEndian;
      else if (f == "binary_big_endian") h.encoding = Encoding::BigEndian;
      else c.fail("unknown PLY format " + quoted(f) + " (expected ascii, binary_little_endian or binary_big_endian)");
      haveFormat = true;
    } else if (kw == "element") {
      Element e;
      e.name = std::string(c.token());
      if (e.name.empty()) c.fail("element without a name");
      e.line = c.line();
      e.count = c.integer("the element count");
      if (e.count < 0) c.fail("negative element count " + std::to_string(e.count));
      h.elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (h.elements.empty()) c.fail("property before any element");
      Property p;
      std::string_view t = c.token();
      if (t == "list") {
        p.list = true;
        t = c.token();
        if (!typeNamed(t, p.countType)) c.fail("unknown PLY type " + quoted(t));
        t = c.token();
      }
      if (!typeNamed(t, p.type)) c.fail("unknown PLY type " + quoted(t));
      p.name = std::string(c.token());
      if (p.name.empty()) c.fail("property without a name");
      h.elements.back().props.push_back(std::move(p));
    } else if (kw != "comment" && kw != "obj_info" && !kw.empty()) {
      c.fail("unexpected PLY header line " + quoted(kw));
    }
    c.nextLine();
  }
  // the elements used, and their properties' roles
  for (size_t i = 0; i < h.elements.size(); ++i) {
    Element& e = h.elements[i];
    if (e.name == "vertex" && h.vertexElement < 0) {
      h.vertexElement = static_cast<int>(i);
      h.vertexCount = e.count;
      const char* axes[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a) {
        Property* found = nullptr;
        for (Property& p : e.props)
          if (p.name == axes[a]) {
            found = &p;
            break;
          }
        if (!found || found->list)
          failLine(name, e.line, std::string("element vertex has no scalar property ") + axes[a]);
        found->role = static_cast<Role>(static_cast<int>(Role::X) + a);
      }
    } else if (e.name == "face" && h.faceElement < 0) {
      h.faceElement = static_cast<int>(i);
      Property* found = nullptr;
      for (Property& p : e.props)
        if (p.name == "vertex_indices" || p.name == "vertex_index") {
          found = &p;
          break;
        }
      if (!found || !found->list)
        failLine(name, e.line, "element face has no list property vertex_indices");
      found->role = Role::Indices;
    }
  }
  return h;
}

// The least bytes (binary) or tokens (ascii) one record of `e` takes.
size_t minimumRecord(const Element& e, bool binary) {
  size_t n = 0;
  for (const Property& p : e.props) {
    if (p.list) {
      n += binary ? typeSize(p.countType) : 1;
      if (p.role == Role::Indices) n += 3 * (binary ? typeSize(p.type) : 1);  // >= 3 vertices
    } else {
      n += binary ? typeSize(p.type) : 1;
    }
  }
  return n;
}

std::string countText(const Element& e) {
  return std::to_string(e.count) + " " + e.name + (e.count == 1 ? "" : " records");
}

// ---------------------------------------------------------------- binary body

void readBinaryBody(std::string_view bytes, size_t start, const Header& h, const std::string& name,
                    PolygonSoup& soup) {
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  const size_t size = bytes.size();
  const bool big = h.encoding == Encoding::BigEndian;
  const double nv = static_cast<double>(h.vertexCount);
  size_t pos = start;
  auto need = [&](size_t n, const Element& e, int64_t r) {
    if (size - pos < n)
      failByte(name, pos, "truncated: the file ends in " + e.name + " record " + std::to_string(r) +
                              " of " + std::to_string(e.count));
  };
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const size_t least = minimumRecord(e, true);
    if (e.count == 0 || least == 0) continue;  // nothing stored
    if (static_cast<uint64_t>(e.count) > (size - pos) / least)
      failByte(name, pos, "truncated: the header declares " + countText(e) + " (at least " +
                              std::to_string(least) + " bytes each), only " +
                              std::to_string(size - pos) + " bytes follow");
    bool simple = true;  // only skipped scalars: skip the records at once
    for (const Property& p : e.props) simple = simple && !p.list && p.role == Role::Skip;
    if (simple) {
      pos += static_cast<size_t>(e.count) * least;
      continue;
    }
    const bool isVertex = static_cast<int>(ei) == h.vertexElement;
    if (isVertex) soup.positions.reserve(3 * static_cast<size_t>(e.count));
    if (static_cast<int>(ei) == h.faceElement) {
      soup.faceStart.reserve(static_cast<size_t>(e.count) + 1);
      soup.faceIndices.reserve(3 * static_cast<size_t>(e.count));
    }
    for (int64_t r = 0; r < e.count; ++r) {
      double xyz[3] = {0, 0, 0};
      for (const Property& p : e.props) {
        if (!p.list) {
          const size_t s = typeSize(p.type);
          need(s, e, r);
          if (p.role != Role::Skip)
            xyz[static_cast<int>(p.role) - static_cast<int>(Role::X)] = loadValue(data + pos, p.type, big);
          pos += s;
          continue;
        }
        const size_t cs = typeSize(p.countType), is = typeSize(p.type);
        need(cs, e, r);
        const size_t countAt = pos;
        const double cv = loadValue(data + pos, p.countType, big);
        pos += cs;
        if (!(cv >= 0) || cv != std::floor(cv))
          failByte(name, countAt, "bad list length " + numberText(cv) + " in " + e.name + " record " +
                                      std::to_string(r));
        if (cv > static_cast<double>((size - pos) / is))
          failByte(name, countAt, "truncated: a list of " + numberText(cv) + " items in " + e.name +
                                      " record " + std::to_string(r) + ", only " +
                                      std::to_string(size - pos) + " bytes follow");
        const auto n = static_cast<int64_t>(cv);
        if (p.role != Role::Indices) {
          pos += static_cast<size_t>(n) * is;
          continue;
        }
        if (n < 3)
          failByte(name, countAt, "face " + std::to_string(r) + " has " + std::to_string(n) +
                                      " vertices (at least 3 needed)");
        for (int64_t k = 0; k < n; ++k, pos += is) {
          const double iv = loadValue(data + pos, p.type, big);
          const int64_t id = wholeBelow(iv, nv);
          if (id < 0)
            failByte(name, pos, "face vertex index " + numberText(iv) +
                                    " out of range (the file has " + std::to_string(h.vertexCount) +
                                    " vertices)");
          soup.faceIndices.push_back(id);
        }
        soup.faceStart.push_back(static_cast<int64_t>(soup.faceIndices.size()));
      }
      if (isVertex) soup.addVertex(xyz[0], xyz[1], xyz[2]);
    }
  }
}

// ---------------------------------------------------------------- ascii body

void readAsciiBody(TextCursor& c, const Header& h, PolygonSoup& soup) {
  const double nv = static_cast<double>(h.vertexCount);
  for (size_t ei = 0; ei < h.elements.size(); ++ei) {
    const Element& e = h.elements[ei];
    const size_t least = minimumRecord(e, false);
    if (e.count == 0 || least == 0) continue;
    // a token is at least one character and a separator (the last may lack one)
    if (static_cast<uint64_t>(e.count) > (c.remaining() + 1) / (2 * least))
      c.fail("truncated: the header declares " + countText(e) + " (at least " + std::to_string(least) +
             " numbers each), more than the " + std::to_string(c.remaining()) + " bytes left can hold");
    const bool isVertex = static_cast<int>(ei) == h.vertexElement;
    if (isVertex) soup.positions.reserve(3 * static_cast<size_t>(e.count));
    if (static_cast<int>(ei) == h.faceElement) {
      soup.faceStart.reserve(static_cast<size_t>(e.count) + 1);
      soup.faceIndices.reserve(3 * static_cast<size_t>(e.count));
    }
    for (int64_t r = 0; r < e.count; ++r) {
      auto next = [&]() {
        const std::string_view t = c.anyToken();
        if (t.empty())
          c.fail("truncated: the file ends in " + e.name + " record " + std::to_string(r) + " of " +
                 std::to_string(e.count));
        double v;
        if (!parseDouble(t, v)) c.fail("expected a number in " + e.name + " record " + std::to_string(r) +
                                       ", found " + quoted(t));
        return v;
      };
      double xyz[3] = {0, 0, 0};
      for (const Property& p : e.props) {
        const double v = next();
        if (!p.list) {
          if (p.role != Role::Skip) xyz[static_cast<int>(p.role) - static_cast<int>(Role::X)] = v;
          continue;
        }
        if (!(v >= 0) || v != std::floor(v))
          c.fail("bad list length " + numberText(v) + " in " + e.name + " record " + std::to_string(r));
        if (v > static_cast<double>(c.remaining()))
          c.fail("truncated: a list of " + numberText(v) + " items in " + e.name + " record " +
                 std::to_string(r) + ", longer than the rest of the file");
        const auto n = static_cast<int64_t>(v);
        if (p.role != Role::Indices) {
          for (int64_t k = 0; k < n; ++k) (void)next();
          continue;
        }
        if (n < 3)
          c.fail("face " + std::to_string(r) + " has " + std::to_string(n) + " vertices (at least 3 needed)");
        for (int64_t k = 0; k < n; ++k) {
          const double iv = next();
          const int64_t id = wholeBelow(iv, nv);
          if (id < 0)
            c.fail("face vertex index " + numberText(iv) + " out of range (the file has " +
                   std::to_string(h.vertexCount) + " vertices)");
          soup.faceIndices.push_back(id);
        }
        soup.faceStart.push_back(static_cast<int64_t>(soup.faceIndices.size()));
      }
      if (isVertex) soup.addVertex(xyz[0], xyz[1], xyz[2]);
    }
  }
}

}  // namespace

PolygonSoup readPly(std::string_view bytes, const std::string& name, LoadReport& report) {
  TextCursor c(bytes, name);
  const Header h = readHeader(c, name);
  PolygonSoup soup;
  switch (h.encoding) {
    case Encoding::Ascii:
      report.format = "ply-ascii";
      readAsciiBody(c, h, soup);
      break;
    case Encoding::LittleEndian:
      report.format = "ply-binary-le";
      readBinaryBody(bytes, c.offset(), h, name, soup);
      break;
    case Encoding::BigEndian:
      report.format = "ply-binary-be";
      readBinaryBody(bytes, c.offset(), h, name, soup);
      break;
  }
  return soup;
}

// ---------------------------------------------------------------- writing

std::string writePly(const PolygonSoup& soup, bool ascii) {
  const int64_t nv = soup.vertexCount(), nf = soup.faceCount();
  int64_t largest = 0;
  for (int64_t f = 0; f < nf; ++f) largest = std::max(largest, soup.faceSize(f));
  if (nv > int64_t(std::numeric_limits<uint32_t>::max()) + 1)
    fail(ErrorKind::Value, "PLY: more than 2^32 vertices");
  const bool wideCount = largest > 255;
  const bool wideIndex = nv - 1 > std::numeric_limits<int32_t>::max();
  std::string out;
  out.reserve(static_cast<size_t>(nv) * (ascii ? 60 : 24) +
              static_cast<size_t>(soup.faceIndices.size()) * (ascii ? 8 : 4) +
              static_cast<size_t>(nf) * 4 + 256);
  out += "ply\nformat ";
  out += ascii ? "ascii" : "binary_little_endian";
  out += " 1.0\ncomment written by tgLang\nelement vertex ";
  appendInt(out, nv);
  out += "\nproperty double x\nproperty double y\nproperty double z\nelement face ";
  appendInt(out, nf);
  out += "\nproperty list ";
  out += wideCount ? "uint " : "uchar ";
  out += wideIndex ? "uint" : "int";
  out += " vertex_indices\nend_header\n";
  if (ascii) {
    appendPositionRows(out, soup, "");
    appendFaceRows(out, soup, "", 0);
    return out;
  }
  const double* p = soup.positions.data();
  for (size_t i = 0; i < soup.positions.size(); ++i) appendLE<double>(out, p[i]);
  for (int64_t f = 0; f < nf; ++f) {
    if (wideCount) appendLE<uint32_t>(out, static_cast<uint32_t>(soup.faceSize(f)));
    else out += static_cast<char>(static_cast<unsigned char>(soup.faceSize(f)));
    for (int64_t i = soup.faceStart[f]; i < soup.faceStart[f + 1]; ++i) {
      const int64_t id = soup.faceIndices[static_cast<size_t>(i)];
      if (wideIndex) appendLE<uint32_t>(out, static_cast<uint32_t>(id));
      else appendLE<int32_t>(out, static_cast<int32_t>(id));
    }
  }
  return out;
}

}  // namespace tg::geom::meshio
