// The .tgvis writer and reader (core/vis/, docs/tgvis.md): round trips of every structure
// and quantity kind, the container's layout, the writer's validation, and the reader's
// rejection of malformed files.
#include <gtest/gtest.h>

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <unistd.h>

#include "tgvis_test_scenes.h"
#include "vis/tgvis_format.h"
#include "vis/tgvis_reader.h"
#include "vis/tgvis_writer.h"

using namespace tg::vis;
using tg::vis::testing::emptyScene;
using tg::vis::testing::fullScene;
using tg::vis::testing::gridScene;
using Json = nlohmann::json;

namespace {

// ---------------------------------------------------------------- deep comparison
// Doubles compare bit for bit (so NaN equals NaN and f64 buffers must keep every bit).
struct Cmp {
  std::vector<std::string> diffs;
  void d(const std::string& path, double a, double b) {
    if (std::bit_cast<uint64_t>(a) != std::bit_cast<uint64_t>(b))
      diffs.push_back(path + ": " + std::to_string(a) + " != " + std::to_string(b));
  }
  template <class T>
  void eq(const std::string& path, const T& a, const T& b) {
    if (!(a == b)) diffs.push_back(path + " differs");
  }
  void v(const std::string& path, const std::vector<double>& a, const std::vector<double>& b) {
    if (a.size() != b.size()) return diffs.push_back(path + ": size " + std::to_string(a.size()) + " != " + std::to_string(b.size()));
    for (size_t i = 0; i < a.size(); ++i) d(path + "[" + std::to_string(i) + "]", a[i], b[i]);
  }
  template <size_t N>
  void a(const std::string& path, const std::array<double, N>& x, const std::array<double, N>& y) {
    for (size_t i = 0; i < N; ++i) d(path + "[" + std::to_string(i) + "]", x[i], y[i]);
  }
  template <size_t N>
  void oa(const std::string& path, const std::optional<std::array<double, N>>& x, const std::optional<std::array<double, N>>& y) {
    if (x.has_value() != y.has_value()) return diffs.push_back(path + ": presence differs");
    if (x) a(path, *x, *y);
  }
  void od(const std::string& path, const std::optional<double>& x, const std::optional<double>& y) {
    if (x.has_value() != y.has_value()) return diffs.push_back(path + ": presence differs");
    if (x) d(path, *x, *y);
  }

  void quantity(const std::string& p, const Quantity& x, const Quantity& y) {
    eq(p + ".kind", x.kind, y.kind);
    eq(p + ".name", x.name, y.name);
    eq(p + ".on", x.on, y.on);
    v(p + ".values", x.values, y.values);
    eq(p + ".enabled", x.enabled, y.enabled);
    if (x.kind == QuantityKind::Scalar) {
      eq(p + ".colormap", x.colormap, y.colormap);
      oa(p + ".range", x.range, y.range);
    }
    if (x.kind == QuantityKind::Vector) {
      od(p + ".lengthScale", x.lengthScale, y.lengthScale);
      oa(p + ".color", x.color, y.color);
    }
  }
  void structure(const std::string& p, const Structure& x, const Structure& y) {
    eq(p + ".kind", x.kind, y.kind);
    eq(p + ".name", x.name, y.name);
    eq(p + ".options.visible", x.options.visible, y.options.visible);
    if (x.kind != StructureKind::Heatmap) oa(p + ".options.color", x.options.color, y.options.color);
    if (x.kind == StructureKind::SurfaceMesh) {
      eq(p + ".options.shading", x.options.shading, y.options.shading);
      eq(p + ".options.showEdges", x.options.showEdges, y.options.showEdges);
      oa(p + ".options.edgeColor", x.options.edgeColor, y.options.edgeColor);
      eq(p + ".faceKind", x.faceKind, y.faceKind);
    }
    if (x.kind == StructureKind::PointCloud || x.kind == StructureKind::CurveNetwork)
      od(p + ".options.radius", x.options.radius, y.options.radius);
    v(p + ".positions", x.positions, y.positions);
    eq(p + ".faceIndices", x.faceIndices, y.faceIndices);
    eq(p + ".faceOffsets", x.faceOffsets, y.faceOffsets);
    eq(p + ".edges", x.edges, y.edges);
    eq(p + ".heatmap.nx", x.heatmap.nx, y.heatmap.nx);
    eq(p + ".heatmap.ny", x.heatmap.ny, y.heatmap.ny);
    v(p + ".heatmap.values", x.heatmap.values, y.heatmap.values);
    if (x.kind == StructureKind::Heatmap) {
      a(p + ".heatmap.origin", x.heatmap.origin, y.heatmap.origin);
      a(p + ".heatmap.size", x.heatmap.size, y.heatmap.size);
      eq(p + ".heatmap.plane", x.heatmap.plane.has_value(), y.heatmap.plane.has_value());
      if (x.heatmap.plane && y.heatmap.plane) {
        a(p + ".heatmap.plane.origin", x.heatmap.plane->origin, y.heatmap.plane->origin);
        a(p + ".heatmap.plane.u", x.heatmap.plane->u, y.heatmap.plane->u);
        a(p + ".heatmap.plane.v", x.heatmap.plane->v, y.heatmap.plane->v);
      }
      eq(p + ".heatmap.colormap", x.heatmap.colormap, y.heatmap.colormap);
      oa(p + ".heatmap.range", x.heatmap.range, y.heatmap.range);
    }
    if (x.quantities.size() != y.quantities.size()) return diffs.push_back(p + ": quantity count differs");
    for (size_t i = 0; i < x.quantities.size(); ++i)
      quantity(p + ".quantities[" + std::to_string(i) + "] '" + x.quantities[i].name + "'", x.quantities[i], y.quantities[i]);
  }
  void scene(const Scene& x, const Scene& y) {
    eq("title", x.title, y.title);
    eq("camera", x.camera.has_value(), y.camera.has_value());
    if (x.camera && y.camera) {
      a("camera.position", x.camera->position, y.camera->position);
      a("camera.target", x.camera->target, y.camera->target);
      a("camera.up", x.camera->up, y.camera->up);
      d("camera.fov", x.camera->fovDegrees, y.camera->fovDegrees);
    }
    if (x.structures.size() != y.structures.size()) return diffs.push_back("structure count differs");
    for (size_t i = 0; i < x.structures.size(); ++i)
      structure("structures[" + std::to_string(i) + "] '" + x.structures[i].name + "'", x.structures[i], y.structures[i]);
  }
};

// What the reader gives back for a scene: colours went through f32.
Scene afterRoundTrip(Scene s) {
  for (auto& st : s.structures)
    for (auto& q : st.quantities)
      if (q.kind == QuantityKind::Color)
        for (double& x : q.values) x = double(float(x));
  return s;
}

void expectSame(const Scene& expected, const Scene& got) {
  Cmp c;
  c.scene(expected, got);
  for (const auto& d : c.diffs) ADD_FAILURE() << d;
}

// ---------------------------------------------------------------- file surgery
struct Parts {
  uint16_t major = 1, minor = 0;
  std::string json, bin;
};

uint64_t le(const std::string& s, size_t at, int n) {
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t(uint8_t(s[at + i])) << (8 * i);
  return v;
}
void putLE(std::string& out, uint64_t v, int n) {
  for (int i = 0; i < n; ++i) out.push_back(char((v >> (8 * i)) & 0xff));
}

Parts split(const std::string& f) {
  Parts p;
  p.major = uint16_t(le(f, 4, 2));
  p.minor = uint16_t(le(f, 6, 2));
  uint64_t J = le(f, 8, 8), B = le(f, 16, 8);
  p.json = f.substr(24, J);
  p.bin = f.substr(24 + J, B);
  return p;
}

// Pads the JSON the way the writer does unless pad is false.
std::string assemble(const Parts& p, bool pad = true) {
  std::string json = p.json;
  if (pad)
    while ((24 + json.size()) % 16) json.push_back(' ');
  std::string out = "TGVS";
  putLE(out, p.major, 2);
  putLE(out, p.minor, 2);
  putLE(out, json.size(), 8);
  putLE(out, p.bin.size(), 8);
  return out + json + p.bin;
}

std::string withManifest(const std::string& file, const std::function<void(Json&)>& edit) {
  Parts p = split(file);
  Json j = Json::parse(p.json);
  edit(j);
  p.json = j.dump();
  return assemble(p);
}

// The index of the buffer a structure's key refers to.
size_t bufferOf(const Json& m, size_t structure, const char* key) {
  return m["structures"][structure][key].get<size_t>();
}

void expectMalformed(const std::string& bytes, const std::string& fragment) {
  try {
    decodeTgvis(bytes);
    ADD_FAILURE() << "accepted; expected an error containing: " << fragment;
  } catch (const TgvisError& e) {
    EXPECT_EQ(e.kind, TgvisErrorKind::Malformed) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << "message: " << e.what() << "\nexpected: " << fragment;
  }
}

void expectInvalid(const Scene& s, const std::vector<std::string>& fragments) {
  try {
    encodeTgvis(s);
    ADD_FAILURE() << "encoded; expected an error containing: " << fragments[0];
  } catch (const TgvisError& e) {
    EXPECT_EQ(e.kind, TgvisErrorKind::InvalidScene) << e.what();
    for (const auto& f : fragments)
      EXPECT_NE(std::string(e.what()).find(f), std::string::npos) << "message: " << e.what() << "\nexpected: " << f;
  }
}

Structure& byName(Scene& s, const std::string& name) {
  for (auto& st : s.structures)
    if (st.name == name) return st;
  throw std::runtime_error("no structure " + name);
}

std::string tempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("tgvis_test_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace

// ---------------------------------------------------------------- round trips

TEST(TgvisRoundTrip, EveryStructureAndQuantityKind) {
  Scene s = fullScene();
  std::string bytes = encodeTgvis(s);
  TgvisInfo info;
  Scene back = decodeTgvis(bytes, &info);
  EXPECT_EQ(info.major, 1);
  EXPECT_EQ(info.minor, 0);
  EXPECT_EQ(info.generator, "tgLang");
  EXPECT_TRUE(info.warnings.empty());
  expectSame(afterRoundTrip(s), back);
  // The same bytes again (encoding is deterministic).
  EXPECT_EQ(encodeTgvis(back), bytes);
}

TEST(TgvisRoundTrip, PositionsAndScalarsKeepEveryBit) {
  Scene s = fullScene();
  Scene back = decodeTgvis(encodeTgvis(s));
  const Structure& tet = back.structures[0];
  EXPECT_EQ(tet.positions[0], 0.1);
  EXPECT_EQ(tet.positions[3], 1.0 / 3.0);
  EXPECT_EQ(tet.positions[7], 1e-300);
  EXPECT_EQ(tet.positions[9], 9007199254740994.0);
  EXPECT_TRUE(std::isnan(tet.quantities[0].values[2]));
  // Colours are f32: the float nearest the value.
  EXPECT_EQ(tet.quantities[4].values[9], double(0.1f));
}

TEST(TgvisRoundTrip, EmptySceneAndGrid) {
  expectSame(emptyScene(), decodeTgvis(encodeTgvis(emptyScene())));
  Scene g = gridScene();
  expectSame(afterRoundTrip(g), decodeTgvis(encodeTgvis(g)));
}

TEST(TgvisRoundTrip, WriteAndReadAFile) {
  std::string path = tempPath("full.tgvis");
  writeTgvis(path, fullScene());
  expectSame(afterRoundTrip(fullScene()), readTgvis(path));
  std::remove(path.c_str());
}

TEST(TgvisRoundTrip, OptionsNotForTheKindAreNotWritten) {
  Scene s;
  Structure m = surfaceMesh("m", {0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2});
  m.options.radius = 3;  // a mesh has no radius
  Structure p = pointCloud("p", {0, 0, 0});
  p.options.shading = Shading::Flat;  // points have no shading
  s.structures = {m, p};
  Parts parts = split(encodeTgvis(s));
  Json j = Json::parse(parts.json);
  EXPECT_FALSE(j["structures"][0]["options"].contains("radius"));
  EXPECT_FALSE(j["structures"][1]["options"].contains("shading"));
  Scene back = decodeTgvis(encodeTgvis(s));
  EXPECT_FALSE(back.structures[0].options.radius.has_value());
}

TEST(TgvisRoundTrip, InvalidUtf8InStringsIsReplaced) {
  Scene s;
  s.title = "bad \xff byte";
  s.structures.push_back(pointCloud("p\xfe", {0, 0, 0}));
  Scene back = decodeTgvis(encodeTgvis(s));
  EXPECT_EQ(back.title, "bad \xEF\xBF\xBD byte");
  EXPECT_EQ(back.structures[0].name, "p\xEF\xBF\xBD");
  // Two names that differ only in invalid bytes would be the same name in the file.
  s.structures.push_back(pointCloud("p\xfd", {0, 0, 0}));
  expectInvalid(s, {"two structures are named"});
}

// ---------------------------------------------------------------- the container

TEST(TgvisFormat, HeaderPaddingAndAlignment) {
  std::string f = encodeTgvis(fullScene());
  ASSERT_GE(f.size(), 24u);
  EXPECT_EQ(f.substr(0, 4), "TGVS");
  EXPECT_EQ(le(f, 4, 2), 1u);
  EXPECT_EQ(le(f, 6, 2), 0u);
  uint64_t J = le(f, 8, 8), B = le(f, 16, 8);
  EXPECT_EQ(24 + J + B, f.size());
  EXPECT_EQ((24 + J) % 16, 0u) << "the binary section starts 16-byte aligned in the file";
  EXPECT_EQ(B % 16, 0u);
  std::string json = f.substr(24, J);
  size_t end = json.find_last_not_of(' ');
  EXPECT_EQ(json[end], '}');
  EXPECT_LT(json.size() - end - 1, 16u) << "at most 15 spaces of padding";
  Json m = Json::parse(json);
  ASSERT_TRUE(m["buffers"].is_array());
  for (const Json& b : m["buffers"]) {
    EXPECT_EQ(b["offset"].get<uint64_t>() % 16, 0u);
    EXPECT_EQ((24 + J + b["offset"].get<uint64_t>()) % 16, 0u);
    EXPECT_LE(b["offset"].get<uint64_t>() + b["length"].get<uint64_t>(), B);
  }
}

TEST(TgvisFormat, DtypesPerRole) {
  Json m = Json::parse(split(encodeTgvis(fullScene())).json);
  auto dtype = [&](const Json& idx) { return m["buffers"][idx.get<size_t>()]["dtype"].get<std::string>(); };
  auto shape = [&](const Json& idx) { return m["buffers"][idx.get<size_t>()]["shape"]; };
  const Json& tet = m["structures"][0];
  EXPECT_EQ(tet["kind"], "surfaceMesh");
  EXPECT_EQ(dtype(tet["vertices"]), "f64");
  EXPECT_EQ(shape(tet["vertices"]), Json::parse("[4,3]"));
  EXPECT_EQ(tet["faces"]["kind"], "triangles");
  EXPECT_EQ(dtype(tet["faces"]["indices"]), "u32");
  EXPECT_EQ(shape(tet["faces"]["indices"]), Json::parse("[4,3]"));
  EXPECT_EQ(tet["options"]["shading"], "flat");
  EXPECT_EQ(tet["options"]["edges"], true);
  for (const Json& q : tet["quantities"]) {
    std::string k = q["kind"];
    EXPECT_EQ(dtype(q["values"]), k == "color" ? "f32" : "f64") << q["name"];
    EXPECT_EQ(shape(q["values"]).size(), k == "scalar" ? 1u : 2u) << q["name"];
  }
  const Json& prism = m["structures"][1];
  EXPECT_EQ(prism["faces"]["kind"], "polygons");
  EXPECT_EQ(shape(prism["faces"]["offsets"]), Json::parse("[6]"));
  EXPECT_EQ(shape(prism["faces"]["indices"]), Json::parse("[18]"));
  EXPECT_EQ(dtype(m["structures"][2]["points"]), "f64");
  EXPECT_EQ(m["structures"][2]["options"]["radius"], 0.02);
  EXPECT_EQ(dtype(m["structures"][3]["edges"]), "u32");
  EXPECT_EQ(shape(m["structures"][3]["edges"]), Json::parse("[6,2]"));
  const Json& hm = m["structures"][4];
  EXPECT_EQ(shape(hm["values"]), Json::parse("[3,4]"));
  EXPECT_EQ(hm["extent"]["origin"], Json::parse("[-1,-0.5]"));
  EXPECT_EQ(m["camera"]["fov"], 50.0);
}

// ---------------------------------------------------------------- writer validation

TEST(TgvisWriter, QuantityLengthMustMatchItsStructure) {
  Scene s = fullScene();
  byName(s, "tetra").quantities[0].values.pop_back();
  expectInvalid(s, {"surfaceMesh 'tetra'", "scalar quantity 'height'", "on vertices has 3 values", "the mesh has 4 vertices"});
  s = fullScene();
  byName(s, "helix").quantities[1].values.push_back(1);
  expectInvalid(s, {"curveNetwork 'helix'", "scalar quantity 'length'", "7 values", "6 edges"});
  s = fullScene();
  byName(s, "samples").quantities[1].values.resize(12);
  expectInvalid(s, {"pointCloud 'samples'", "vector quantity 'velocity'", "4 vectors", "5 points"});
  s = fullScene();
  byName(s, "prism").quantities[1].values.resize(14);
  expectInvalid(s, {"surfaceMesh 'prism'", "color quantity 'faceColor'", "not a multiple of 3"});
}

TEST(TgvisWriter, RejectsInvalidScenes) {
  struct Case {
    const char* what;
    std::function<void(Scene&)> edit;
    std::vector<std::string> fragments;
  };
  std::vector<Case> cases = {
      {"face index", [](Scene& s) { byName(s, "tetra").faceIndices[4] = 9; },
       {"surfaceMesh 'tetra'", "face 1 refers to vertex 9", "4 vertices"}},
      {"polygon index", [](Scene& s) { byName(s, "prism").faceIndices[7] = 6; }, {"'prism'", "face 2 refers to vertex 6"}},
      {"triangle count", [](Scene& s) { byName(s, "tetra").faceIndices.pop_back(); }, {"'tetra'", "not a multiple of 3"}},
      {"offsets start", [](Scene& s) { byName(s, "prism").faceOffsets[0] = 1; }, {"'prism'", "faceOffsets[0] is 1"}},
      {"offsets end", [](Scene& s) { byName(s, "prism").faceOffsets.back() = 17; }, {"'prism'", "faceOffsets ends at 17 but there are 18 face corners"}},
      {"short polygon", [](Scene& s) { byName(s, "prism").faceOffsets[1] = 2; }, {"face 0 has 2 corners"}},
      {"offsets with triangles", [](Scene& s) { byName(s, "tetra").faceOffsets = {0}; }, {"faces are triangles"}},
      {"edge index", [](Scene& s) { byName(s, "helix").edges[3] = 6; }, {"curveNetwork 'helix'", "edge 1 refers to node 6"}},
      {"odd edges", [](Scene& s) { byName(s, "helix").edges.pop_back(); }, {"not a multiple of 2"}},
      {"position count", [](Scene& s) { byName(s, "samples").positions.pop_back(); }, {"pointCloud 'samples'", "14 point coordinates"}},
      {"nan position", [](Scene& s) { byName(s, "tetra").positions[4] = NAN; }, {"'tetra'", "vertex 1 has coordinate nan"}},
      {"inf scalar", [](Scene& s) { byName(s, "tetra").quantities[1].values[0] = INFINITY; }, {"quantity 'area'", "value 0 is inf"}},
      {"nan vector", [](Scene& s) { byName(s, "samples").quantities[1].values[4] = NAN; }, {"'velocity'", "vector 1"}},
      {"colour range", [](Scene& s) { byName(s, "tetra").quantities[4].values[2] = 1.5; }, {"color quantity 'tint'", "colour 0", "1.5"}},
      {"colormap", [](Scene& s) { byName(s, "tetra").quantities[0].colormap = "viridi"; }, {"'height'", "'viridi' is not a known colormap", "viridis"}},
      {"range order", [](Scene& s) { byName(s, "tetra").quantities[1].range = Range{2, 1}; }, {"'area'", "min > max"}},
      {"vector on edges", [](Scene& s) { byName(s, "helix").quantities.push_back(vectorQuantity("v", Location::Edge, std::vector<double>(18))); },
       {"'helix'", "vector quantities cannot be on edges"}},
      {"faces of points", [](Scene& s) { byName(s, "samples").quantities.push_back(scalarQuantity("f", Location::Face, {})); },
       {"'samples'", "a pointCloud has no faces"}},
      {"quantity on heatmap", [](Scene& s) { byName(s, "field").quantities.push_back(scalarQuantity("q", Location::Vertex, {})); },
       {"heatmap 'field'", "no quantities"}},
      {"duplicate structure", [](Scene& s) { byName(s, "helix").name = "tetra"; }, {"two structures are named 'tetra'"}},
      {"duplicate quantity", [](Scene& s) { byName(s, "tetra").quantities[1].name = "height"; }, {"'tetra'", "two quantities are named 'height'"}},
      {"empty name", [](Scene& s) { byName(s, "tetra").name = ""; }, {"a surfaceMesh has an empty name"}},
      {"empty quantity name", [](Scene& s) { byName(s, "tetra").quantities[0].name = ""; }, {"'tetra'", "empty name"}},
      {"heatmap size", [](Scene& s) { byName(s, "field").heatmap.values.pop_back(); }, {"heatmap 'field'", "11 values for a 3 x 4 grid"}},
      {"heatmap zero", [](Scene& s) { byName(s, "field").heatmap.nx = 0; }, {"heatmap 'field'", "both must be >= 1"}},
      {"heatmap extent", [](Scene& s) { byName(s, "field").heatmap.size[1] = 0; }, {"'field'", "extent size 0"}},
      {"heatmap plane", [](Scene& s) { byName(s, "field").heatmap.plane->v = {2, 0, 0}; }, {"'field'", "not parallel"}},
      {"heatmap inf", [](Scene& s) { byName(s, "field").heatmap.values[6] = -INFINITY; }, {"'field'", "row 1, column 2"}},
      {"option colour", [](Scene& s) { byName(s, "tetra").options.color = Rgb{0, -0.1, 0}; }, {"'tetra'", "colour has component -0.1"}},
      {"radius", [](Scene& s) { byName(s, "samples").options.radius = 0; }, {"'samples'", "radius 0"}},
      {"length scale", [](Scene& s) { byName(s, "tetra").quantities[2].lengthScale = -1; }, {"'normal'", "length scale -1"}},
      {"faces on a curve", [](Scene& s) { byName(s, "helix").faceIndices = {0, 1, 2}; }, {"'helix'", "has no faces"}},
      {"camera target", [](Scene& s) { s.camera->target = s.camera->position; }, {"camera", "same point"}},
      {"camera up", [](Scene& s) { s.camera->up = {0, 0, 0}; }, {"camera", "up must be non-zero"}},
      {"camera fov", [](Scene& s) { s.camera->fovDegrees = 180; }, {"camera", "field of view 180"}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    Scene s = fullScene();
    c.edit(s);
    expectInvalid(s, c.fragments);
  }
}

TEST(TgvisWriter, IOErrorNamesThePath) {
  std::string path = "/nonexistent-tgvis-dir/sub/x.tgvis";
  try {
    writeTgvis(path, fullScene());
    FAIL() << "wrote to " << path;
  } catch (const TgvisError& e) {
    EXPECT_EQ(e.kind, TgvisErrorKind::IO);
    std::string m = e.what();
    EXPECT_NE(m.find(path), std::string::npos) << m;
    EXPECT_NE(m.find("No such file or directory"), std::string::npos) << m;
  }
  // A directory is not a file either.
  std::string dir = std::filesystem::temp_directory_path().string();
  EXPECT_THROW(writeTgvis(dir, fullScene()), std::runtime_error);
  // An invalid scene writes nothing.
  std::string out = tempPath("invalid.tgvis");
  std::remove(out.c_str());
  Scene bad = fullScene();
  bad.structures[0].faceIndices[0] = 100;
  EXPECT_THROW(writeTgvis(out, bad), TgvisError);
  EXPECT_FALSE(std::filesystem::exists(out));
  try {
    readTgvis(out);
    FAIL();
  } catch (const TgvisError& e) {
    EXPECT_EQ(e.kind, TgvisErrorKind::IO);
  }
}

// ---------------------------------------------------------------- reader: malformed files

TEST(TgvisReader, RejectsBrokenContainers) {
  const std::string good = encodeTgvis(fullScene());
  expectMalformed("", "truncated: 0 bytes");
  expectMalformed("TGVS", "truncated: 4 bytes");
  std::string b = good;
  b[0] = 'G';
  expectMalformed(b, "bad magic");
  expectMalformed("glTF" + good.substr(4), "bad magic");
  Parts p = split(good);
  p.major = 2;
  expectMalformed(assemble(p), "unknown major version 2.0");
  p.major = 0;
  expectMalformed(assemble(p), "unknown major version 0.0");
  expectMalformed(good + std::string(16, '\0'), "16 bytes after the end of the binary section");
  // Every truncation of the file is rejected (and none crashes).
  for (size_t n = 0; n < good.size(); ++n) {
    try {
      decodeTgvis(std::string_view(good).substr(0, n));
      ADD_FAILURE() << "accepted a truncation to " << n << " bytes";
    } catch (const TgvisError& e) {
      ASSERT_EQ(e.kind, TgvisErrorKind::Malformed);
      if (n >= 24) {
        ASSERT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
      }
    }
  }
  // Huge lengths in the header (no overflow in the size arithmetic).
  std::string h = good;
  for (int i = 8; i < 16; ++i) h[i] = char(0xff);
  expectMalformed(h, "truncated: the manifest is 18446744073709551615 bytes");
  h = good;
  for (int i = 16; i < 24; ++i) h[i] = char(0xff);
  expectMalformed(h, "truncated: the binary section");
  // Unpadded manifest: the binary section would not be 16-byte aligned.
  Parts u = split(good);
  u.json = Json::parse(u.json).dump() + " ";
  while ((24 + u.json.size()) % 16 != 4) u.json.push_back(' ');
  expectMalformed(assemble(u, false), "not a multiple of 16");
}

TEST(TgvisReader, RejectsBadManifests) {
  const std::string good = encodeTgvis(fullScene());
  Parts p = split(good);
  Parts q = p;
  q.json = "{\"buffers\": [}";
  expectMalformed(assemble(q), "manifest is not valid JSON");
  q.json = "[1, 2]";
  expectMalformed(assemble(q), "top level must be a JSON object");
  q.json = std::string(100, '[') + std::string(100, ']');
  expectMalformed(assemble(q), "nested deeper than 64");
  q.json = "{\"title\": \"\xff\xfe\", \"buffers\": [], \"structures\": []}";
  expectMalformed(assemble(q), "not valid JSON");
  q.json = "{\"structures\": []}";
  expectMalformed(assemble(q), "manifest: missing \"buffers\"");
  q.json = "{\"buffers\": [], \"structures\": {}}";
  expectMalformed(assemble(q), "structures must be an array");
  // 16.0 is the integer 16, as in JavaScript.
  EXPECT_NO_THROW(decodeTgvis(withManifest(good, [](Json& m) { m["buffers"][1]["offset"] = m["buffers"][1]["offset"].get<double>(); })));
  // A string holding brackets does not count as nesting.
  q.json = "{\"title\": \"" + std::string(100, '[') + "\", \"buffers\": [], \"structures\": []}";
  EXPECT_EQ(decodeTgvis(assemble(q)).title, std::string(100, '['));
}

TEST(TgvisReader, RejectsBadBuffersAndReferences) {
  const std::string good = encodeTgvis(fullScene());
  Json m0 = Json::parse(split(good).json);
  size_t verts = bufferOf(m0, 0, "vertices");
  size_t tris = m0["structures"][0]["faces"]["indices"].get<size_t>();
  uint64_t B = le(good, 16, 8);
  struct Case {
    const char* what;
    std::function<void(Json&)> edit;
    std::string fragment;
  };
  std::vector<Case> cases = {
      {"offset out of range", [&](Json& m) { m["buffers"][verts]["offset"] = B; }, "buffer " + std::to_string(verts) + ": bytes " + std::to_string(B)},
      {"offset far out", [&](Json& m) { m["buffers"][verts]["offset"] = uint64_t(1) << 52; }, "out of range"},
      {"unaligned", [&](Json& m) { m["buffers"][verts]["offset"] = 8; }, "offset 8 is not a multiple of 16"},
      {"length", [&](Json& m) { m["buffers"][verts]["length"] = 95; }, "length 95 does not match shape [4,3] of f64"},
      {"shape overflow", [&](Json& m) { m["buffers"][verts]["shape"] = Json::parse("[4294967296, 4294967296]"); }, "too many elements"},
      {"negative", [&](Json& m) { m["buffers"][verts]["offset"] = -16; }, "offset must be an integer"},
      {"fraction", [&](Json& m) { m["buffers"][verts]["offset"] = 16.5; }, "offset must be an integer"},
      {"huge integer", [&](Json& m) { m["buffers"][verts]["offset"] = uint64_t(1) << 60; }, "offset must be an integer in [0, 2^53 - 1]"},
      {"dtype", [&](Json& m) { m["buffers"][verts]["dtype"] = "f16"; }, "unknown dtype 'f16'"},
      {"empty shape", [&](Json& m) { m["buffers"][verts]["shape"] = Json::array(); }, "shape must be a non-empty array"},
      {"missing buffer", [&](Json& m) { m["structures"][0]["vertices"] = 999; }, "structure 0 ('tetra'): vertices: buffer 999 does not exist"},
      {"wrong role dtype", [&](Json& m) { m["structures"][0]["vertices"] = tris; }, "vertices: buffer " + std::to_string(tris) + " has dtype u32, expected f64 or f32"},
      {"index dtype", [&](Json& m) { m["structures"][0]["faces"]["indices"] = verts; }, "faces: indices: buffer " + std::to_string(verts) + " has dtype f64, expected u32"},
      {"wrong shape", [&](Json& m) { m["buffers"][tris]["shape"] = Json::parse("[6,2]"); }, "has shape [6,2], expected [F,3]"},
      {"face kind", [&](Json& m) { m["structures"][0]["faces"]["kind"] = "quads"; }, "faces.kind 'quads' is not triangles or polygons"},
      {"missing faces", [&](Json& m) { m["structures"][0].erase("faces"); }, "structure 0 ('tetra'): missing \"faces\""},
      {"quantity shape", [&](Json& m) { m["structures"][0]["quantities"][0]["values"] = m["structures"][0]["quantities"][2]["values"]; }, "quantity 0 ('height'): values: buffer"},
      {"quantity on", [&](Json& m) { m["structures"][2]["quantities"][0]["values"] = m["structures"][0]["quantities"][0]["values"]; }, "has shape [4], expected [5]"},
      {"options colour", [&](Json& m) { m["structures"][0]["options"]["color"] = Json::parse("[1,2,3]"); }, "options.color must have components in [0, 1]"},
      {"options type", [&](Json& m) { m["structures"][0]["options"]["visible"] = 1; }, "options.visible must be true or false"},
      {"radius", [&](Json& m) { m["structures"][2]["options"]["radius"] = -1; }, "options.radius must be > 0"},
      {"name", [&](Json& m) { m["structures"][1]["name"] = "tetra"; }, "two structures are named 'tetra'"},
      {"name type", [&](Json& m) { m["structures"][1]["name"] = 7; }, "structure 1: name must be a string"},
      {"camera", [&](Json& m) { m["camera"]["fov"] = 0; }, "camera: fov must be in (0, 180)"},
      {"camera finite", [&](Json& m) { m["camera"]["position"] = Json::parse("[1,2]"); }, "camera: position must be an array of 3 numbers"},
      {"heatmap extent", [&](Json& m) { m["structures"][4]["extent"]["size"] = Json::parse("[1,0]"); }, "extent.size must be > 0"},
      {"heatmap shape", [&](Json& m) { m["structures"][4]["values"] = m["structures"][0]["quantities"][0]["values"]; }, "expected [ny,nx]"},
      {"range", [&](Json& m) { m["structures"][0]["quantities"][1]["range"] = Json::parse("[1,0]"); }, "range has min > max"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.what);
    expectMalformed(withManifest(good, c.edit), c.fragment);
  }
}

TEST(TgvisReader, RejectsIndicesOutOfRange) {
  Scene s = fullScene();
  const std::string good = encodeTgvis(s);
  Json m = Json::parse(split(good).json);
  auto patchU32 = [&](const Json& bufferIndex, size_t element, uint32_t value) {
    size_t buffer = bufferIndex.get<size_t>();
    Parts p = split(good);
    size_t at = m["buffers"][buffer]["offset"].get<size_t>() + 4 * element;
    std::memcpy(&p.bin[at], &value, 4);
    return assemble(p);
  };
  expectMalformed(patchU32(m["structures"][0]["faces"]["indices"], 5, 4), "structure 0 ('tetra'): faces: face 1 refers to index 4 (there are 4)");
  expectMalformed(patchU32(m["structures"][1]["faces"]["indices"], 17, 0xffffffffu), "faces: corner 17 refers to index 4294967295");
  expectMalformed(patchU32(m["structures"][1]["faces"]["offsets"], 0, 1), "offsets[0] is 1, expected 0");
  expectMalformed(patchU32(m["structures"][1]["faces"]["offsets"], 2, 5), "face 1 spans offsets 3 to 5");
  expectMalformed(patchU32(m["structures"][1]["faces"]["offsets"], 5, 17), "offsets end at 17 but there are 18 indices");
  expectMalformed(patchU32(m["structures"][3]["edges"], 11, 6), "structure 3 ('helix'): edges: edge 5 refers to index 6 (there are 6)");
}

TEST(TgvisReader, IgnoresUnknownKeysAndKindsAcceptsLaterMinors) {
  const std::string good = encodeTgvis(fullScene());
  std::string bytes = withManifest(good, [](Json& m) {
    m["futureKey"] = {{"a", 1}};
    m["buffers"][0]["compression"] = "none";
    m["structures"][0]["futureKey"] = Json::array({1, 2, 3});
    m["structures"][0]["options"]["opacity"] = 0.5;
    m["structures"][0]["options"]["shading"] = "toon";  // unknown value: the default
    m["structures"][0]["quantities"][0]["futureKey"] = true;
    m["structures"][0]["quantities"].push_back({{"kind", "tensor"}, {"name", "stress"}, {"on", "vertex"}, {"values", 0}});
    m["structures"][0]["quantities"].push_back({{"kind", "scalar"}, {"name", "corner"}, {"on", "corner"}, {"values", 0}});
    m["structures"].push_back({{"kind", "volumeGrid"}, {"name", "vol"}, {"whatever", 3}});
  });
  Parts p = split(bytes);
  p.minor = 7;
  TgvisInfo info;
  Scene s = decodeTgvis(assemble(p), &info);
  EXPECT_EQ(info.minor, 7);
  ASSERT_EQ(info.warnings.size(), 3u);
  EXPECT_NE(info.warnings[0].find("unknown kind 'tensor' skipped"), std::string::npos) << info.warnings[0];
  EXPECT_NE(info.warnings[1].find("on 'corner' is not known"), std::string::npos) << info.warnings[1];
  EXPECT_NE(info.warnings[2].find("structure 7: unknown kind 'volumeGrid' skipped"), std::string::npos) << info.warnings[2];
  Scene expected = afterRoundTrip(fullScene());
  expected.structures[0].options.shading = Shading::Smooth;
  expectSame(expected, s);
}

TEST(TgvisReader, AcceptsF32FloatsAndMissingOptionals) {
  // A hand-made file: f32 positions, f64 colours, no options, no quantities key, no title.
  std::string bin;
  float pts[6] = {0.5f, 1.5f, 2.5f, -1, -2, -3};
  bin.append(reinterpret_cast<const char*>(pts), sizeof pts);
  bin.resize(32, '\0');
  double rgb[6] = {0.25, 0.5, 0.75, 1, 0, 0.125};
  bin.append(reinterpret_cast<const char*>(rgb), sizeof rgb);
  bin.resize(80, '\0');
  Parts p;
  p.json = R"({"buffers":[{"dtype":"f32","shape":[2,3],"offset":0,"length":24},
                          {"dtype":"f64","shape":[2,3],"offset":32,"length":48}],
              "structures":[{"kind":"pointCloud","name":"p","points":0},
                            {"kind":"pointCloud","name":"q","points":0,
                             "quantities":[{"kind":"color","name":"c","on":"point","values":1}]}]})";
  p.bin = bin;
  Scene s = decodeTgvis(assemble(p));
  ASSERT_EQ(s.structures.size(), 2u);
  EXPECT_EQ(s.title, "");
  EXPECT_FALSE(s.camera.has_value());
  EXPECT_EQ(s.structures[0].positions, (std::vector<double>{0.5, 1.5, 2.5, -1, -2, -3}));
  EXPECT_TRUE(s.structures[0].options.visible);
  EXPECT_FALSE(s.structures[0].options.radius.has_value());
  ASSERT_EQ(s.structures[1].quantities.size(), 1u);
  EXPECT_EQ(s.structures[1].quantities[0].values, (std::vector<double>{0.25, 0.5, 0.75, 1, 0, 0.125}));
  EXPECT_FALSE(s.structures[1].quantities[0].enabled);
}

TEST(TgvisReader, RandomCorruptionNeverCrashes) {
  // Flipped bytes anywhere: every outcome is a Scene or a Malformed error, never anything else.
  const std::string good = encodeTgvis(fullScene());
  std::mt19937 rng(12345);
  int accepted = 0, rejected = 0;
  for (int i = 0; i < 3000; ++i) {
    std::string b = good;
    int flips = 1 + int(rng() % 4);
    for (int k = 0; k < flips; ++k) {
      // Half the flips land in the header and manifest, where the structure is.
      size_t at = (rng() % 2) ? rng() % std::min<size_t>(b.size(), 24 + le(good, 8, 8)) : rng() % b.size();
      b[at] = char(rng() % 256);
    }
    try {
      decodeTgvis(b);
      ++accepted;
    } catch (const TgvisError& e) {
      ASSERT_EQ(e.kind, TgvisErrorKind::Malformed) << e.what();
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(accepted, 0);
}
