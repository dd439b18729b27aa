#include "geom/fdm_grid.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "geom/geom_error.h"
#include "geom/predicates.h"

namespace tg::geom {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Distance from p to the segment a-b (a == b: to the point).
double segmentDistance(double px, double py, double ax, double ay, double bx, double by) {
  const double ex = bx - ax, ey = by - ay;
  const double len2 = ex * ex + ey * ey;
  double t = len2 > 0 ? ((px - ax) * ex + (py - ay) * ey) / len2 : 0.0;
  t = std::clamp(t, 0.0, 1.0);
  const double dx = px - (ax + t * ex), dy = py - (ay + t * ey);
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

FdmGrid::FdmGrid(int dim) : dim_(dim) {
  if (dim != 2 && dim != 3) fail(ErrorKind::Value, "an fdm grid has 2 or 3 dimensions, not " + std::to_string(dim));
}

void FdmGrid::initializeUniform(const Point3& origin, double length, int64_t n, int64_t maxNodes) {
  if (!(std::isfinite(length) && length > 0)) fail(ErrorKind::Value, "the length must be finite and positive, got " + formatNumber(length));
  if (n < 2) fail(ErrorKind::Value, "a grid needs at least 2 nodes per axis, got " + std::to_string(n));
  for (int a = 0; a < dim_; ++a)
    if (!std::isfinite(origin[static_cast<size_t>(a)])) fail(ErrorKind::Value, "the origin must be finite");
  const double nodes = std::pow(static_cast<double>(n), dim_);
  if (nodes > static_cast<double>(maxNodes))
    fail(ErrorKind::Memory, "out of memory: " + formatNumber(nodes) + " nodes would pass the heap limit");
  if (!std::isfinite(length / static_cast<double>(n - 1)) || length / static_cast<double>(n - 1) < std::numeric_limits<double>::min())
    fail(ErrorKind::Value, "the spacing length / (n - 1) = " + formatNumber(length / static_cast<double>(n - 1)) + " is not a normal double");
  for (int a = 0; a < dim_; ++a)
    if (!std::isfinite(origin[static_cast<size_t>(a)] + length))
      fail(ErrorKind::Value, "the grid would reach past the largest double (origin + length is not finite)");
  origin_ = {0, 0, 0};
  for (int a = 0; a < dim_; ++a) origin_[static_cast<size_t>(a)] = origin[static_cast<size_t>(a)];
  h_ = length / static_cast<double>(n - 1);
  n_ = {n, n, dim_ == 3 ? n : 1};
  segments_.clear();
  triangles_.clear();
  shapes_ = 0;
  inside_.assign(static_cast<size_t>(nodeCount()), 0);
  onBoundary_.assign(static_cast<size_t>(nodeCount()), 0);
  mask_.assign(static_cast<size_t>(nodeCount()), 0);
}

Point3 FdmGrid::node(int64_t i, int64_t j, int64_t k) const {
  return {origin_[0] + static_cast<double>(i) * h_, origin_[1] + static_cast<double>(j) * h_,
          dim_ == 3 ? origin_[2] + static_cast<double>(k) * h_ : 0.0};
}

// ---------------------------------------------------------------- shapes

void FdmGrid::addCurve(const std::vector<double>& positions, const std::vector<int64_t>& edges) {
  if (dim_ != 2) fail(ErrorKind::Value, "a curve is a shape of a 2-D grid; a 3-D grid takes a closed surfaceMesh");
  if (edges.empty()) fail(ErrorKind::Value, "the curve has no edges");
  const auto nodes = static_cast<int64_t>(positions.size() / 3);
  std::vector<int> ends(static_cast<size_t>(nodes), 0);
  for (size_t e = 0; e + 1 < edges.size(); e += 2) {
    const int64_t a = edges[e], b = edges[e + 1];
    if (a < 0 || a >= nodes || b < 0 || b >= nodes) failIndex("node", a < 0 || a >= nodes ? a : b, nodes, "curve");
    if (a == b) fail(ErrorKind::Value, "the curve is not closed: edge " + std::to_string(e / 2) + " joins node " + std::to_string(a) + " to itself");
    ++ends[static_cast<size_t>(a)];
    ++ends[static_cast<size_t>(b)];
  }
  for (int64_t v = 0; v < nodes; ++v) {
    const int k = ends[static_cast<size_t>(v)];
    if (k == 1) fail(ErrorKind::Value, "the curve is not closed: node " + std::to_string(v) + " is an open end (on 1 edge; a closed curve has 2 at every node)");
    if (k > 2)
      fail(ErrorKind::Value, "the curve branches at node " + std::to_string(v) + " (" + std::to_string(k) +
                                 " edges meet there; a shape is closed loops, 2 edges at every node: split the curve into loops)");
  }

  // This shape's segments, and the parity of each node's rightward ray crossings with them.
  std::vector<double> seg;
  seg.reserve(edges.size() * 2);
  for (size_t e = 0; e + 1 < edges.size(); e += 2) {
    const double* p = &positions[static_cast<size_t>(3 * edges[e])];
    const double* q = &positions[static_cast<size_t>(3 * edges[e + 1])];
    seg.insert(seg.end(), {p[0], p[1], q[0], q[1]});
  }
  const size_t S = seg.size() / 4;
  // Rows: a segment crosses the row at y when min(ya, yb) <= y < max(ya, yb) (half-open,
  // so a vertex on the row counts once and horizontal segments never).
  struct Crossing {
    double x;     // approximate crossing abscissa, for ordering
    size_t s;     // segment
  };
  std::vector<std::vector<size_t>> byRow(static_cast<size_t>(n_[1]));
  double extent = h_ * static_cast<double>(n_[0]);
  for (size_t s = 0; s < S; ++s) {
    const double ya = seg[4 * s + 1], yb = seg[4 * s + 3];
    extent = std::max({extent, std::fabs(seg[4 * s]), std::fabs(seg[4 * s + 2]), std::fabs(ya), std::fabs(yb)});
    const double lo = std::min(ya, yb), hi = std::max(ya, yb);
    const auto j0 = static_cast<int64_t>(std::max(0.0, std::floor((lo - origin_[1]) / h_) - 1));
    const auto j1 = static_cast<int64_t>(std::min(static_cast<double>(n_[1] - 1), std::ceil((hi - origin_[1]) / h_) + 1));
    for (int64_t j = j0; j <= j1; ++j) {
      const double y = origin_[1] + static_cast<double>(j) * h_;
      if (lo <= y && y < hi) byRow[static_cast<size_t>(j)].push_back(s);
      else if (ya == yb && ya == y) {  // horizontal, on the row: its nodes are on the boundary
        const double x0 = std::min(seg[4 * s], seg[4 * s + 2]), x1 = std::max(seg[4 * s], seg[4 * s + 2]);
        for (int64_t i = 0; i < n_[0]; ++i) {
          const double x = origin_[0] + static_cast<double>(i) * h_;
          if (x0 <= x && x <= x1) onBoundary_[static_cast<size_t>(index(i, j, 0))] = 1;
        }
      }
    }
  }
  const double tol = 1e-9 * extent;
  std::vector<Crossing> cr;
  for (int64_t j = 0; j < n_[1]; ++j) {
    const double y = origin_[1] + static_cast<double>(j) * h_;
    cr.clear();
    for (size_t s : byRow[static_cast<size_t>(j)]) {
      double ax = seg[4 * s], ay = seg[4 * s + 1], bx = seg[4 * s + 2], by = seg[4 * s + 3];
      cr.push_back({ax + (y - ay) * (bx - ax) / (by - ay), s});
    }
    std::sort(cr.begin(), cr.end(), [](const Crossing& a, const Crossing& b) { return a.x != b.x ? a.x < b.x : a.s < b.s; });
    size_t left = 0;  // crossings surely left of the node
    for (int64_t i = 0; i < n_[0]; ++i) {
      const double x = origin_[0] + static_cast<double>(i) * h_;
      while (left < cr.size() && cr[left].x < x - tol) ++left;
      size_t count = left;
      bool on = false;
      for (size_t k = left; k < cr.size() && cr[k].x <= x + tol; ++k) {  // close: decide exactly
        const size_t s = cr[k].s;
        double ax = seg[4 * s], ay = seg[4 * s + 1], bx = seg[4 * s + 2], by = seg[4 * s + 3];
        if (ay > by) {
          std::swap(ax, bx);
          std::swap(ay, by);
        }
        const int o = orient2d(ax, ay, bx, by, x, y);
        if (o < 0) ++count;  // the node is right of the upward segment: the crossing is left of it
        if (o == 0) on = true;
      }
      const auto id = static_cast<size_t>(index(i, j, 0));
      inside_[id] ^= static_cast<uint8_t>(count & 1);
      if (on) onBoundary_[id] = 1;
    }
  }
  segments_.insert(segments_.end(), seg.begin(), seg.end());
  ++shapes_;
  for (size_t v = 0; v < mask_.size(); ++v) mask_[v] = inside_[v] | onBoundary_[v];
}

void FdmGrid::requireShapes(const char* what) const {
  if (!initialized()) fail(ErrorKind::Value, std::string(what) + ": the grid has no nodes yet");
  if (shapes_ == 0) fail(ErrorKind::Value, std::string(what) + ": the grid has no shapes (addShape first)");
}

// ---------------------------------------------------------------- distance

std::vector<double> FdmGrid::distanceField(DistanceMethod method) const {
  requireShapes("distanceField");
  if (method == DistanceMethod::Heat) {
    std::vector<double> d = heatDistance();  // signed already; the sign test decides at the curves
    for (size_t v = 0; v < d.size(); ++v) {
      if (onBoundary_[v]) d[v] = 0.0;
      else if ((inside_[v] != 0) != (d[v] < 0)) d[v] = inside_[v] ? -0.0 : 0.0;  // (never the wrong sign)
    }
    return d;
  }
  std::vector<double> d = fastMarching();
  applySign(d);
  return d;
}

void FdmGrid::applySign(std::vector<double>& d) const {
  for (size_t v = 0; v < d.size(); ++v) {
    if (onBoundary_[v]) d[v] = 0.0;
    else if (inside_[v]) d[v] = -d[v];
  }
}

std::vector<double> FdmGrid::bandDistances(double R) const {
  const auto N = static_cast<size_t>(nodeCount());
  std::vector<double> d(N, kInf);
  // Long segments are visited piece by piece (pieces of length <= h) so the boxes stay small.
  const size_t S = segments_.size() / 4;
  for (size_t s = 0; s < S; ++s) {
    const double ax = segments_[4 * s], ay = segments_[4 * s + 1], bx = segments_[4 * s + 2], by = segments_[4 * s + 3];
    const double len = std::sqrt((bx - ax) * (bx - ax) + (by - ay) * (by - ay));
    const auto pieces = static_cast<int64_t>(std::min(1e7, std::ceil(len / h_))) + 1;
    for (int64_t k = 0; k < pieces; ++k) {
      const double t0 = static_cast<double>(k) / static_cast<double>(pieces), t1 = static_cast<double>(k + 1) / static_cast<double>(pieces);
      const double x0 = ax + t0 * (bx - ax), x1 = ax + t1 * (bx - ax), y0 = ay + t0 * (by - ay), y1 = ay + t1 * (by - ay);
      const auto i0 = static_cast<int64_t>(std::max(0.0, std::floor((std::min(x0, x1) - R - origin_[0]) / h_)));
      const auto i1 = static_cast<int64_t>(std::min(static_cast<double>(n_[0] - 1), std::ceil((std::max(x0, x1) + R - origin_[0]) / h_)));
      const auto j0 = static_cast<int64_t>(std::max(0.0, std::floor((std::min(y0, y1) - R - origin_[1]) / h_)));
      const auto j1 = static_cast<int64_t>(std::min(static_cast<double>(n_[1] - 1), std::ceil((std::max(y0, y1) + R - origin_[1]) / h_)));
      for (int64_t i = i0; i <= i1; ++i)
        for (int64_t j = j0; j <= j1; ++j) {
          const Point3 p = node(i, j);
          const double dist = segmentDistance(p[0], p[1], ax, ay, bx, by);
          double& slot = d[static_cast<size_t>(index(i, j, 0))];
          slot = std::min(slot, dist);
        }
    }
  }
  if (dim_ == 3) surfaceBand(R, d);
  for (size_t v = 0; v < N; ++v) {
    if (onBoundary_[v]) d[v] = 0;
    if (d[v] > R) d[v] = kInf;
  }
  return d;
}

double FdmGrid::exactDistance(int64_t v) const {
  const int64_t k = v % n_[2], j = (v / n_[2]) % n_[1], i = v / (n_[1] * n_[2]);
  const Point3 p = node(i, j, k);
  double best = kInf;
  for (size_t s = 0; s + 3 < segments_.size(); s += 4)
    best = std::min(best, segmentDistance(p[0], p[1], segments_[s], segments_[s + 1], segments_[s + 2], segments_[s + 3]));
  if (dim_ == 3) best = std::min(best, surfaceDistance(p));
  return best;
}

std::vector<double> FdmGrid::fastMarching() const {
  const auto N = static_cast<size_t>(nodeCount());
  const double R = 1.5 * h_;
  std::vector<double> d = bandDistances(R);
  std::vector<uint8_t> known(N, 0);
  const std::array<int64_t, 3> stride{n_[1] * n_[2], n_[2], 1};
  auto coord = [&](int64_t v, int a) { return (v / stride[static_cast<size_t>(a)]) % n_[static_cast<size_t>(a)]; };
  size_t band = 0;
  for (size_t v = 0; v < N; ++v) band += (known[v] = d[v] <= R);
  if (band == 0) {
    // No node within 1.5 h of a shape (the shapes lie outside the grid, or enclose it):
    // the grid's outer nodes get their exact distances and the marching goes inwards.
    for (size_t v = 0; v < N; ++v) {
      bool outer = false;
      for (int a = 0; a < dim_; ++a) {
        const int64_t c = coord(static_cast<int64_t>(v), a);
        outer = outer || c == 0 || c == n_[static_cast<size_t>(a)] - 1;
      }
      if (!outer) continue;
      d[v] = exactDistance(static_cast<int64_t>(v));
      known[v] = 1;
    }
  }
  // Fast marching from the band (Sethian 1996): the smallest tentative value becomes known
  // and updates its neighbours; ties go by node index, so the result is deterministic.
  auto sameSide = [&](int64_t v, int64_t w) {
    const auto a = static_cast<size_t>(v), b = static_cast<size_t>(w);
    return onBoundary_[b] || (!onBoundary_[a] && inside_[a] == inside_[b]);
  };
  auto solve = [&](int64_t v) {
    double c2[3], ref[3];
    int m = 0;
    for (int a = 0; a < dim_; ++a) {
      const int64_t ca = coord(v, a), st = stride[static_cast<size_t>(a)];
      double best = kInf, second = kInf;
      for (int dir = -1; dir <= 1; dir += 2) {
        const int64_t c1 = ca + dir;
        if (c1 < 0 || c1 >= n_[static_cast<size_t>(a)]) continue;
        const int64_t nb = v + dir * st;
        if (!known[static_cast<size_t>(nb)] || d[static_cast<size_t>(nb)] >= best) continue;
        best = d[static_cast<size_t>(nb)];
        second = kInf;
        // second order along this axis when the next node upwind is known, no farther, and
        // on v's side of the boundary (the unsigned distance folds across it: a node over
        // the boundary would extrapolate the fold)
        const int64_t c2i = ca + 2 * dir, nb2 = nb + dir * st;
        if (c2i >= 0 && c2i < n_[static_cast<size_t>(a)] && known[static_cast<size_t>(nb2)] &&
            d[static_cast<size_t>(nb2)] <= best && sameSide(v, nb2))
          second = d[static_cast<size_t>(nb2)];
      }
      if (best == kInf) continue;
      if (second < kInf) {  // second order: (3u - 4u1 + u2) / 2h
        c2[m] = 9.0 / (4.0 * h_ * h_);
        ref[m] = (4.0 * best - second) / 3.0;
      } else {
        c2[m] = 1.0 / (h_ * h_);
        ref[m] = best;
      }
      ++m;
    }
    // sum_a c2_a (u - ref_a)^2 = 1 over the axes whose ref lies below u, smallest refs first
    int order[3] = {0, 1, 2};
    std::sort(order, order + m, [&](int x, int y) { return ref[x] < ref[y]; });
    double u = kInf, A = 0, B = 0, C = -1;
    for (int k = 0; k < m; ++k) {
      const int a = order[k];
      A += c2[a];
      B -= 2 * c2[a] * ref[a];
      C += c2[a] * ref[a] * ref[a];
      const double disc = B * B - 4 * A * C;
      if (disc < 0) break;
      const double cand = (-B + std::sqrt(disc)) / (2 * A);
      if (cand < ref[a]) break;  // this axis is not upwind of the solution
      u = cand;
      if (k + 1 == m || u <= ref[order[k + 1]]) break;
    }
    if (u == kInf && m > 0) u = ref[order[0]] + h_;  // (degenerate: one-sided first order)
    return u;
  };
  // The trial nodes in a binary heap indexed by node (slot[v]: v's place, -1 if not in
  // it), ordered by (d, node): a changed value moves its node up or down, so the heap holds
  // the narrow band once, not every stale value (a lazy heap popped 3x as often).
  std::vector<int64_t> heap;
  std::vector<int32_t> slot(N, -1);
  auto before = [&](int64_t a, int64_t b) {
    const double da = d[static_cast<size_t>(a)], db = d[static_cast<size_t>(b)];
    return da < db || (da == db && a < b);
  };
  auto place = [&](size_t k, int64_t v) {
    heap[k] = v;
    slot[static_cast<size_t>(v)] = static_cast<int32_t>(k);
  };
  auto siftUp = [&](size_t k) {
    const int64_t v = heap[k];
    while (k > 0 && before(v, heap[(k - 1) / 2])) {
      place(k, heap[(k - 1) / 2]);
      k = (k - 1) / 2;
    }
    place(k, v);
  };
  auto siftDown = [&](size_t k) {
    const int64_t v = heap[k];
    for (;;) {
      size_t c = 2 * k + 1;
      if (c >= heap.size()) break;
      if (c + 1 < heap.size() && before(heap[c + 1], heap[c])) ++c;
      if (!before(heap[c], v)) break;
      place(k, heap[c]);
      k = c;
    }
    place(k, v);
  };
  auto relaxNeighbors = [&](int64_t v) {
    for (int a = 0; a < dim_; ++a)
      for (int dir = -1; dir <= 1; dir += 2) {
        const int64_t c = coord(v, a) + dir;
        if (c < 0 || c >= n_[static_cast<size_t>(a)]) continue;
        const int64_t nb = v + dir * stride[static_cast<size_t>(a)];
        if (known[static_cast<size_t>(nb)]) continue;
        // recomputed from the known neighbours as they stand: with the second-order
        // stencil a later neighbour may raise the value as well as lower it
        const double u = solve(nb);
        const double old = d[static_cast<size_t>(nb)];
        if (u == old) continue;
        d[static_cast<size_t>(nb)] = u;
        const int32_t k = slot[static_cast<size_t>(nb)];
        if (k < 0) {
          heap.push_back(nb);
          siftUp(heap.size() - 1);
        } else if (u < old) {
          siftUp(static_cast<size_t>(k));
        } else {
          siftDown(static_cast<size_t>(k));
        }
      }
  };
  for (size_t v = 0; v < N; ++v)
    if (known[v]) relaxNeighbors(static_cast<int64_t>(v));
  while (!heap.empty()) {
    const int64_t v = heap.front();
    slot[static_cast<size_t>(v)] = -1;
    const int64_t last = heap.back();
    heap.pop_back();
    if (!heap.empty()) {
      place(0, last);
      siftDown(0);
    }
    known[static_cast<size_t>(v)] = 1;
    relaxNeighbors(v);
  }
  return d;
}

std::vector<double> FdmGrid::gradient(const std::vector<double>& field) const {
  if (static_cast<int64_t>(field.size()) != nodeCount())
    fail(ErrorKind::Value, "expected " + std::to_string(nodeCount()) + " values (one per node), got " + std::to_string(field.size()));
  const std::array<int64_t, 3> stride{n_[1] * n_[2], n_[2], 1};
  std::vector<double> g(field.size() * static_cast<size_t>(dim_));
  for (int64_t v = 0; v < nodeCount(); ++v)
    for (int a = 0; a < dim_; ++a) {
      const int64_t st = stride[static_cast<size_t>(a)], c = (v / st) % n_[static_cast<size_t>(a)];
      const int64_t lo = c > 0 ? v - st : v, hi = c + 1 < n_[static_cast<size_t>(a)] ? v + st : v;
      const double span = static_cast<double>((hi - lo) / st) * h_;
      g[static_cast<size_t>(v * dim_ + a)] = (field[static_cast<size_t>(hi)] - field[static_cast<size_t>(lo)]) / span;
    }
  return g;
}

size_t FdmGrid::byteSize() const {
  return (segments_.capacity() + triangles_.capacity()) * sizeof(double) + inside_.capacity() + onBoundary_.capacity() + mask_.capacity();
}

std::string FdmGrid::describe() const {
  std::string s = "fdmGrid<" + std::to_string(dim_) + ">(";
  if (!initialized()) return s + "uninitialized)";
  for (int a = 0; a < dim_; ++a) s += (a ? "x" : "") + std::to_string(n_[static_cast<size_t>(a)]);
  return s + " nodes, h=" + formatNumber(h_) + ", " + std::to_string(shapes_) + (shapes_ == 1 ? " shape)" : " shapes)");
}

}  // namespace tg::geom
