#include "geom/curve_intersections.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <unordered_map>

#include "geom/geom_error.h"
#include "geom/predicates.h"

namespace tg::geom {

namespace {
// sqrt of basic operations: correctly rounded on every target (std::hypot need not be).
inline double dist(double dx, double dy) { return std::sqrt(dx * dx + dy * dy); }
}  // namespace


namespace {

struct Box2 {
  double x0, y0, x1, y1;
};

// A node where an edge must be cut: an existing one (a T-junction or overlap) or the node
// of a crossing.
struct Split {
  int64_t edge;
  double t;  // position along the edge (for ordering only)
  int64_t node;
  bool crossing;
};

struct Crossing {
  int64_t e, f;
  Point3 p;
  double te, tf;  // parameters along e and f
};

// Uniform grid over edge boxes; calls pair(e, f) once for every pair of edges (e < f)
// whose boxes overlap, in the cell holding the lower-left corner of the overlap.
class EdgeGrid {
 public:
  explicit EdgeGrid(const std::vector<Box2>& boxes) : boxes_(boxes) { build(); }

  template <class F>
  void forEachPair(F&& pair) const {
    for (int64_t c = 0; c + 1 < static_cast<int64_t>(start_.size()); ++c) {
      const int64_t cx = c % nx_, cy = c / nx_;
      for (int64_t i = start_[c]; i < start_[c + 1]; ++i)
        for (int64_t j = i + 1; j < start_[c + 1]; ++j) {
          const int64_t e = items_[i], f = items_[j];
          const Box2 &a = boxes_[e], &b = boxes_[f];
          if (a.x1 < b.x0 || b.x1 < a.x0 || a.y1 < b.y0 || b.y1 < a.y0) continue;
          if (cellX(std::max(a.x0, b.x0)) != cx || cellY(std::max(a.y0, b.y0)) != cy) continue;
          pair(e, f);
        }
    }
  }

 private:
  int64_t cellX(double x) const { return std::clamp<int64_t>(static_cast<int64_t>(std::floor((x - x0_) / h_)), 0, nx_ - 1); }
  int64_t cellY(double y) const { return std::clamp<int64_t>(static_cast<int64_t>(std::floor((y - y0_) / h_)), 0, ny_ - 1); }

  void build() {
    const auto E = static_cast<int64_t>(boxes_.size());
    x0_ = y0_ = INFINITY;
    double x1 = -INFINITY, y1 = -INFINITY, extent = 0;
    for (const Box2& b : boxes_) {
      x0_ = std::min(x0_, b.x0), y0_ = std::min(y0_, b.y0);
      x1 = std::max(x1, b.x1), y1 = std::max(y1, b.y1);
      extent += std::max(b.x1 - b.x0, b.y1 - b.y0);
    }
    const double W = x1 - x0_, H = y1 - y0_;
    h_ = extent / static_cast<double>(E);
    if (!(h_ > 0)) h_ = std::max(W, H);
    if (!(h_ > 0)) h_ = 1;
    // At most about 4 cells per edge, and edges covering at most about 64 cells each on
    // average (long edges in a fine grid): coarsen until both hold.
    const double maxCells = 4.0 * static_cast<double>(E) + 16;
    while (true) {
      const double nx = std::floor(W / h_) + 1, ny = std::floor(H / h_) + 1;
      if (nx * ny > maxCells) {
        h_ *= 2;
        continue;
      }
      nx_ = static_cast<int64_t>(nx), ny_ = static_cast<int64_t>(ny);
      double covered = 0;
      for (const Box2& b : boxes_)
        covered += static_cast<double>(cellX(b.x1) - cellX(b.x0) + 1) * static_cast<double>(cellY(b.y1) - cellY(b.y0) + 1);
      if (covered > 64.0 * static_cast<double>(E) + 64 && nx_ * ny_ > 1) {
        h_ *= 2;
        continue;
      }
      break;
    }
    start_.assign(static_cast<size_t>(nx_ * ny_ + 1), 0);
    auto forCells = [&](const Box2& b, auto&& fn) {
      for (int64_t cy = cellY(b.y0); cy <= cellY(b.y1); ++cy)
        for (int64_t cx = cellX(b.x0); cx <= cellX(b.x1); ++cx) fn(cy * nx_ + cx);
    };
    for (const Box2& b : boxes_) forCells(b, [&](int64_t c) { ++start_[c + 1]; });
    for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
    items_.resize(static_cast<size_t>(start_.back()));
    std::vector<int64_t> fill(start_.begin(), start_.end() - 1);
    for (int64_t e = 0; e < E; ++e) forCells(boxes_[e], [&](int64_t c) { items_[fill[c]++] = e; });
  }

  const std::vector<Box2>& boxes_;
  double x0_ = 0, y0_ = 0, h_ = 1;
  int64_t nx_ = 1, ny_ = 1;
  std::vector<int64_t> start_, items_;  // CSR: cell -> edges, ascending
};

// Minimum-root union-find: every set is named by its smallest member.
struct MinUnion {
  std::vector<int64_t> parent;
  explicit MinUnion(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), int64_t{0}); }
  int64_t find(int64_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void unite(int64_t a, int64_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

class Planarizer {
 public:
  Planarizer(CurveNetwork& net, double tol) : net_(net), tol_(tol), P_(net.positions()), E_(net.edges()) {}

  int64_t run(IntersectionStats& stats) {
    const int64_t edges = net_.edgeCount();
    if (edges < 2) return 0;
    std::vector<Box2> boxes(static_cast<size_t>(edges));
    for (int64_t e = 0; e < edges; ++e) {
      const int64_t a = E_[2 * e], b = E_[2 * e + 1];
      boxes[e] = {std::min(x(a), x(b)) - tol_, std::min(y(a), y(b)) - tol_, std::max(x(a), x(b)) + tol_,
                  std::max(y(a), y(b)) + tol_};
    }
    EdgeGrid(boxes).forEachPair([&](int64_t e, int64_t f) { testPair(e, f); });
    const int64_t inserted = insertCrossingNodes();
    rebuildEdges(stats);
    stats.nodesInserted = inserted;
    return inserted;
  }

 private:
  double x(int64_t n) const { return P_[3 * n]; }
  double y(int64_t n) const { return P_[3 * n + 1]; }
  double dist2d(const Point3& p, int64_t n) const { return dist(p[0] - x(n), p[1] - y(n)); }

  // Position along edge e of the point (px, py): monotone in its coordinate along the
  // edge's dominant axis, so exactly ordered for points on the edge's line.
  double along(int64_t e, double px, double py) const {
    const int64_t a = E_[2 * e], b = E_[2 * e + 1];
    const double dx = x(b) - x(a), dy = y(b) - y(a);
    return std::abs(dx) >= std::abs(dy) ? (px - x(a)) / dx : (py - y(a)) / dy;
  }

  // Node p on the open segment (a, b)?
  bool onOpenSegment(int64_t p, int64_t a, int64_t b) const {
    const double ax = x(a), ay = y(a), bx = x(b), by = y(b), px = x(p), py = y(p);
    if (ax == bx && ay == by) return false;  // no interior in XY
    if (tol_ == 0) {
      if (orient2d(ax, ay, bx, by, px, py) != 0) return false;
      auto strictlyBetween = [](double v, double lo, double hi) {
        return lo < hi ? lo < v && v < hi : hi < v && v < lo;
      };
      return std::abs(bx - ax) >= std::abs(by - ay) ? strictlyBetween(px, ax, bx) : strictlyBetween(py, ay, by);
    }
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    const double t = ((px - ax) * dx + (py - ay) * dy) / len2;
    if (!(t > 0 && t < 1)) return false;
    if (std::abs((px - ax) * dy - (py - ay) * dx) / std::sqrt(len2) > tol_) return false;
    return dist(px - ax, py - ay) > tol_ && dist(px - bx, py - by) > tol_;
  }

  void testPair(int64_t e, int64_t f) {
    const int64_t a = E_[2 * e], b = E_[2 * e + 1], c = E_[2 * f], d = E_[2 * f + 1];
    bool touched = false;
    auto endpointOn = [&](int64_t p, int64_t edge, int64_t u, int64_t v) {
      if (p == u || p == v || !onOpenSegment(p, u, v)) return;
      splits_.push_back({edge, along(edge, x(p), y(p)), p, false});
      touched = true;
    };
    endpointOn(c, e, a, b);
    endpointOn(d, e, a, b);
    endpointOn(a, f, c, d);
    endpointOn(b, f, c, d);
    if (touched || a == c || a == d || b == c || b == d) return;
    const int o1 = orient2d(x(a), y(a), x(b), y(b), x(c), y(c));
    const int o2 = orient2d(x(a), y(a), x(b), y(b), x(d), y(d));
    if (o1 == 0 || o2 == 0 || o1 == o2) return;
    const int o3 = orient2d(x(c), y(c), x(d), y(d), x(a), y(a));
    const int o4 = orient2d(x(c), y(c), x(d), y(d), x(b), y(b));
    if (o3 == 0 || o4 == 0 || o3 == o4) return;
    addCrossing(e, f);
  }

  void addCrossing(int64_t e, int64_t f) {
    const int64_t a = E_[2 * e], b = E_[2 * e + 1], c = E_[2 * f], d = E_[2 * f + 1];
    const double rx = x(b) - x(a), ry = y(b) - y(a), sx = x(d) - x(c), sy = y(d) - y(c);
    const double qx = x(c) - x(a), qy = y(c) - y(a);
    const double denom = rx * sy - ry * sx;
    double t = (qx * sy - qy * sx) / denom, u = (qx * ry - qy * rx) / denom;
    t = std::isfinite(t) ? std::clamp(t, 0.0, 1.0) : 0.5;
    u = std::isfinite(u) ? std::clamp(u, 0.0, 1.0) : 0.5;
    Point3 p;
    for (int k = 0; k < 3; ++k) {
      const double pe = P_[3 * a + k] + t * (P_[3 * b + k] - P_[3 * a + k]);
      const double pf = P_[3 * c + k] + u * (P_[3 * d + k] - P_[3 * c + k]);
      p[k] = 0.5 * (pe + pf);
    }
    if (tol_ > 0 && (dist2d(p, a) <= tol_ || dist2d(p, b) <= tol_ || dist2d(p, c) <= tol_ || dist2d(p, d) <= tol_))
      return;
    crossings_.push_back({e, f, p, t, u});
  }

  // Groups crossings at one point, gives each group a node; returns how many.
  int64_t insertCrossingNodes() {
    std::sort(crossings_.begin(), crossings_.end(),
              [](const Crossing& l, const Crossing& r) { return l.e != r.e ? l.e < r.e : l.f < r.f; });
    const size_t n = crossings_.size();
    MinUnion groups(n);
    if (tol_ == 0) {
      std::vector<int64_t> order(n);
      std::iota(order.begin(), order.end(), int64_t{0});
      std::sort(order.begin(), order.end(), [&](int64_t i, int64_t j) {
        const Point3 &p = crossings_[i].p, &q = crossings_[j].p;
        return p[0] != q[0] ? p[0] < q[0] : p[1] != q[1] ? p[1] < q[1] : i < j;
      });
      for (size_t k = 1; k < n; ++k) {
        const Point3 &p = crossings_[order[k]].p, &q = crossings_[order[k - 1]].p;
        if (p[0] == q[0] && p[1] == q[1]) groups.unite(order[k], order[k - 1]);
      }
    } else {
      std::unordered_map<uint64_t, std::vector<int64_t>> cells;  // looked up only
      auto key = [](int64_t cx, int64_t cy) { return (static_cast<uint64_t>(cx) << 32) ^ static_cast<uint64_t>(cy); };
      for (size_t i = 0; i < n; ++i) {
        const Point3& p = crossings_[i].p;
        const auto cx = static_cast<int64_t>(std::floor(p[0] / tol_)), cy = static_cast<int64_t>(std::floor(p[1] / tol_));
        for (int64_t dx = -1; dx <= 1; ++dx)
          for (int64_t dy = -1; dy <= 1; ++dy) {
            auto it = cells.find(key(cx + dx, cy + dy));
            if (it == cells.end()) continue;
            for (int64_t j : it->second) {
              const Point3& q = crossings_[j].p;
              if (dist(p[0] - q[0], p[1] - q[1]) <= tol_) groups.unite(static_cast<int64_t>(i), j);
            }
          }
        cells[key(cx, cy)].push_back(static_cast<int64_t>(i));
      }
    }
    std::vector<int64_t> nodeOf(n, -1);
    int64_t inserted = 0;
    for (size_t i = 0; i < n; ++i) {
      const int64_t root = groups.find(static_cast<int64_t>(i));
      if (nodeOf[root] < 0) {
        const Crossing& c = crossings_[root];
        const int64_t a = E_[2 * c.e], b = E_[2 * c.e + 1], u = E_[2 * c.f], v = E_[2 * c.f + 1];
        nodeOf[root] = net_.addInterpolatedNode(
            c.p, {{a, 0.5 * (1 - c.te)}, {b, 0.5 * c.te}, {u, 0.5 * (1 - c.tf)}, {v, 0.5 * c.tf}});
        ++inserted;
      }
      const int64_t node = nodeOf[root];
      for (int64_t edge : {crossings_[i].e, crossings_[i].f})
        splits_.push_back({edge, along(edge, x(node), y(node)), node, true});
    }
    return inserted;
  }

  void rebuildEdges(IntersectionStats& stats) {
    std::sort(splits_.begin(), splits_.end(), [](const Split& l, const Split& r) {
      return l.edge != r.edge ? l.edge < r.edge : l.t != r.t ? l.t < r.t : l.node < r.node;
    });
    std::vector<int64_t> out = E_;
    for (size_t i = 0; i < splits_.size();) {
      const int64_t e = splits_[i].edge;
      const int64_t a = E_[2 * e], b = E_[2 * e + 1];
      int64_t prev = a;
      bool first = true;
      for (; i < splits_.size() && splits_[i].edge == e; ++i) {
        const int64_t m = splits_[i].node;
        if (m == prev) continue;  // the same node from several pairs
        if (!splits_[i].crossing) ++stats.tJunctions;
        if (first) out[2 * e + 1] = m;
        else out.insert(out.end(), {prev, m});
        first = false;
        prev = m;
      }
      out.insert(out.end(), {prev, b});
      ++stats.edgesSplit;
    }
    stats.duplicatesRemoved = removeDuplicates(out);
    net_.setEdges(std::move(out));
  }

  // Drops every edge joining the same two nodes as an edge of smaller id.
  static int64_t removeDuplicates(std::vector<int64_t>& edges) {
    const size_t m = edges.size() / 2;
    std::vector<int64_t> order(m);
    std::iota(order.begin(), order.end(), int64_t{0});
    auto key = [&](int64_t e) {
      return std::array<int64_t, 3>{std::min(edges[2 * e], edges[2 * e + 1]), std::max(edges[2 * e], edges[2 * e + 1]), e};
    };
    std::sort(order.begin(), order.end(), [&](int64_t l, int64_t r) { return key(l) < key(r); });
    std::vector<char> drop(m, 0);
    int64_t dropped = 0;
    for (size_t k = 1; k < m; ++k) {
      const auto p = key(order[k - 1]), q = key(order[k]);
      if (p[0] == q[0] && p[1] == q[1]) drop[order[k]] = 1, ++dropped;
    }
    if (dropped == 0) return 0;
    size_t w = 0;
    for (size_t e = 0; e < m; ++e)
      if (!drop[e]) edges[2 * w] = edges[2 * e], edges[2 * w + 1] = edges[2 * e + 1], ++w;
    edges.resize(2 * w);
    return dropped;
  }

  CurveNetwork& net_;
  double tol_;
  const std::vector<double>& P_;
  const std::vector<int64_t>& E_;
  std::vector<Split> splits_;
  std::vector<Crossing> crossings_;
};

}  // namespace

int64_t splitIntersections(CurveNetwork& network, double tolerance, IntersectionStats* stats) {
  if (!(tolerance >= 0) || !std::isfinite(tolerance))
    fail(ErrorKind::Value, "intersection tolerance must be finite and >= 0 (got " + formatNumber(tolerance) + ")");
  IntersectionStats local;
  const int64_t inserted = Planarizer(network, tolerance).run(local);
  if (stats) *stats = local;
  return inserted;
}

}  // namespace tg::geom
