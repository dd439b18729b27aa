// A uniform node grid for finite-difference fields: tgLang's `fdmGrid<2>` and `fdmGrid<3>`
// (docs/grids.md).
//
// n[a] nodes per axis at origin + i * h (h = length / (n - 1), the same on every axis), so
// the nodes span the square (cube) [origin, origin + length] corner to corner. A field is
// one double per node, stored x-major: node (i, j) of a 2-D grid is value i * ny + j and
// node (i, j, k) of a 3-D one (i * ny + j) * nz + k, so a field read as an array of shape
// [nx, ny] (or [nx, ny, nz]) is indexed phi[i, j] with i along x.
//
// Shapes: closed curves (2-D, as segments) or closed triangle surfaces (3-D) whose inside
// is the region an odd number of them encloses (even-odd rule; holes work). Nodes exactly on a curve count as inside and
// get distance 0; the decisions are exact (orient2d), so a node on the boundary is found
// on it whatever the rounding of the curve's coordinates.
//
// Signed distance to the shapes' boundary, negative inside:
// - FastMarching (the default): exact point-to-segment distances in a band of nodes
//   within 1.5 h of the curves, then Sethian's fast marching outwards with the
//   second-order upwind stencil where two known nodes line up (first order elsewhere).
// - Heat (Crane, Weischedel & Wardetzky 2013): heat from the curves diffused for t = h^2
//   ((I - t L) u = u0), its normalised negative gradient X, then the Poisson problem
//   L phi = div X, shifted to the exact distances of the band. Smooth, and slightly
//   biased (docs/grids.md). Both sparse factorisations depend only on the grid: they are
//   made on first use and kept for every later call on the same grid (copies share them).
#pragma once
#include <array>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "geom/point3.h"

namespace tg::geom {

enum class DistanceMethod { FastMarching, Heat };

class FdmGrid {
 public:
  explicit FdmGrid(int dim = 2);

  // n nodes per axis over [origin, origin + length]; GeomError(Value) unless length is
  // finite and positive and 2 <= n, GeomError(Memory) for more than maxNodes nodes.
  void initializeUniform(const Point3& origin, double length, int64_t n, int64_t maxNodes);

  int dimension() const { return dim_; }
  bool initialized() const { return h_ > 0; }
  const std::array<int64_t, 3>& dims() const { return n_; }  // unused axes: 1
  double spacing() const { return h_; }
  const Point3& origin() const { return origin_; }
  int64_t nodeCount() const { return n_[0] * n_[1] * n_[2]; }
  Point3 node(int64_t i, int64_t j, int64_t k = 0) const;

  // ---- shapes
  // A closed 2-D curve: positions [N, 3] (z ignored), edges [E, 2]. GeomError(Value) for a
  // 3-D grid, a curve that is not closed (a node not on exactly two edge ends: an open end
  // or a branch), or no edges.
  void addCurve(const std::vector<double>& positions, const std::vector<int64_t>& edges);
  // A closed triangle surface (3-D grids): positions [V, 3], triangles [F, 3]; every edge on
  // exactly two triangles (GeomError(Value) otherwise: a hole, a fin, no faces). Inside as
  // for curves: what an odd number of surfaces enclose (fdm_surface.cpp).
  void addSurface(const std::vector<double>& positions, const std::vector<int64_t>& triangles);
  int64_t shapeCount() const { return shapes_; }
  // 1 for nodes inside a shape or on its boundary, per node in field order.
  const std::vector<uint8_t>& insideMask() const { return mask_; }

  // ---- fields
  std::vector<double> distanceField(DistanceMethod method = DistanceMethod::FastMarching) const;
  // Central differences inside, one-sided at the sides: [nodeCount(), dim] values.
  std::vector<double> gradient(const std::vector<double>& field) const;

  size_t byteSize() const;
  std::string describe() const;  // "fdmGrid<2>(256x256 nodes, h=0.0047, 1 shape)"

 private:
  int64_t index(int64_t i, int64_t j, int64_t k) const { return (i * n_[1] + j) * n_[2] + k; }
  // Exact distances to the nearest segment for nodes within R of one (infinity elsewhere;
  // 0 on a boundary).
  std::vector<double> bandDistances(double R) const;
  void surfaceBand(double R, std::vector<double>& d) const;  // fdm_surface.cpp
  double surfaceDistance(const Point3& p) const;             // to the nearest triangle (fdm_surface.cpp)
  double exactDistance(int64_t node) const;                  // to the nearest shape element
  void markOnVerticalTriangle(const double* a, const double* b, const double* c);
  std::vector<double> fastMarching() const;
  std::vector<double> heatDistance() const;
  void applySign(std::vector<double>& d) const;
  void requireShapes(const char* what) const;

  int dim_;
  Point3 origin_{0, 0, 0};
  double h_ = 0;
  std::array<int64_t, 3> n_{1, 1, 1};
  std::vector<double> segments_;  // x0 y0 x1 y1 per boundary segment, every shape's (2-D)
  std::vector<double> triangles_; // 9 doubles per boundary triangle (3-D)
  std::vector<uint8_t> inside_;   // per node: parity of enclosing shapes, or on a boundary
  std::vector<uint8_t> onBoundary_;
  std::vector<uint8_t> mask_;     // inside_ or onBoundary_
  int64_t shapes_ = 0;
  struct HeatSolver;  // heat_distance.cpp: the two factorisations
  struct HeatCache {
    std::mutex mutex;
    std::shared_ptr<const HeatSolver> solver;
    HeatCache() = default;
    HeatCache(const HeatCache& o) : solver(o.solver) {}
    HeatCache& operator=(const HeatCache& o) {
      if (this != &o) solver = o.solver;
      return *this;
    }
  };
  mutable HeatCache heat_;
};

}  // namespace tg::geom
