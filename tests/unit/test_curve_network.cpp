// Unit tests: the curve-network kernels of core/geom (CurveNetwork, exact orient2d,
// splitIntersections, Taubin smoothing, resampling, polylines).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "geom/curve_intersections.h"
#include "geom/curve_network.h"
#include "geom/curve_ops.h"
#include "geom/geom_error.h"
#include "geom/predicates.h"
#include "geom/random.h"

using namespace tg::geom;

namespace {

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

const double kPi = 3.14159265358979323846;

std::vector<double> circlePoints(int n, double r, double phase = 0) {
  std::vector<double> p;
  for (int i = 0; i < n; ++i) {
    const double a = phase + 2 * kPi * i / n;
    p.insert(p.end(), {r * std::cos(a), r * std::sin(a), 0});
  }
  return p;
}

// Edges as a set of unordered node pairs.
std::set<std::pair<int64_t, int64_t>> edgeSet(const CurveNetwork& net) {
  std::set<std::pair<int64_t, int64_t>> s;
  for (int64_t e = 0; e < net.edgeCount(); ++e) {
    const auto ab = net.edge(e);
    s.insert({std::min(ab[0], ab[1]), std::max(ab[0], ab[1])});
  }
  return s;
}

// The polar web: `rings` closed rings (radius 1 .. rings) of `spokes` nodes, and `spokes`
// radial edges from a hub node at the origin to radius rings + 1, each crossing every
// ring. Ring nodes sit at angle (j + offset) * 2 pi / spokes; offset 0.5 puts every
// spoke through the middle of a ring edge, offset 0 through a ring node.
CurveNetwork polarWeb(int rings, int spokes, double offset) {
  CurveNetwork net;
  for (int r = 1; r <= rings; ++r) {
    const int64_t first = net.nodeCount();
    for (int j = 0; j < spokes; ++j) {
      const double a = 2 * kPi * (j + offset) / spokes;
      net.addNode(r * std::cos(a), r * std::sin(a), 0);
    }
    for (int j = 0; j < spokes; ++j) net.addEdge(first + j, first + (j + 1) % spokes);
  }
  const int64_t hub = net.addNode(0, 0, 0);
  for (int j = 0; j < spokes; ++j) {
    const double a = 2 * kPi * j / spokes;
    const int64_t end = net.addNode((rings + 1) * std::cos(a), (rings + 1) * std::sin(a), 0);
    net.addEdge(hub, end);
  }
  return net;
}

}  // namespace

// ---------------------------------------------------------------- the container

TEST(CurveNetworkBasics, IdsAndValidation) {
  CurveNetwork net;
  EXPECT_EQ(net.addNode(0, 0, 0), 0);
  EXPECT_EQ(net.addNode(1, 0, 0), 1);
  EXPECT_EQ(net.addNode(1, 2, 0), 2);
  EXPECT_EQ(net.addEdge(0, 1), 0);
  EXPECT_EQ(net.addEdge(1, 2), 1);
  EXPECT_EQ(net.nodeCount(), 3);
  EXPECT_EQ(net.edgeCount(), 2);
  EXPECT_EQ(net.edge(1), (std::array<int64_t, 2>{1, 2}));
  EXPECT_EQ(net.edgesData()[2], 1);
  EXPECT_EQ(net.positionsData()[7], 2);
  expectGeomError([&] { net.addEdge(0, 3); }, ErrorKind::Bounds, "node 3 out of range (the curve network has 3 nodes)");
  expectGeomError([&] { net.addEdge(-1, 0); }, ErrorKind::Bounds, "node -1 out of range");
  expectGeomError([&] { net.addEdge(2, 2); }, ErrorKind::Value, "itself");
  expectGeomError([&] { net.addNode(0, INFINITY, 0); }, ErrorKind::Value, "finite");
  expectGeomError([&] { net.edge(2); }, ErrorKind::Bounds, "edge 2 out of range");
  expectGeomError([&] { net.node(5); }, ErrorKind::Bounds, "node 5 out of range");
  EXPECT_DOUBLE_EQ(net.length(), 3.0);
  const Box3 b = net.aabb();
  EXPECT_EQ(b.min, (Point3{0, 0, 0}));
  EXPECT_EQ(b.max, (Point3{1, 2, 0}));
  expectGeomError([] { CurveNetwork().aabb(); }, ErrorKind::Value, "empty");
}

TEST(CurveNetworkBasics, BuildFromArrays) {
  CurveNetwork net;
  net.buildFromArrays({0, 0, 0, 1, 0, 0, 2, 0, 0, 5, 5, 5}, {0, 1, 1, 2});
  EXPECT_EQ(net.nodeCount(), 4);
  EXPECT_EQ(net.edgeCount(), 2);
  expectGeomError([&] { net.buildFromArrays({0, 0, 0, 1}, {}); }, ErrorKind::Value, "[N, 3]");
  expectGeomError([&] { net.buildFromArrays({0, 0, 0, 1, 1, 1}, {0}); }, ErrorKind::Value, "[E, 2]");
  expectGeomError([&] { net.buildFromArrays({0, 0, 0, 1, 1, 1}, {0, 1, 1, 2}); }, ErrorKind::Bounds,
                  "edge 1: node 2 out of range");
  expectGeomError([&] { net.buildFromArrays({0, 0, 0, 1, 1, 1}, {0, 1, 1, 1}); }, ErrorKind::Value,
                  "edge 1 joins node 1 to itself");
  expectGeomError([&] { net.buildFromArrays({0, 0, NAN}, {}); }, ErrorKind::Value, "node 0");
  // a failed build leaves the network as it was
  EXPECT_EQ(net.nodeCount(), 4);
}

TEST(CurveNetworkBasics, ConnectivityAndComponents) {
  CurveNetwork net;
  for (int i = 0; i < 7; ++i) net.addNode(i, 0, 0);
  net.addEdge(5, 6);
  net.addEdge(0, 2);
  net.addEdge(2, 4);
  net.addEdge(4, 0);  // triangle 0-2-4; node 1 and 3 isolated; 5-6
  EXPECT_EQ(net.degree(0), 2);
  EXPECT_EQ(net.degree(1), 0);
  const auto inc = net.incidentEdges(2);
  EXPECT_EQ(std::vector<int64_t>(inc.begin(), inc.end()), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(net.opposite(1, 2), 0);
  expectGeomError([&] { net.opposite(0, 2); }, ErrorKind::Value, "does not touch");
  EXPECT_EQ(net.componentLabels(), (std::vector<int64_t>{0, 1, 0, 2, 0, 3, 3}));
  EXPECT_EQ(net.componentCount(), 4);
  // edits rebuild the adjacency
  net.addEdge(1, 3);
  net.addEdge(3, 6);
  EXPECT_EQ(net.componentLabels(), (std::vector<int64_t>{0, 1, 0, 1, 0, 1, 1}));
  EXPECT_EQ(net.componentCount(), 2);
  EXPECT_EQ(CurveNetwork().componentCount(), 0);
}

TEST(CurveNetworkBasics, NodeProperties) {
  CurveNetwork net;
  net.addNode(0, 0, 0);
  net.addNode(1, 0, 0);
  net.setNodeProperty("w", 1, {2, 4});
  net.setNodeProperty("color", 3, {1, 0, 0, 0, 0, 1});
  EXPECT_EQ(net.nodePropertyNames(), (std::vector<std::string>{"color", "w"}));
  EXPECT_EQ(net.getNodeProperty("w").values, (std::vector<double>{2, 4}));
  expectGeomError([&] { net.setNodeProperty("v", 2, {1, 2, 3, 4}); }, ErrorKind::Value, "width 2 (it must be 1 or 3)");
  expectGeomError([&] { net.setNodeProperty("v", 1, {1, 2, 3}); }, ErrorKind::Value,
                  "has 3 values, expected 2 (2 nodes x width 1)");
  expectGeomError([&] { net.getNodeProperty("nope"); }, ErrorKind::Value, "has no property 'nope'");
  net.addNode(2, 0, 0);
  EXPECT_EQ(net.getNodeProperty("w").values, (std::vector<double>{2, 4, 0}));
  const int64_t m = net.addInterpolatedNode({0.25, 0, 0}, {{0, 0.75}, {1, 0.25}});
  EXPECT_EQ(net.getNodeProperty("w").values[m], 2.5);
  EXPECT_EQ(net.getNodeProperty("color").values[3 * m + 2], 0.25);
}

// ---------------------------------------------------------------- predicates

TEST(CurveNetworkPredicates, Orient2dIsExact) {
  EXPECT_EQ(orient2d(0, 0, 1, 0, 0, 1), 1);
  EXPECT_EQ(orient2d(0, 0, 0, 1, 1, 0), -1);
  EXPECT_EQ(orient2d(0, 0, 1, 1, 2, 2), 0);
  // Points nearly on the line y = x, perturbed by one ulp: the naive formula gets many of
  // these wrong; the exact sign is the sign of the perturbation (Kettner et al.'s classic
  // failure of the floating-point predicate).
  const double b = 12.0, c = 24.0;
  for (int i = 0; i < 256; ++i) {
    const double px = 0.5 + i * 0x1.0p-53;
    for (int j = 0; j < 256; ++j) {
      const double py = 0.5 + j * 0x1.0p-53;
      // orient(p, (b,b), (c,c)) = (px - c)(b - c) - (py - c)(b - c) = (b - c)(px - py),
      // and b - c < 0
      const int want = px > py ? -1 : (px < py ? 1 : 0);
      ASSERT_EQ(orient2d(px, py, b, b, c, c), want) << i << " " << j;
    }
  }
  // a large-magnitude, tiny-area triangle
  EXPECT_EQ(orient2d(1e15, 1e15, 1e15 + 1, 1e15 + 1, 1e15 + 2, 1e15 + 2), 0);
  EXPECT_EQ(orient2d(1e15, 1e15, 1e15 + 1, 1e15 + 1, 1e15 + 2, 1e15 + 2.125), 1);
}

// ---------------------------------------------------------------- intersections

TEST(CurveNetworkIntersections, XCrossing) {
  CurveNetwork net;
  net.buildFromArrays({0, 0, 0, 2, 2, 2, 0, 2, 0, 2, 0, 4}, {0, 1, 2, 3});
  net.setNodeProperty("w", 1, {0, 2, 10, 20});
  IntersectionStats st;
  EXPECT_EQ(splitIntersections(net, 0, &st), 1);
  EXPECT_EQ(st.nodesInserted, 1);
  EXPECT_EQ(st.edgesSplit, 2);
  EXPECT_EQ(net.nodeCount(), 5);
  EXPECT_EQ(net.edgeCount(), 4);
  const Point3 m = net.node(4);
  EXPECT_DOUBLE_EQ(m[0], 1);
  EXPECT_DOUBLE_EQ(m[1], 1);
  EXPECT_DOUBLE_EQ(m[2], 1.5);  // mean of z = 1 (first edge) and z = 2 (second)
  EXPECT_DOUBLE_EQ(net.getNodeProperty("w").values[4], 0.5 * (1 + 15));
  EXPECT_EQ(edgeSet(net), (std::set<std::pair<int64_t, int64_t>>{{0, 4}, {1, 4}, {2, 4}, {3, 4}}));
  EXPECT_EQ(net.componentCount(), 1);
  // a second pass finds nothing more
  EXPECT_EQ(splitIntersections(net), 0);
  EXPECT_EQ(net.edgeCount(), 4);
}

TEST(CurveNetworkIntersections, TouchingAndDisjointAreLeftAlone) {
  CurveNetwork net;
  // L shape sharing node 1; a disjoint parallel edge; an edge ending exactly where
  // another ends (distinct nodes at the same point: not merged)
  net.buildFromArrays({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0.5, 0, 0.9, 0.5, 0, 1, 1, 0, 2, 2, 0},
                      {0, 1, 1, 2, 3, 4, 5, 6});
  EXPECT_EQ(splitIntersections(net), 0);
  EXPECT_EQ(net.edgeCount(), 4);
  EXPECT_EQ(net.componentCount(), 3);  // {0,1,2}, {3,4}, {5,6}
}

TEST(CurveNetworkIntersections, TJunction) {
  CurveNetwork net;
  net.buildFromArrays({0, 0, 0, 2, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 1, 2, 3});
  IntersectionStats st;
  EXPECT_EQ(splitIntersections(net, 0, &st), 0);
  EXPECT_EQ(st.tJunctions, 1);
  EXPECT_EQ(st.edgesSplit, 1);
  EXPECT_EQ(net.nodeCount(), 4);
  EXPECT_EQ(edgeSet(net), (std::set<std::pair<int64_t, int64_t>>{{0, 2}, {1, 2}, {2, 3}}));
  EXPECT_EQ(net.componentCount(), 1);
  // an endpoint a hair off the edge: not a T-junction exactly, one with a tolerance
  CurveNetwork near;
  near.buildFromArrays({0, 0, 0, 2, 0, 0, 1, 1e-12, 0, 1, 1, 0}, {0, 1, 2, 3});
  EXPECT_EQ(splitIntersections(near), 0);
  EXPECT_EQ(near.edgeCount(), 2);
  EXPECT_EQ(splitIntersections(near, 1e-9), 0);
  EXPECT_EQ(near.edgeCount(), 3);
  EXPECT_EQ(near.componentCount(), 1);
  // an endpoint just across the edge: a proper crossing exactly (a new node very close to
  // it); with a tolerance the T-junction at the existing node instead
  CurveNetwork across;
  across.buildFromArrays({0, 0, 0, 2, 0, 0, 1, -1e-12, 0, 1, 1, 0}, {0, 1, 2, 3});
  CurveNetwork across2 = across;
  EXPECT_EQ(splitIntersections(across), 1);
  EXPECT_EQ(splitIntersections(across2, 1e-9), 0);
  EXPECT_EQ(across2.nodeCount(), 4);
  EXPECT_EQ(across2.edgeCount(), 3);
  expectGeomError([&] { splitIntersections(across, -1); }, ErrorKind::Value, "tolerance");
}

TEST(CurveNetworkIntersections, CollinearOverlap) {
  CurveNetwork net;
  // 0 (0,0) - 1 (2,0) and 2 (1,0) - 3 (3,0) overlap on [1, 2]
  net.buildFromArrays({0, 0, 0, 2, 0, 0, 1, 0, 0, 3, 0, 0}, {0, 1, 2, 3});
  IntersectionStats st;
  EXPECT_EQ(splitIntersections(net, 0, &st), 0);
  EXPECT_EQ(st.tJunctions, 2);
  EXPECT_EQ(st.duplicatesRemoved, 1);
  EXPECT_EQ(net.edges(), (std::vector<int64_t>{0, 2, 2, 1, 1, 3}));
  EXPECT_DOUBLE_EQ(net.length(), 3);
  // containment: the inner edge is a copy of the middle piece
  CurveNetwork in;
  in.buildFromArrays({0, 0, 0, 3, 3, 0, 1, 1, 0, 2, 2, 0}, {0, 1, 2, 3});
  EXPECT_EQ(splitIntersections(in), 0);
  EXPECT_EQ(edgeSet(in), (std::set<std::pair<int64_t, int64_t>>{{0, 2}, {2, 3}, {1, 3}}));
  EXPECT_EQ(in.edgeCount(), 3);
  EXPECT_EQ(in.edge(1), (std::array<int64_t, 2>{2, 3}));  // the inner edge keeps its id
  // collinear edges sharing a node, one longer
  CurveNetwork shared;
  shared.buildFromArrays({0, 0, 0, 1, 0, 0, 2, 0, 0}, {0, 1, 0, 2});
  EXPECT_EQ(splitIntersections(shared), 0);
  EXPECT_EQ(edgeSet(shared), (std::set<std::pair<int64_t, int64_t>>{{0, 1}, {1, 2}}));
  // an exact duplicate edge is removed
  CurveNetwork dup;
  dup.buildFromArrays({0, 0, 0, 1, 0, 0}, {0, 1, 1, 0});
  EXPECT_EQ(splitIntersections(dup), 0);
  EXPECT_EQ(dup.edgeCount(), 1);
}

TEST(CurveNetworkIntersections, ConcurrentCrossingsShareANode) {
  // three lines through (1, 1) at exactly representable points: one node, not three
  CurveNetwork net;
  net.buildFromArrays({0, 0, 0, 2, 2, 0, 0, 2, 0, 2, 0, 0, 0, 1, 0, 2, 1, 0}, {0, 1, 2, 3, 4, 5});
  EXPECT_EQ(splitIntersections(net), 1);
  EXPECT_EQ(net.edgeCount(), 6);
  EXPECT_EQ(net.degree(6), 6);
}

TEST(CurveNetworkIntersections, PolarWeb) {
  // spokes through the middle of ring edges: 5 x 12 proper crossings
  CurveNetwork web = polarWeb(5, 12, 0.5);
  EXPECT_EQ(web.componentCount(), 6);  // 5 rings + the hub with its spokes
  const double before = web.length();
  IntersectionStats st;
  EXPECT_EQ(splitIntersections(web, 0, &st), 60);
  EXPECT_EQ(st.edgesSplit, 60 + 12);
  EXPECT_EQ(web.nodeCount(), 60 + 1 + 12 + 60);
  EXPECT_EQ(web.edgeCount(), 2 * 60 + 12 * 6);
  EXPECT_EQ(web.componentCount(), 1);
  EXPECT_EQ(web.componentLabels(), std::vector<int64_t>(static_cast<size_t>(web.nodeCount()), 0));
  EXPECT_NEAR(web.length(), before, 1e-9);  // the pieces add up to the edges
  for (int64_t n = 73; n < web.nodeCount(); ++n) EXPECT_EQ(web.degree(n), 4) << n;
  EXPECT_EQ(splitIntersections(web), 0);

  // spokes through ring nodes: with a tolerance these are T-junctions, no new node
  CurveNetwork web2 = polarWeb(5, 12, 0.0);
  EXPECT_EQ(splitIntersections(web2, 1e-9, &st), 0);
  EXPECT_EQ(st.tJunctions, 60);
  EXPECT_EQ(web2.edgeCount(), 60 + 12 * 6);
  EXPECT_EQ(web2.componentCount(), 1);
}

TEST(CurveNetworkIntersections, RandomSegmentsMatchBruteForce) {
  // Random segments in general position: the number of inserted nodes equals the number of
  // properly crossing pairs found by testing all pairs.
  Rng rng(2024);
  std::vector<double> pos;
  std::vector<int64_t> edges;
  const int n = 400;
  for (int i = 0; i < n; ++i) {
    const double x = rng.uniform01() * 10, y = rng.uniform01() * 10;
    const double a = rng.uniform01() * 2 * kPi, len = 0.2 + rng.uniform01() * (i % 20 == 0 ? 8 : 1);
    pos.insert(pos.end(), {x, y, 0, x + len * std::cos(a), y + len * std::sin(a), 0});
    edges.insert(edges.end(), {2 * i, 2 * i + 1});
  }
  int64_t want = 0;
  auto P = [&](int64_t v, int d) { return pos[3 * v + d]; };
  for (int e = 0; e < n; ++e)
    for (int f = e + 1; f < n; ++f) {
      const int64_t a = 2 * e, b = 2 * e + 1, c = 2 * f, d = 2 * f + 1;
      const int o1 = orient2d(P(a, 0), P(a, 1), P(b, 0), P(b, 1), P(c, 0), P(c, 1));
      const int o2 = orient2d(P(a, 0), P(a, 1), P(b, 0), P(b, 1), P(d, 0), P(d, 1));
      const int o3 = orient2d(P(c, 0), P(c, 1), P(d, 0), P(d, 1), P(a, 0), P(a, 1));
      const int o4 = orient2d(P(c, 0), P(c, 1), P(d, 0), P(d, 1), P(b, 0), P(b, 1));
      if (o1 * o2 < 0 && o3 * o4 < 0) ++want;
    }
  ASSERT_GT(want, 100);
  CurveNetwork net;
  net.buildFromArrays(pos, edges);
  EXPECT_EQ(splitIntersections(net), want);
  EXPECT_EQ(net.edgeCount(), n + 2 * want);
}

// ---------------------------------------------------------------- curve operations

TEST(CurveNetworkOps, BuildPolyline) {
  const CurveNetwork open = buildPolyline({0, 0, 0, 1, 0, 0, 1, 1, 0}, false);
  EXPECT_EQ(open.edges(), (std::vector<int64_t>{0, 1, 1, 2}));
  const CurveNetwork loop = buildPolyline({0, 0, 0, 1, 0, 0, 1, 1, 0}, true);
  EXPECT_EQ(loop.edges(), (std::vector<int64_t>{0, 1, 1, 2, 2, 0}));
  EXPECT_DOUBLE_EQ(loop.length(), 2 + std::sqrt(2.0));
  expectGeomError([] { buildPolyline({0, 0, 0, 1, 0, 0}, true); }, ErrorKind::Value, "at least 3 points");
  expectGeomError([] { buildPolyline({0, 0, 0}, false); }, ErrorKind::Value, "at least 2 points");
  expectGeomError([] { buildPolyline({0, 0, 0, 1}, false); }, ErrorKind::Value, "[N, 3]");
}

TEST(CurveNetworkOps, TaubinKeepsACircle) {
  // a noisy circle: Taubin smooths the noise and keeps the radius (a plain umbrella
  // Laplacian would shrink it by several percent over the same steps)
  Rng rng(3);
  std::vector<double> pts = circlePoints(100, 1.0);
  for (size_t i = 0; i < pts.size(); i += 3) {
    const double s = 1 + 0.01 * (rng.uniform01() - 0.5);
    pts[i] *= s, pts[i + 1] *= s;
  }
  CurveNetwork net = buildPolyline(pts, true);
  taubinSmooth(net, 50, 0.5, -0.53);
  double minR = INFINITY, maxR = 0;
  for (int64_t n = 0; n < net.nodeCount(); ++n) {
    const Point3 p = net.node(n);
    const double r = std::hypot(p[0], p[1]);
    minR = std::min(minR, r), maxR = std::max(maxR, r);
  }
  EXPECT_NEAR(minR, 1.0, 0.01);
  EXPECT_NEAR(maxR, 1.0, 0.01);
  EXPECT_LT(maxR - minR, 0.004);  // the 1% noise is smoothed out
  // endpoints of an open polyline and junctions stay fixed
  CurveNetwork open = buildPolyline({0, 0, 0, 1, 1, 0, 2, 0, 0, 3, 1, 0}, false);
  taubinSmooth(open, 10);
  EXPECT_EQ(open.node(0), (Point3{0, 0, 0}));
  EXPECT_EQ(open.node(3), (Point3{3, 1, 0}));
  EXPECT_NE(open.node(1), (Point3{1, 1, 0}));
  expectGeomError([&] { taubinSmooth(open, 1, 0.5, -0.4); }, ErrorKind::Value, "mu < -lambda");
  expectGeomError([&] { taubinSmooth(open, -1); }, ErrorKind::Value, "iterations");
}

TEST(CurveNetworkOps, ResamplingIsUniform) {
  // a straight line with uneven vertices: equal chord spacing
  const std::vector<double> line = {0, 0, 0, 0.1, 0, 0, 0.15, 0, 0, 3, 0, 0, 4, 0, 0};
  const std::vector<double> r = resampleUniformCurve(line, 9, false);
  ASSERT_EQ(r.size(), 27u);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(r[3 * i], 0.5 * i, 1e-12) << i;
  EXPECT_EQ(r[24], 4.0);  // the end exactly
  // a closed square of side 1 (length 4) into 16 points: arc spacing 0.25, each point on
  // the boundary, the start not repeated
  const std::vector<double> sq = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  const std::vector<double> s = resampleUniformCurve(sq, 16, true);
  ASSERT_EQ(s.size(), 48u);
  for (int i = 0; i < 16; ++i) {
    const double t = 0.25 * i;
    const double x = t <= 1 ? t : t <= 2 ? 1 : t <= 3 ? 3 - t : 0;
    const double y = t <= 1 ? 0 : t <= 2 ? t - 1 : t <= 3 ? 1 : 4 - t;
    EXPECT_NEAR(s[3 * i], x, 1e-12) << i;
    EXPECT_NEAR(s[3 * i + 1], y, 1e-12) << i;
  }
  // by spacing: a circle of circumference ~2 pi at spacing 0.1 -> 63 points
  const std::vector<double> c = resampleUniformCurveSpacing(circlePoints(400, 1.0), 0.1, true);
  ASSERT_EQ(c.size() % 3, 0u);
  const size_t n = c.size() / 3;
  EXPECT_EQ(n, 63u);
  double minD = INFINITY, maxD = 0;
  for (size_t i = 0; i < n; ++i) {
    const size_t j = (i + 1) % n;
    const double d = std::hypot(c[3 * i] - c[3 * j], c[3 * i + 1] - c[3 * j + 1]);
    minD = std::min(minD, d), maxD = std::max(maxD, d);
  }
  EXPECT_LT(maxD - minD, 1e-4);
  EXPECT_EQ(resampleUniformCurveSpacing(line, 1.0, false).size(), 15u);  // 5 points
  expectGeomError([&] { resampleUniformCurve(line, 1, false); }, ErrorKind::Value, "count >= 2");
  expectGeomError([&] { resampleUniformCurve(sq, 2, true); }, ErrorKind::Value, "count >= 3");
  expectGeomError([] { resampleUniformCurve({1, 1, 1, 1, 1, 1}, 4, false); }, ErrorKind::Value, "length 0");
  expectGeomError([&] { resampleUniformCurveSpacing(line, 0, false); }, ErrorKind::Value, "spacing");
}
