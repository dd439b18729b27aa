#include "vis/tgvis_reader.h"

#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "vis/tgvis_format.h"

namespace tg::vis {

static_assert(std::endian::native == std::endian::little, "the .tgvis reader copies buffers as they are in the file");

namespace {

using Json = nlohmann::json;

[[noreturn]] void bad(const std::string& message) { throw TgvisError(TgvisErrorKind::Malformed, message); }

uint64_t readLE(const char* p, int bytes) {
  uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v |= uint64_t(uint8_t(p[i])) << (8 * i);
  return v;
}

std::string shapeText(const std::vector<uint64_t>& shape) {
  std::string s = "[";
  for (size_t i = 0; i < shape.size(); ++i) s += (i ? "," : "") + std::to_string(shape[i]);
  return s + "]";
}

// nlohmann's parser recurses once per nesting level: refuse deep input before parsing.
void checkDepth(std::string_view text) {
  int depth = 0;
  bool inString = false;
  for (size_t i = 0; i < text.size(); ++i) {
    char c = text[i];
    if (inString) {
      if (c == '\\') ++i;
      else if (c == '"') inString = false;
    } else if (c == '"') {
      inString = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kTgvisMaxJsonDepth)
        bad("manifest: JSON nested deeper than " + std::to_string(kTgvisMaxJsonDepth) + " levels");
    } else if (c == ']' || c == '}') {
      --depth;
    }
  }
}

struct Buffer {
  DType dtype;
  std::vector<uint64_t> shape;
  uint64_t offset = 0, length = 0, count = 0;
};

class Reader {
 public:
  Reader(std::string_view bin, TgvisInfo& info) : bin_(bin), info_(info) {}

  Scene read(const Json& m) {
    if (!m.is_object()) bad("manifest: the top level must be a JSON object");
    Scene scene;
    if (const Json* t = opt(m, "title")) scene.title = str(*t, "manifest: title");
    if (const Json* g = opt(m, "generator")) info_.generator = str(*g, "manifest: generator");
    if (const Json* c = opt(m, "camera")) scene.camera = camera(*c);
    const Json& buffers = req(m, "buffers", "manifest");
    if (!buffers.is_array()) bad("manifest: buffers must be an array");
    for (size_t i = 0; i < buffers.size(); ++i) buffers_.push_back(buffer(buffers[i], i));
    const Json& structures = req(m, "structures", "manifest");
    if (!structures.is_array()) bad("manifest: structures must be an array");
    std::set<std::string> names;
    for (size_t i = 0; i < structures.size(); ++i) {
      std::optional<Structure> s = structure(structures[i], i);
      if (!s) continue;
      if (!names.insert(s->name).second) bad("structure " + std::to_string(i) + ": two structures are named '" + s->name + "'");
      scene.structures.push_back(std::move(*s));
    }
    return scene;
  }

 private:
  std::string_view bin_;
  TgvisInfo& info_;
  std::vector<Buffer> buffers_;

  // ------------------------------------------------------------ JSON values
  static const Json* opt(const Json& obj, const char* key) {
    auto it = obj.find(key);
    return it == obj.end() ? nullptr : &*it;
  }
  static const Json& req(const Json& obj, const char* key, const std::string& where) {
    auto it = obj.find(key);
    if (it == obj.end()) bad(where + ": missing \"" + key + "\"");
    return *it;
  }
  static void object(const Json& v, const std::string& where) {
    if (!v.is_object()) bad(where + " must be an object");
  }
  static std::string str(const Json& v, const std::string& where) {
    if (!v.is_string()) bad(where + " must be a string");
    return v.get<std::string>();
  }
  static bool boolean(const Json& v, const std::string& where) {
    if (!v.is_boolean()) bad(where + " must be true or false");
    return v.get<bool>();
  }
  static double number(const Json& v, const std::string& where) {
    if (!v.is_number()) bad(where + " must be a number");
    double d = v.get<double>();
    if (!std::isfinite(d)) bad(where + " must be finite");
    return d;
  }
  static double positive(const Json& v, const std::string& where) {
    double d = number(v, where);
    if (!(d > 0)) bad(where + " must be > 0");
    return d;
  }
  // JSON has one number type: 16, 16.0 and 1.6e1 are the same integer (as JavaScript reads them).
  static uint64_t integer(const Json& v, const std::string& where) {
    if (v.is_number_unsigned() && v.get<uint64_t>() <= kTgvisMaxSafeInteger) return v.get<uint64_t>();
    if (v.is_number_float()) {
      double d = v.get<double>();
      if (d >= 0 && d <= double(kTgvisMaxSafeInteger) && d == std::floor(d)) return uint64_t(d);
    }
    bad(where + " must be an integer in [0, 2^53 - 1]");
  }
  template <size_t N>
  static std::array<double, N> numbers(const Json& v, const std::string& where) {
    if (!v.is_array() || v.size() != N) bad(where + " must be an array of " + std::to_string(N) + " numbers");
    std::array<double, N> a{};
    for (size_t i = 0; i < N; ++i) a[i] = number(v[i], where + "[" + std::to_string(i) + "]");
    return a;
  }
  static Rgb rgb(const Json& v, const std::string& where) {
    Rgb c = numbers<3>(v, where);
    for (double x : c)
      if (x < 0 || x > 1) bad(where + " must have components in [0, 1]");
    return c;
  }
  static Range range(const Json& v, const std::string& where) {
    Range r = numbers<2>(v, where);
    if (r[0] > r[1]) bad(where + " has min > max");
    return r;
  }
  static bool independent(const Vec3& a, const Vec3& b) {
    auto n = [](const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); };
    Vec3 c{a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
    return n(a) > 0 && n(b) > 0 && n(c) > 1e-12 * n(a) * n(b);
  }

  // ------------------------------------------------------------ buffers
  Buffer buffer(const Json& j, size_t i) {
    std::string where = "buffer " + std::to_string(i);
    object(j, where);
    Buffer b;
    std::string dt = str(req(j, "dtype", where), where + ": dtype");
    auto d = dtypeFromString(dt);
    if (!d) bad(where + ": unknown dtype '" + dt + "'");
    b.dtype = *d;
    const Json& shape = req(j, "shape", where);
    if (!shape.is_array() || shape.empty()) bad(where + ": shape must be a non-empty array of integers");
    uint64_t count = 1;
    for (size_t k = 0; k < shape.size(); ++k) {
      uint64_t n = integer(shape[k], where + ": shape[" + std::to_string(k) + "]");
      b.shape.push_back(n);
      if (n != 0 && count > kTgvisMaxSafeInteger / n) bad(where + ": shape " + shapeText(b.shape) + "... has too many elements");
      count *= n;
    }
    b.count = count;
    b.offset = integer(req(j, "offset", where), where + ": offset");
    b.length = integer(req(j, "length", where), where + ": length");
    if (b.offset % kTgvisAlignment != 0) bad(where + ": offset " + std::to_string(b.offset) + " is not a multiple of 16");
    if (count > kTgvisMaxSafeInteger / dtypeSize(b.dtype) || b.length != count * dtypeSize(b.dtype))
      bad(where + ": length " + std::to_string(b.length) + " does not match shape " + shapeText(b.shape) + " of " + dt +
          " (" + std::to_string(count) + " x " + std::to_string(dtypeSize(b.dtype)) + " bytes)");
    if (b.offset > bin_.size() || b.length > bin_.size() - b.offset)
      bad(where + ": bytes " + std::to_string(b.offset) + ".." + std::to_string(b.offset + b.length) +
          " out of range (the binary section has " + std::to_string(bin_.size()) + " bytes)");
    return b;
  }

  enum class Role { Float, Index };

  // The buffer a key refers to, with a dtype right for the role and `cols` columns
  // (0: one-dimensional); `rows` is the expected row count, if known ("expected" names it).
  const Buffer& ref(const Json& obj, const char* key, const std::string& where, Role role, int cols,
                    std::optional<uint64_t> rows = std::nullopt, const char* rowName = "n") {
    std::string w = where + ": " + key;
    uint64_t idx = integer(req(obj, key, where), w + " (a buffer index)");
    if (idx >= buffers_.size())
      bad(w + ": buffer " + std::to_string(idx) + " does not exist (there are " + std::to_string(buffers_.size()) + ")");
    const Buffer& b = buffers_[idx];
    std::string bw = w + ": buffer " + std::to_string(idx);
    if (role == Role::Float && b.dtype != DType::F64 && b.dtype != DType::F32)
      bad(bw + " has dtype " + toString(b.dtype) + ", expected f64 or f32");
    if (role == Role::Index && b.dtype != DType::U32) bad(bw + " has dtype " + toString(b.dtype) + ", expected u32");
    std::string expected = std::string("[") + (rows ? std::to_string(*rows) : rowName) +
                           (cols ? "," + std::to_string(cols) : "") + "]";
    bool ok = b.shape.size() == (cols ? 2u : 1u) && (!cols || b.shape[1] == uint64_t(cols)) && (!rows || b.shape[0] == *rows);
    if (!ok) bad(bw + " has shape " + shapeText(b.shape) + ", expected " + expected);
    return b;
  }

  std::vector<double> floats(const Buffer& b) const {
    const char* p = bin_.data() + b.offset;
    std::vector<double> v(b.count);
    if (b.dtype == DType::F64) {
      if (b.count) std::memcpy(v.data(), p, b.length);
    } else {
      std::vector<float> f(b.count);
      if (b.count) std::memcpy(f.data(), p, b.length);
      v.assign(f.begin(), f.end());
    }
    return v;
  }
  std::vector<uint32_t> u32s(const Buffer& b) const {
    std::vector<uint32_t> v(b.count);
    if (b.count) std::memcpy(v.data(), bin_.data() + b.offset, b.length);
    return v;
  }
  static void indicesBelow(const std::vector<uint32_t>& idx, uint64_t n, const std::string& where, const char* what,
                           size_t per) {
    for (size_t i = 0; i < idx.size(); ++i)
      if (idx[i] >= n)
        bad(where + ": " + what + " " + std::to_string(i / per) + " refers to index " + std::to_string(idx[i]) + " (there are " +
            std::to_string(n) + ")");
  }

  // ------------------------------------------------------------ scene parts
  Camera camera(const Json& j) {
    object(j, "camera");
    Camera c;
    c.position = numbers<3>(req(j, "position", "camera"), "camera: position");
    c.target = numbers<3>(req(j, "target", "camera"), "camera: target");
    if (const Json* u = opt(j, "up")) c.up = numbers<3>(*u, "camera: up");
    if (const Json* f = opt(j, "fov")) c.fovDegrees = number(*f, "camera: fov");
    Vec3 dir{c.target[0] - c.position[0], c.target[1] - c.position[1], c.target[2] - c.position[2]};
    if (dir == Vec3{0, 0, 0}) bad("camera: position and target are the same point");
    if (!independent(dir, c.up)) bad("camera: up must be non-zero and not parallel to the view direction");
    if (!(c.fovDegrees > 0 && c.fovDegrees < 180)) bad("camera: fov must be in (0, 180) degrees");
    return c;
  }

  Options options(const Json* j, StructureKind kind, const std::string& where) {
    Options o;
    if (!j) return o;
    std::string w = where + ": options";
    object(*j, w);
    if (const Json* v = opt(*j, "visible")) o.visible = boolean(*v, w + ".visible");
    if (kind == StructureKind::Heatmap) return o;
    if (const Json* v = opt(*j, "color")) o.color = rgb(*v, w + ".color");
    if (kind == StructureKind::SurfaceMesh) {
      if (const Json* v = opt(*j, "shading")) o.shading = str(*v, w + ".shading") == "flat" ? Shading::Flat : Shading::Smooth;
      if (const Json* v = opt(*j, "edges")) o.showEdges = boolean(*v, w + ".edges");
      if (const Json* v = opt(*j, "edgeColor")) o.edgeColor = rgb(*v, w + ".edgeColor");
    } else if (const Json* v = opt(*j, "radius")) {
      o.radius = positive(*v, w + ".radius");
    }
    return o;
  }

  std::optional<Structure> structure(const Json& j, size_t i) {
    std::string where = "structure " + std::to_string(i);
    object(j, where);
    std::string kindName = str(req(j, "kind", where), where + ": kind");
    auto kind = structureKindFromString(kindName);
    if (!kind) {
      info_.warnings.push_back(where + ": unknown kind '" + kindName + "' skipped");
      return std::nullopt;
    }
    Structure s;
    s.kind = *kind;
    s.name = str(req(j, "name", where), where + ": name");
    if (s.name.empty()) bad(where + ": name must not be empty");
    where += " ('" + s.name + "')";
    s.options = options(opt(j, "options"), s.kind, where);
    uint64_t n = 0;
    switch (s.kind) {
      case StructureKind::SurfaceMesh: {
        const Buffer& vb = ref(j, "vertices", where, Role::Float, 3, std::nullopt, "V");
        n = vb.shape[0];
        s.positions = floats(vb);
        const Json& f = req(j, "faces", where);
        std::string fw = where + ": faces";
        object(f, fw);
        std::string fk = str(req(f, "kind", fw), fw + ".kind");
        if (fk == "triangles") {
          s.faceKind = FaceKind::Triangles;
          s.faceIndices = u32s(ref(f, "indices", fw, Role::Index, 3, std::nullopt, "F"));
          indicesBelow(s.faceIndices, n, fw, "face", 3);
        } else if (fk == "polygons") {
          s.faceKind = FaceKind::Polygons;
          const Buffer& ob = ref(f, "offsets", fw, Role::Index, 0, std::nullopt, "F+1");
          if (ob.count == 0) bad(fw + ": offsets has no entries (it needs F + 1, the first 0)");
          s.faceOffsets = u32s(ob);
          s.faceIndices = u32s(ref(f, "indices", fw, Role::Index, 0, std::nullopt, "K"));
          const auto& off = s.faceOffsets;
          if (off[0] != 0) bad(fw + ": offsets[0] is " + std::to_string(off[0]) + ", expected 0");
          for (size_t k = 0; k + 1 < off.size(); ++k)
            if (off[k + 1] < off[k] || off[k + 1] - off[k] < 3)
              bad(fw + ": face " + std::to_string(k) + " spans offsets " + std::to_string(off[k]) + " to " +
                  std::to_string(off[k + 1]) + " (a face needs at least 3 corners)");
          if (off.back() != s.faceIndices.size())
            bad(fw + ": offsets end at " + std::to_string(off.back()) + " but there are " + std::to_string(s.faceIndices.size()) +
                " indices");
          indicesBelow(s.faceIndices, n, fw, "corner", 1);
        } else {
          bad(fw + ".kind '" + fk + "' is not triangles or polygons");
        }
        break;
      }
      case StructureKind::PointCloud: {
        const Buffer& pb = ref(j, "points", where, Role::Float, 3, std::nullopt, "N");
        s.positions = floats(pb);
        break;
      }
      case StructureKind::CurveNetwork: {
        const Buffer& nb = ref(j, "nodes", where, Role::Float, 3, std::nullopt, "N");
        n = nb.shape[0];
        s.positions = floats(nb);
        s.edges = u32s(ref(j, "edges", where, Role::Index, 2, std::nullopt, "E"));
        indicesBelow(s.edges, n, where + ": edges", "edge", 2);
        break;
      }
      case StructureKind::Heatmap: {
        Heatmap& h = s.heatmap;
        std::string vw = where + ": values";
        uint64_t idx = integer(req(j, "values", where), vw + " (a buffer index)");
        if (idx >= buffers_.size()) bad(vw + ": buffer " + std::to_string(idx) + " does not exist");
        const Buffer& b = buffers_[idx];
        if (b.shape.size() != 2 || b.shape[0] == 0 || b.shape[1] == 0)
          bad(vw + ": buffer " + std::to_string(idx) + " has shape " + shapeText(b.shape) + ", expected [ny,nx] with ny, nx >= 1");
        if (b.dtype != DType::F64 && b.dtype != DType::F32)
          bad(vw + ": buffer " + std::to_string(idx) + " has dtype " + toString(b.dtype) + ", expected f64 or f32");
        h.ny = b.shape[0];
        h.nx = b.shape[1];
        h.values = floats(b);
        std::string ew = where + ": extent";
        const Json& e = req(j, "extent", where);
        object(e, ew);
        auto origin = numbers<2>(req(e, "origin", ew), ew + ".origin");
        auto size = numbers<2>(req(e, "size", ew), ew + ".size");
        if (!(size[0] > 0 && size[1] > 0)) bad(ew + ".size must be > 0 in both directions");
        h.origin = origin;
        h.size = size;
        if (const Json* p = opt(j, "plane")) {
          std::string pw = where + ": plane";
          object(*p, pw);
          Plane pl;
          pl.origin = numbers<3>(req(*p, "origin", pw), pw + ".origin");
          pl.u = numbers<3>(req(*p, "u", pw), pw + ".u");
          pl.v = numbers<3>(req(*p, "v", pw), pw + ".v");
          if (!independent(pl.u, pl.v)) bad(pw + ": u and v must be non-zero and not parallel");
          h.plane = pl;
        }
        if (const Json* v = opt(j, "colormap")) h.colormap = str(*v, where + ": colormap");
        if (const Json* v = opt(j, "range")) h.range = range(*v, where + ": range");
        break;
      }
    }
    if (s.kind == StructureKind::Heatmap) return s;
    if (const Json* qs = opt(j, "quantities")) {
      if (!qs->is_array()) bad(where + ": quantities must be an array");
      std::set<std::string> names;
      for (size_t k = 0; k < qs->size(); ++k) {
        std::optional<Quantity> q = quantity((*qs)[k], s, where + ": quantity " + std::to_string(k));
        if (!q) continue;
        if (!names.insert(q->name).second) bad(where + ": two quantities are named '" + q->name + "'");
        s.quantities.push_back(std::move(*q));
      }
    }
    return s;
  }

  std::optional<Quantity> quantity(const Json& j, const Structure& s, std::string where) {
    object(j, where);
    std::string kindName = str(req(j, "kind", where), where + ": kind");
    std::string onName = str(req(j, "on", where), where + ": on");
    auto kind = quantityKindFromString(kindName);
    auto on = locationFromString(onName);
    if (!kind) {
      info_.warnings.push_back(where + ": unknown kind '" + kindName + "' skipped");
      return std::nullopt;
    }
    if (!on || !quantityAllowed(s.kind, *kind, *on)) {
      info_.warnings.push_back(where + ": " + kindName + " quantity on '" + onName + "' is not known for a " + toString(s.kind) + ", skipped");
      return std::nullopt;
    }
    Quantity q;
    q.kind = *kind;
    q.on = *on;
    q.name = str(req(j, "name", where), where + ": name");
    if (q.name.empty()) bad(where + ": name must not be empty");
    where += " ('" + q.name + "')";
    uint64_t n = s.elementCount(q.on);
    q.values = floats(ref(j, "values", where, Role::Float, q.kind == QuantityKind::Scalar ? 0 : 3, n));
    if (const Json* v = opt(j, "enabled")) q.enabled = boolean(*v, where + ": enabled");
    if (q.kind == QuantityKind::Scalar) {
      if (const Json* v = opt(j, "colormap")) q.colormap = str(*v, where + ": colormap");
      if (const Json* v = opt(j, "range")) q.range = range(*v, where + ": range");
    }
    if (q.kind == QuantityKind::Vector) {
      if (const Json* v = opt(j, "lengthScale")) q.lengthScale = positive(*v, where + ": lengthScale");
      if (const Json* v = opt(j, "color")) q.color = rgb(*v, where + ": color");
    }
    return q;
  }
};

}  // namespace

Scene decodeTgvis(std::string_view bytes, TgvisInfo* infoOut) {
  TgvisInfo info;
  size_t size = bytes.size();
  if (size < kTgvisHeaderSize)
    bad("truncated: " + std::to_string(size) + " bytes, shorter than the 24-byte header");
  if (std::memcmp(bytes.data(), kTgvisMagic, 4) != 0) bad("bad magic: not a .tgvis file (it must start with \"TGVS\")");
  info.major = uint16_t(readLE(bytes.data() + 4, 2));
  info.minor = uint16_t(readLE(bytes.data() + 6, 2));
  if (info.major != kTgvisMajor)
    bad("unknown major version " + std::to_string(info.major) + "." + std::to_string(info.minor) + " (this reader knows " +
        std::to_string(kTgvisMajor) + ".x)");
  uint64_t J = readLE(bytes.data() + 8, 8), B = readLE(bytes.data() + 16, 8);
  uint64_t rest = size - kTgvisHeaderSize;
  if (J > rest)
    bad("truncated: the manifest is " + std::to_string(J) + " bytes but only " + std::to_string(rest) + " follow the header");
  if (B > rest - J)
    bad("truncated: the binary section is " + std::to_string(B) + " bytes but only " + std::to_string(rest - J) +
        " follow the manifest");
  if (B < rest - J) bad(std::to_string(rest - J - B) + " bytes after the end of the binary section");
  if ((kTgvisHeaderSize + J) % kTgvisAlignment != 0)
    bad("manifest length " + std::to_string(J) + " leaves the binary section at offset " + std::to_string(kTgvisHeaderSize + J) +
        ", not a multiple of 16");
  std::string_view text = bytes.substr(kTgvisHeaderSize, J);
  checkDepth(text);
  Json manifest;
  try {
    manifest = Json::parse(text.begin(), text.end());
  } catch (const Json::exception& e) {
    bad(std::string("manifest is not valid JSON: ") + e.what());
  }
  Reader r(bytes.substr(kTgvisHeaderSize + J, B), info);
  Scene scene = r.read(manifest);
  if (infoOut) *infoOut = std::move(info);
  return scene;
}

Scene readTgvis(const std::string& path, TgvisInfo* info) {
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw TgvisError(TgvisErrorKind::IO, "cannot open '" + path + "': " + (errno ? std::strerror(errno) : "unknown error"));
  std::string bytes;
  char buf[65536];
  size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, f)) > 0) bytes.append(buf, got);
  bool err = std::ferror(f);
  std::fclose(f);
  if (err) throw TgvisError(TgvisErrorKind::IO, "cannot read '" + path + "'");
  try {
    return decodeTgvis(bytes, info);
  } catch (const TgvisError& e) {
    if (e.kind != TgvisErrorKind::Malformed) throw;
    throw TgvisError(TgvisErrorKind::Malformed, path + ": " + e.what());
  }
}

}  // namespace tg::vis
