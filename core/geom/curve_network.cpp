#include "geom/curve_network.h"

#include <algorithm>
#include <cmath>

#include "geom/geom_error.h"

namespace tg::geom {

namespace {
constexpr unsigned kNodePropertyWidths = (1u << 1) | (1u << 3);
}

// ---------------------------------------------------------------- copy / move
// (the adjacency cache is never carried over: it is rebuilt on demand)

CurveNetwork::CurveNetwork(const CurveNetwork& other)
    : positions_(other.positions_), edges_(other.edges_), props_(other.props_) {}

CurveNetwork::CurveNetwork(CurveNetwork&& other) noexcept
    : positions_(std::move(other.positions_)), edges_(std::move(other.edges_)), props_(std::move(other.props_)) {
  other.edited();
}

CurveNetwork& CurveNetwork::operator=(const CurveNetwork& other) {
  if (this != &other) {
    positions_ = other.positions_;
    edges_ = other.edges_;
    props_ = other.props_;
    edited();
  }
  return *this;
}

CurveNetwork& CurveNetwork::operator=(CurveNetwork&& other) noexcept {
  if (this != &other) {
    positions_ = std::move(other.positions_);
    edges_ = std::move(other.edges_);
    props_ = std::move(other.props_);
    edited();
    other.edited();
  }
  return *this;
}

void CurveNetwork::edited() {
  adj_ = Adjacency{};
  adjReady_.store(false, std::memory_order_release);
}

// ---------------------------------------------------------------- building

void CurveNetwork::validatePositions(const std::vector<double>& positions) {
  if (positions.size() % 3 != 0)
    fail(ErrorKind::Value, "node positions must be [N, 3] (got " + std::to_string(positions.size()) +
                               " values, not a multiple of 3)");
  for (size_t i = 0; i < positions.size(); ++i)
    if (!std::isfinite(positions[i]))
      fail(ErrorKind::Value, "node " + std::to_string(i / 3) + " has a coordinate that is not finite");
}

void CurveNetwork::validateEdges(const std::vector<int64_t>& edges, int64_t nodes) const {
  if (edges.size() % 2 != 0)
    fail(ErrorKind::Value, "edges must be [E, 2] (got " + std::to_string(edges.size()) + " values, not a multiple of 2)");
  for (size_t e = 0; e < edges.size() / 2; ++e) {
    for (int j = 0; j < 2; ++j) {
      const int64_t n = edges[2 * e + j];
      if (n < 0 || n >= nodes)
        fail(ErrorKind::Bounds, "edge " + std::to_string(e) + ": node " + std::to_string(n) +
                                    " out of range (the curve network has " + std::to_string(nodes) + " nodes)");
    }
    if (edges[2 * e] == edges[2 * e + 1])
      fail(ErrorKind::Value, "edge " + std::to_string(e) + " joins node " + std::to_string(edges[2 * e]) +
                                 " to itself (self-loops are not allowed)");
  }
}

int64_t CurveNetwork::addNode(double x, double y, double z) {
  if (!std::isfinite(x) || !std::isfinite(y) || !std::isfinite(z))
    fail(ErrorKind::Value, "node coordinates must be finite");
  positions_.insert(positions_.end(), {x, y, z});
  props_.appendElement();
  edited();
  return nodeCount() - 1;
}

int64_t CurveNetwork::addEdge(int64_t a, int64_t b) {
  if (a < 0 || a >= nodeCount()) failIndex("node", a, nodeCount(), "curve network");
  if (b < 0 || b >= nodeCount()) failIndex("node", b, nodeCount(), "curve network");
  if (a == b) fail(ErrorKind::Value, "an edge cannot join node " + std::to_string(a) + " to itself");
  edges_.insert(edges_.end(), {a, b});
  edited();
  return edgeCount() - 1;
}

void CurveNetwork::buildFromArrays(std::vector<double> positions, std::vector<int64_t> edges) {
  validatePositions(positions);
  validateEdges(edges, static_cast<int64_t>(positions.size() / 3));
  positions_ = std::move(positions);
  edges_ = std::move(edges);
  props_.clear();
  edited();
}

void CurveNetwork::setEdges(std::vector<int64_t> edges) {
  validateEdges(edges, nodeCount());
  edges_ = std::move(edges);
  edited();
}

int64_t CurveNetwork::addInterpolatedNode(const Point3& p, const std::vector<std::pair<int64_t, double>>& weights) {
  for (const auto& [n, w] : weights)
    if (n < 0 || n >= nodeCount()) failIndex("node", n, nodeCount(), "curve network");
  if (!isFinite(p)) fail(ErrorKind::Value, "node coordinates must be finite");
  positions_.insert(positions_.end(), p.begin(), p.end());
  props_.appendBlend(weights);
  edited();
  return nodeCount() - 1;
}

void CurveNetwork::clear() {
  positions_.clear();
  edges_.clear();
  props_.clear();
  edited();
}

// ---------------------------------------------------------------- nodes and edges

Point3 CurveNetwork::node(int64_t i) const {
  if (i < 0 || i >= nodeCount()) failIndex("node", i, nodeCount(), "curve network");
  return {positions_[3 * i], positions_[3 * i + 1], positions_[3 * i + 2]};
}

void CurveNetwork::setNode(int64_t i, const Point3& p) {
  if (i < 0 || i >= nodeCount()) failIndex("node", i, nodeCount(), "curve network");
  if (!isFinite(p)) fail(ErrorKind::Value, "node coordinates must be finite");
  std::copy(p.begin(), p.end(), positions_.begin() + 3 * i);
}

void CurveNetwork::setPositions(std::vector<double> positions) {
  if (positions.size() != positions_.size())
    fail(ErrorKind::Value, "positions must be [" + std::to_string(nodeCount()) + ", 3] (got " +
                               std::to_string(positions.size()) + " values)");
  validatePositions(positions);
  positions_ = std::move(positions);
}

std::array<int64_t, 2> CurveNetwork::edge(int64_t e) const {
  if (e < 0 || e >= edgeCount()) failIndex("edge", e, edgeCount(), "curve network");
  return {edges_[2 * e], edges_[2 * e + 1]};
}

// ---------------------------------------------------------------- connectivity

const CurveNetwork::Adjacency& CurveNetwork::adjacency() const {
  if (!adjReady_.load(std::memory_order_acquire)) {
    std::lock_guard<std::mutex> lock(adjMutex_);
    if (!adjReady_.load(std::memory_order_relaxed)) {
      Adjacency a;
      a.start.assign(static_cast<size_t>(nodeCount() + 1), 0);
      for (int64_t n : edges_) ++a.start[n + 1];
      for (int64_t i = 0; i < nodeCount(); ++i) a.start[i + 1] += a.start[i];
      a.incident.resize(edges_.size());
      std::vector<int64_t> fill(a.start.begin(), a.start.end() - 1);
      for (int64_t e = 0; e < edgeCount(); ++e) {  // ascending edge ids at every node
        a.incident[fill[edges_[2 * e]]++] = e;
        a.incident[fill[edges_[2 * e + 1]]++] = e;
      }
      adj_ = std::move(a);
      adjReady_.store(true, std::memory_order_release);
    }
  }
  return adj_;
}

void CurveNetwork::buildConnectivity() const { (void)adjacency(); }

int64_t CurveNetwork::degree(int64_t n) const {
  if (n < 0 || n >= nodeCount()) failIndex("node", n, nodeCount(), "curve network");
  const Adjacency& a = adjacency();
  return a.start[n + 1] - a.start[n];
}

std::span<const int64_t> CurveNetwork::incidentEdges(int64_t n) const {
  if (n < 0 || n >= nodeCount()) failIndex("node", n, nodeCount(), "curve network");
  const Adjacency& a = adjacency();
  return {a.incident.data() + a.start[n], static_cast<size_t>(a.start[n + 1] - a.start[n])};
}

int64_t CurveNetwork::opposite(int64_t e, int64_t n) const {
  const auto ab = edge(e);
  if (ab[0] == n) return ab[1];
  if (ab[1] == n) return ab[0];
  fail(ErrorKind::Value, "edge " + std::to_string(e) + " does not touch node " + std::to_string(n));
}

std::vector<int64_t> CurveNetwork::componentLabels() const {
  const Adjacency& a = adjacency();
  std::vector<int64_t> label(static_cast<size_t>(nodeCount()), -1);
  std::vector<int64_t> stack;
  int64_t next = 0;
  for (int64_t seed = 0; seed < nodeCount(); ++seed) {
    if (label[seed] >= 0) continue;
    label[seed] = next;
    stack.push_back(seed);
    while (!stack.empty()) {
      const int64_t n = stack.back();
      stack.pop_back();
      for (int64_t j = a.start[n]; j < a.start[n + 1]; ++j) {
        const int64_t e = a.incident[j];
        const int64_t m = edges_[2 * e] == n ? edges_[2 * e + 1] : edges_[2 * e];
        if (label[m] < 0) {
          label[m] = next;
          stack.push_back(m);
        }
      }
    }
    ++next;
  }
  return label;
}

int64_t CurveNetwork::componentCount() const {
  const std::vector<int64_t> labels = componentLabels();
  return labels.empty() ? 0 : *std::max_element(labels.begin(), labels.end()) + 1;
}

// ---------------------------------------------------------------- measures

Box3 CurveNetwork::aabb() const {
  if (nodeCount() == 0) fail(ErrorKind::Value, "an empty curve network has no bounding box");
  Box3 b{node(0), node(0)};
  for (int64_t i = 1; i < nodeCount(); ++i)
    for (int d = 0; d < 3; ++d) {
      b.min[d] = std::min(b.min[d], positions_[3 * i + d]);
      b.max[d] = std::max(b.max[d], positions_[3 * i + d]);
    }
  return b;
}

double CurveNetwork::edgeLength(int64_t e) const {
  const auto ab = edge(e);
  return distance(node(ab[0]), node(ab[1]));
}

double CurveNetwork::length() const {
  double sum = 0;
  for (int64_t e = 0; e < edgeCount(); ++e) sum += edgeLength(e);
  return sum;
}

// ---------------------------------------------------------------- properties

void CurveNetwork::setNodeProperty(const std::string& name, int width, std::vector<double> values) {
  props_.set(name, width, std::move(values), nodeCount(), kNodePropertyWidths);
}

const Property& CurveNetwork::getNodeProperty(const std::string& name) const { return props_.get(name); }

}  // namespace tg::geom
