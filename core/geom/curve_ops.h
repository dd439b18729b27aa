// Operations on curves: Taubin smoothing of a network, uniform resampling of a polyline,
// building a network from a polyline.
#pragma once
#include <cstdint>
#include <vector>

#include "geom/curve_network.h"

namespace tg::geom {

// Taubin's lambda|mu smoothing (Taubin 1995, "A signal processing approach to fair
// surface design"), in place. Each iteration is two Jacobi steps, first with factor
// lambda, then with mu: p_i += factor * (mean of p_i's neighbours - p_i), neighbours
// being the other ends of p_i's edges, all computed from the positions before the step.
// Only nodes of degree 2 move: endpoints (degree 1), junctions (degree >= 3) and isolated
// nodes stay fixed. Value error unless iterations >= 0, lambda > 0 and mu < -lambda (the
// usual choice is lambda = 0.5, mu = -0.53: a low-pass filter that does not shrink).
void taubinSmooth(CurveNetwork& network, int64_t iterations, double lambda = 0.5, double mu = -0.53);

// Points uniformly spaced in arc length along the polyline `points` ([N, 3], N >= 2; with
// closed, the segment from the last point back to the first is part of it). Open: `count`
// >= 2 points, the first and last being the polyline's ends, spacing L / (count - 1).
// Closed: `count` >= 3 points starting at the first input point, spacing L / count (the
// start is not repeated at the end). Value error for a bad shape or count, a non-finite
// coordinate, or a curve of length 0.
std::vector<double> resampleUniformCurve(const std::vector<double>& points, int64_t count, bool closed);
// The same with the count chosen from a target spacing (> 0): round(L / spacing) + 1
// points when open (at least 2), round(L / spacing) when closed (at least 3); the actual
// spacing is then L / (count - 1) or L / count.
std::vector<double> resampleUniformCurveSpacing(const std::vector<double>& points, double spacing, bool closed);

// The polyline through `points` ([N, 3]) as a network: node i at point i, edges i -> i+1
// and, when closed, N-1 -> 0. Value error unless N >= 2 (open) or N >= 3 (closed).
CurveNetwork buildPolyline(const std::vector<double>& points, bool closed);

}  // namespace tg::geom
