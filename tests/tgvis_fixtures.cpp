// tgvis_fixtures DIR: writes .tgvis files with the C++ writer for the JavaScript reader's
// tests (web/test/tgvis.test.mjs, ctest web/node). For each scene NAME of
// unit/tgvis_test_scenes.h it writes DIR/NAME.tgvis and DIR/NAME.expected.json, the
// scene as web/tgvis.js's parseTgvis should return it (typed arrays as
// {"dtype": "f64", "data": [...]}, NaN as null, f32 data already rounded to float), and
// DIR/fixtures.json lists the names.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "unit/tgvis_test_scenes.h"
#include "vis/tgvis_writer.h"

using namespace tg::vis;
using Json = nlohmann::ordered_json;

namespace {

Json array(const char* dtype, const std::vector<double>& v, bool f32 = false) {
  Json data = Json::array();
  for (double x : v) data.push_back(f32 ? double(float(x)) : x);  // NaN dumps as null
  return {{"dtype", dtype}, {"data", data}};
}
Json array(const std::vector<uint32_t>& v) { return {{"dtype", "u32"}, {"data", v}}; }
template <size_t N>
Json nums(const std::array<double, N>& a) {
  return Json(std::vector<double>(a.begin(), a.end()));
}
template <size_t N>
Json optNums(const std::optional<std::array<double, N>>& a) {
  return a ? nums(*a) : Json(nullptr);
}
Json optNum(const std::optional<double>& d) { return d ? Json(*d) : Json(nullptr); }

Json options(const Structure& s) {
  const Options& o = s.options;
  bool mesh = s.kind == StructureKind::SurfaceMesh, heat = s.kind == StructureKind::Heatmap;
  return {{"visible", o.visible},
          {"color", heat ? Json(nullptr) : optNums(o.color)},
          {"shading", mesh ? toString(o.shading) : "smooth"},
          {"edges", mesh && o.showEdges},
          {"edgeColor", mesh ? optNums(o.edgeColor) : Json(nullptr)},
          {"radius", mesh || heat ? Json(nullptr) : optNum(o.radius)}};
}

Json quantity(const Structure& s, const Quantity& q) {
  bool scalar = q.kind == QuantityKind::Scalar, vector = q.kind == QuantityKind::Vector;
  return {{"kind", toString(q.kind)},
          {"name", q.name},
          {"on", toString(q.on)},
          {"count", s.elementCount(q.on)},
          {"values", array(q.kind == QuantityKind::Color ? "f32" : "f64", q.values, q.kind == QuantityKind::Color)},
          {"enabled", q.enabled},
          {"colormap", scalar ? Json(q.colormap) : Json(nullptr)},
          {"range", scalar ? optNums(q.range) : Json(nullptr)},
          {"lengthScale", vector ? optNum(q.lengthScale) : Json(nullptr)},
          {"color", vector ? optNums(q.color) : Json(nullptr)}};
}

Json structure(const Structure& s) {
  Json j = {{"kind", toString(s.kind)}, {"name", s.name}, {"options", options(s)}};
  switch (s.kind) {
    case StructureKind::SurfaceMesh:
      j["vertexCount"] = s.vertexCount();
      j["vertices"] = array("f64", s.positions);
      if (s.faceKind == FaceKind::Triangles)
        j["faces"] = {{"kind", "triangles"}, {"indices", array(s.faceIndices)}};
      else
        j["faces"] = {{"kind", "polygons"}, {"offsets", array(s.faceOffsets)}, {"indices", array(s.faceIndices)}};
      j["faceCount"] = s.faceCount();
      break;
    case StructureKind::PointCloud:
      j["pointCount"] = s.vertexCount();
      j["points"] = array("f64", s.positions);
      break;
    case StructureKind::CurveNetwork:
      j["nodeCount"] = s.vertexCount();
      j["nodes"] = array("f64", s.positions);
      j["edges"] = array(s.edges);
      j["edgeCount"] = s.edgeCount();
      break;
    case StructureKind::Heatmap: {
      const Heatmap& h = s.heatmap;
      Plane p = h.plane.value_or(Plane{});
      j["ny"] = h.ny;
      j["nx"] = h.nx;
      j["values"] = array("f64", h.values);
      j["extent"] = {{"origin", nums(h.origin)}, {"size", nums(h.size)}};
      j["plane"] = {{"origin", nums(p.origin)}, {"u", nums(p.u)}, {"v", nums(p.v)}};
      j["colormap"] = h.colormap;
      j["range"] = optNums(h.range);
      break;
    }
  }
  Json qs = Json::array();
  for (const Quantity& q : s.quantities) qs.push_back(quantity(s, q));
  j["quantities"] = qs;
  return j;
}

Json expected(const Scene& sc) {
  Json camera = nullptr;
  if (sc.camera)
    camera = {{"position", nums(sc.camera->position)}, {"target", nums(sc.camera->target)},
              {"up", nums(sc.camera->up)}, {"fov", sc.camera->fovDegrees}};
  Json structures = Json::array();
  for (const Structure& s : sc.structures) structures.push_back(structure(s));
  return {{"version", {{"major", 1}, {"minor", 0}}}, {"title", sc.title}, {"generator", "tgLang"},
          {"camera", camera}, {"structures", structures}, {"warnings", Json::array()}};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: tgvis_fixtures DIR\n");
    return 2;
  }
  namespace fs = std::filesystem;
  fs::path dir = argv[1];
  try {
    fs::create_directories(dir);
    std::vector<std::pair<std::string, Scene>> scenes = {
        {"full", tg::vis::testing::fullScene()},
        {"empty", tg::vis::testing::emptyScene()},
        {"grid", tg::vis::testing::gridScene()},
    };
    Json names = Json::array();
    for (const auto& [name, scene] : scenes) {
      writeTgvis((dir / (name + ".tgvis")).string(), scene);
      std::ofstream out(dir / (name + ".expected.json"));
      out << expected(scene).dump(1) << "\n";
      if (!out) throw std::runtime_error("cannot write " + (dir / (name + ".expected.json")).string());
      names.push_back(name);
    }
    std::ofstream list(dir / "fixtures.json");
    list << names.dump() << "\n";
    if (!list) throw std::runtime_error("cannot write " + (dir / "fixtures.json").string());
    std::printf("tgvis_fixtures: %zu scenes written to %s\n", scenes.size(), dir.string().c_str());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "tgvis_fixtures: %s\n", e.what());
    return 1;
  }
  return 0;
}
