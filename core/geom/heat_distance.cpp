// The heat method for distance on an fdm grid (Crane, Weischedel & Wardetzky, "Geodesics
// in Heat", 2013), with the grid's 5-point (7-point) Laplacian and insulated grid sides:
//
//   1. u0 = the hat max(0, 1 - d / h) of the exact distance d to the curves (1 on them);
//   2. (I - t L) u = u0 with t = 4 h^2. (Crane et al. recommend t = h^2; on a grid its
//      heat falls off by ~0.38 per cell, below double precision's resolution of the peak
//      some 40 cells out, and the noisy directions there cost accuracy everywhere as the
//      grid is refined: with t = h^2 the mean error near the curves grew from 0.07 h at
//      n = 129 to 0.7 h at n = 513. t = 4 h^2 (0.64 per cell) converges: 0.09 h at 513.);
//   3. X = -grad u / |grad u| at the nodes (central differences), turned round inside the
//      shapes (the inside test is known): X then points out of the shapes everywhere and
//      is continuous across the curves, so step 4 gives the signed distance directly,
//      with no kink to smear at the curves (the unsigned field's Poisson problem has a
//      line source there, which costs the unsigned variant ~0.5 h everywhere);
//   4. L phi = div X, div the negative adjoint of the edge gradient (so sum div X = 0 and
//      the Neumann problem is consistent); the constant is fixed by pinning node 0, then
//      phi is shifted so its mean over the band (nodes within 1.5 h of a curve) matches the
//      exact signed distances there.
//
// Both matrices depend only on the grid: their sparse LDL^T factorisations (Eigen,
// AMD ordering) are made once per grid and reused. In 3-D a direct factor fills in far
// too much (a 65^3 grid's would take gigabytes), so there the solves are conjugate
// gradients preconditioned by an incomplete Cholesky factorisation, itself made once.
#include <Eigen/IterativeLinearSolvers>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>
#include <algorithm>
#include <cmath>
#include <limits>

#include "geom/fdm_grid.h"
#include "geom/geom_error.h"

namespace tg::geom {

using SparseMatrix = Eigen::SparseMatrix<double>;
using Factorization = Eigen::SimplicialLDLT<SparseMatrix, Eigen::Lower, Eigen::AMDOrdering<int>>;

using Iterative = Eigen::ConjugateGradient<SparseMatrix, Eigen::Lower, Eigen::IncompleteCholesky<double, Eigen::Lower>>;

// One of the two systems: factorised (2-D) or by preconditioned conjugate gradients (3-D).
struct HeatSystem {
  bool direct = true;
  SparseMatrix matrix;  // kept: the iterative solver refers to it
  Factorization ldlt;
  Iterative cg;
  Eigen::VectorXd solve(const Eigen::VectorXd& b) const {
    if (direct) return ldlt.solve(b);
    return cg.solve(b);
  }
};

struct FdmGrid::HeatSolver {
  HeatSystem diffusion;  // (I - t L) h^2 / t = h^2 / t I + (degree - adjacency)
  HeatSystem poisson;    // -h^2 L with node 0 pinned (rows and columns of the others)
};

namespace {

constexpr double kTimeStepCells = 4.0;  // t = 4 h^2 (see above)

// The grid graph's Laplacian times -h^2 (degree on the diagonal, -1 per edge), plus
// `shift` on the diagonal; node `pinned` (or none: -1) removed.
SparseMatrix gridLaplacian(const std::array<int64_t, 3>& n, int dim, double shift, int64_t pinned) {
  const int64_t N = n[0] * n[1] * n[2];
  const std::array<int64_t, 3> stride{n[1] * n[2], n[2], 1};
  auto col = [&](int64_t v) { return pinned < 0 || v < pinned ? v : v - 1; };
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(N) * static_cast<size_t>(2 * dim + 1));
  for (int64_t v = 0; v < N; ++v) {
    if (v == pinned) continue;
    double degree = 0;
    for (int a = 0; a < dim; ++a) {
      const int64_t c = (v / stride[static_cast<size_t>(a)]) % n[static_cast<size_t>(a)];
      for (int dir = -1; dir <= 1; dir += 2) {
        if (c + dir < 0 || c + dir >= n[static_cast<size_t>(a)]) continue;
        const int64_t w = v + dir * stride[static_cast<size_t>(a)];
        degree += 1;
        if (w != pinned && w < v) t.emplace_back(static_cast<int>(col(v)), static_cast<int>(col(w)), -1.0);
      }
    }
    t.emplace_back(static_cast<int>(col(v)), static_cast<int>(col(v)), degree + shift);
  }
  const int64_t size = pinned < 0 ? N : N - 1;
  SparseMatrix m(static_cast<int>(size), static_cast<int>(size));
  m.setFromTriplets(t.begin(), t.end());  // lower triangle: what SimplicialLDLT<Lower> reads
  return m;
}

void prepare(HeatSystem& s, SparseMatrix&& m, bool direct, const char* what) {
  s.direct = direct;
  if (direct) {
    s.ldlt.compute(m);
    if (s.ldlt.info() != Eigen::Success) fail(ErrorKind::Memory, std::string("the heat method's ") + what + " factorisation failed");
  } else {
    s.cg.setTolerance(1e-12);
    s.cg.setMaxIterations(std::max<Eigen::Index>(1000, 4 * m.rows() / 1000));
    s.matrix = std::move(m);
    s.cg.compute(s.matrix);
    if (s.cg.info() != Eigen::Success) fail(ErrorKind::Memory, std::string("the heat method's ") + what + " preconditioner failed");
  }
}

}  // namespace

std::vector<double> FdmGrid::heatDistance() const {
  if (nodeCount() > int64_t{1} << 30) fail(ErrorKind::Value, "the heat method takes grids of up to 2^30 nodes");
  for (int a = 0; a < dim_; ++a)
    if (n_[static_cast<size_t>(a)] < 8)
      fail(ErrorKind::Value, "the heat method needs at least 8 nodes per axis (its heat spreads over ~4 cells); use \"fmm\" on smaller grids");
  std::shared_ptr<const HeatSolver> solver;
  {
    std::lock_guard<std::mutex> lock(heat_.mutex);
    if (!heat_.solver) {
      auto s = std::make_shared<HeatSolver>();
      const bool direct = dim_ == 2;
      prepare(s->diffusion, gridLaplacian(n_, dim_, 1.0 / kTimeStepCells, -1), direct, "diffusion");
      prepare(s->poisson, gridLaplacian(n_, dim_, 0.0, 0), direct, "Poisson");
      heat_.solver = std::move(s);
    }
    solver = heat_.solver;
  }
  const auto N = static_cast<size_t>(nodeCount());
  const std::vector<double> band = bandDistances(1.5 * h_);
  bool any = false;
  for (double b : band) any = any || b < std::numeric_limits<double>::infinity();
  if (!any) fail(ErrorKind::Value, "the heat method needs the shapes to pass within 1.5 h of a node (its heat starts there); use \"fmm\"");
  Eigen::VectorXd u0(static_cast<Eigen::Index>(N));
  for (size_t v = 0; v < N; ++v) u0[static_cast<Eigen::Index>(v)] = band[v] < h_ ? 1.0 - band[v] / h_ : 0.0;
  const Eigen::VectorXd u = solver->diffusion.solve(u0);

  // X = -grad u / |grad u|, central differences (one-sided at the sides)
  const std::array<int64_t, 3> stride{n_[1] * n_[2], n_[2], 1};
  std::vector<double> X(N * static_cast<size_t>(dim_), 0.0);
  for (int64_t v = 0; v < static_cast<int64_t>(N); ++v) {
    double g[3] = {0, 0, 0}, len2 = 0;
    for (int a = 0; a < dim_; ++a) {
      const int64_t st = stride[static_cast<size_t>(a)], c = (v / st) % n_[static_cast<size_t>(a)];
      const int64_t lo = c > 0 ? v - st : v, hi = c + 1 < n_[static_cast<size_t>(a)] ? v + st : v;
      g[a] = (u[hi] - u[lo]) / (static_cast<double>((hi - lo) / st) * h_);
      len2 += g[a] * g[a];
    }
    const double len = std::sqrt(len2);
    const double outward = inside_[static_cast<size_t>(v)] && !onBoundary_[static_cast<size_t>(v)] ? 1.0 : -1.0;
    if (len > 0)
      for (int a = 0; a < dim_; ++a) X[static_cast<size_t>(v) * static_cast<size_t>(dim_) + static_cast<size_t>(a)] = outward * g[a] / len;
  }
  // -h^2 div X, div the negative adjoint of the edge gradient (phi_w - phi_v) / h: an edge
  // v -> w along +a with X_e (the mean of its ends' X_a) adds X_e / h to div at v and
  // takes it from w, so -h^2 div X gets -h X_e at v and +h X_e at w.
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(N));
  for (int64_t v = 0; v < static_cast<int64_t>(N); ++v)
    for (int a = 0; a < dim_; ++a) {
      const int64_t st = stride[static_cast<size_t>(a)], c = (v / st) % n_[static_cast<size_t>(a)];
      if (c + 1 >= n_[static_cast<size_t>(a)]) continue;
      const int64_t w = v + st;
      const double flux = 0.5 * (X[static_cast<size_t>(v * dim_ + a)] + X[static_cast<size_t>(w * dim_ + a)]) * h_;
      rhs[v] -= flux;
      rhs[w] += flux;
    }
  // pinned node 0: phi_0 = 0, the others from the reduced system
  Eigen::VectorXd reduced = rhs.tail(static_cast<Eigen::Index>(N - 1));
  const Eigen::VectorXd phiRest = solver->poisson.solve(reduced);
  std::vector<double> phi(N);
  phi[0] = 0;
  for (size_t v = 1; v < N; ++v) phi[v] = phiRest[static_cast<Eigen::Index>(v - 1)];
  // shift to the band's exact signed distances
  double offset = 0;
  int64_t count = 0;
  for (size_t v = 0; v < N; ++v)
    if (band[v] < std::numeric_limits<double>::infinity()) {
      offset += (inside_[v] ? -band[v] : band[v]) - phi[v];
      ++count;
    }
  if (count) offset /= static_cast<double>(count);
  for (size_t v = 0; v < N; ++v) phi[v] += offset;
  return phi;  // signed
}

}  // namespace tg::geom
