#include "geom/curve_ops.h"

#include <algorithm>
#include <cmath>

#include "geom/geom_error.h"

namespace tg::geom {

namespace {

// One Jacobi umbrella step over the nodes of degree 2.
void umbrellaStep(CurveNetwork& net, double factor) {
  const std::vector<double>& p = net.positions();
  std::vector<double> next = p;
  for (int64_t n = 0; n < net.nodeCount(); ++n) {
    const auto edges = net.incidentEdges(n);
    if (edges.size() != 2) continue;
    const int64_t u = net.opposite(edges[0], n), v = net.opposite(edges[1], n);
    for (int d = 0; d < 3; ++d) next[3 * n + d] = p[3 * n + d] + factor * (0.5 * (p[3 * u + d] + p[3 * v + d]) - p[3 * n + d]);
  }
  net.setPositions(std::move(next));
}

Point3 pointAt(const std::vector<double>& pts, size_t i) { return {pts[3 * i], pts[3 * i + 1], pts[3 * i + 2]}; }

void checkPolyline(const std::vector<double>& points, size_t minPoints, const char* what) {
  if (points.size() % 3 != 0)
    fail(ErrorKind::Value, std::string(what) + ": points must be [N, 3] (got " + std::to_string(points.size()) + " values)");
  if (points.size() / 3 < minPoints)
    fail(ErrorKind::Value, std::string(what) + " needs at least " + std::to_string(minPoints) + " points (got " +
                               std::to_string(points.size() / 3) + ")");
  for (double v : points)
    if (!std::isfinite(v)) fail(ErrorKind::Value, std::string(what) + ": point coordinates must be finite");
}

// Arc length at each vertex (and, closed, at the return to the start): cum[0] = 0.
std::vector<double> arcLengths(const std::vector<double>& points, bool closed) {
  const size_t n = points.size() / 3;
  std::vector<double> cum{0.0};
  for (size_t i = 1; i < n; ++i) cum.push_back(cum.back() + distance(pointAt(points, i - 1), pointAt(points, i)));
  if (closed) cum.push_back(cum.back() + distance(pointAt(points, n - 1), pointAt(points, 0)));
  return cum;
}

double polylineLength(const std::vector<double>& points, bool closed) {
  checkPolyline(points, 2, "resampling");
  return arcLengths(points, closed).back();
}

}  // namespace

void taubinSmooth(CurveNetwork& network, int64_t iterations, double lambda, double mu) {
  if (iterations < 0) fail(ErrorKind::Value, "iterations must be >= 0 (got " + std::to_string(iterations) + ")");
  if (!(lambda > 0) || !std::isfinite(lambda) || !(mu < -lambda) || !std::isfinite(mu))
    fail(ErrorKind::Value, "Taubin smoothing needs lambda > 0 and mu < -lambda (got lambda = " + formatNumber(lambda) +
                               ", mu = " + formatNumber(mu) + ")");
  for (int64_t it = 0; it < iterations; ++it) {
    umbrellaStep(network, lambda);
    umbrellaStep(network, mu);
  }
}

std::vector<double> resampleUniformCurve(const std::vector<double>& points, int64_t count, bool closed) {
  checkPolyline(points, 2, "resampling");
  const int64_t minCount = closed ? 3 : 2;
  if (count < minCount)
    fail(ErrorKind::Value, std::string("resampling a ") + (closed ? "closed" : "open") + " curve needs count >= " +
                               std::to_string(minCount) + " (got " + std::to_string(count) + ")");
  const std::vector<double> cum = arcLengths(points, closed);
  const double L = cum.back();
  if (!(L > 0)) fail(ErrorKind::Value, "cannot resample a curve of length 0");
  const size_t n = points.size() / 3;
  const double step = L / static_cast<double>(closed ? count : count - 1);
  std::vector<double> out;
  out.reserve(static_cast<size_t>(3 * count));
  size_t seg = 0;  // segment [cum[seg], cum[seg + 1]] from vertex seg to seg + 1 (mod n)
  for (int64_t j = 0; j < count; ++j) {
    if (!closed && j == count - 1) {  // the end exactly
      const Point3 last = pointAt(points, n - 1);
      out.insert(out.end(), last.begin(), last.end());
      break;
    }
    const double s = step * static_cast<double>(j);
    while (seg + 2 < cum.size() && cum[seg + 1] <= s) ++seg;
    const Point3 a = pointAt(points, seg), b = pointAt(points, (seg + 1) % n);
    const double len = cum[seg + 1] - cum[seg];
    const double t = len > 0 ? std::clamp((s - cum[seg]) / len, 0.0, 1.0) : 0.0;
    for (int d = 0; d < 3; ++d) out.push_back(a[d] + t * (b[d] - a[d]));
  }
  return out;
}

std::vector<double> resampleUniformCurveSpacing(const std::vector<double>& points, double spacing, bool closed) {
  if (!(spacing > 0) || !std::isfinite(spacing))
    fail(ErrorKind::Value, "resampling spacing must be finite and > 0 (got " + formatNumber(spacing) + ")");
  const double L = polylineLength(points, closed);
  if (!(L > 0)) fail(ErrorKind::Value, "cannot resample a curve of length 0");
  const double segments = std::round(L / spacing);
  if (!(segments < 1e9)) fail(ErrorKind::Value, "resampling spacing is too small for the curve (over 1e9 points)");
  const auto k = static_cast<int64_t>(segments);
  return resampleUniformCurve(points, closed ? std::max<int64_t>(k, 3) : std::max<int64_t>(k + 1, 2), closed);
}

CurveNetwork buildPolyline(const std::vector<double>& points, bool closed) {
  checkPolyline(points, closed ? 3 : 2, closed ? "a closed polyline" : "a polyline");
  const auto n = static_cast<int64_t>(points.size() / 3);
  std::vector<int64_t> edges;
  edges.reserve(static_cast<size_t>(2 * n));
  for (int64_t i = 0; i + 1 < n; ++i) edges.insert(edges.end(), {i, i + 1});
  if (closed) edges.insert(edges.end(), {n - 1, 0});
  CurveNetwork net;
  net.buildFromArrays(points, std::move(edges));
  return net;
}

}  // namespace tg::geom
