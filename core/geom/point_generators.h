// Synthetic point clouds for examples and tests.
#pragma once
#include <cstdint>

#include "geom/point_cloud.h"

namespace tg::geom {

// n points on the sphere |p - center| = radius, on a Fibonacci lattice (deterministic and
// close to uniform: equal-area latitude bands, the golden angle between successive points):
// point i has z = 1 - (2i + 1) / n, longitude i * pi * (3 - sqrt 5) + offset, scaled by
// radius and moved to center. seed 0 gives offset 0; any other seed rotates the lattice
// about the z axis by offset = 2 pi * Rng(seed).uniform01(). (Longitudes go through
// std::cos/std::sin, so the last bit can differ between C libraries.)
// Value error for n < 0, radius not finite and > 0, or a non-finite center.
PointCloud generateSphere(int64_t n, double radius, const Point3& center = {0, 0, 0}, uint64_t seed = 0);

}  // namespace tg::geom
