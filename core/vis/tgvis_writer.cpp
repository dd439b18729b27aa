#include "vis/tgvis_writer.h"

#include <algorithm>
#include <bit>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <nlohmann/json.hpp>
#include <set>

#include "vis/tgvis_format.h"

namespace tg::vis {

static_assert(std::endian::native == std::endian::little, "the .tgvis writer copies buffers as they are in memory");

namespace {

using Json = nlohmann::ordered_json;

[[noreturn]] void invalid(const std::string& message) { throw TgvisError(TgvisErrorKind::InvalidScene, message); }

std::string num(double d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  return buf;
}

const char* noun(StructureKind k) {
  switch (k) {
    case StructureKind::SurfaceMesh: return "mesh";
    case StructureKind::PointCloud: return "point cloud";
    case StructureKind::CurveNetwork: return "curve network";
    case StructureKind::Heatmap: return "heatmap";
  }
  return "structure";
}

// ---------------------------------------------------------------- validation

struct Checker {
  std::string where;  // "surfaceMesh 'bunny'"

  [[noreturn]] void fail(const std::string& what) const { invalid(where + ": " + what); }

  void finite(double d, const std::string& what) const {
    if (!std::isfinite(d)) fail(what + " is " + num(d) + " (must be finite)");
  }
  void color(const Rgb& c, const std::string& what) const {
    for (double x : c)
      if (!(x >= 0 && x <= 1)) fail(what + " has component " + num(x) + " (must be in [0, 1])");
  }
  void range(const std::optional<Range>& r, const std::string& what) const {
    if (!r) return;
    finite((*r)[0], what + " minimum");
    finite((*r)[1], what + " maximum");
    if ((*r)[0] > (*r)[1]) fail(what + " [" + num((*r)[0]) + ", " + num((*r)[1]) + "] has min > max");
  }
  void colormap(const std::string& name, const std::string& what) const {
    if (isKnownColormap(name)) return;
    std::string known;
    for (const auto& n : knownColormaps()) known += (known.empty() ? "" : ", ") + n;
    fail(what + " '" + name + "' is not a known colormap (" + known + ")");
  }
};

// A name as the file will hold it: invalid UTF-8 replaced by U+FFFD (as encodeTgvis dumps
// the manifest), so names that differ only in invalid bytes count as the same name.
std::string fileName(const std::string& name) {
  return nlohmann::json(name).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

double norm(const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }
Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
// Non-zero and not parallel (relative test, so small and large units both work).
bool independent(const Vec3& a, const Vec3& b) {
  double na = norm(a), nb = norm(b);
  return na > 0 && nb > 0 && norm(cross(a, b)) > 1e-12 * na * nb;
}

void checkVec3(const Checker& c, const Vec3& v, const std::string& what) {
  for (double x : v) c.finite(x, what + " component");
}

// Mesh face corners against the vertex count (offsets: the polygons' CSR offsets, or
// null for triangles).
void checkFaceIndices(const Checker& c, const std::vector<uint32_t>& idx, const std::vector<uint32_t>* offsets,
                      size_t count) {
  for (size_t i = 0; i < idx.size(); ++i)
    if (idx[i] >= count) {
      size_t face = offsets ? size_t(std::upper_bound(offsets->begin(), offsets->end(), uint32_t(i)) - offsets->begin()) - 1
                            : i / 3;
      c.fail("face " + std::to_string(face) + " refers to vertex " + std::to_string(idx[i]) + " (the mesh has " +
             std::to_string(count) + " vert" + (count == 1 ? "ex" : "ices") + ")");
    }
}

void checkQuantity(const Structure& s, const Checker& sc, const Quantity& q) {
  Checker c{sc.where + ": " + toString(q.kind) + " quantity '" + q.name + "'"};
  if (q.name.empty()) sc.fail(std::string("a ") + toString(q.kind) + " quantity has an empty name");
  if (!locationAllowed(s.kind, q.on)) {
    if (s.kind == StructureKind::Heatmap) c.fail("a heatmap has no quantities (its values are its one quantity)");
    c.fail(std::string("a ") + toString(s.kind) + " has no " + pluralName(q.on));
  }
  if (!quantityAllowed(s.kind, q.kind, q.on)) c.fail(std::string("vector quantities cannot be on ") + pluralName(q.on));
  size_t n = s.elementCount(q.on);
  size_t per = q.kind == QuantityKind::Scalar ? 1 : 3;
  std::string on = std::string(" on ") + pluralName(q.on);
  if (per == 3 && q.values.size() % 3 != 0)
    c.fail(on.substr(1) + " has " + std::to_string(q.values.size()) + " numbers, not a multiple of 3");
  size_t have = q.values.size() / per;
  if (have != n)
    invalid(c.where + on + " has " + std::to_string(have) + (per == 1 ? " value" : " vector") +
            (have == 1 ? "" : "s") + (q.kind == QuantityKind::Color ? " (colours)" : "") + ", the " + noun(s.kind) +
            " has " + std::to_string(n) + " " + pluralName(q.on));
  switch (q.kind) {
    case QuantityKind::Scalar:
      for (size_t i = 0; i < q.values.size(); ++i)
        if (std::isinf(q.values[i])) c.fail("value " + std::to_string(i) + " is " + num(q.values[i]) + " (NaN means no data; infinities are not allowed)");
      c.colormap(q.colormap, "colormap");
      c.range(q.range, "range");
      break;
    case QuantityKind::Vector:
      for (size_t i = 0; i < q.values.size(); ++i)
        if (!std::isfinite(q.values[i])) c.fail("vector " + std::to_string(i / 3) + " has component " + num(q.values[i]) + " (must be finite)");
      if (q.lengthScale && !(std::isfinite(*q.lengthScale) && *q.lengthScale > 0))
        c.fail("length scale " + num(*q.lengthScale) + " must be finite and > 0");
      if (q.color) c.color(*q.color, "arrow colour");
      break;
    case QuantityKind::Color:
      for (size_t i = 0; i < q.values.size(); ++i)
        if (!(q.values[i] >= 0 && q.values[i] <= 1))
          c.fail("colour " + std::to_string(i / 3) + " has component " + num(q.values[i]) + " (must be in [0, 1])");
      break;
  }
}

void checkStructure(const Structure& s) {
  Checker c{std::string(toString(s.kind)) + " '" + s.name + "'"};
  if (s.name.empty()) invalid(std::string("a ") + toString(s.kind) + " has an empty name");
  const Options& o = s.options;
  if (o.color) c.color(*o.color, "colour");
  if (o.edgeColor) c.color(*o.edgeColor, "edge colour");
  if (o.radius && !(std::isfinite(*o.radius) && *o.radius > 0)) c.fail("radius " + num(*o.radius) + " must be finite and > 0");

  bool isMesh = s.kind == StructureKind::SurfaceMesh, isCurve = s.kind == StructureKind::CurveNetwork;
  bool isHeat = s.kind == StructureKind::Heatmap;
  if (!isMesh && (!s.faceIndices.empty() || !s.faceOffsets.empty())) c.fail(std::string("a ") + toString(s.kind) + " has no faces (faceIndices/faceOffsets must be empty)");
  if (!isCurve && !s.edges.empty()) c.fail(std::string("a ") + toString(s.kind) + " has no edges (edges must be empty)");
  if (!isHeat && (!s.heatmap.values.empty() || s.heatmap.nx || s.heatmap.ny)) c.fail(std::string("a ") + toString(s.kind) + " has no heatmap values");

  if (isHeat) {
    const Heatmap& h = s.heatmap;
    if (!s.positions.empty()) c.fail("a heatmap has no positions (positions must be empty)");
    if (h.nx == 0 || h.ny == 0) c.fail("the grid is " + std::to_string(h.ny) + " x " + std::to_string(h.nx) + " (ny x nx; both must be >= 1)");
    if (h.nx > kTgvisMaxSafeInteger / h.ny || h.values.size() != h.nx * h.ny)
      c.fail("has " + std::to_string(h.values.size()) + " values for a " + std::to_string(h.ny) + " x " + std::to_string(h.nx) + " grid");
    for (size_t i = 0; i < h.values.size(); ++i)
      if (std::isinf(h.values[i])) c.fail("value " + std::to_string(i) + " (row " + std::to_string(i / h.nx) + ", column " + std::to_string(i % h.nx) + ") is " + num(h.values[i]) + " (NaN means no data; infinities are not allowed)");
    c.finite(h.origin[0], "extent origin");
    c.finite(h.origin[1], "extent origin");
    for (double d : h.size)
      if (!(std::isfinite(d) && d > 0)) c.fail("extent size " + num(d) + " must be finite and > 0");
    if (h.plane) {
      checkVec3(c, h.plane->origin, "plane origin");
      checkVec3(c, h.plane->u, "plane u");
      checkVec3(c, h.plane->v, "plane v");
      if (!independent(h.plane->u, h.plane->v)) c.fail("plane axes u and v must be non-zero and not parallel");
    }
    c.colormap(h.colormap, "colormap");
    c.range(h.range, "range");
    if (!s.quantities.empty()) c.fail("a heatmap has no quantities (its values are its one quantity)");
    return;
  }

  const char* vname = isMesh ? "vertex" : isCurve ? "node" : "point";
  if (s.positions.size() % 3 != 0)
    c.fail("has " + std::to_string(s.positions.size()) + " " + vname + " coordinates, not a multiple of 3");
  for (size_t i = 0; i < s.positions.size(); ++i)
    if (!std::isfinite(s.positions[i])) c.fail(std::string(vname) + " " + std::to_string(i / 3) + " has coordinate " + num(s.positions[i]) + " (must be finite)");
  size_t n = s.positions.size() / 3;
  if (n > uint64_t(UINT32_MAX) + 1) c.fail("has " + std::to_string(n) + " " + vname + "s (at most 2^32, indices are u32)");

  if (isMesh) {
    if (s.faceKind == FaceKind::Triangles) {
      if (!s.faceOffsets.empty()) c.fail("faceOffsets is set but the faces are triangles (use FaceKind::Polygons)");
      if (s.faceIndices.size() % 3 != 0) c.fail("has " + std::to_string(s.faceIndices.size()) + " triangle corners, not a multiple of 3");
      checkFaceIndices(c, s.faceIndices, nullptr, n);
    } else {
      const auto& off = s.faceOffsets;
      if (off.empty()) c.fail("polygon faces need faceOffsets (F + 1 entries, 0 first)");
      if (off[0] != 0) c.fail("faceOffsets[0] is " + std::to_string(off[0]) + " (must be 0)");
      for (size_t f = 0; f + 1 < off.size(); ++f)
        if (off[f + 1] < off[f] || off[f + 1] - off[f] < 3)
          c.fail("face " + std::to_string(f) + " has " + (off[f + 1] < off[f] ? std::string("a negative number of") : std::to_string(off[f + 1] - off[f])) + " corners (faceOffsets " + std::to_string(off[f]) + " to " + std::to_string(off[f + 1]) + "; at least 3)");
      if (off.back() != s.faceIndices.size())
        c.fail("faceOffsets ends at " + std::to_string(off.back()) + " but there are " + std::to_string(s.faceIndices.size()) + " face corners");
      checkFaceIndices(c, s.faceIndices, &off, n);
    }
  }
  if (isCurve) {
    if (s.edges.size() % 2 != 0) c.fail("has " + std::to_string(s.edges.size()) + " edge ends, not a multiple of 2");
    for (size_t i = 0; i < s.edges.size(); ++i)
      if (s.edges[i] >= n)
        c.fail("edge " + std::to_string(i / 2) + " refers to node " + std::to_string(s.edges[i]) + " (the curve network has " + std::to_string(n) + " node" + (n == 1 ? "" : "s") + ")");
  }
  std::set<std::string> names;
  for (const Quantity& q : s.quantities) {
    checkQuantity(s, c, q);
    if (!names.insert(fileName(q.name)).second) c.fail("two quantities are named '" + q.name + "'");
  }
}

// ---------------------------------------------------------------- encoding

class Encoder {
 public:
  // Appends a buffer (16-byte aligned) and returns its index.
  template <class T>
  size_t add(DType dtype, std::vector<uint64_t> shape, const T* data, size_t count) {
    size_t bytes = count * sizeof(T);
    Json b;
    b["dtype"] = toString(dtype);
    b["shape"] = shape;
    b["offset"] = bin_.size();
    b["length"] = bytes;
    buffers_.push_back(std::move(b));
    if (bytes) bin_.append(reinterpret_cast<const char*>(data), bytes);
    bin_.resize((bin_.size() + kTgvisAlignment - 1) / kTgvisAlignment * kTgvisAlignment, '\0');
    return buffers_.size() - 1;
  }
  size_t f64(std::vector<uint64_t> shape, const std::vector<double>& v) {
    return add(DType::F64, std::move(shape), v.data(), v.size());
  }
  size_t f32(std::vector<uint64_t> shape, const std::vector<double>& v) {
    std::vector<float> f(v.begin(), v.end());
    return add(DType::F32, std::move(shape), f.data(), f.size());
  }
  size_t u32(std::vector<uint64_t> shape, const std::vector<uint32_t>& v) {
    return add(DType::U32, std::move(shape), v.data(), v.size());
  }

  Json& buffers() { return buffers_; }
  const std::string& binary() const { return bin_; }

 private:
  Json buffers_ = Json::array();
  std::string bin_;
};

Json rgb(const Rgb& c) { return Json::array({c[0], c[1], c[2]}); }
Json vec3(const Vec3& v) { return Json::array({v[0], v[1], v[2]}); }
Json range(const Range& r) { return Json::array({r[0], r[1]}); }

Json encodeQuantity(Encoder& enc, const Quantity& q) {
  Json j;
  j["kind"] = toString(q.kind);
  j["name"] = q.name;
  j["on"] = toString(q.on);
  uint64_t n = q.kind == QuantityKind::Scalar ? q.values.size() : q.values.size() / 3;
  switch (q.kind) {
    case QuantityKind::Scalar: j["values"] = enc.f64({n}, q.values); break;
    case QuantityKind::Vector: j["values"] = enc.f64({n, 3}, q.values); break;
    case QuantityKind::Color: j["values"] = enc.f32({n, 3}, q.values); break;
  }
  j["enabled"] = q.enabled;
  if (q.kind == QuantityKind::Scalar) {
    j["colormap"] = q.colormap;
    if (q.range) j["range"] = range(*q.range);
  }
  if (q.kind == QuantityKind::Vector) {
    if (q.lengthScale) j["lengthScale"] = *q.lengthScale;
    if (q.color) j["color"] = rgb(*q.color);
  }
  return j;
}

Json encodeOptions(const Structure& s) {
  const Options& o = s.options;
  Json j = Json::object();
  j["visible"] = o.visible;
  if (s.kind == StructureKind::Heatmap) return j;
  if (o.color) j["color"] = rgb(*o.color);
  if (s.kind == StructureKind::SurfaceMesh) {
    j["shading"] = toString(o.shading);
    j["edges"] = o.showEdges;
    if (o.edgeColor) j["edgeColor"] = rgb(*o.edgeColor);
  } else if (o.radius) {
    j["radius"] = *o.radius;
  }
  return j;
}

Json encodeStructure(Encoder& enc, const Structure& s) {
  Json j;
  j["kind"] = toString(s.kind);
  j["name"] = s.name;
  j["options"] = encodeOptions(s);
  uint64_t n = s.positions.size() / 3;
  switch (s.kind) {
    case StructureKind::SurfaceMesh: {
      j["vertices"] = enc.f64({n, 3}, s.positions);
      Json f;
      f["kind"] = toString(s.faceKind);
      if (s.faceKind == FaceKind::Triangles) {
        f["indices"] = enc.u32({s.faceIndices.size() / 3, 3}, s.faceIndices);
      } else {
        f["offsets"] = enc.u32({s.faceOffsets.size()}, s.faceOffsets);
        f["indices"] = enc.u32({s.faceIndices.size()}, s.faceIndices);
      }
      j["faces"] = std::move(f);
      break;
    }
    case StructureKind::PointCloud: j["points"] = enc.f64({n, 3}, s.positions); break;
    case StructureKind::CurveNetwork:
      j["nodes"] = enc.f64({n, 3}, s.positions);
      j["edges"] = enc.u32({s.edges.size() / 2, 2}, s.edges);
      break;
    case StructureKind::Heatmap: {
      const Heatmap& h = s.heatmap;
      j["values"] = enc.f64({h.ny, h.nx}, h.values);
      j["extent"] = {{"origin", Json::array({h.origin[0], h.origin[1]})}, {"size", Json::array({h.size[0], h.size[1]})}};
      if (h.plane) j["plane"] = {{"origin", vec3(h.plane->origin)}, {"u", vec3(h.plane->u)}, {"v", vec3(h.plane->v)}};
      j["colormap"] = h.colormap;
      if (h.range) j["range"] = range(*h.range);
      return j;  // no quantities
    }
  }
  Json qs = Json::array();
  for (const Quantity& q : s.quantities) qs.push_back(encodeQuantity(enc, q));
  j["quantities"] = std::move(qs);
  return j;
}

void putLE(std::string& out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
}

}  // namespace

void validateScene(const Scene& scene) {
  if (scene.camera) {
    const Camera& cam = *scene.camera;
    Checker c{"camera"};
    checkVec3(c, cam.position, "position");
    checkVec3(c, cam.target, "target");
    checkVec3(c, cam.up, "up");
    Vec3 dir{cam.target[0] - cam.position[0], cam.target[1] - cam.position[1], cam.target[2] - cam.position[2]};
    if (norm(dir) == 0) c.fail("position and target are the same point");
    if (!independent(dir, cam.up)) c.fail("up must be non-zero and not parallel to the view direction");
    if (!(cam.fovDegrees > 0 && cam.fovDegrees < 180)) c.fail("field of view " + num(cam.fovDegrees) + " must be in (0, 180) degrees");
  }
  std::set<std::string> names;
  for (const Structure& s : scene.structures) {
    checkStructure(s);
    if (!names.insert(fileName(s.name)).second) invalid("two structures are named '" + s.name + "'");
  }
}

std::string encodeTgvis(const Scene& scene) {
  validateScene(scene);
  Encoder enc;
  Json structures = Json::array();
  for (const Structure& s : scene.structures) structures.push_back(encodeStructure(enc, s));
  Json m;
  m["generator"] = "tgLang";
  m["title"] = scene.title;
  if (scene.camera) {
    const Camera& c = *scene.camera;
    m["camera"] = {{"position", vec3(c.position)}, {"target", vec3(c.target)}, {"up", vec3(c.up)}, {"fov", c.fovDegrees}};
  }
  m["buffers"] = std::move(enc.buffers());
  m["structures"] = std::move(structures);
  // Titles and names are the program's strings: replace invalid UTF-8 rather than fail.
  std::string json = m.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  // Pad so that 24 + J is a multiple of 16 (J = 8 mod 16): every buffer is then 16-byte
  // aligned in the file, not only within the binary section.
  while ((kTgvisHeaderSize + json.size()) % kTgvisAlignment != 0) json.push_back(' ');

  const std::string& bin = enc.binary();
  std::string out;
  out.reserve(kTgvisHeaderSize + json.size() + bin.size());
  out.append(kTgvisMagic, 4);
  putLE(out, kTgvisMajor, 2);
  putLE(out, kTgvisMinor, 2);
  putLE(out, json.size(), 8);
  putLE(out, bin.size(), 8);
  out += json;
  out += bin;
  return out;
}

void writeTgvis(const std::string& path, const Scene& scene) {
  std::string bytes = encodeTgvis(scene);
  auto ioFail = [&](const char* what) {
    throw TgvisError(TgvisErrorKind::IO, std::string(what) + " '" + path + "': " +
                                                (errno ? std::strerror(errno) : "unknown error"));
  };
  errno = 0;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) ioFail("cannot open for writing");
  size_t wrote = std::fwrite(bytes.data(), 1, bytes.size(), f);
  int writeErr = errno;
  if (wrote != bytes.size()) {
    std::fclose(f);
    errno = writeErr;
    ioFail("cannot write");
  }
  if (std::fclose(f) != 0) ioFail("cannot write");
}

}  // namespace tg::vis
