// fdmGrid<3> shapes: closed triangle surfaces. The inside test shoots a ray along +z from
// every node column: a triangle covers a column when the column's (x, y) lies in its
// projection, decided exactly (orient2d) with the rasteriser's top-left rule on edges and
// vertices, so on a closed surface every sheet over a column is counted exactly once; the
// crossings' heights then give each node's parity, and a node within 1e-12 of the extent
// of a crossing counts as on the surface. The band's exact distances are point-to-triangle.
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "geom/fdm_grid.h"
#include "geom/geom_error.h"
#include "geom/predicates.h"

namespace tg::geom {

namespace {

using V3 = std::array<double, 3>;
V3 sub3(const V3& a, const V3& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double dot3(const V3& a, const V3& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

// Distance from p to the triangle abc (Ericson, Real-Time Collision Detection, 5.1.5).
double triangleDistance(const V3& p, const V3& a, const V3& b, const V3& c) {
  const V3 ab = sub3(b, a), ac = sub3(c, a), ap = sub3(p, a);
  auto dist = [&](const V3& q) { return std::sqrt(dot3(sub3(p, q), sub3(p, q))); };
  auto at = [&](double v, double w) { return V3{a[0] + v * ab[0] + w * ac[0], a[1] + v * ab[1] + w * ac[1], a[2] + v * ab[2] + w * ac[2]}; };
  const double d1 = dot3(ab, ap), d2 = dot3(ac, ap);
  if (d1 <= 0 && d2 <= 0) return dist(a);
  const V3 bp = sub3(p, b);
  const double d3 = dot3(ab, bp), d4 = dot3(ac, bp);
  if (d3 >= 0 && d4 <= d3) return dist(b);
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return dist(at(d1 / (d1 - d3), 0));
  const V3 cp = sub3(p, c);
  const double d5 = dot3(ab, cp), d6 = dot3(ac, cp);
  if (d6 >= 0 && d5 <= d6) return dist(c);
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return dist(at(0, d2 / (d2 - d6)));
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
    const double w = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return dist(V3{b[0] + w * (c[0] - b[0]), b[1] + w * (c[1] - b[1]), b[2] + w * (c[2] - b[2])});
  }
  const double denom = 1.0 / (va + vb + vc);
  return dist(at(vb * denom, vc * denom));
}

// Whether a counter-clockwise edge u -> v owns the points on it (top-left rule: the edges
// going down, and the horizontal ones going left).
bool ownsEdge(double ux, double uy, double vx, double vy) { return vy < uy || (vy == uy && vx < ux); }

}  // namespace

void FdmGrid::addSurface(const std::vector<double>& positions, const std::vector<int64_t>& triangles) {
  if (dim_ != 3) fail(ErrorKind::Value, "a surface is a shape of a 3-D grid; a 2-D grid takes a closed curve");
  if (triangles.empty()) fail(ErrorKind::Value, "the surface has no faces");
  const auto V = static_cast<int64_t>(positions.size() / 3);
  // closed: every edge on exactly two triangles
  std::map<std::pair<int64_t, int64_t>, int> edgeUse;
  for (size_t t = 0; t + 2 < triangles.size(); t += 3)
    for (int k = 0; k < 3; ++k) {
      int64_t a = triangles[t + static_cast<size_t>(k)], b = triangles[t + static_cast<size_t>((k + 1) % 3)];
      if (a < 0 || a >= V || b < 0 || b >= V) failIndex("vertex", a < 0 || a >= V ? a : b, V, "surface");
      if (a > b) std::swap(a, b);
      ++edgeUse[{a, b}];
    }
  for (const auto& [e, uses] : edgeUse)
    if (uses != 2)
      fail(ErrorKind::Value, "the surface is not closed: edge " + std::to_string(e.first) + "-" + std::to_string(e.second) + " is on " +
                                 std::to_string(uses) + (uses == 1 ? " face" : " faces") + " (a closed surface has 2 on every edge)");

  std::vector<double> tri;
  tri.reserve(triangles.size() * 3);
  for (int64_t id : triangles) tri.insert(tri.end(), positions.begin() + 3 * id, positions.begin() + 3 * id + 3);
  const size_t T = tri.size() / 9;

  double extent = h_ * static_cast<double>(n_[0]);
  for (double x : tri) extent = std::max(extent, std::fabs(x));
  const double tol = 1e-12 * extent;
  // crossings (column, z) of the +z rays with the triangles
  std::vector<std::pair<int64_t, double>> crossings;
  for (size_t t = 0; t < T; ++t) {
    const double* p = &tri[9 * t];
    double a[3] = {p[0], p[1], p[2]}, b[3] = {p[3], p[4], p[5]}, c[3] = {p[6], p[7], p[8]};
    const int o = orient2d(a[0], a[1], b[0], b[1], c[0], c[1]);
    if (o == 0) {  // seen edge-on from above: no ray crosses it (its neighbours do)
      markOnVerticalTriangle(a, b, c);
      continue;
    }
    if (o < 0) std::swap(b, c);
    const auto i0 = static_cast<int64_t>(std::max(0.0, std::floor((std::min({a[0], b[0], c[0]}) - origin_[0]) / h_)));
    const auto i1 = static_cast<int64_t>(std::min(static_cast<double>(n_[0] - 1), std::ceil((std::max({a[0], b[0], c[0]}) - origin_[0]) / h_)));
    const auto j0 = static_cast<int64_t>(std::max(0.0, std::floor((std::min({a[1], b[1], c[1]}) - origin_[1]) / h_)));
    const auto j1 = static_cast<int64_t>(std::min(static_cast<double>(n_[1] - 1), std::ceil((std::max({a[1], b[1], c[1]}) - origin_[1]) / h_)));
    const double area = orient2dApprox(a[0], a[1], b[0], b[1], c[0], c[1]);
    for (int64_t i = i0; i <= i1; ++i)
      for (int64_t j = j0; j <= j1; ++j) {
        const double x = origin_[0] + static_cast<double>(i) * h_, y = origin_[1] + static_cast<double>(j) * h_;
        const int e0 = orient2d(a[0], a[1], b[0], b[1], x, y), e1 = orient2d(b[0], b[1], c[0], c[1], x, y),
                  e2 = orient2d(c[0], c[1], a[0], a[1], x, y);
        if (e0 < 0 || e1 < 0 || e2 < 0) continue;
        if ((e0 == 0 && !ownsEdge(a[0], a[1], b[0], b[1])) || (e1 == 0 && !ownsEdge(b[0], b[1], c[0], c[1])) ||
            (e2 == 0 && !ownsEdge(c[0], c[1], a[0], a[1])))
          continue;
        // the height of the plane over (x, y), from barycentric weights
        const double wa = orient2dApprox(b[0], b[1], c[0], c[1], x, y) / area, wb = orient2dApprox(c[0], c[1], a[0], a[1], x, y) / area;
        const double z = wa * a[2] + wb * b[2] + (1.0 - wa - wb) * c[2];
        crossings.push_back({i * n_[1] + j, z});
      }
  }
  std::sort(crossings.begin(), crossings.end());
  for (size_t s = 0; s < crossings.size();) {
    const int64_t column = crossings[s].first;
    size_t e = s;
    while (e < crossings.size() && crossings[e].first == column) ++e;
    size_t below = s;  // crossings under the node
    for (int64_t k = 0; k < n_[2]; ++k) {
      const double z = origin_[2] + static_cast<double>(k) * h_;
      while (below < e && crossings[below].second < z - tol) ++below;
      bool on = false;
      for (size_t q = below; q < e && crossings[q].second <= z + tol; ++q) on = true;
      const auto id = static_cast<size_t>(column * n_[2] + k);
      inside_[id] ^= static_cast<uint8_t>((below - s) & 1);
      if (on) onBoundary_[id] = 1;
    }
    s = e;
  }
  triangles_.insert(triangles_.end(), tri.begin(), tri.end());
  ++shapes_;
  for (size_t v = 0; v < mask_.size(); ++v) mask_[v] = inside_[v] | onBoundary_[v];
}

// A vertical triangle (its projection is a segment): the nodes in it are on the surface.
// In the triangle's own plane, coordinates (u, z) with u the horizontal axis along which
// it extends most, the test is exact (orient2d); a node must also lie on the projected
// segment's line, exactly.
void FdmGrid::markOnVerticalTriangle(const double* a, const double* b, const double* c) {
  const double* pts[3] = {a, b, c};
  const int u = std::max({a[0], b[0], c[0]}) - std::min({a[0], b[0], c[0]}) >= std::max({a[1], b[1], c[1]}) - std::min({a[1], b[1], c[1]}) ? 0 : 1;
  // the two xy points farthest apart span the projected line
  int p = 0, q = 1;
  double best = -1;
  for (int s = 0; s < 3; ++s)
    for (int t = s + 1; t < 3; ++t) {
      const double dx = pts[s][0] - pts[t][0], dy = pts[s][1] - pts[t][1];
      if (dx * dx + dy * dy > best) {
        best = dx * dx + dy * dy;
        p = s;
        q = t;
      }
    }
  if (best <= 0) return;  // a vertical segment: the neighbouring faces carry it
  const int area = orient2d(a[u], a[2], b[u], b[2], c[u], c[2]);
  if (area == 0) return;  // degenerate (zero area)
  int64_t lo[3], hi[3];
  for (int ax = 0; ax < 3; ++ax) {
    const double mn = std::min({a[ax], b[ax], c[ax]}), mx = std::max({a[ax], b[ax], c[ax]});
    lo[ax] = static_cast<int64_t>(std::max(0.0, std::ceil((mn - origin_[static_cast<size_t>(ax)]) / h_) - 1));
    hi[ax] = static_cast<int64_t>(std::min(static_cast<double>(n_[static_cast<size_t>(ax)] - 1), std::floor((mx - origin_[static_cast<size_t>(ax)]) / h_) + 1));
  }
  for (int64_t i = lo[0]; i <= hi[0]; ++i)
    for (int64_t j = lo[1]; j <= hi[1]; ++j) {
      const Point3 col = node(i, j, 0);
      if (orient2d(pts[p][0], pts[p][1], pts[q][0], pts[q][1], col[0], col[1]) != 0) continue;
      for (int64_t k = lo[2]; k <= hi[2]; ++k) {
        const Point3 x = node(i, j, k);
        const int e0 = orient2d(a[u], a[2], b[u], b[2], x[static_cast<size_t>(u)], x[2]);
        const int e1 = orient2d(b[u], b[2], c[u], c[2], x[static_cast<size_t>(u)], x[2]);
        const int e2 = orient2d(c[u], c[2], a[u], a[2], x[static_cast<size_t>(u)], x[2]);
        const bool in = area > 0 ? (e0 >= 0 && e1 >= 0 && e2 >= 0) : (e0 <= 0 && e1 <= 0 && e2 <= 0);
        if (in) onBoundary_[static_cast<size_t>(index(i, j, k))] = 1;
      }
    }
}

double FdmGrid::surfaceDistance(const Point3& q) const {
  double best = std::numeric_limits<double>::infinity();
  for (size_t t = 0; t + 8 < triangles_.size(); t += 9) {
    const double* p = &triangles_[t];
    best = std::min(best, triangleDistance({q[0], q[1], q[2]}, {p[0], p[1], p[2]}, {p[3], p[4], p[5]}, {p[6], p[7], p[8]}));
  }
  return best;
}

void FdmGrid::surfaceBand(double R, std::vector<double>& d) const {
  const size_t T = triangles_.size() / 9;
  for (size_t t = 0; t < T; ++t) {
    const double* p = &triangles_[9 * t];
    const V3 a{p[0], p[1], p[2]}, b{p[3], p[4], p[5]}, c{p[6], p[7], p[8]};
    int64_t lo[3], hi[3];
    for (int ax = 0; ax < 3; ++ax) {
      const double mn = std::min({a[static_cast<size_t>(ax)], b[static_cast<size_t>(ax)], c[static_cast<size_t>(ax)]}) - R;
      const double mx = std::max({a[static_cast<size_t>(ax)], b[static_cast<size_t>(ax)], c[static_cast<size_t>(ax)]}) + R;
      lo[ax] = static_cast<int64_t>(std::max(0.0, std::floor((mn - origin_[static_cast<size_t>(ax)]) / h_)));
      hi[ax] = static_cast<int64_t>(std::min(static_cast<double>(n_[static_cast<size_t>(ax)] - 1), std::ceil((mx - origin_[static_cast<size_t>(ax)]) / h_)));
    }
    for (int64_t i = lo[0]; i <= hi[0]; ++i)
      for (int64_t j = lo[1]; j <= hi[1]; ++j)
        for (int64_t k = lo[2]; k <= hi[2]; ++k) {
          const Point3 q = node(i, j, k);
          double& slot = d[static_cast<size_t>(index(i, j, k))];
          slot = std::min(slot, triangleDistance({q[0], q[1], q[2]}, a, b, c));
        }
  }
}

}  // namespace tg::geom
