// Unit tests: the point-cloud kernels of core/geom (PointCloud, its kD-tree queries,
// normals, voxel downsampling, surface sampling, generators, file I/O).
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numeric>
#include <string>
#include <vector>

#include "geom/geom_error.h"
#include "geom/point_cloud.h"
#include "geom/point_cloud_io.h"
#include "geom/point_cloud_normals.h"
#include "geom/point_generators.h"
#include "geom/random.h"
#include "geom/surface_sampling.h"
#include "geom/voxel_downsample.h"

using namespace tg::geom;

namespace {

namespace fs = std::filesystem;

// Expects `f` to throw a GeomError of `kind` whose message contains `part`.
template <class F>
void expectGeomError(F&& f, ErrorKind kind, const std::string& part) {
  try {
    f();
    ADD_FAILURE() << "no GeomError (expected one containing '" << part << "')";
  } catch (const GeomError& e) {
    EXPECT_EQ(static_cast<int>(e.kind), static_cast<int>(kind)) << e.what();
    EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << "message: " << e.what();
  }
}

// Random cloud; with `grid` the coordinates are small integers, so many points coincide
// and many distances tie.
PointCloud randomCloud(int64_t n, uint64_t seed, bool grid) {
  Rng rng(seed);
  PointCloud c;
  for (int64_t i = 0; i < n; ++i) {
    Point3 p;
    for (double& v : p) v = grid ? std::floor(rng.uniform01() * 6) : rng.uniform01() * 2 - 1;
    c.addPoint(p);
  }
  return c;
}

// Brute force: (d2, index) ascending.
std::vector<std::pair<double, int64_t>> bruteOrder(const PointCloud& c, const Point3& q) {
  std::vector<std::pair<double, int64_t>> all;
  for (int64_t i = 0; i < c.size(); ++i) all.push_back({distance2(q, c.point(i)), i});
  std::sort(all.begin(), all.end());
  return all;
}

void expectKnnEqualsBruteForce(const PointCloud& c, const Point3& q, int64_t k) {
  const Neighbors got = c.knn(q, k);
  const auto want = bruteOrder(c, q);
  const size_t n = std::min<size_t>(static_cast<size_t>(k), want.size());
  ASSERT_EQ(got.indices.size(), n);
  ASSERT_EQ(got.distances.size(), n);
  for (size_t j = 0; j < n; ++j) {
    EXPECT_EQ(got.indices[j], want[j].second) << "k=" << k << " rank " << j;
    EXPECT_EQ(got.distances[j], std::sqrt(want[j].first)) << "k=" << k << " rank " << j;
  }
}

struct TempDir {
  fs::path dir;
  TempDir() {
    dir = fs::temp_directory_path() / ("tg_point_cloud_test_" + std::to_string(::getpid()));
    fs::create_directories(dir);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string file(const std::string& name) const { return (dir / name).string(); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
    return file(name);
  }
};

}  // namespace

// ---------------------------------------------------------------- the container

TEST(PointCloudBasics, PointsBoundsAndValidation) {
  PointCloud c;
  EXPECT_TRUE(c.empty());
  EXPECT_EQ(c.addPoint(1, 2, 3), 0);
  EXPECT_EQ(c.addPoint(-1, 5, 0), 1);
  EXPECT_EQ(c.size(), 2);
  const Box3 b = c.bounds();
  EXPECT_EQ(b.min, (Point3{-1, 2, 0}));
  EXPECT_EQ(b.max, (Point3{1, 5, 3}));
  EXPECT_EQ(c.positionsData()[3], -1);
  EXPECT_EQ(c.point(1), (Point3{-1, 5, 0}));
  expectGeomError([&] { c.point(2); }, ErrorKind::Bounds, "point 2 out of range");
  expectGeomError([&] { c.addPoint(NAN, 0, 0); }, ErrorKind::Value, "finite");
  expectGeomError([] { PointCloud(std::vector<double>{1, 2}); }, ErrorKind::Value, "3 columns");
  expectGeomError([] { PointCloud().bounds(); }, ErrorKind::Value, "empty");
}

TEST(PointCloudBasics, PropertiesFollowThePoints) {
  PointCloud c(std::vector<double>{0, 0, 0, 1, 1, 1});
  c.setProperty("intensity", 1, {0.5, 0.25});
  c.setProperty("color", 3, {1, 0, 0, 0, 1, 0});
  EXPECT_EQ(c.propertyNames(), (std::vector<std::string>{"color", "intensity"}));
  expectGeomError([&] { c.setProperty("bad", 3, {1, 2}); }, ErrorKind::Value, "expected 6");
  expectGeomError([&] { c.setProperty("bad", 0, {}); }, ErrorKind::Value, "width 0");
  expectGeomError([&] { c.property("missing"); }, ErrorKind::Value, "no property 'missing'");
  c.addPoint(2, 2, 2);
  EXPECT_EQ(c.property("intensity").values, (std::vector<double>{0.5, 0.25, 0}));
  EXPECT_EQ(c.property("color").values.size(), 9u);
  PointCloud copy = c;  // copies properties, not the tree
  EXPECT_EQ(copy.knn({2, 2, 2}, 1).indices[0], 2);
  EXPECT_TRUE(c.removeProperty("color"));
  EXPECT_TRUE(copy.hasProperty("color"));
}

// ---------------------------------------------------------------- queries

TEST(PointCloudKnn, EqualsBruteForceWithTies) {
  for (bool grid : {false, true}) {
    const PointCloud c = randomCloud(600, grid ? 7 : 8, grid);
    Rng rng(99);
    for (int q = 0; q < 60; ++q) {
      Point3 p;
      for (double& v : p) v = grid ? std::floor(rng.uniform01() * 12) * 0.5 : rng.uniform01() * 2.4 - 1.2;
      for (int64_t k : {1, 8, 16}) expectKnnEqualsBruteForce(c, p, k);
    }
  }
}

TEST(PointCloudKnn, SmallAndEmptyClouds) {
  PointCloud c;
  EXPECT_TRUE(c.knn({0, 0, 0}, 3).indices.empty());
  c.addPoint(1, 0, 0);
  c.addPoint(1, 0, 0);
  c.addPoint(0, 0, 0);
  const Neighbors n = c.knn({1, 0, 0}, 8);  // fewer points than k: all of them
  EXPECT_EQ(n.indices, (std::vector<int64_t>{0, 1, 2}));
  EXPECT_EQ(n.distances, (std::vector<double>{0, 0, 1}));
  expectGeomError([&] { c.knn({0, 0, 0}, 0); }, ErrorKind::Value, "k >= 1");
  expectGeomError([&] { c.knn({INFINITY, 0, 0}, 1); }, ErrorKind::Value, "finite");
  // an edit drops the tree: the new point is found
  c.addPoint(5, 5, 5);
  EXPECT_EQ(c.knn({5, 5, 4}, 1).indices[0], 3);
  c.setPoint(3, {-5, 0, 0});
  EXPECT_EQ(c.knn({5, 5, 4}, 1).indices[0], 0);
}

TEST(PointCloudKnn, KnnAllSelfRuleAndThreads) {
  const PointCloud c = randomCloud(1000, 3, true);  // many duplicates
  const NeighborTable with = c.knnAll(8, true, 1);
  const NeighborTable without = c.knnAll(8, false, 1);
  ASSERT_EQ(with.rows, c.size());
  ASSERT_EQ(with.indices.size(), static_cast<size_t>(8 * c.size()));
  for (int64_t i = 0; i < c.size(); ++i) {
    const auto want = bruteOrder(c, c.point(i));
    for (int64_t j = 0; j < 8; ++j) EXPECT_EQ(with.indices[i * 8 + j], want[j].second);
    std::vector<int64_t> others;
    for (const auto& [d2, idx] : want)
      if (idx != i && others.size() < 8) others.push_back(idx);
    for (int64_t j = 0; j < 8; ++j) EXPECT_EQ(without.indices[i * 8 + j], others[j]) << "row " << i;
  }
  const NeighborTable threaded = c.knnAll(8, false, 4);
  EXPECT_EQ(threaded.indices, without.indices);
  EXPECT_EQ(threaded.distances, without.distances);
  expectGeomError([&] { c.knnAll(c.size(), false); }, ErrorKind::Value, "self excluded");
  EXPECT_NO_THROW(c.knnAll(c.size(), true));
}

TEST(PointCloudRadius, EqualsBruteForce) {
  for (bool grid : {false, true}) {
    const PointCloud c = randomCloud(800, 11, grid);
    Rng rng(5);
    for (int q = 0; q < 40; ++q) {
      Point3 p;
      for (double& v : p) v = grid ? std::floor(rng.uniform01() * 6) : rng.uniform01() * 2 - 1;
      for (double r : {0.0, 0.1, 0.35, 1.0, std::sqrt(2.0), 2.0}) {
        const Neighbors got = c.radiusSearch(p, r);
        std::vector<std::pair<double, int64_t>> want;
        for (const auto& item : bruteOrder(c, p))
          if (item.first <= r * r) want.push_back(item);
        ASSERT_EQ(got.indices.size(), want.size()) << "r=" << r;
        for (size_t j = 0; j < want.size(); ++j) {
          EXPECT_EQ(got.indices[j], want[j].second);
          EXPECT_EQ(got.distances[j], std::sqrt(want[j].first));
        }
      }
    }
  }
  expectGeomError([] { PointCloud().radiusSearch({0, 0, 0}, -1); }, ErrorKind::Value, "radius");
}

// ---------------------------------------------------------------- normals

TEST(PointCloudNormals, SphereNormalsAreRadialAndOutward) {
  const Point3 center{1, -2, 0.5};
  const PointCloud c = generateSphere(2000, 2.0, center, 17);
  const std::vector<double> n = computeNormals(c, 12, true, 2);
  ASSERT_EQ(n.size(), static_cast<size_t>(3 * c.size()));
  for (int64_t i = 0; i < c.size(); ++i) {
    const Point3 r = sub(c.point(i), center);
    const double along = (n[3 * i] * r[0] + n[3 * i + 1] * r[1] + n[3 * i + 2] * r[2]) / std::sqrt(dot(r, r));
    ASSERT_GT(std::abs(along), 0.99) << "point " << i;
    ASSERT_GT(along, 0) << "point " << i << " points inward";
  }
  // threads do not change the result
  EXPECT_EQ(computeNormals(c, 12, true, 1), n);
}

TEST(PointCloudNormals, UnorientedAreUnitAndOrientationSeedsUp) {
  // a plane z = 0: every normal is +-z; orientation makes all +z
  PointCloud c;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) c.addPoint(i * 0.1, j * 0.1 + 0.01 * i, 0);
  std::vector<double> n = estimateNormals(c, 8);
  for (int64_t i = 0; i < c.size(); ++i) EXPECT_NEAR(std::abs(n[3 * i + 2]), 1.0, 1e-12);
  orientNormals(c, n, 8);
  for (int64_t i = 0; i < c.size(); ++i) EXPECT_NEAR(n[3 * i + 2], 1.0, 1e-12);
  expectGeomError([&] { estimateNormals(c, 2); }, ErrorKind::Value, "3 <= k");
  std::vector<double> wrong(5);
  expectGeomError([&] { orientNormals(c, wrong, 8); }, ErrorKind::Value, "normals must be");
}

// ---------------------------------------------------------------- voxels

TEST(PointCloudVoxel, CentroidsEqualMapReference) {
  PointCloud c = randomCloud(3000, 21, false);
  std::vector<double> w(static_cast<size_t>(c.size()));
  for (int64_t i = 0; i < c.size(); ++i) w[i] = static_cast<double>(i % 7);
  c.setProperty("w", 1, w);
  const double size = 0.3;
  const PointCloud out = voxelDownsample(c, size);

  struct Acc {
    double x = 0, y = 0, z = 0, w = 0;
    int64_t n = 0;
  };
  std::map<std::array<int64_t, 3>, Acc> ref;
  const Point3 o = c.bounds().min;
  for (int64_t i = 0; i < c.size(); ++i) {
    const Point3 p = c.point(i);
    std::array<int64_t, 3> key;
    for (int d = 0; d < 3; ++d) key[d] = static_cast<int64_t>(std::floor((p[d] - o[d]) / size));
    Acc& a = ref[key];
    a.x += p[0], a.y += p[1], a.z += p[2], a.w += w[i], ++a.n;
  }
  ASSERT_EQ(out.size(), static_cast<int64_t>(ref.size()));
  int64_t i = 0;
  for (const auto& [key, a] : ref) {
    const double n = static_cast<double>(a.n);
    EXPECT_EQ(out.point(i), (Point3{a.x / n, a.y / n, a.z / n})) << "voxel " << i;
    EXPECT_EQ(out.property("w").values[i], a.w / n);
    ++i;
  }
  expectGeomError([&] { voxelDownsample(c, 0); }, ErrorKind::Value, "voxel size");
  expectGeomError([&] { voxelDownsample(c, -1); }, ErrorKind::Value, "voxel size");
  expectGeomError([&] { voxelDownsample(c, 1e-300); }, ErrorKind::Value, "too small");
  EXPECT_EQ(voxelDownsample(PointCloud(), 1).size(), 0);
}

// ---------------------------------------------------------------- sampling

TEST(PointCloudSampling, RngIsPinned) {
  // xoshiro256** seeded through splitmix64, the reference algorithms (values computed with
  // an independent implementation): must be the same on every platform.
  Rng a(0), b(42);
  EXPECT_EQ(a.next(), 0x99ec5f36cb75f2b4ull);
  EXPECT_EQ(a.next(), 0xbf6e1f784956452aull);
  EXPECT_EQ(b.next(), 0x15780b2e0c2ec716ull);
  EXPECT_EQ(Rng(42).uniform01(), 0.08386297105988216);
}

namespace {
// Two triangles of area 0.5 and 1 in z = 0, plus a degenerate one.
const std::vector<double> kSoupV = {0, 0, 0, 1, 0, 0, 0, 1, 0, 3, 0, 0, 3, 1, 0, 0, 0, 0};
const std::vector<int64_t> kSoupF = {0, 1, 2, 1, 3, 4, 0, 5, 1};
}  // namespace

TEST(PointCloudSampling, AreaWeightedAndDeterministic) {
  const SurfaceSamples s = sampleSurface(kSoupV, kSoupF, 20000, 1234);
  ASSERT_EQ(s.positions.size(), 60000u);
  int64_t onFirst = 0;
  for (size_t i = 0; i < s.faces.size(); ++i) {
    const double x = s.positions[3 * i], y = s.positions[3 * i + 1];
    EXPECT_EQ(s.positions[3 * i + 2], 0);
    ASSERT_NE(s.faces[i], 2) << "a zero-area triangle was sampled";
    if (s.faces[i] == 0) {
      ++onFirst;
      EXPECT_TRUE(x >= 0 && y >= 0 && x + y <= 1 + 1e-12);
    } else {
      EXPECT_TRUE(x >= 1 - 1e-12 && x <= 3 && y >= 0 && y <= (x - 1) / 2 + 1e-12);
    }
  }
  EXPECT_NEAR(static_cast<double>(onFirst) / 20000, 1.0 / 3, 0.015);
  const SurfaceSamples again = sampleSurface(kSoupV, kSoupF, 20000, 1234);
  EXPECT_EQ(again.positions, s.positions);
  EXPECT_EQ(again.faces, s.faces);
  EXPECT_NE(sampleSurface(kSoupV, kSoupF, 10, 1235).positions,
            std::vector<double>(s.positions.begin(), s.positions.begin() + 30));
  expectGeomError([] { sampleSurface(kSoupV, {0, 1, 9}, 1, 0); }, ErrorKind::Bounds, "vertex 9 out of range");
  expectGeomError([] { sampleSurface(kSoupV, {0, 1}, 1, 0); }, ErrorKind::Value, "[F, 3]");
  expectGeomError([] { sampleSurface(kSoupV, {0, 5, 1}, 1, 0); }, ErrorKind::Value, "zero area");
  expectGeomError([] { sampleSurface(kSoupV, kSoupF, -1, 0); }, ErrorKind::Value, ">= 0");
}

TEST(PointCloudSampling, PoissonDiskRespectsTheRadius) {
  const double r = 0.05;
  const SurfaceSamples s = poissonDiskSample(kSoupV, kSoupF, r, 77);
  const int64_t n = static_cast<int64_t>(s.faces.size());
  // area 1.5; a hexagonal packing holds about 1.5 / (0.866 r^2) = 693 points; saturated
  // dart throwing (random sequential adsorption) about 0.547 / 0.907 = 60% of that
  EXPECT_GT(n, 350);
  EXPECT_LT(n, 693);
  double minD2 = INFINITY;
  for (int64_t i = 0; i < n; ++i)
    for (int64_t j = i + 1; j < n; ++j) {
      const Point3 a{s.positions[3 * i], s.positions[3 * i + 1], s.positions[3 * i + 2]};
      const Point3 b{s.positions[3 * j], s.positions[3 * j + 1], s.positions[3 * j + 2]};
      minD2 = std::min(minD2, distance2(a, b));
    }
  EXPECT_GE(minD2, r * r);
  EXPECT_EQ(poissonDiskSample(kSoupV, kSoupF, r, 77).positions, s.positions);
  expectGeomError([] { poissonDiskSample(kSoupV, kSoupF, 0, 1); }, ErrorKind::Value, "radius");
  expectGeomError([] { poissonDiskSample(kSoupV, kSoupF, 1e-6, 1); }, ErrorKind::Value, "too small");
}

TEST(PointCloudSampling, SphereGenerator) {
  const PointCloud s = generateSphere(500, 3.0, {1, 2, 3});
  ASSERT_EQ(s.size(), 500);
  for (int64_t i = 0; i < s.size(); ++i) EXPECT_NEAR(distance(s.point(i), {1, 2, 3}), 3.0, 1e-12);
  // equal-area bands: z is uniform, so the mean of z is the center's
  double zsum = 0;
  for (int64_t i = 0; i < s.size(); ++i) zsum += s.point(i)[2] - 3;
  EXPECT_NEAR(zsum / 500, 0, 1e-12);
  EXPECT_EQ(generateSphere(500, 3.0, {1, 2, 3}, 9).positions(), generateSphere(500, 3.0, {1, 2, 3}, 9).positions());
  EXPECT_NE(generateSphere(500, 3.0, {1, 2, 3}, 9).positions(), s.positions());
  EXPECT_EQ(generateSphere(0, 1).size(), 0);
  expectGeomError([] { generateSphere(10, 0); }, ErrorKind::Value, "radius");
  expectGeomError([] { generateSphere(-1, 1); }, ErrorKind::Value, "count");
}

// ---------------------------------------------------------------- files

TEST(PointCloudIO, RoundTripsAreExact) {
  TempDir tmp;
  PointCloud c = randomCloud(200, 4, false);
  c.addPoint(1e-300, -1e300, 0.1);
  c.addPoint(0, -0.0, 123456789.123456789);
  for (const char* name : {"a.xyz", "a.pts", "a.ply", "A.PLY"}) {
    writePointCloud(c, tmp.file(name));
    EXPECT_EQ(readPointCloud(tmp.file(name)).positions(), c.positions()) << name;
  }
  writePointCloud(c, tmp.file("ascii.ply"), PointFileFormat::PlyAscii);
  EXPECT_EQ(readPointCloud(tmp.file("ascii.ply")).positions(), c.positions());
  std::ifstream in(tmp.file("ascii.ply"));
  std::string first;
  std::getline(in, first);
  std::getline(in, first);
  EXPECT_EQ(first, "format ascii 1.0");
  writePointCloud(PointCloud(), tmp.file("empty.ply"));
  EXPECT_EQ(readPointCloud(tmp.file("empty.ply")).size(), 0);
}

TEST(PointCloudIO, TextFormatsRules) {
  TempDir tmp;
  const std::string xyz = tmp.write("c.xyz",
                                    "# a comment\n"
                                    "1 2 3 0.5 255 0 0\r\n"
                                    "\n"
                                    "4,5,6   # trailing comment\n"
                                    "  -7\t8e0 9.5\n");
  EXPECT_EQ(readPointCloud(xyz).positions(), (std::vector<double>{1, 2, 3, 4, 5, 6, -7, 8, 9.5}));
  const std::string pts = tmp.write("c.pts", "2\n1 2 3 10\n4 5 6 11\n1\n7 8 9\n");
  EXPECT_EQ(readPointCloud(pts).positions(), (std::vector<double>{1, 2, 3, 4, 5, 6, 7, 8, 9}));
  const std::string ptsNoCount = tmp.write("n.pts", "1 2 3\n");
  EXPECT_EQ(readPointCloud(ptsNoCount).size(), 1);

  const std::string bad = tmp.write("bad.xyz", "1 2 3\n4 five 6\n");
  expectGeomError([&] { readPointCloud(bad); }, ErrorKind::IO, bad + ":2: 'five' is not a number");
  const std::string shortLine = tmp.write("short.xyz", "1 2 3\n\n# x\n4 5\n");
  expectGeomError([&] { readPointCloud(shortLine); }, ErrorKind::IO, shortLine + ":4: expected x y z, found 2 values");
  const std::string nan = tmp.write("nan.xyz", "1 2 nan\n");
  expectGeomError([&] { readPointCloud(nan); }, ErrorKind::IO, nan + ":1: 'nan' is not a finite number");
  const std::string few = tmp.write("few.pts", "3\n1 2 3\n4 5 6\n");
  expectGeomError([&] { readPointCloud(few); }, ErrorKind::IO, few + ":3: expected 3 points after the count on line 1, found 2");
  const std::string many = tmp.write("many.pts", "1\n1 2 3\n4 5 6\n");
  expectGeomError([&] { readPointCloud(many); }, ErrorKind::IO, many + ":3: more points than the count 1 on line 1");
  expectGeomError([&] { readPointCloud(tmp.file("missing.xyz")); }, ErrorKind::IO, "missing.xyz: cannot open");
  expectGeomError([&] { readPointCloud(tmp.file("x.obj")); }, ErrorKind::IO, "unknown point-cloud file extension '.obj'");
  expectGeomError([&] { writePointCloud(PointCloud(), (tmp.dir / "no" / "dir.xyz").string()); }, ErrorKind::IO,
                  "cannot open for writing");
}

TEST(PointCloudIO, PlyReaderSkipsOtherDataAndReportsLines) {
  TempDir tmp;
  const std::string ascii = tmp.write("m.ply",
                                      "ply\n"
                                      "format ascii 1.0\n"
                                      "comment made by hand\n"
                                      "element camera 1\n"
                                      "property list uchar float view\n"
                                      "element vertex 3\n"
                                      "property float y\n"
                                      "property uchar red\n"
                                      "property float x\n"
                                      "property list uchar int tags\n"
                                      "property double z\n"
                                      "element face 1\n"
                                      "property list uchar int vertex_indices\n"
                                      "end_header\n"
                                      "2 0.5 0.25\n"
                                      "1 255 2 0 3.5\n"
                                      "4 0 5 2 7 8 6\n"
                                      "7 1 8 1 0 9\n"
                                      "3 0 1 2\n");
  EXPECT_EQ(readPointCloud(ascii).positions(), (std::vector<double>{2, 1, 3.5, 5, 4, 6, 8, 7, 9}));

  // binary little endian: float x y z, a uchar, then faces
  std::string bin = "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar flag\nelement face 1\nproperty list uchar int vertex_indices\n"
                    "end_header\n";
  auto putFloat = [&](float f) { bin.append(reinterpret_cast<const char*>(&f), 4); };
  for (float f : {1.5f, 2.0f, -3.0f}) putFloat(f);
  bin.push_back(7);
  for (float f : {4.0f, 0.25f, 6.0f}) putFloat(f);
  bin.push_back(1);
  const std::string b = tmp.write("b.ply", bin);
  EXPECT_EQ(readPointCloud(b).positions(), (std::vector<double>{1.5, 2, -3, 4, 0.25, 6}));
  const std::string truncated = tmp.write("t.ply", bin.substr(0, bin.size() - 3));
  expectGeomError([&] { readPointCloud(truncated); }, ErrorKind::IO,
                  truncated + ":11: unexpected end of file in the binary data: vertex 1 of 2");

  const std::string noZ = tmp.write("noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                                               "property float y\nend_header\n1 2\n");
  expectGeomError([&] { readPointCloud(noZ); }, ErrorKind::IO, noZ + ":6: the PLY vertex element has no 'z' property");
  const std::string badType = tmp.write("bt.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n");
  expectGeomError([&] { readPointCloud(badType); }, ErrorKind::IO, badType + ":4: unknown PLY property type 'quad'");
  const std::string shortRow = tmp.write("sr.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                                   "property float y\nproperty float z\nend_header\n1 2 3\n4 5\n");
  expectGeomError([&] { readPointCloud(shortRow); }, ErrorKind::IO, shortRow + ":9: vertex 1: too few values");
  const std::string missingRow = tmp.write("mr.ply", "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\n"
                                                     "property float y\nproperty float z\nend_header\n1 2 3\n");
  expectGeomError([&] { readPointCloud(missingRow); }, ErrorKind::IO, missingRow + ":8: unexpected end of file: vertex 1 of 2");
  const std::string notPly = tmp.write("np.ply", "hello\n");
  expectGeomError([&] { readPointCloud(notPly); }, ErrorKind::IO, notPly + ":1: not a PLY file");
  const std::string noEnd = tmp.write("ne.ply", "ply\nformat ascii 1.0\nelement vertex 0\n");
  expectGeomError([&] { readPointCloud(noEnd); }, ErrorKind::IO, noEnd + ":3: PLY header has no 'end_header'");
}
