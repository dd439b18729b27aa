#include "geom/point_cloud_normals.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <queue>

#include "geom/geom_error.h"
#include "geom/parallel.h"

namespace tg::geom {

namespace {

// Smallest-eigenvalue eigenvector of the neighbourhood covariance (unit length).
Point3 pcaNormal(const PointCloud& cloud, const int64_t* nbrs, int64_t k) {
  const double* p = cloud.positionsData();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int64_t j = 0; j < k; ++j) mean += Eigen::Vector3d(p[3 * nbrs[j]], p[3 * nbrs[j] + 1], p[3 * nbrs[j] + 2]);
  mean /= static_cast<double>(k);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int64_t j = 0; j < k; ++j) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[3 * nbrs[j]], p[3 * nbrs[j] + 1], p[3 * nbrs[j] + 2]) - mean;
    cov.noalias() += d * d.transpose();
  }
  if (cov.cwiseAbs().maxCoeff() == 0) return {0, 0, 1};
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cov);  // eigenvalues ascending
  Eigen::Vector3d n = solver.eigenvectors().col(0).normalized();
  return {n.x(), n.y(), n.z()};
}

// The symmetrised kNN graph as adjacency lists, each sorted by neighbour index (so edge
// order, and with it the spanning tree, depends only on the cloud).
std::vector<std::vector<int64_t>> knnGraph(const NeighborTable& t) {
  std::vector<std::vector<int64_t>> adj(static_cast<size_t>(t.rows));
  for (int64_t i = 0; i < t.rows; ++i)
    for (int64_t j = 0; j < t.k; ++j) {
      const int64_t n = t.indices[i * t.k + j];
      adj[i].push_back(n);
      adj[n].push_back(i);
    }
  for (auto& a : adj) {
    std::sort(a.begin(), a.end());
    a.erase(std::unique(a.begin(), a.end()), a.end());
  }
  return adj;
}

double absDot(const std::vector<double>& n, int64_t a, int64_t b) {
  return std::abs(n[3 * a] * n[3 * b] + n[3 * a + 1] * n[3 * b + 1] + n[3 * a + 2] * n[3 * b + 2]);
}

void flipIfOpposed(std::vector<double>& n, int64_t child, int64_t parent) {
  const double d = n[3 * child] * n[3 * parent] + n[3 * child + 1] * n[3 * parent + 1] + n[3 * child + 2] * n[3 * parent + 2];
  if (d < 0)
    for (int c = 0; c < 3; ++c) n[3 * child + c] = -n[3 * child + c];
}

// Seeds in order: largest z first, ties by smallest index.
std::vector<int64_t> seedOrder(const PointCloud& cloud) {
  std::vector<int64_t> order(static_cast<size_t>(cloud.size()));
  for (int64_t i = 0; i < cloud.size(); ++i) order[i] = i;
  const double* p = cloud.positionsData();
  std::sort(order.begin(), order.end(), [p](int64_t a, int64_t b) {
    return p[3 * a + 2] > p[3 * b + 2] || (p[3 * a + 2] == p[3 * b + 2] && a < b);
  });
  return order;
}

}  // namespace

std::vector<double> estimateNormals(const PointCloud& cloud, int64_t k, int threads) {
  if (k < 3 || k > cloud.size())
    fail(ErrorKind::Value, "normal estimation needs 3 <= k <= " + std::to_string(cloud.size()) +
                               " neighbours (got k = " + std::to_string(k) + ")");
  const NeighborTable t = cloud.knnAll(k, /*includeSelf=*/true, threads);
  std::vector<double> normals(static_cast<size_t>(3 * cloud.size()));
  parallelFor(cloud.size(), threads, [&](int64_t begin, int64_t end) {
    for (int64_t i = begin; i < end; ++i) {
      const Point3 n = pcaNormal(cloud, t.indices.data() + i * k, k);
      std::copy(n.begin(), n.end(), normals.begin() + 3 * i);
    }
  });
  return normals;
}

void orientNormals(const PointCloud& cloud, std::vector<double>& normals, int64_t k, int threads) {
  const int64_t n = cloud.size();
  if (normals.size() != static_cast<size_t>(3 * n))
    fail(ErrorKind::Value, "normals must be [" + std::to_string(n) + ", 3] (got " + std::to_string(normals.size()) +
                               " values)");
  if (n == 0) return;
  if (n == 1) {
    if (normals[2] < 0)
      for (int c = 0; c < 3; ++c) normals[c] = -normals[c];
    return;
  }
  if (k < 1 || k >= n)
    fail(ErrorKind::Value, "normal orientation needs 1 <= k < " + std::to_string(n) + " neighbours (got k = " +
                               std::to_string(k) + ")");
  const auto adj = knnGraph(cloud.knnAll(k, /*includeSelf=*/false, threads));
  std::vector<char> done(static_cast<size_t>(n), 0);
  // Prim: a heap of (weight, to, from); std::greater pops the smallest weight, then the
  // smallest target index, then the smallest parent index.
  struct Entry {
    double w;
    int64_t to, from;
    bool operator>(const Entry& o) const {
      if (w != o.w) return w > o.w;
      if (to != o.to) return to > o.to;
      return from > o.from;
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> heap;
  for (int64_t seed : seedOrder(cloud)) {
    if (done[seed]) continue;
    if (normals[3 * seed + 2] < 0)
      for (int c = 0; c < 3; ++c) normals[3 * seed + c] = -normals[3 * seed + c];
    done[seed] = 1;
    for (int64_t j : adj[seed]) heap.push({1.0 - absDot(normals, seed, j), j, seed});
    while (!heap.empty()) {
      const Entry e = heap.top();
      heap.pop();
      if (done[e.to]) continue;
      done[e.to] = 1;
      flipIfOpposed(normals, e.to, e.from);
      for (int64_t j : adj[e.to])
        if (!done[j]) heap.push({1.0 - absDot(normals, e.to, j), j, e.to});
    }
  }
}

std::vector<double> computeNormals(const PointCloud& cloud, int64_t k, bool orient, int threads) {
  std::vector<double> normals = estimateNormals(cloud, k, threads);
  if (orient) orientNormals(cloud, normals, std::min<int64_t>(k, cloud.size() - 1), threads);
  return normals;
}

}  // namespace tg::geom
