// Mesh file I/O (geom/mesh_io.h): round trips of every format, hand-written files of each,
// STL detection and welding, the repairs the LoadReport counts, and every kind of bad input
// with its message (file name and line or byte offset).
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "geom/geom_error.h"
#include "geom/mesh_io.h"
#include "geom/polygon_soup.h"

using namespace tg::geom;

namespace {

namespace fs = std::filesystem;

// A fresh directory per test program run, removed at exit.
const fs::path& tempDir() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("tg_mesh_io_" + std::to_string(::getpid()));
    fs::create_directories(d);
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(fs::temp_directory_path() / ("tg_mesh_io_" + std::to_string(::getpid())), ec);
    });
    return d;
  }();
  return dir;
}

std::string tempPath(const std::string& name) { return (tempDir() / name).string(); }

void writeFile(const std::string& path, const std::string& bytes) {
  std::ofstream f(path, std::ios::binary);
  f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Little- and big-endian byte strings for binary files.
struct Bytes {
  std::string s;
  template <class T>
  Bytes& le(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    s.append(b, sizeof(T));
    return *this;
  }
  template <class T>
  Bytes& be(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    for (size_t i = sizeof(T); i-- > 0;) s += b[i];
    return *this;
  }
  Bytes& text(const std::string& t) {
    s += t;
    return *this;
  }
};

// The error readMeshBytes throws (fails the test if none, or not an IO error).
std::string readError(const std::string& bytes, const std::string& format, const std::string& name) {
  try {
    (void)readMeshBytes(bytes, format, name);
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::IO) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error reading " << name;
  return {};
}

std::string fileError(const std::string& path) {
  try {
    (void)readMesh(path);
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::IO) << e.what();
    return e.what();
  }
  ADD_FAILURE() << "no error reading " << path;
  return {};
}

std::vector<std::vector<int64_t>> facesOf(const PolygonSoup& s) {
  std::vector<std::vector<int64_t>> out;
  for (int64_t f = 0; f < s.faceCount(); ++f)
    out.emplace_back(s.faceIndices.begin() + s.faceStart[f], s.faceIndices.begin() + s.faceStart[f + 1]);
  return out;
}

bool sameBits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

// A unit cube: 8 vertices, 6 quads (counter-clockwise from outside).
PolygonSoup cubeQuads() {
  PolygonSoup s;
  for (int i = 0; i < 8; ++i) s.addVertex(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  const int64_t q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) s.addFace(f, 4);
  return s;
}

// The cube as 12 triangles, vertices in order of first use (what STL welding gives back).
PolygonSoup cubeTriangles() {
  const PolygonSoup quads = cubeQuads();
  PolygonSoup t;
  std::vector<int64_t> newId(8, -1);
  auto id = [&](int64_t v) {
    if (newId[v] < 0) {
      newId[v] = t.vertexCount();
      t.addVertex(quads.positions[3 * v], quads.positions[3 * v + 1], quads.positions[3 * v + 2]);
    }
    return newId[v];
  };
  for (int64_t f = 0; f < 6; ++f) {
    const int64_t* q = quads.faceIndices.data() + 4 * f;
    const int64_t a = id(q[0]), b = id(q[1]), c = id(q[2]);
    t.addTriangle(a, b, c);
    const int64_t d = id(q[3]);
    t.addTriangle(a, c, d);
  }
  return t;
}

// Positions that only a bit-exact text round trip keeps.
PolygonSoup awkwardPolygons() {
  PolygonSoup s;
  const double v[][3] = {{0.1, 1.0 / 3.0, -2.0 / 7.0},
                         {1e-300, -0.0, 5e-324},
                         {1.7976931348623157e308, -123456789.123456789, 2.5},
                         {3.141592653589793, 2.718281828459045, 1e22},
                         {-1e-7, 0.30000000000000004, 7},
                         {6.02214076e23, -4.9e-324, 0.5}};
  for (const auto& p : v) s.addVertex(p[0], p[1], p[2]);
  const int64_t quad[4] = {0, 1, 2, 3};
  const int64_t pent[5] = {1, 2, 3, 4, 5};
  s.addFace(quad, 4);
  s.addTriangle(0, 4, 5);
  s.addFace(pent, 5);
  return s;
}

// ---------------------------------------------------------------- round trips

struct Variant {
  const char* ext;
  bool ascii;
  const char* format;  // the LoadReport's
};

TEST(MeshIORoundTrip, PolygonFormatsKeepPositionsBitsAndFaces) {
  const PolygonSoup s = awkwardPolygons();
  for (const Variant& v : {Variant{"obj", false, "obj"}, Variant{"off", false, "off"},
                           Variant{"ply", false, "ply-binary-le"}, Variant{"ply", true, "ply-ascii"}}) {
    SCOPED_TRACE(std::string(v.ext) + (v.ascii ? " ascii" : ""));
    const std::string path = tempPath(std::string("round.") + v.ext);
    MeshWriteOptions o;
    o.ascii = v.ascii;
    writeMesh(path, s, o);
    LoadReport r;
    const PolygonSoup back = readMesh(path, &r);
    EXPECT_TRUE(sameBits(back.positions, s.positions));
    EXPECT_EQ(facesOf(back), facesOf(s));
    EXPECT_EQ(r.format, v.format);
    EXPECT_EQ(r.file, path);
    EXPECT_TRUE(r.clean());
    // writeMeshBytes gives the same bytes as the file
    std::ifstream f(path, std::ios::binary);
    const std::string onDisk((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    EXPECT_EQ(onDisk, writeMeshBytes(s, v.ext, o));
  }
}

TEST(MeshIORoundTrip, StlBinaryAndAsciiGiveTheWeldedTriangles) {
  const PolygonSoup t = cubeTriangles();
  for (bool ascii : {false, true}) {
    SCOPED_TRACE(ascii ? "ascii" : "binary");
    const std::string path = tempPath(ascii ? "round_a.stl" : "round_b.stl");
    MeshWriteOptions o;
    o.ascii = ascii;
    writeMesh(path, t, o);
    LoadReport r;
    const PolygonSoup back = readMesh(path, &r);
    EXPECT_TRUE(sameBits(back.positions, t.positions));
    EXPECT_EQ(facesOf(back), facesOf(t));
    EXPECT_EQ(r.format, ascii ? "stl-ascii" : "stl-binary");
    EXPECT_EQ(r.verticesMerged, 36 - 8);
  }
}

TEST(MeshIORoundTrip, StlAsciiKeepsDoublesAndBinaryRoundsToFloat) {
  PolygonSoup s;
  s.addVertex(0.1, 0.2, 0.3);
  s.addVertex(1.0 / 3.0, 0, 0);
  s.addVertex(0, 1e-300, 1);
  s.addTriangle(0, 1, 2);
  MeshWriteOptions ascii;
  ascii.ascii = true;
  PolygonSoup back = readMeshBytes(writeMeshBytes(s, "stl", ascii), "stl", "a.stl");
  EXPECT_TRUE(sameBits(back.positions, s.positions));
  back = readMeshBytes(writeMeshBytes(s, "stl"), "stl", "b.stl");
  ASSERT_EQ(back.positions.size(), 9u);
  for (size_t i = 0; i < 9; ++i)
    EXPECT_EQ(back.positions[i], static_cast<double>(static_cast<float>(s.positions[i])));
}

TEST(MeshIORoundTrip, StlFanTriangulatesPolygons) {
  const PolygonSoup q = cubeQuads();
  for (bool ascii : {false, true}) {
    MeshWriteOptions o;
    o.ascii = ascii;
    const PolygonSoup back = readMeshBytes(writeMeshBytes(q, "stl", o), "stl", "cube.stl");
    EXPECT_EQ(back.faceCount(), 12);
    EXPECT_EQ(back.vertexCount(), 8);
    EXPECT_TRUE(back.allTriangles());
    // the first quad (0 2 3 1) becomes (0 2 3) and (0 3 1): corner positions match
    auto corner = [&](const PolygonSoup& s, int64_t f, int k, int axis) {
      return s.positions[3 * s.faceIndices[s.faceStart[f] + k] + axis];
    };
    const int64_t fan[2][3] = {{0, 2, 3}, {0, 3, 1}};
    for (int t = 0; t < 2; ++t)
      for (int k = 0; k < 3; ++k)
        for (int a = 0; a < 3; ++a) EXPECT_EQ(corner(back, t, k, a), q.positions[3 * fan[t][k] + a]);
  }
}

TEST(MeshIORoundTrip, EmptyMeshesInEveryFormat) {
  const PolygonSoup empty;
  for (const Variant& v : {Variant{"stl", false, "stl-binary"}, Variant{"stl", true, "stl-ascii"},
                           Variant{"obj", false, "obj"}, Variant{"off", false, "off"},
                           Variant{"ply", false, "ply-binary-le"}, Variant{"ply", true, "ply-ascii"}}) {
    MeshWriteOptions o;
    o.ascii = v.ascii;
    LoadReport r;
    const PolygonSoup back = readMeshBytes(writeMeshBytes(empty, v.ext, o), v.ext, "empty", &r);
    EXPECT_EQ(back.vertexCount(), 0) << v.format;
    EXPECT_EQ(back.faceCount(), 0) << v.format;
    EXPECT_EQ(r.format, v.format);
  }
  // vertices without faces (a point cloud) stay
  PolygonSoup points;
  points.addVertex(1, 2, 3);
  for (const char* f : {"obj", "off", "ply"}) {
    const PolygonSoup back = readMeshBytes(writeMeshBytes(points, f), f, "points");
    EXPECT_EQ(back.positions, points.positions) << f;
    EXPECT_EQ(back.faceCount(), 0) << f;
  }
}

TEST(MeshIORoundTrip, ExtensionCaseDoesNotMatter) {
  const std::string path = tempPath("UPPER.OBJ");
  writeMesh(path, cubeQuads());
  EXPECT_EQ(readMesh(path).faceCount(), 6);
  EXPECT_EQ(readMeshBytes(writeMeshBytes(cubeQuads(), ".PLY"), "Ply", "x").faceCount(), 6);
}

TEST(MeshIORoundTrip, LargeFacesUseWideCountsInPly) {
  PolygonSoup s;
  std::vector<int64_t> ring;
  for (int i = 0; i < 300; ++i) {
    s.addVertex(std::cos(i * 0.02), std::sin(i * 0.02), 0);
    ring.push_back(i);
  }
  s.addFace(ring.data(), 300);
  for (bool ascii : {false, true}) {
    MeshWriteOptions o;
    o.ascii = ascii;
    const PolygonSoup back = readMeshBytes(writeMeshBytes(s, "ply", o), "ply", "ring.ply");
    EXPECT_EQ(facesOf(back), facesOf(s));
    EXPECT_TRUE(sameBits(back.positions, s.positions));
  }
}

// ---------------------------------------------------------------- hand-written files

TEST(MeshIOObj, AllFaceVertexFormsNegativeIndicesAndOtherRecords) {
  const std::string obj =
      "# a comment\n"
      "mtllib x.mtl\n"
      "o thing\n"
      "v 0 0 0\n"
      "v 1 0 0   # trailing comment\n"
      "v 1 1 0 1.0\n"             // w ignored
      "v 0 1 0 0.5 0.5 0.5\r\n"   // colour ignored, CRLF
      "vt 0 0\nvt 1 0\nvt 1 1\n"
      "vn 0 0 1\n"
      "g group\nusemtl m\ns off\n"
      "f 1 2 3 4\n"               // a quad stays a quad
      "f 1/1 2/2 3/3\n"
      "f 1/1/1 3/3/1 4/1/1\n"
      "f 1//1 2//1 4//1\n"
      "f -4 -3 -1\n"              // relative: 1 2 4
      "l 1 2\n"
      "\n"
      "  v +2 -0.5e1 .25\n"       // leading blanks, '+', exponents
      "f 5 1 2\n";
  LoadReport r;
  const PolygonSoup s = readMeshBytes(obj, "obj", "hand.obj", &r);
  EXPECT_EQ(r.format, "obj");
  EXPECT_TRUE(r.clean());
  EXPECT_EQ(s.positions, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 2, -5, 0.25}));
  EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{
                            {0, 1, 2, 3}, {0, 1, 2}, {0, 2, 3}, {0, 1, 3}, {0, 1, 3}, {4, 0, 1}}));
}

TEST(MeshIOObj, FacesMayNameVerticesDefinedLater) {
  const PolygonSoup s = readMeshBytes("f 1 2 3\nv 0 0 0\nv 1 0 0\nv 0 1 0\n", "obj", "fwd.obj");
  EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{{0, 1, 2}}));
}

TEST(MeshIOOff, CommentsColoursAndQuads) {
  const std::string off =
      "# leading comment\n"
      "COFF\n"
      "# counts next\n"
      "5 2 0\n"
      "0 0 0 255 0 0 255\n"
      "1 0 0 255 0 0 255 # red\n"
      "\n"
      "1 1 0 0 255 0 255\n"
      "0 1 0 0 0 255 255\n"
      "0.5 0.5 1 1 1 1 1\n"
      "4 0 1 2 3 0.5 0.5 0.5\n"   // a face colour ignored
      "3 0 1 4\n";
  LoadReport r;
  const PolygonSoup s = readMeshBytes(off, "off", "hand.off", &r);
  EXPECT_EQ(r.format, "off");
  EXPECT_EQ(s.vertexCount(), 5);
  EXPECT_EQ(s.positions[12], 0.5);
  EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{{0, 1, 2, 3}, {0, 1, 4}}));
}

TEST(MeshIOOff, HeaderVariants) {
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  for (const std::string head : {"OFF\n3 1 0\n", "OFF 3 1 0\n", "NOFF\n3 1\n", "STCNOFF\n3 1 0\n",
                                 "OFF3 1 0\n", "\xEF\xBB\xBFOFF\n3 1 0\n"}) {
    SCOPED_TRACE(head);
    const PolygonSoup s = readMeshBytes(head + body, "off", "v.off");
    EXPECT_EQ(s.vertexCount(), 3);
    EXPECT_EQ(s.faceCount(), 1);
  }
  EXPECT_EQ(readMeshBytes("OFF\n0 0 0\n", "off", "empty.off").faceCount(), 0);
}

TEST(MeshIOPly, AsciiWithExtraPropertiesAndElements) {
  const std::string ply =
      "ply\r\n"
      "format ascii 1.0\r\n"
      "comment made by hand\r\n"
      "obj_info nothing\r\n"
      "element vertex 4\r\n"
      "property float nx\r\n"
      "property float x\r\n"
      "property list uchar float junk\r\n"
      "property double y\r\n"
      "property int z\r\n"
      "property uchar red\r\n"
      "element face 2\r\n"
      "property uchar flags\r\n"
      "property list uint8 int32 vertex_index\r\n"
      "property list uchar float texcoord\r\n"
      "element edge 1\r\n"
      "property int vertex1\r\n"
      "property int vertex2\r\n"
      "end_header\r\n"
      "9 0 2 7 7 0 0 255\r\n"
      "9 1 0 0 0 255\r\n"
      "9 1 1 5 1 0 255\r\n"
      "9 0 0 1 0 255\r\n"
      "1 4 0 1 2 3 0\r\n"          // a quad
      "1 3 0 2 3 2 0.5 0.5\r\n"
      "0 1\r\n";
  LoadReport r;
  const PolygonSoup s = readMeshBytes(ply, "ply", "hand.ply", &r);
  EXPECT_EQ(r.format, "ply-ascii");
  EXPECT_EQ(s.positions, (std::vector<double>{0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0}));
  EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{{0, 1, 2, 3}, {0, 2, 3}}));
}

// A binary PLY with mixed types, in either byte order.
std::string binaryPly(bool big) {
  Bytes b;
  b.text(std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
         " 1.0\n"
         "element material 2\n"          // skipped, fixed size
         "property uchar a\n"
         "property double b\n"
         "element vertex 4\n"
         "property short x\n"
         "property float y\n"
         "property double z\n"
         "property list ushort uint extra\n"  // skipped, variable size
         "property uint8 w\n"
         "element face 2\n"
         "property list ushort uint vertex_indices\n"
         "property int16 flags\n"
         "element note 1\n"              // skipped, with a list
         "property list int char text\n"
         "end_header\n");
  auto put = [&](auto v) {
    if (big) b.be(v);
    else b.le(v);
  };
  for (int i = 0; i < 2; ++i) {
    put(uint8_t(7));
    put(1.5);
  }
  const double xyz[4][3] = {{0, 0, 0}, {1, 0, 0.25}, {1, 1, 0.5}, {-2, 1, 0.75}};
  for (int i = 0; i < 4; ++i) {
    put(int16_t(xyz[i][0]));
    put(float(xyz[i][1]));
    put(xyz[i][2]);
    put(uint16_t(i));  // a list of i uints
    for (int k = 0; k < i; ++k) put(uint32_t(99));
    put(uint8_t(1));
  }
  put(uint16_t(4));
  for (uint32_t v : {0u, 1u, 2u, 3u}) put(v);
  put(int16_t(-1));
  put(uint16_t(3));
  for (uint32_t v : {3u, 2u, 1u}) put(v);
  put(int16_t(-1));
  put(int32_t(3));
  b.text("abc");
  return b.s;
}

TEST(MeshIOPly, BinaryBothByteOrdersAnyTypesSkippedElements) {
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big-endian" : "little-endian");
    LoadReport r;
    const PolygonSoup s = readMeshBytes(binaryPly(big), "ply", "hand.ply", &r);
    EXPECT_EQ(r.format, big ? "ply-binary-be" : "ply-binary-le");
    EXPECT_EQ(s.positions, (std::vector<double>{0, 0, 0, 1, 0, 0.25, 1, 1, 0.5, -2, 1, 0.75}));
    EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{{0, 1, 2, 3}, {3, 2, 1}}));
  }
}

TEST(MeshIOPly, VerticesOnlyIsAPointCloud) {
  const PolygonSoup s = readMeshBytes(
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n1 2 3\n4 5 6\n",
      "ply", "points.ply");
  EXPECT_EQ(s.vertexCount(), 2);
  EXPECT_EQ(s.faceCount(), 0);
}

// ---------------------------------------------------------------- STL

std::string binaryStl(const std::string& header80, const std::vector<std::array<float, 9>>& tris) {
  Bytes b;
  std::string h = header80;
  h.resize(80, ' ');
  b.text(h).le(uint32_t(tris.size()));
  for (const auto& t : tris) {
    for (int i = 0; i < 3; ++i) b.le(0.0f);
    for (float v : t) b.le(v);
    b.le(uint16_t(0));
  }
  return b.s;
}

std::vector<std::array<float, 9>> cubeCorners() {
  const PolygonSoup t = cubeTriangles();
  std::vector<std::array<float, 9>> out;
  for (int64_t f = 0; f < t.faceCount(); ++f) {
    std::array<float, 9> a;
    for (int k = 0; k < 3; ++k)
      for (int i = 0; i < 3; ++i) a[3 * k + i] = float(t.positions[3 * t.faceIndices[3 * f + k] + i]);
    out.push_back(a);
  }
  return out;
}

TEST(MeshIOStl, BinaryWhoseHeaderSaysSolid) {
  const std::string bytes = binaryStl("solid cube exported by a CAD tool", cubeCorners());
  ASSERT_EQ(bytes.compare(0, 5, "solid"), 0);
  LoadReport r;
  const PolygonSoup s = readMeshBytes(bytes, "stl", "solid.stl", &r);
  EXPECT_EQ(r.format, "stl-binary");
  EXPECT_EQ(s.faceCount(), 12);
  EXPECT_EQ(s.vertexCount(), 8);
}

TEST(MeshIOStl, WeldingTheCube) {
  LoadReport r;
  const PolygonSoup s = readMeshBytes(binaryStl("cube", cubeCorners()), "stl", "cube.stl", &r);
  EXPECT_EQ(s.faceCount(), 12);
  EXPECT_EQ(s.vertexCount(), 8);
  EXPECT_EQ(r.verticesMerged, 28);
  EXPECT_EQ(r.facesDropped, 0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0], "36 triangle corners welded into 8 shared vertices (28 merged)");
  // deterministic: vertices in order of first occurrence
  EXPECT_TRUE(sameBits(s.positions, cubeTriangles().positions));
  EXPECT_EQ(facesOf(s), facesOf(cubeTriangles()));
}

TEST(MeshIOStl, AsciiWithSeveralSolidsAndMinusZero) {
  const std::string stl =
      "solid one\n"
      "  facet normal 0 0 1\n    outer loop\n"
      "      vertex 0 0 0\n      vertex 1 0 0\n      vertex 0 1 0\n"
      "    endloop\n  endfacet\n"
      "endsolid one\n"
      "SOLID two\n"
      "FACET NORMAL 0 0 -1\nOUTER LOOP\n"
      "VERTEX -0 0 0\nVERTEX 0 1 0\nVERTEX 1 0 -0.0\n"   // -0 welds with 0
      "ENDLOOP\nENDFACET\n"
      "ENDSOLID two\n";
  LoadReport r;
  const PolygonSoup s = readMeshBytes(stl, "stl", "two.stl", &r);
  EXPECT_EQ(r.format, "stl-ascii");
  EXPECT_EQ(s.vertexCount(), 3);
  EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{{0, 1, 2}, {0, 2, 1}}));
  EXPECT_EQ(r.verticesMerged, 3);
}

TEST(MeshIOStl, DegenerateTrianglesAfterWeldingAreDropped) {
  auto tris = cubeCorners();
  tris.push_back({0, 0, 0, 0, 0, 0, 1, 1, 1});  // two equal corners
  LoadReport r;
  const PolygonSoup s = readMeshBytes(binaryStl("x", tris), "stl", "deg.stl", &r);
  EXPECT_EQ(s.faceCount(), 12);
  EXPECT_EQ(r.facesDropped, 1);
  EXPECT_EQ(r.notes.back(), "1 degenerate faces (a vertex repeated) dropped");
}

TEST(MeshIOStl, TrailingBytesAfterBinaryTrianglesAreNoted) {
  std::string bytes = binaryStl("x", cubeCorners());
  bytes += "trailer";
  LoadReport r;
  EXPECT_EQ(readMeshBytes(bytes, "stl", "t.stl", &r).faceCount(), 12);
  EXPECT_EQ(r.notes.back(), "7 bytes after the last triangle ignored");
}

// ---------------------------------------------------------------- repairs

TEST(MeshIORepair, NonFiniteVerticesAreRemovedWithTheirFaces) {
  const std::string obj =
      "v 0 0 0\nv 1 0 0\nv nan 1 0\nv 0 1 0\nv 1 inf 0\nv 1 1 1\n"
      "f 1 2 3\n"   // touches nan: dropped
      "f 1 2 4\n"   // kept -> 0 1 2 after renumbering
      "f 2 5 6\n"   // touches inf: dropped
      "f 2 6 4\n";  // kept -> 1 3 2
  LoadReport r;
  const PolygonSoup s = readMeshBytes(obj, "obj", "nan.obj", &r);
  EXPECT_EQ(r.nonFiniteVertices, 2);
  EXPECT_EQ(r.facesDropped, 2);
  EXPECT_FALSE(r.clean());
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0], "2 vertices with NaN or infinite coordinates removed, 2 faces touching them dropped");
  EXPECT_EQ(s.positions, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 1}));
  EXPECT_EQ(facesOf(s), (std::vector<std::vector<int64_t>>{{0, 1, 2}, {1, 3, 2}}));
}

TEST(MeshIORepair, NaNInEveryFormat) {
  // binary STL and PLY carry NaN as bits; text formats as "nan"
  PolygonSoup s = cubeQuads();
  s.positions[0] = std::numeric_limits<double>::quiet_NaN();  // vertex 0: in 3 quads
  for (const char* f : {"stl", "obj", "off", "ply"}) {
    for (bool ascii : {false, true}) {
      MeshWriteOptions o;
      o.ascii = ascii;
      LoadReport r;
      const PolygonSoup back = readMeshBytes(writeMeshBytes(s, f, o), f, "nan", &r);
      SCOPED_TRACE(r.format);
      EXPECT_EQ(r.nonFiniteVertices, 1);
      EXPECT_EQ(r.facesDropped, std::string(f) == "stl" ? 6 : 3);
      EXPECT_EQ(back.vertexCount(), 7);
      for (double p : back.positions) EXPECT_TRUE(std::isfinite(p));
    }
  }
}

TEST(MeshIORepair, DegenerateFacesAreDropped) {
  LoadReport r;
  const PolygonSoup s = readMeshBytes(
      "OFF\n4 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 1\n4 0 1 2 3\n5 0 1 2 3 1\n", "off", "d.off", &r);
  EXPECT_EQ(s.faceCount(), 1);
  EXPECT_EQ(r.facesDropped, 2);
  EXPECT_EQ(r.nonFiniteVertices, 0);
  ASSERT_EQ(r.notes.size(), 1u);
  EXPECT_EQ(r.notes[0], "2 degenerate faces (a vertex repeated) dropped");
}

// ---------------------------------------------------------------- errors

TEST(MeshIOErrors, MissingFileAndUnknownExtension) {
  EXPECT_EQ(fileError("x.stl"), "cannot open \"x.stl\": No such file or directory");
  EXPECT_EQ(fileError("/nonexistent/dir/m.obj"),
            "cannot open \"/nonexistent/dir/m.obj\": No such file or directory");
  EXPECT_EQ(fileError("mesh.3ds"),
            "cannot read \"mesh.3ds\": unknown mesh format \".3ds\" (expected .stl, .obj, .off or .ply)");
  EXPECT_EQ(fileError("mesh"),
            "cannot read \"mesh\": no file extension (expected .stl, .obj, .off or .ply)");
  EXPECT_EQ(fileError(tempDir().string() + "/dir.obj/"),
            "cannot read \"" + tempDir().string() + "/dir.obj/\": no file extension (expected .stl, .obj, .off or .ply)");
  fs::create_directories(tempDir() / "folder.off");
  EXPECT_EQ(fileError(tempPath("folder.off")), "cannot read \"" + tempPath("folder.off") + "\": Is a directory");
  EXPECT_EQ(readError("", "3mf", "a.3mf"),
            "cannot read \"a.3mf\": unknown mesh format \"3mf\" (expected stl, obj, off or ply)");
}

TEST(MeshIOErrors, ThroughFilesTheMessageNamesThePath) {
  const std::string path = tempPath("bad.obj");
  writeFile(path, "v 0 0 0\nv 1 0 0\nf 1 2\n");
  EXPECT_EQ(fileError(path), path + ":3: face has 2 vertices (at least 3 needed)");
}

TEST(MeshIOErrors, Truncated) {
  std::string stl = binaryStl("x", cubeCorners());
  EXPECT_EQ(readError(stl.substr(0, 600), "stl", "t.stl"),
            "t.stl: byte 600: truncated binary STL: the header says 12 triangles (684 bytes), "
            "the file ends after 10 of them (600 bytes)");
  EXPECT_EQ(readError(stl.substr(0, 50), "stl", "t.stl"),
            "t.stl: byte 50: truncated binary STL: the 80-byte header and the triangle count need 84 "
            "bytes, the file has 50");
  EXPECT_EQ(readError("", "stl", "e.stl"),
            "e.stl: byte 0: truncated binary STL: the 80-byte header and the triangle count need 84 "
            "bytes, the file has 0");
  // a binary STL with "solid" in its header, cut short: still binary (it holds NUL bytes)
  std::string solid = binaryStl("solid x", cubeCorners());
  EXPECT_EQ(readError(solid.substr(0, 300), "stl", "s.stl"),
            "s.stl: byte 300: truncated binary STL: the header says 12 triangles (684 bytes), "
            "the file ends after 4 of them (300 bytes)");
  EXPECT_EQ(readError("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n", "stl", "a.stl"),
            "a.stl:5: truncated: the file ends in a facet's loop (expected \"vertex\")");
  EXPECT_EQ(readError("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                      "endloop\nendfacet\n",
                      "stl", "a.stl"),
            "a.stl:8: truncated: the file ends inside a solid (no \"endsolid\")");
  EXPECT_EQ(readError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1\n", "off", "t.off"),
            "t.off:6: face 0: expected 3 vertex indices, found 2");
  EXPECT_EQ(readError("OFF\n4 1 0\n0 0 0\n1 0 0\n0 1 0\n1 1 1\n\n# the faces were lost\n", "off", "t.off"),
            "t.off:8: truncated: the file ends after 0 of 1 faces");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n", "ply", "t.ply"),
            "t.ply:4: truncated: the header has no \"end_header\" line");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n1 2 3\n4     5\n",
                      "ply", "t.ply"),
            "t.ply:9: truncated: the file ends in vertex record 1 of 2");
  std::string ply = writeMeshBytes(cubeQuads(), "ply");
  EXPECT_EQ(readError(ply.substr(0, ply.size() - 3), "ply", "t.ply"),
            "t.ply: byte " + std::to_string(ply.size() - 17) +
                ": truncated: a list of 4 items in face record 5, only 13 bytes follow");
}

TEST(MeshIOErrors, CountsBeyondTheFileSize) {
  // a binary STL claiming 2^32-1 triangles in 134 bytes: refused before any allocation
  Bytes b;
  b.text(std::string(80, ' ')).le(uint32_t(0xFFFFFFFF)).text(std::string(50, '\0'));
  EXPECT_EQ(readError(b.s, "stl", "big.stl"),
            "big.stl: byte 134: truncated binary STL: the header says 4294967295 triangles "
            "(214748364834 bytes), the file ends after 1 of them (134 bytes)");
  EXPECT_EQ(readError("OFF\n1000000000 1000000000 0\n0 0 0\n", "off", "big.off"),
            "big.off:2: truncated: the header says 1000000000 vertices and 1000000000 faces, more "
            "than the 9 bytes after it can hold");
  EXPECT_EQ(readError("OFF\n9223372036854775807 0 0\n", "off", "big.off"),
            "big.off:2: truncated: the header says 9223372036854775807 vertices and 0 faces, more "
            "than the 3 bytes after it can hold");
  const std::string head =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_EQ(readError(head + std::string(24, '\0'), "ply", "big.ply"),
            "big.ply: byte " + std::to_string(head.size()) +
                ": truncated: the header declares 4000000000 vertex records (at least 12 bytes "
                "each), only 24 bytes follow");
  const std::string face =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\nproperty list uint int vertex_indices\n"
      "end_header\n";
  Bytes f;
  f.text(face).text(std::string(36, '\0')).le(uint32_t(1000000)).le(int32_t(0)).le(int32_t(1)).le(int32_t(2));
  EXPECT_EQ(readError(f.s, "ply", "list.ply"),
            "list.ply: byte " + std::to_string(face.size() + 36) +
                ": truncated: a list of 1000000 items in face record 0, only 12 bytes follow");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 99999999999\nproperty float x\n"
                      "property float y\nproperty float z\nend_header\n0 0 0\n",
                      "ply", "big.ply"),
            "big.ply:8: truncated: the header declares 99999999999 vertex records (at least 3 numbers "
            "each), more than the 6 bytes left can hold");
}

TEST(MeshIOErrors, Garbage) {
  EXPECT_EQ(readError("v 0 0 0\n\x01\x02\x03 garbage\n", "obj", "g.obj"),
            "g.obj:2: not an OBJ record: \"\\x01\\x02\\x03\"");
  EXPECT_EQ(readError("v 0 zero 0\n", "obj", "g.obj"), "g.obj:1: expected a vertex coordinate, found \"zero\"");
  EXPECT_EQ(readError("v 0 0\n", "obj", "g.obj"),
            "g.obj:1: expected a vertex coordinate, found the end of the line");
  EXPECT_EQ(readError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2/x 3\n", "obj", "g.obj"),
            "g.obj:4: bad face vertex \"2/x\" (expected v, v/vt, v/vt/vn or v//vn)");
  EXPECT_EQ(readError("hello world\n", "off", "g.off"),
            "g.off:1: expected an OFF header (OFF, COFF, NOFF, STOFF, ...), found \"hello\"");
  EXPECT_EQ(readError("4OFF\n", "off", "g.off"), "g.off:1: \"4OFF\": OFF in other dimensions than 3 is not supported");
  EXPECT_EQ(readError("OFF BINARY\n", "off", "g.off"), "g.off:1: binary OFF is not supported");
  EXPECT_EQ(readError("OFF\n1 0 0\n0 0 x\n", "off", "g.off"), "g.off:3: expected a vertex coordinate, found \"x\"");
  EXPECT_EQ(readError("PK\x03\x04", "ply", "g.ply"), "g.ply:1: not a PLY file (the first line is not \"ply\")");
  EXPECT_EQ(readError("ply\nformat xml 1.0\nend_header\n", "ply", "g.ply"),
            "g.ply:2: unknown PLY format \"xml\" (expected ascii, binary_little_endian or binary_big_endian)");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float128 x\nend_header\n", "ply", "g.ply"),
            "g.ply:4: unknown PLY type \"float128\"");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n0 0\n",
                      "ply", "g.ply"),
            "g.ply:3: element vertex has no scalar property z");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                      "property float z\nend_header\n0 0 abc\n",
                      "ply", "g.ply"),
            "g.ply:8: expected a number in vertex record 0, found \"abc\"");
  EXPECT_EQ(readError("solid x\nfacet normal 0 0 1\ninner loop\n", "stl", "g.stl"),
            "g.stl:3: expected \"outer\" in a facet, found \"inner\"");
  EXPECT_EQ(readError("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 zero\n", "stl", "g.stl"),
            "g.stl:4: expected a vertex coordinate, found \"zero\"");
  // not "solid", not a plausible binary STL: random text is a truncated binary one
  EXPECT_EQ(readError(std::string(100, 'z'), "stl", "g.stl"),
            "g.stl: byte 100: truncated binary STL: the header says 2054847098 triangles "
            "(102742354984 bytes), the file ends after 0 of them (100 bytes)");
}

TEST(MeshIOErrors, FaceIndicesOutOfRange) {
  EXPECT_EQ(readError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "obj", "r.obj"),
            "r.obj:4: face vertex index 4 out of range (the file has 3 vertices)");
  EXPECT_EQ(readError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "obj", "r.obj"),
            "r.obj:4: face vertex index -4 out of range (3 vertices so far)");
  EXPECT_EQ(readError("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n", "obj", "r.obj"),
            "r.obj:4: face vertex index 0 (OBJ counts vertices from 1)");
  EXPECT_EQ(readError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "off", "r.off"),
            "r.off:6: face vertex index 3 out of range (the file has 3 vertices)");
  EXPECT_EQ(readError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", "off", "r.off"),
            "r.off:6: face vertex index -1 out of range (the file has 3 vertices)");
  const std::string asciiHead =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_EQ(readError(asciiHead + "3 0 1 7\n", "ply", "r.ply"),
            "r.ply:13: face vertex index 7 out of range (the file has 3 vertices)");
  EXPECT_EQ(readError(asciiHead + "3 0 1 1.5\n", "ply", "r.ply"),
            "r.ply:13: face vertex index 1.5 out of range (the file has 3 vertices)");
  const std::string binHead =
      "ply\nformat binary_big_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Bytes b;
  b.text(binHead).text(std::string(36, '\0')).be(uint8_t(3)).be(int32_t(0)).be(int32_t(-5)).be(int32_t(1));
  EXPECT_EQ(readError(b.s, "ply", "r.ply"),
            "r.ply: byte " + std::to_string(binHead.size() + 36 + 1 + 4) +
                ": face vertex index -5 out of range (the file has 3 vertices)");
}

TEST(MeshIOErrors, FacesWithFewerThanThreeVertices) {
  EXPECT_EQ(readError("v 0 0 0\nv 1 0 0\nf 1 2\n", "obj", "s.obj"),
            "s.obj:3: face has 2 vertices (at least 3 needed)");
  EXPECT_EQ(readError("v 0 0 0\nf\n", "obj", "s.obj"), "s.obj:2: face has 0 vertices (at least 3 needed)");
  EXPECT_EQ(readError("OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "off", "s.off"),
            "s.off:6: face 0 has 2 vertices (at least 3 needed)");
  EXPECT_EQ(readError("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                      "end_header\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n",
                      "ply", "s.ply"),
            "s.ply:13: face 0 has 2 vertices (at least 3 needed)");
  const std::string binHead =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n";
  Bytes b;
  b.text(binHead).text(std::string(36, '\0')).le(uint8_t(2)).le(int32_t(0)).le(int32_t(1)).le(int32_t(0));
  EXPECT_EQ(readError(b.s, "ply", "s.ply"),
            "s.ply: byte " + std::to_string(binHead.size() + 36) + ": face 0 has 2 vertices (at least 3 needed)");
  EXPECT_EQ(readError("solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nendloop\n"
                      "endfacet\nendsolid\n",
                      "stl", "s.stl"),
            "s.stl:6: facet has 2 vertices (at least 3 needed)");
}

TEST(MeshIOErrors, WritingBadSoupsAndPaths) {
  PolygonSoup s = cubeQuads();
  EXPECT_THROW(
      {
        try {
          writeMesh(tempPath("out.3ds"), s);
        } catch (const GeomError& e) {
          EXPECT_EQ(e.kind, ErrorKind::IO);
          EXPECT_STREQ(e.what(), ("cannot write \"" + tempPath("out.3ds") +
                                  "\": unknown mesh format \".3ds\" (expected .stl, .obj, .off or .ply)")
                                     .c_str());
          throw;
        }
      },
      GeomError);
  try {
    writeMesh("/nonexistent/dir/out.obj", s);
    ADD_FAILURE();
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::IO);
    EXPECT_STREQ(e.what(), "cannot write \"/nonexistent/dir/out.obj\": No such file or directory");
  }
  s.faceIndices[5] = 8;
  try {
    (void)writeMeshBytes(s, "obj");
    ADD_FAILURE();
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::Bounds);
    EXPECT_STREQ(e.what(), "vertex 8 out of range (the mesh has 8 vertices)");
  }
  PolygonSoup line;
  line.addVertex(0, 0, 0);
  line.addVertex(1, 0, 0);
  const int64_t two[2] = {0, 1};
  line.addFace(two, 2);
  try {
    (void)writeMeshBytes(line, "stl");
    ADD_FAILURE();
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::Value);
    EXPECT_STREQ(e.what(), "face 0 has 2 vertices (at least 3 needed)");
  }
  PolygonSoup broken = cubeQuads();
  broken.faceStart[2] = 100;
  EXPECT_THROW((void)writeMeshBytes(broken, "off"), GeomError);
}

// ---------------------------------------------------------------- speed (not an assertion)

// A w x h grid of squares, 2 triangles each, as a binary STL.
std::string gridStl(int w, int h) {
  Bytes b;
  b.text(std::string(80, ' ')).le(uint32_t(2 * w * h));
  b.s.reserve(84 + 100 * size_t(w) * h);
  auto tri = [&](float x0, float y0, float x1, float y1, float x2, float y2) {
    b.le(0.0f).le(0.0f).le(1.0f);
    b.le(x0).le(y0).le(0.0f).le(x1).le(y1).le(0.0f).le(x2).le(y2).le(0.0f).le(uint16_t(0));
  };
  for (int j = 0; j < h; ++j)
    for (int i = 0; i < w; ++i) {
      const float x = float(i), y = float(j);
      tri(x, y, x + 1, y, x + 1, y + 1);
      tri(x, y, x + 1, y + 1, x, y + 1);
    }
  return b.s;
}

// Prints the load time of a binary STL of TG_MESHIO_BENCH_TRIANGLES triangles (default
// 200000; 1000000 for the 50 MB figure).
TEST(MeshIOSpeed, BinaryStlLoadTime) {
  int64_t n = 200000;
  if (const char* e = std::getenv("TG_MESHIO_BENCH_TRIANGLES")) n = std::atoll(e);
  const int w = 1000, h = static_cast<int>((n / 2 + w - 1) / w);
  const std::string path = tempPath("speed.stl");
  writeFile(path, gridStl(w, h));
  const auto t0 = std::chrono::steady_clock::now();
  LoadReport r;
  const PolygonSoup s = readMesh(path, &r);
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(s.faceCount(), 2 * int64_t(w) * h);
  EXPECT_EQ(s.vertexCount(), int64_t(w + 1) * (h + 1));
  std::printf("[ info     ] %lld triangles (%.1f MB binary STL) -> %lld vertices in %.1f ms\n",
              static_cast<long long>(s.faceCount()), double(fs::file_size(path)) / 1e6,
              static_cast<long long>(s.vertexCount()),
              std::chrono::duration<double, std::milli>(t1 - t0).count());
  fs::remove(path);
}

}  // namespace
