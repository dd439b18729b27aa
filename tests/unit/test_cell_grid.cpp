// Unit tests: geom::CellGrid (lineGrid / squareGrid / cubeGrid): ids, location, refinement
// with 2:1 balance, coarsening, and the finite-volume face sum against hand-computed values
// and its conservation on adaptive grids.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <set>
#include <string>
#include <vector>

#include "geom/cell_grid.h"
#include "geom/geom_error.h"

using namespace tg::geom;

namespace {

constexpr int64_t kBig = int64_t{1} << 40;

CellGrid uniform(int dim, double L, double h) {
  CellGrid g(dim);
  g.initializeUniform({0, 0, 0}, {L, L, L}, h, kBig);
  return g;
}

// 2:1 face balance over every face of every cell.
void expectBalanced(const CellGrid& g) {
  for (int64_t c = 0; c < g.cellCount(); ++c)
    for (int64_t nb : g.faceNeighbors(c)) ASSERT_LE(std::abs(g.level(c) - g.level(nb)), 1) << c << " " << nb;
}

// Face neighbours are mutual.
void expectSymmetric(const CellGrid& g) {
  for (int64_t c = 0; c < g.cellCount(); ++c)
    for (int64_t nb : g.faceNeighbors(c)) {
      const auto back = g.faceNeighbors(nb);
      ASSERT_NE(std::find(back.begin(), back.end(), c), back.end()) << c << " -> " << nb;
    }
}

TEST(CellGrid, UniformIdsAreXFastestAndLocateIsHalfOpen) {
  CellGrid g = uniform(2, 1.0, 0.25);
  EXPECT_EQ(g.cellCount(), 16);
  EXPECT_EQ(g.locate({0.3, 0.6, 0}), 1 + 4 * 2);
  EXPECT_EQ(g.locate({0.25, 0.0, 0}), 1);  // on a face: the upper cell
  EXPECT_EQ(g.locate({1.0, 1.0, 0}), 15);  // the grid's upper side belongs to the last cell
  EXPECT_EQ(g.locate({1.0000001, 0.5, 0}), -1);
  EXPECT_EQ(g.locate({NAN, 0.5, 0}), -1);
  const Point3 c = g.center(9);
  EXPECT_DOUBLE_EQ(c[0], 0.375);
  EXPECT_DOUBLE_EQ(c[1], 0.625);
  EXPECT_EQ(g.faceNeighbors(0), (std::vector<int64_t>{1, 4}));
  EXPECT_EQ(g.faceNeighbors(5), (std::vector<int64_t>{4, 6, 1, 9}));
}

TEST(CellGrid, LengthOverHRoundsUpUnlessWhole) {
  CellGrid a(3);
  a.initializeUniform({0, 0, 0}, {1, 1, 1}, 1.0 / 16, kBig);
  EXPECT_EQ(a.cellCount(), 4096);
  CellGrid b(1);
  b.initializeUniform({0, 0, 0}, {4.0000001, 0, 0}, 0.1, kBig);
  EXPECT_EQ(b.cellCount(), 41);
  EXPECT_DOUBLE_EQ(b.size(40), 0.1);
}

TEST(CellGrid, BadSizesAndBudgetsAreErrors) {
  CellGrid g(2);
  EXPECT_THROW(g.initializeUniform({0, 0, 0}, {1, 1, 1}, 0.0, kBig), GeomError);
  EXPECT_THROW(g.initializeUniform({0, 0, 0}, {-1, 1, 1}, 0.1, kBig), GeomError);
  EXPECT_THROW(g.initializeUniform({0, 0, 0}, {1, 1, 1}, NAN, kBig), GeomError);
  try {
    g.initializeUniform({0, 0, 0}, {1, 1, 1}, 1e-4, 1000);
    ADD_FAILURE();
  } catch (const GeomError& e) {
    EXPECT_EQ(e.kind, ErrorKind::Memory);
  }
  g.initializeUniform({0, 0, 0}, {1, 1, 1}, 0.5, kBig);
  EXPECT_THROW(g.level(4), GeomError);
  EXPECT_THROW(g.refine({0, 1, 2, 3}, 8), GeomError);
  EXPECT_EQ(g.cellCount(), 4);  // unchanged by the refused refinement
}

TEST(CellGrid, RefineKeepsFaceBalanceAndCoarsenUndoesIt) {
  for (int dim = 1; dim <= 3; ++dim) {
    CellGrid g = uniform(dim, 1.0, 0.25);
    const int64_t base = g.cellCount();
    // refine the cell at the origin corner four times: the ripple must keep 2:1
    for (int round = 0; round < 4; ++round) g.refine({g.locate({0.01, 0.01, 0.01})}, kBig);
    expectBalanced(g);
    expectSymmetric(g);
    EXPECT_EQ(g.maxLevel(), 4);
    const auto per = g.cellsPerLevel();
    EXPECT_EQ(std::accumulate(per.begin(), per.end(), int64_t{0}), g.cellCount());
    // locate agrees with the cells' boxes
    for (int64_t c = 0; c < g.cellCount(); ++c) EXPECT_EQ(g.locate(g.center(c)), c);
    // coarsen everything, level by level, until the base is back
    for (int round = 0; round < 8 && g.cellCount() > base; ++round) {
      std::vector<int64_t> all(static_cast<size_t>(g.cellCount()));
      std::iota(all.begin(), all.end(), 0);
      g.coarsen(all);
      expectBalanced(g);
    }
    EXPECT_EQ(g.cellCount(), base) << dim;
  }
}

TEST(CellGrid, FaceSumOnAUniformGridIsTheFivePointStencil) {
  CellGrid g = uniform(2, 1.0, 0.25);
  std::vector<double> T(16);
  for (int i = 0; i < 16; ++i) T[static_cast<size_t>(i)] = i * i * 0.5;
  g.clearBoundaryConditions();
  auto S = g.applyFaceSum(T.data(), 16, 0.25);
  // cell 5 (1,1) is interior: sum of neighbours minus 4 T
  EXPECT_DOUBLE_EQ(S[5], T[4] + T[6] + T[1] + T[9] - 4 * T[5]);
  // corner 0, zero-flux sides: two neighbours only
  EXPECT_DOUBLE_EQ(S[0], T[1] + T[4] - 2 * T[0]);
  // Dirichlet g on every side: 2 (g - T) per boundary face
  g.setBoundaryConditionAll({BoundaryKind::Dirichlet, 3.0});
  S = g.applyFaceSum(T.data(), 16, 0.25);
  EXPECT_DOUBLE_EQ(S[0], (T[1] - T[0]) + (T[4] - T[0]) + 2 * (3.0 - T[0]) + 2 * (3.0 - T[0]));
  // Neumann q on the low x side: h q there
  g.clearBoundaryConditions();
  g.setBoundaryCondition(0, {BoundaryKind::Neumann, 2.0});
  S = g.applyFaceSum(T.data(), 16, 0.25);
  EXPECT_DOUBLE_EQ(S[4], (T[5] - T[4]) + (T[0] - T[4]) + (T[8] - T[4]) + 0.25 * 2.0);
  EXPECT_THROW(g.applyFaceSum(T.data(), 15, 0.25), GeomError);
}

TEST(CellGrid, FaceSumConservesOnAdaptiveGrids) {
  for (int dim = 2; dim <= 3; ++dim) {
    CellGrid g = uniform(dim, 1.0, 0.125);
    for (int round = 0; round < 3; ++round) {
      std::vector<int64_t> near;
      for (int64_t c = 0; c < g.cellCount(); ++c) {
        const Point3 p = g.center(c);
        double r = 0;
        for (int a = 0; a < dim; ++a) r += (p[static_cast<size_t>(a)] - 0.5) * (p[static_cast<size_t>(a)] - 0.5);
        if (std::fabs(std::sqrt(r) - 0.3) < g.size(c)) near.push_back(c);
      }
      g.refine(near, kBig);
    }
    expectBalanced(g);
    expectSymmetric(g);
    std::vector<double> T(static_cast<size_t>(g.cellCount()));
    for (int64_t c = 0; c < g.cellCount(); ++c) T[static_cast<size_t>(c)] = std::sin(7.0 * g.center(c)[0]) + g.center(c)[1];
    const auto S = g.applyFaceSum(T.data(), g.cellCount(), 0.125);
    double total = 0, scale = 0;
    for (int64_t c = 0; c < g.cellCount(); ++c) {
      total += std::pow(g.size(c), dim) * S[static_cast<size_t>(c)];
      scale += std::pow(g.size(c), dim) * std::fabs(S[static_cast<size_t>(c)]);
    }
    EXPECT_LT(std::fabs(total), 1e-12 * scale) << dim;  // zero-flux sides: nothing leaves
    // a linear field has zero Laplacian in the interior of a uniform region
    std::vector<double> lin(T.size());
    for (int64_t c = 0; c < g.cellCount(); ++c) lin[static_cast<size_t>(c)] = 2 * g.center(c)[0] - g.center(c)[1];
    const auto L = g.applyFaceSum(lin.data(), g.cellCount(), 0.125);
    const int64_t mid = g.locate({0.5, 0.5, 0.5});
    EXPECT_NEAR(L[static_cast<size_t>(mid)], 0.0, 1e-12);
  }
}

TEST(CellGrid, CopiesAreIndependent) {
  CellGrid a = uniform(3, 1.0, 0.5);
  CellGrid b = a;
  b.refine({0}, kBig);
  EXPECT_EQ(a.cellCount(), 8);
  EXPECT_EQ(b.cellCount(), 15);
  std::vector<double> T(8, 1.0);
  EXPECT_EQ(a.applyFaceSum(T.data(), 8, 0.5).size(), 8u);
}

}  // namespace
