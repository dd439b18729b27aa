// Unit tests: geom::FdmGrid (exact inside tests, nodes on the boundary, fast-marching
// accuracy against exact distances) and the NACA generators (codes, the generator's own
// mean line against the analytic one, the 5-digit constants against NACA's tables).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "geom/fdm_grid.h"
#include "geom/geom_error.h"
#include "geom/naca.h"

using namespace tg::geom;

namespace {

const double kPi = 3.14159265358979323846;

void addPolygon(FdmGrid& g, const std::vector<std::array<double, 2>>& pts) {
  std::vector<double> P;
  std::vector<int64_t> E;
  for (size_t k = 0; k < pts.size(); ++k) {
    P.insert(P.end(), {pts[k][0], pts[k][1], 0.0});
    E.insert(E.end(), {static_cast<int64_t>(k), static_cast<int64_t>((k + 1) % pts.size())});
  }
  g.addCurve(P, E);
}

TEST(FdmGrid, NodesOnTheBoundaryAreInsideWithDistanceZero) {
  FdmGrid g(2);
  g.initializeUniform({0, 0, 0}, 1.0, 11, 1 << 20);  // h = 0.1: the square's sides pass through nodes
  addPolygon(g, {{0.2, 0.2}, {0.8, 0.2}, {0.8, 0.8}, {0.2, 0.8}});
  const auto& in = g.insideMask();
  const auto d = g.distanceField();
  auto at = [&](int i, int j) { return static_cast<size_t>(i * 11 + j); };
  EXPECT_EQ(in[at(2, 5)], 1);  // on the left side
  EXPECT_EQ(in[at(2, 2)], 1);  // a corner
  EXPECT_EQ(in[at(5, 5)], 1);
  EXPECT_EQ(in[at(1, 5)], 0);
  EXPECT_EQ(in[at(9, 9)], 0);
  EXPECT_EQ(d[at(2, 5)], 0.0);
  EXPECT_EQ(d[at(8, 8)], 0.0);
  EXPECT_NEAR(d[at(4, 5)], -0.2, 1e-12);  // marched from the left side: a plane front, exact
  EXPECT_NEAR(d[at(5, 5)], -0.3, 0.25 * 0.1);  // the centre, where four fronts meet: O(h)
  EXPECT_NEAR(d[at(0, 5)], 0.2, 1e-12);
}

TEST(FdmGrid, EvenOddRuleMakesHoles) {
  FdmGrid g(2);
  g.initializeUniform({0, 0, 0}, 1.0, 21, 1 << 20);
  addPolygon(g, {{0.1, 0.1}, {0.9, 0.1}, {0.9, 0.9}, {0.1, 0.9}});
  addPolygon(g, {{0.4, 0.4}, {0.6, 0.4}, {0.6, 0.6}, {0.4, 0.6}});
  const auto& in = g.insideMask();
  EXPECT_EQ(in[static_cast<size_t>(4 * 21 + 4)], 1);   // (0.2, 0.2): in the ring
  EXPECT_EQ(in[static_cast<size_t>(10 * 21 + 10)], 0); // (0.5, 0.5): in the hole
  EXPECT_EQ(g.shapeCount(), 2);
}

TEST(FdmGrid, OpenOrBranchedCurvesAreRefused) {
  FdmGrid g(2);
  g.initializeUniform({0, 0, 0}, 1.0, 5, 1 << 20);
  EXPECT_THROW(g.addCurve({0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 1, 1, 2}), GeomError);  // open
  EXPECT_THROW(g.addCurve({0, 0, 0, 1, 0, 0}, {0, 0}), GeomError);                // a loop on itself
  EXPECT_THROW(g.addCurve({}, {}), GeomError);
  EXPECT_THROW(g.distanceField(), GeomError);  // no shape
  FdmGrid big(2);
  EXPECT_THROW(big.initializeUniform({0, 0, 0}, 1.0, 100000, 1 << 20), GeomError);
  EXPECT_THROW(big.initializeUniform({0, 0, 0}, -1.0, 10, 1 << 20), GeomError);
  EXPECT_THROW(big.initializeUniform({0, 0, 0}, 1.0, 1, 1 << 20), GeomError);
}

// Second-order marching: outside a circle the error falls like h^2 (it is a fraction of a
// percent of h at n = 256); the centre, where fronts meet, keeps an O(h) error.
TEST(FdmGrid, FastMarchingIsSecondOrderOutsideACircle) {
  double previous = 0;
  for (int n : {65, 129, 257}) {
    FdmGrid g(2);
    g.initializeUniform({0, 0, 0}, 1.0, n, 1 << 24);
    std::vector<std::array<double, 2>> pts;
    for (int k = 0; k < 2048; ++k) pts.push_back({0.5 + 0.3 * std::cos(2 * kPi * k / 2048), 0.5 + 0.3 * std::sin(2 * kPi * k / 2048)});
    addPolygon(g, pts);
    const auto d = g.distanceField();
    const double h = g.spacing();
    double worstOut = 0, worst = 0;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        const double exact = std::hypot(i * h - 0.5, j * h - 0.5) - 0.3;
        const double e = std::fabs(d[static_cast<size_t>(i * n + j)] - exact);
        worst = std::max(worst, e);
        if (exact > 0) worstOut = std::max(worstOut, e);
      }
    EXPECT_LT(worstOut, 0.02 * h) << n;
    EXPECT_LT(worst, 0.3 * h) << n;
    if (previous > 0) EXPECT_LT(worstOut, 0.35 * previous) << n;  // ~ h^2: a quarter per halving
    previous = worstOut;
  }
}

// The heat method: close to the exact distance (its known bias: a fraction of a cell on
// average), the right sign everywhere, and the same field on a second call, which reuses
// the factorisations.
TEST(FdmGrid, HeatMethodIsCloseAndReusesItsFactorisations) {
  FdmGrid g(2);
  g.initializeUniform({0, 0, 0}, 1.0, 129, 1 << 24);
  std::vector<std::array<double, 2>> pts;
  for (int k = 0; k < 1024; ++k) pts.push_back({0.5 + 0.3 * std::cos(2 * kPi * k / 1024), 0.5 + 0.3 * std::sin(2 * kPi * k / 1024)});
  addPolygon(g, pts);
  const auto d = g.distanceField(DistanceMethod::Heat);
  const double h = g.spacing();
  double sum = 0;
  bool signs = true;
  for (int i = 0; i < 129; ++i)
    for (int j = 0; j < 129; ++j) {
      const double exact = std::hypot(i * h - 0.5, j * h - 0.5) - 0.3;
      const double v = d[static_cast<size_t>(i * 129 + j)];
      sum += std::fabs(v - exact);
      if (std::fabs(exact) > h && (v < 0) != (exact < 0)) signs = false;
    }
  EXPECT_LT(sum / (129.0 * 129.0), 0.3 * h);
  EXPECT_TRUE(signs);
  FdmGrid copy = g;  // shares the factorisations
  EXPECT_EQ(copy.distanceField(DistanceMethod::Heat), d);
  EXPECT_EQ(g.distanceField(DistanceMethod::Heat), d);
}

TEST(FdmGrid, GradientOfALinearFieldIsExact) {
  FdmGrid g(2);
  g.initializeUniform({0, 0, 0}, 2.0, 9, 1 << 20);
  std::vector<double> f(81);
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) f[static_cast<size_t>(i * 9 + j)] = 3.0 * i * g.spacing() - 2.0 * j * g.spacing();
  const auto gr = g.gradient(f);
  for (size_t k = 0; k < 81; ++k) {
    EXPECT_NEAR(gr[2 * k], 3.0, 1e-12);
    EXPECT_NEAR(gr[2 * k + 1], -2.0, 1e-12);
  }
}

// ---------------------------------------------------------------- 3-D surfaces

// An axis-aligned box [-0.25, 0.25]^3 as 12 triangles, outward.
void addBox(FdmGrid& g) {
  std::vector<double> P;
  for (int k = 0; k < 8; ++k) P.insert(P.end(), {k & 1 ? 0.25 : -0.25, k & 2 ? 0.25 : -0.25, k & 4 ? 0.25 : -0.25});
  const std::vector<int64_t> T{0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5};
  g.addSurface(P, T);
}

TEST(FdmGrid3, NodesOnABoxAreFoundOnItWhateverTheFace) {
  FdmGrid g(3);
  g.initializeUniform({-0.5, -0.5, -0.5}, 1.0, 9, 1 << 20);  // h = 0.125: the faces pass through nodes
  addBox(g);
  const auto& m = g.insideMask();
  int64_t count = 0;
  for (uint8_t v : m) count += v;
  EXPECT_EQ(count, 125);  // 5^3 nodes in [-0.25, 0.25]^3, the 98 on the faces included
  const auto d = g.distanceField();
  auto at = [](int i, int j, int k) { return static_cast<size_t>((i * 9 + j) * 9 + k); };
  for (int i = 2; i <= 6; ++i) EXPECT_EQ(d[at(i, 2, 4)], 0.0) << i;  // on the y = -0.25 face
  EXPECT_EQ(d[at(6, 6, 6)], 0.0);                                   // a corner
  EXPECT_NEAR(d[at(1, 4, 4)], 0.125, 1e-12);
  EXPECT_LT(d[at(4, 4, 4)], -0.2);
}

TEST(FdmGrid3, FastMarchingAroundASphereIsWithinACellAndTheHeatMethodClose) {
  // an octahedron subdivided three times and pushed onto the sphere of radius 0.3
  std::vector<std::array<double, 3>> V{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::vector<std::array<int64_t, 3>> F{{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  for (int level = 0; level < 4; ++level) {
    std::map<std::pair<int64_t, int64_t>, int64_t> mid;
    auto midpoint = [&](int64_t a, int64_t b) {
      auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      std::array<double, 3> p{V[a][0] + V[b][0], V[a][1] + V[b][1], V[a][2] + V[b][2]};
      const double l = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      V.push_back({p[0] / l, p[1] / l, p[2] / l});
      return mid[key] = static_cast<int64_t>(V.size() - 1);
    };
    std::vector<std::array<int64_t, 3>> next;
    for (const auto& f : F) {
      const int64_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.insert(next.end(), {{f[0], a, c}, {a, f[1], b}, {c, b, f[2]}, {a, b, c}});
    }
    F = next;
  }
  std::vector<double> P;
  for (const auto& v : V) P.insert(P.end(), {0.3 * v[0], 0.3 * v[1], 0.3 * v[2]});
  std::vector<int64_t> T;
  for (const auto& f : F) T.insert(T.end(), f.begin(), f.end());
  FdmGrid g(3);
  g.initializeUniform({-0.5, -0.5, -0.5}, 1.0, 41, 1 << 24);
  g.addSurface(P, T);
  const double h = g.spacing();
  for (auto method : {DistanceMethod::FastMarching, DistanceMethod::Heat}) {
    const auto d = g.distanceField(method);
    double worst = 0, sum = 0;
    for (int i = 0; i < 41; ++i)
      for (int j = 0; j < 41; ++j)
        for (int k = 0; k < 41; ++k) {
          const double exact = std::sqrt(std::pow(i * h - 0.5, 2) + std::pow(j * h - 0.5, 2) + std::pow(k * h - 0.5, 2)) - 0.3;
          const double e = std::fabs(d[static_cast<size_t>((i * 41 + j) * 41 + k)] - exact);
          worst = std::max(worst, e);
          sum += e;
        }
    const double mean = sum / (41.0 * 41 * 41);
    if (method == DistanceMethod::FastMarching) {
      EXPECT_LT(worst, 0.6 * h);
      EXPECT_LT(mean, 0.05 * h);
    } else {
      EXPECT_LT(mean, 0.5 * h);
    }
  }
}

TEST(FdmGrid3, OpenSurfacesAndWrongDimensionsAreRefused) {
  FdmGrid g(3);
  g.initializeUniform({0, 0, 0}, 1.0, 5, 1 << 20);
  EXPECT_THROW(g.addSurface({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 2}), GeomError);  // one triangle: open
  EXPECT_THROW(g.addCurve({0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 1, 1, 2, 2, 0}), GeomError);
  FdmGrid flat(2);
  flat.initializeUniform({0, 0, 0}, 1.0, 5, 1 << 20);
  EXPECT_THROW(addBox(flat), GeomError);
}

// ---------------------------------------------------------------- NACA

TEST(Naca, TheGeneratorsOwnMeanLineIsTheAnalyticOne) {
  struct Case {
    const char* series;
    const char* code;
  };
  for (const Case& c : {Case{"naca4", "2412"}, Case{"naca4", "4415"}, Case{"naca5", "23012"}, Case{"naca5", "23112"},
                        Case{"naca6", "63-412"}, Case{"naca6", "64A210"}}) {
    AirfoilOptions o;
    o.pointsPerSide = 80;
    const std::string s = c.series;
    const Airfoil a = s == "naca4" ? naca4(c.code, o) : s == "naca5" ? naca5(c.code, o) : naca6(c.code, o);
    const auto N = static_cast<int64_t>(a.positions.size() / 3);
    ASSERT_EQ(N, 2 * 80 - 2) << c.code;
    // node k on the upper side (from the trailing edge) pairs with node N - k on the lower
    for (int64_t k = 1; k < 79; ++k) {
      const double* u = &a.positions[static_cast<size_t>(3 * k)];
      const double* l = &a.positions[static_cast<size_t>(3 * ((N - k) % N))];
      const double x = 0.5 * (u[0] + l[0]), y = 0.5 * (u[1] + l[1]);
      EXPECT_NEAR(y, nacaMeanLine(c.series, c.code, x).y, 1e-6) << c.code << " x " << x;
    }
    // leading edge at the origin, closed trailing edge at (1, 0)
    const double* le = &a.positions[static_cast<size_t>(3 * 79)];
    EXPECT_NEAR(le[0], 0.0, 1e-15);
    EXPECT_NEAR(le[1], 0.0, 1e-15);
    EXPECT_NEAR(a.positions[0], 1.0, 1e-15);
    EXPECT_NEAR(a.positions[1], 0.0, 1e-12);
  }
}

TEST(Naca, FiveDigitConstantsMatchNacasTables) {
  // NACA 230: r = 0.2025, k1 = 15.957 (Abbott & von Doenhoff): the maximum camber at x = 0.15
  const double r = 0.2025, k1 = 15.957, p = 0.15;
  const double tabulated = k1 / 6 * (p * p * p - 3 * r * p * p + r * r * (3 - r) * p);
  EXPECT_NEAR(nacaMeanLine("naca5", "23012", p).y, tabulated, 2e-5);
  // aft of r the lines are straight, k1 r^3 (1 - x) / 6: against the tables' r and k1 for
  // 220 ... 250 within 1 % (NACA rounded r to four places, r^3 moves 0.6 %; its 210 row, k1 = 361.4, is
  // 3 % above thin-airfoil theory's 350.3 and is left out)
  const double rs[4] = {0.1260, 0.2025, 0.2900, 0.3910}, ks[4] = {51.64, 15.957, 6.643, 3.230};
  const char* codes[4] = {"22012", "23012", "24012", "25012"};
  for (int i = 0; i < 4; ++i) {
    const double table = ks[i] * rs[i] * rs[i] * rs[i] * 0.05 / 6;
    EXPECT_NEAR(nacaMeanLine("naca5", codes[i], 0.95).y / table, 1.0, 0.01) << codes[i];
  }
  // a = 1 mean line: y(0.5) = cl ln 2 / (4 pi)
  EXPECT_NEAR(nacaMeanLine("naca6", "63-212", 0.5).y, 0.2 * std::log(2.0) / (4 * kPi), 1e-12);
  EXPECT_DOUBLE_EQ(nacaMeanLine("naca6", "63A012", 0.3).y, 0.0);
  // 4-digit: m at p
  EXPECT_NEAR(nacaMeanLine("naca4", "2412", 0.4).y, 0.02, 1e-15);
}

TEST(Naca, BadCodesAreValueErrors) {
  AirfoilOptions o;
  for (const char* code : {"24x2", "241", "24120", "2012", "0212", "0000"}) EXPECT_THROW(naca4(code, o), GeomError) << code;
  for (const char* code : {"2301", "23212", "2x012"}) EXPECT_THROW(naca5(code, o), GeomError) << code;
  for (const char* code : {"62-012", "63B012", "63-2x2", "68-012", "66A012", "6"}) EXPECT_THROW(naca6(code, o), GeomError) << code;
  o.pointsPerSide = 2;
  EXPECT_THROW(naca4("0012", o), GeomError);
  try {
    naca4("24x2", AirfoilOptions{});
  } catch (const GeomError& e) {
    EXPECT_NE(std::string(e.what()).find("\"24x2\""), std::string::npos) << e.what();
  }
}

TEST(Naca, OpenTrailingEdgeKeepsTwoTrailingNodes) {
  AirfoilOptions o;
  o.pointsPerSide = 50;
  o.closedTrailingEdge = false;
  const Airfoil a = naca4("0012", o);
  EXPECT_EQ(a.positions.size() / 3, 2u * 50 - 1);
  const double* first = &a.positions[0];
  const double* last = &a.positions[a.positions.size() - 3];
  EXPECT_NEAR(first[1], -last[1], 1e-15);
  EXPECT_NEAR(first[1], 5 * 0.12 * (0.2969 - 0.1260 - 0.3516 + 0.2843 - 0.1015), 1e-12);  // 0.00126
}

}  // namespace
