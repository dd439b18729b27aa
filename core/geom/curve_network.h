// A curve network: nodes (3 doubles each) joined by straight edges (pairs of node ids),
// with named per-node properties. Polylines, closed loops, graphs of curves (a "polar web"
// of rings and spokes) are all curve networks.
//
// Edges are undirected for connectivity (an edge keeps the order it was given in); two
// edges may join the same nodes, an edge may not join a node to itself. The node ->
// incident-edges adjacency (CSR) is built on first use and dropped whenever nodes or
// edges are added or replaced (moving a node keeps it).
//
// Threads: const members may be called from several threads at once (the adjacency is
// built once under a mutex); edits need exclusive access.
#pragma once
#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "geom/point3.h"
#include "geom/property_table.h"

namespace tg::geom {

class CurveNetwork {
 public:
  CurveNetwork() = default;
  CurveNetwork(const CurveNetwork& other);
  CurveNetwork(CurveNetwork&& other) noexcept;
  CurveNetwork& operator=(const CurveNetwork& other);
  CurveNetwork& operator=(CurveNetwork&& other) noexcept;

  // ---- building
  // Appends a node (Value error for a non-finite coordinate); every node property grows by
  // a zero element. Returns its id.
  int64_t addNode(double x, double y, double z);
  int64_t addNode(const Point3& p) { return addNode(p[0], p[1], p[2]); }
  // Appends edge a -> b and returns its id. Bounds error for a node id out of range, Value
  // error for a == b.
  int64_t addEdge(int64_t a, int64_t b);
  // Replaces everything (node properties are dropped): positions [N, 3], edges [E, 2],
  // validated as addNode/addEdge (Value error for a bad shape, naming the edge at fault).
  void buildFromArrays(std::vector<double> positions, std::vector<int64_t> edges);
  // Replaces the edges only (validated the same way).
  void setEdges(std::vector<int64_t> edges);
  // A node at p whose properties are the weighted sums sum_i w_i * property(node_i) of
  // the (node, weight) pairs given (Bounds error for a bad id); used to insert nodes on
  // edges with interpolated properties.
  int64_t addInterpolatedNode(const Point3& p, const std::vector<std::pair<int64_t, double>>& weights);
  void clear();

  // ---- nodes and edges
  int64_t nodeCount() const { return static_cast<int64_t>(positions_.size() / 3); }
  int64_t edgeCount() const { return static_cast<int64_t>(edges_.size() / 2); }
  Point3 node(int64_t i) const;                     // Bounds error for a bad id
  void setNode(int64_t i, const Point3& p);         // Bounds / Value errors
  // Replaces all positions; Value error unless [nodeCount(), 3] and finite.
  void setPositions(std::vector<double> positions);
  std::array<int64_t, 2> edge(int64_t e) const;     // Bounds error for a bad id
  const std::vector<double>& positions() const { return positions_; }
  const std::vector<int64_t>& edges() const { return edges_; }
  // For zero-copy array views ([N, 3] doubles, [E, 2] int64, row-major). Invalidated by
  // any edit.
  const double* positionsData() const { return positions_.data(); }
  const int64_t* edgesData() const { return edges_.data(); }

  // ---- connectivity (built lazily; buildConnectivity() builds it now)
  void buildConnectivity() const;
  int64_t degree(int64_t node) const;  // incident edges (an edge listed twice counts twice)
  // The edges at a node, ascending ids. Valid until the next edit.
  std::span<const int64_t> incidentEdges(int64_t node) const;
  // The other end of edge e from node n (Value error if e does not touch n).
  int64_t opposite(int64_t e, int64_t n) const;
  // Per node, its connected component: labels 0 .. C-1 numbered in order of each
  // component's smallest node id (an isolated node is a component of its own).
  std::vector<int64_t> componentLabels() const;
  int64_t componentCount() const;

  // ---- measures
  Box3 aabb() const;  // Value error if there are no nodes
  double edgeLength(int64_t e) const;
  double length() const;  // sum of the edge lengths, in edge order

  // ---- node properties: width 1 or 3, values.size() == width * nodeCount()
  void setNodeProperty(const std::string& name, int width, std::vector<double> values);
  const Property& getNodeProperty(const std::string& name) const;  // Value error if absent
  bool hasNodeProperty(const std::string& name) const { return props_.has(name); }
  bool removeNodeProperty(const std::string& name) { return props_.remove(name); }
  std::vector<std::string> nodePropertyNames() const { return props_.names(); }  // sorted
  const PropertyTable& nodeProperties() const { return props_; }

 private:
  struct Adjacency {
    std::vector<int64_t> start;  // CSR: node n's edges are incident[start[n] .. start[n+1])
    std::vector<int64_t> incident;
  };
  const Adjacency& adjacency() const;
  void edited();
  void validateEdges(const std::vector<int64_t>& edges, int64_t nodes) const;
  static void validatePositions(const std::vector<double>& positions);

  std::vector<double> positions_;
  std::vector<int64_t> edges_;
  PropertyTable props_{"curve network", "node"};
  mutable std::mutex adjMutex_;
  mutable Adjacency adj_;
  mutable std::atomic<bool> adjReady_{false};
};

}  // namespace tg::geom
