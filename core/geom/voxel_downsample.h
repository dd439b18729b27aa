// Voxel-grid downsampling of a point cloud.
#pragma once
#include "geom/point_cloud.h"

namespace tg::geom {

// One point per occupied voxel: the centroid of the points in it, and for every property
// the plain mean of its values over those points (a normal property comes out averaged,
// not renormalised).
//
// Key rule: with origin o = cloud.bounds().min, point p lies in voxel
//   (ix, iy, iz) = (floor((p.x - o.x) / size), floor((p.y - o.y) / size), floor((p.z - o.z) / size))
// computed in double precision exactly as written (subtract, divide, floor), so every key
// is >= 0. Output points are ordered by key lexicographically (ix, then iy, then iz); the
// sums run over a voxel's points in increasing point index, so the result is
// deterministic. Value error if size is not finite and > 0, or if a key would exceed 2^53
// (size too small for the extent). An empty cloud gives an empty cloud.
PointCloud voxelDownsample(const PointCloud& cloud, double size);

}  // namespace tg::geom
