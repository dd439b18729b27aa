// Random points on a triangle soup: area-weighted uniform sampling and Poisson-disk
// sampling. Input: positions [V, 3] and triangles [F, 3] (vertex ids) as flat arrays.
// Randomness is the platform-independent Rng (geom/random.h: xoshiro256** seeded through
// splitmix64), so a seed gives the same points everywhere.
#pragma once
#include <cstdint>
#include <vector>

namespace tg::geom {

struct SurfaceSamples {
  std::vector<double> positions;  // [count, 3]
  std::vector<int64_t> faces;     // [count]: the triangle each point lies on
};

// `count` points, uniform with respect to area. For each point, three draws u0, u1, u2 of
// Rng::uniform01 in that order: the triangle is the first whose running area sum exceeds
// u0 * totalArea (triangles of zero area are never chosen), and with s = sqrt(u1) the point
// is (1 - s) a + s (1 - u2) b + s u2 c (Osada et al. 2002).
// Value error for a bad array shape, count < 0, a non-finite coordinate or a total area of
// 0; Bounds error for a vertex id out of range.
SurfaceSamples sampleSurface(const std::vector<double>& positions, const std::vector<int64_t>& triangles,
                             int64_t count, uint64_t seed);

// Points at least `radius` apart (Euclidean distance in 3D, not geodesic) by dart
// throwing: candidates come from the area-weighted stream of sampleSurface (same seed,
// same order) and a candidate is kept if no kept point lies closer than radius (checked in
// a hash grid of cell size radius). The stream has 30 * ceil(area / (sqrt(3)/2 radius^2))
// candidates, 30 times the number a hexagonal packing of the surface would hold, enough
// that dart throwing is close to saturation; it is deterministic for a seed.
// Value error for radius not finite and > 0, or when that stream would exceed 2^26
// candidates (radius too small for the area), and as sampleSurface.
SurfaceSamples poissonDiskSample(const std::vector<double>& positions, const std::vector<int64_t>& triangles,
                                 double radius, uint64_t seed);

}  // namespace tg::geom
