#include "geom/point_cloud_io.h"

#include <algorithm>
#include <array>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>

#include "geom/geom_error.h"

namespace tg::geom {

namespace {

// ---------------------------------------------------------------- errors and files

[[noreturn]] void lineFail(const std::string& path, int64_t line, const std::string& message) {
  fail(ErrorKind::IO, path + ":" + std::to_string(line) + ": " + message);
}

[[noreturn]] void fileFail(const std::string& path, const std::string& message) {
  fail(ErrorKind::IO, path + ": " + message);
}

std::string readWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) fileFail(path, std::string("cannot open for reading (") + std::strerror(errno) + ")");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fileFail(path, "read error");
  return ss.str();
}

void writeWhole(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) fileFail(path, std::string("cannot open for writing (") + std::strerror(errno) + ")");
  out.write(data.data(), static_cast<std::streamsize>(data.size()));
  out.close();
  if (!out) fileFail(path, "write error");
}

std::string lowerExtension(const std::string& path) {
  const size_t slash = path.find_last_of("/\\");
  const size_t dot = path.find_last_of('.');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

// ---------------------------------------------------------------- text

// Lines of a text, numbered from 1, without their "\n" or "\r\n".
class LineReader {
 public:
  explicit LineReader(std::string_view text, size_t start = 0, int64_t firstLine = 1)
      : text_(text), pos_(start), line_(firstLine - 1) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    pos_ = end + 1;
    ++line_;
    return true;
  }
  int64_t lineNo() const { return line_; }   // of the last line returned
  size_t position() const { return pos_; }   // just after it

 private:
  std::string_view text_;
  size_t pos_;
  int64_t line_;
};

bool isSeparator(char c) { return c == ' ' || c == '\t' || c == ',' || c == '\v' || c == '\f'; }

void tokenize(std::string_view line, std::vector<std::string_view>& out, bool commas) {
  out.clear();
  size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (isSeparator(line[i]) && (commas || line[i] != ','))) ++i;
    size_t j = i;
    while (j < line.size() && !(isSeparator(line[j]) && (commas || line[j] != ','))) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

std::string_view stripComment(std::string_view line) {
  const size_t hash = line.find('#');
  return hash == std::string_view::npos ? line : line.substr(0, hash);
}

double parseNumber(std::string_view token, const std::string& path, int64_t line) {
  // strtod, not from_chars: Emscripten 3.1.6 has no floating-point from_chars.
  const std::string s(token);
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (s.empty() || end != s.c_str() + s.size()) lineFail(path, line, "'" + s + "' is not a number");
  if (!std::isfinite(v)) lineFail(path, line, "'" + s + "' is not a finite number");
  return v;
}

bool isCount(std::string_view token) {
  if (token.empty() || token.size() > 18) return false;
  for (char c : token)
    if (c < '0' || c > '9') return false;
  return true;
}

// Shortest %g form that reads back as the same double.
std::string formatNumber(double v) {
  char buf[40];
  for (int precision = 15; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

// ---------------------------------------------------------------- .xyz / .pts

PointCloud readXyzText(const std::string& path, const std::string& text, bool pts) {
  std::vector<double> positions;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tokens;
  int64_t expected = -1, inBlock = 0, countLine = 0;
  auto checkBlock = [&](int64_t atLine, const char* where) {
    if (expected >= 0 && inBlock != expected)
      lineFail(path, atLine, "expected " + std::to_string(expected) + " points after the count on line " +
                                 std::to_string(countLine) + ", found " + std::to_string(inBlock) + where);
  };
  while (lines.next(line)) {
    tokenize(stripComment(line), tokens, true);
    if (tokens.empty()) continue;
    if (pts && tokens.size() == 1 && isCount(tokens[0])) {
      checkBlock(lines.lineNo(), "");
      expected = std::strtoll(std::string(tokens[0]).c_str(), nullptr, 10);
      countLine = lines.lineNo();
      inBlock = 0;
      continue;
    }
    if (tokens.size() < 3)
      lineFail(path, lines.lineNo(), "expected x y z, found " + std::to_string(tokens.size()) + " value" +
                                         (tokens.size() == 1 ? "" : "s"));
    if (expected >= 0 && inBlock == expected)
      lineFail(path, lines.lineNo(), "more points than the count " + std::to_string(expected) + " on line " +
                                         std::to_string(countLine));
    for (int d = 0; d < 3; ++d) positions.push_back(parseNumber(tokens[d], path, lines.lineNo()));
    ++inBlock;
  }
  checkBlock(std::max<int64_t>(lines.lineNo(), 1), " (end of file)");
  return PointCloud(std::move(positions));
}

std::string xyzText(const PointCloud& cloud, bool pts) {
  std::string out;
  if (pts) out += std::to_string(cloud.size()) + "\n";
  const double* p = cloud.positionsData();
  for (int64_t i = 0; i < cloud.size(); ++i)
    out += formatNumber(p[3 * i]) + " " + formatNumber(p[3 * i + 1]) + " " + formatNumber(p[3 * i + 2]) + "\n";
  return out;
}

// ---------------------------------------------------------------- .ply

enum class PlyType { I8, U8, I16, U16, I32, U32, F32, F64 };
enum class PlyFormat { Ascii, BinaryLE, BinaryBE };

struct PlyProperty {
  std::string name;
  PlyType type = PlyType::F32;
  bool isList = false;
  PlyType countType = PlyType::U8;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> props;
};

struct PlyHeader {
  PlyFormat format = PlyFormat::Ascii;
  std::vector<PlyElement> elements;
  size_t dataStart = 0;      // byte offset of the body
  int64_t endHeaderLine = 0;  // line number of "end_header"
};

size_t typeSize(PlyType t) {
  switch (t) {
    case PlyType::I8: case PlyType::U8: return 1;
    case PlyType::I16: case PlyType::U16: return 2;
    case PlyType::I32: case PlyType::U32: case PlyType::F32: return 4;
    case PlyType::F64: return 8;
  }
  return 0;
}

PlyType parseType(std::string_view name, const std::string& path, int64_t line) {
  static const std::pair<const char*, PlyType> names[] = {
      {"char", PlyType::I8},    {"int8", PlyType::I8},     {"uchar", PlyType::U8},  {"uint8", PlyType::U8},
      {"short", PlyType::I16},  {"int16", PlyType::I16},   {"ushort", PlyType::U16}, {"uint16", PlyType::U16},
      {"int", PlyType::I32},    {"int32", PlyType::I32},   {"uint", PlyType::U32},  {"uint32", PlyType::U32},
      {"float", PlyType::F32},  {"float32", PlyType::F32}, {"double", PlyType::F64}, {"float64", PlyType::F64}};
  for (const auto& [n, t] : names)
    if (name == n) return t;
  lineFail(path, line, "unknown PLY property type '" + std::string(name) + "'");
}

PlyHeader parsePlyHeader(const std::string& path, const std::string& text) {
  PlyHeader h;
  LineReader lines(text);
  std::string_view line;
  std::vector<std::string_view> tok;
  bool magic = lines.next(line);
  if (magic) {
    tokenize(line, tok, false);
    magic = tok.size() == 1 && tok[0] == "ply";
  }
  if (!magic) lineFail(path, 1, "not a PLY file (the first line is not 'ply')");
  bool haveFormat = false;
  while (true) {
    if (!lines.next(line)) lineFail(path, std::max<int64_t>(lines.lineNo(), 1), "PLY header has no 'end_header'");
    const int64_t n = lines.lineNo();
    tokenize(line, tok, false);
    if (tok.empty() || tok[0] == "comment" || tok[0] == "obj_info") continue;
    if (tok[0] == "end_header") break;
    if (tok[0] == "format") {
      if (tok.size() != 3) lineFail(path, n, "expected 'format <encoding> 1.0'");
      if (tok[1] == "ascii") h.format = PlyFormat::Ascii;
      else if (tok[1] == "binary_little_endian") h.format = PlyFormat::BinaryLE;
      else if (tok[1] == "binary_big_endian") h.format = PlyFormat::BinaryBE;
      else lineFail(path, n, "unknown PLY format '" + std::string(tok[1]) + "'");
      haveFormat = true;
    } else if (tok[0] == "element") {
      if (tok.size() != 3 || !isCount(tok[2])) lineFail(path, n, "expected 'element <name> <count>'");
      h.elements.push_back({std::string(tok[1]), std::strtoll(std::string(tok[2]).c_str(), nullptr, 10), {}});
    } else if (tok[0] == "property") {
      if (h.elements.empty()) lineFail(path, n, "PLY property before any element");
      PlyProperty p;
      if (tok.size() == 5 && tok[1] == "list") {
        p.isList = true;
        p.countType = parseType(tok[2], path, n);
        if (p.countType == PlyType::F32 || p.countType == PlyType::F64)
          lineFail(path, n, "PLY list count type must be an integer type");
        p.type = parseType(tok[3], path, n);
        p.name = std::string(tok[4]);
      } else if (tok.size() == 3) {
        p.type = parseType(tok[1], path, n);
        p.name = std::string(tok[2]);
      } else {
        lineFail(path, n, "expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      h.elements.back().props.push_back(p);
    } else {
      lineFail(path, n, "unexpected PLY header line '" + std::string(tok[0]) + "'");
    }
  }
  h.endHeaderLine = lines.lineNo();
  h.dataStart = lines.position();
  if (!haveFormat) lineFail(path, h.endHeaderLine, "PLY header has no 'format' line");
  return h;
}

// Indices of x, y, z in the vertex element's properties (validated).
std::array<size_t, 3> vertexColumns(const PlyElement& vertex, const std::string& path, int64_t line) {
  std::array<size_t, 3> col{};
  const char* names[3] = {"x", "y", "z"};
  for (int d = 0; d < 3; ++d) {
    size_t i = 0;
    while (i < vertex.props.size() && vertex.props[i].name != names[d]) ++i;
    if (i == vertex.props.size()) lineFail(path, line, std::string("the PLY vertex element has no '") + names[d] + "' property");
    if (vertex.props[i].isList) lineFail(path, line, std::string("the PLY vertex property '") + names[d] + "' is a list");
    col[d] = i;
  }
  return col;
}

size_t findVertexElement(const PlyHeader& h, const std::string& path) {
  for (size_t e = 0; e < h.elements.size(); ++e)
    if (h.elements[e].name == "vertex") return e;
  lineFail(path, h.endHeaderLine, "the PLY file has no vertex element");
}

void checkFinite(const double* p, int64_t row, const std::string& path, int64_t line) {
  if (!std::isfinite(p[0]) || !std::isfinite(p[1]) || !std::isfinite(p[2]))
    lineFail(path, line, "vertex " + std::to_string(row) + " has a coordinate that is not finite");
}

PointCloud readPlyAscii(const std::string& path, const std::string& text, const PlyHeader& h) {
  const size_t ve = findVertexElement(h, path);
  const auto col = vertexColumns(h.elements[ve], path, h.endHeaderLine);
  LineReader lines(text, h.dataStart, h.endHeaderLine + 1);
  std::string_view line;
  std::vector<std::string_view> tok;
  std::vector<double> positions;
  for (size_t e = 0; e <= ve; ++e) {
    const PlyElement& el = h.elements[e];
    if (el.props.empty()) continue;  // rows of nothing
    if (e == ve) positions.reserve(3 * static_cast<size_t>(std::min<uint64_t>(el.count, text.size())));
    for (int64_t row = 0; row < el.count; ++row) {
      do {
        if (!lines.next(line))
          lineFail(path, std::max(lines.lineNo(), h.endHeaderLine), "unexpected end of file: " + el.name + " " +
                                                                         std::to_string(row) + " of " +
                                                                         std::to_string(el.count) + " is missing");
        tokenize(line, tok, false);
      } while (tok.empty());
      const int64_t n = lines.lineNo();
      size_t t = 0;
      double xyz[3] = {0, 0, 0};
      for (size_t pi = 0; pi < el.props.size(); ++pi) {
        const PlyProperty& p = el.props[pi];
        size_t values = 1;
        if (p.isList) {
          if (t >= tok.size() || !isCount(tok[t]))
            lineFail(path, n, el.name + " " + std::to_string(row) + ": expected a list length for '" + p.name + "'");
          values = static_cast<size_t>(std::strtoll(std::string(tok[t]).c_str(), nullptr, 10));
          ++t;
        }
        if (tok.size() - t < values)
          lineFail(path, n, el.name + " " + std::to_string(row) + ": too few values (property '" + p.name + "')");
        if (e == ve)
          for (int d = 0; d < 3; ++d)
            if (col[d] == pi) xyz[d] = parseNumber(tok[t], path, n);
        t += values;
      }
      if (e == ve) positions.insert(positions.end(), xyz, xyz + 3);
    }
  }
  return PointCloud(std::move(positions));
}

// Reads one binary scalar as a double.
class BinaryCursor {
 public:
  BinaryCursor(const std::string& data, size_t pos, bool bigEndian) : data_(data), pos_(pos), swap_(bigEndian != (std::endian::native == std::endian::big)) {}
  size_t remaining() const { return data_.size() - pos_; }
  bool read(PlyType t, double& out) {
    const size_t n = typeSize(t);
    if (remaining() < n) return false;
    unsigned char b[8];
    std::memcpy(b, data_.data() + pos_, n);
    pos_ += n;
    if (swap_)
      for (size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    switch (t) {
      case PlyType::I8: out = static_cast<int8_t>(b[0]); break;
      case PlyType::U8: out = b[0]; break;
      case PlyType::I16: { int16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::U16: { uint16_t v; std::memcpy(&v, b, 2); out = v; break; }
      case PlyType::I32: { int32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::U32: { uint32_t v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::F32: { float v; std::memcpy(&v, b, 4); out = v; break; }
      case PlyType::F64: { double v; std::memcpy(&v, b, 8); out = v; break; }
    }
    return true;
  }
  bool skip(size_t bytes) {
    if (remaining() < bytes) return false;
    pos_ += bytes;
    return true;
  }

 private:
  const std::string& data_;
  size_t pos_;
  bool swap_;
};

PointCloud readPlyBinary(const std::string& path, const std::string& data, const PlyHeader& h) {
  const size_t ve = findVertexElement(h, path);
  const auto col = vertexColumns(h.elements[ve], path, h.endHeaderLine);
  const int64_t bodyLine = h.endHeaderLine + 1;
  BinaryCursor cur(data, h.dataStart, h.format == PlyFormat::BinaryBE);
  std::vector<double> positions;
  for (size_t e = 0; e <= ve; ++e) {
    const PlyElement& el = h.elements[e];
    auto truncated = [&](int64_t row) {
      lineFail(path, bodyLine, "unexpected end of file in the binary data: " + el.name + " " + std::to_string(row) +
                                   " of " + std::to_string(el.count) + " is missing");
    };
    size_t rowBytes = 0;
    bool fixed = true;
    for (const auto& p : el.props) {
      fixed = fixed && !p.isList;
      rowBytes += typeSize(p.type);
    }
    if (fixed && rowBytes > 0 && static_cast<uint64_t>(el.count) > cur.remaining() / rowBytes)
      truncated(static_cast<int64_t>(cur.remaining() / rowBytes));
    if (el.props.empty()) continue;  // rows of nothing
    if (e == ve) positions.reserve(3 * static_cast<size_t>(std::min<uint64_t>(el.count, cur.remaining())));
    for (int64_t row = 0; row < el.count; ++row) {
      double xyz[3] = {0, 0, 0};
      for (size_t pi = 0; pi < el.props.size(); ++pi) {
        const PlyProperty& p = el.props[pi];
        double v = 0;
        if (p.isList) {
          if (!cur.read(p.countType, v)) truncated(row);
          if (v < 0) lineFail(path, bodyLine, el.name + " " + std::to_string(row) + ": negative list length");
          const double bytes = v * static_cast<double>(typeSize(p.type));
          if (bytes > static_cast<double>(cur.remaining()) || !cur.skip(static_cast<size_t>(bytes))) truncated(row);
          continue;
        }
        if (!cur.read(p.type, v)) truncated(row);
        if (e == ve)
          for (int d = 0; d < 3; ++d)
            if (col[d] == pi) xyz[d] = v;
      }
      if (e == ve) {
        checkFinite(xyz, row, path, bodyLine);
        positions.insert(positions.end(), xyz, xyz + 3);
      }
    }
  }
  return PointCloud(std::move(positions));
}

PointCloud readPly(const std::string& path, const std::string& data) {
  const PlyHeader h = parsePlyHeader(path, data);
  return h.format == PlyFormat::Ascii ? readPlyAscii(path, data, h) : readPlyBinary(path, data, h);
}

std::string plyData(const PointCloud& cloud, bool binary) {
  std::string out = "ply\nformat ";
  out += binary ? "binary_little_endian 1.0\n" : "ascii 1.0\n";
  out += "comment written by tgLang\nelement vertex " + std::to_string(cloud.size()) +
         "\nproperty double x\nproperty double y\nproperty double z\nend_header\n";
  const double* p = cloud.positionsData();
  if (!binary) {
    for (int64_t i = 0; i < cloud.size(); ++i)
      out += formatNumber(p[3 * i]) + " " + formatNumber(p[3 * i + 1]) + " " + formatNumber(p[3 * i + 2]) + "\n";
    return out;
  }
  const size_t start = out.size();
  out.resize(start + 24 * static_cast<size_t>(cloud.size()));
  for (size_t i = 0; i < 3 * static_cast<size_t>(cloud.size()); ++i) {
    uint64_t bits;
    std::memcpy(&bits, p + i, 8);
    for (int b = 0; b < 8; ++b) out[start + 8 * i + b] = static_cast<char>((bits >> (8 * b)) & 0xFF);
  }
  return out;
}

PointFileFormat resolve(const std::string& path, PointFileFormat format, bool writing) {
  if (format != PointFileFormat::Auto) return format;
  const std::string ext = lowerExtension(path);
  if (ext == "xyz" || ext == "txt") return PointFileFormat::Xyz;
  if (ext == "pts") return PointFileFormat::Pts;
  if (ext == "ply") return writing ? PointFileFormat::PlyBinary : PointFileFormat::PlyAscii;
  fileFail(path, "unknown point-cloud file extension " + (ext.empty() ? std::string("(none)") : "'." + ext + "'") +
                     " (use .xyz, .pts or .ply)");
}

}  // namespace

PointCloud readPointCloud(const std::string& path, PointFileFormat format) {
  format = resolve(path, format, false);
  const std::string data = readWhole(path);
  switch (format) {
    case PointFileFormat::Xyz: return readXyzText(path, data, false);
    case PointFileFormat::Pts: return readXyzText(path, data, true);
    default: return readPly(path, data);  // the header says ascii or binary
  }
}

void writePointCloud(const PointCloud& cloud, const std::string& path, PointFileFormat format) {
  format = resolve(path, format, true);
  switch (format) {
    case PointFileFormat::Xyz: writeWhole(path, xyzText(cloud, false)); break;
    case PointFileFormat::Pts: writeWhole(path, xyzText(cloud, true)); break;
    case PointFileFormat::PlyAscii: writeWhole(path, plyData(cloud, false)); break;
    default: writeWhole(path, plyData(cloud, true)); break;
  }
}

}  // namespace tg::geom
