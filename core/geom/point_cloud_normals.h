// Normals of a point cloud: principal component analysis over each point's k nearest
// neighbours, then a consistent orientation by propagation along a minimum spanning tree
// (Hoppe, DeRose, Duchamp, McDonald, Stuetzle 1992, "Surface reconstruction from
// unorganized points", section 3.3).
#pragma once
#include <cstdint>
#include <vector>

#include "geom/point_cloud.h"

namespace tg::geom {

// Unoriented unit normals [size(), 3]: for each point, the eigenvector of the smallest
// eigenvalue of the covariance of its k nearest neighbours (the point itself included, so
// k >= 3 neighbours give a plane; Value error unless 3 <= k <= size()). Each sign is
// whatever the eigensolver returns. A neighbourhood of coincident points has no plane:
// its normal is (0, 0, 1). Rows are computed on up to `threads` threads; the result does
// not depend on it.
std::vector<double> estimateNormals(const PointCloud& cloud, int64_t k, int threads = 1);

// Flips normals ([size(), 3], in place) so neighbours agree: the graph is the symmetrised
// k-nearest-neighbour graph (self excluded), edge (i, j) weighted 1 - |n_i . n_j|; its
// minimum spanning forest is grown by Prim's algorithm from, in each connected component,
// the point of largest z (ties: smallest index), whose normal is first turned to point to
// +z (n_z >= 0); each point reached from its tree parent p is flipped if n . n_p < 0.
// Ties in weight are broken by point index, so the result is deterministic.
// Value error unless normals.size() == 3 * size() and 1 <= k < size().
void orientNormals(const PointCloud& cloud, std::vector<double>& normals, int64_t k, int threads = 1);

// estimateNormals, then orientNormals with the same k (orient = false: unoriented).
std::vector<double> computeNormals(const PointCloud& cloud, int64_t k, bool orient = true, int threads = 1);

}  // namespace tg::geom
