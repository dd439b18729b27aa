// Exact geometric predicates on double coordinates.
#pragma once

namespace tg::geom {

// The sign of the orientation determinant
//     | ax - cx   ay - cy |
//     | bx - cx   by - cy |
// +1 if a, b, c turn counter-clockwise, -1 if clockwise, 0 if collinear, exactly (as if
// computed with real numbers) for all finite inputs whose pairwise products neither
// overflow nor underflow (|coordinates| in [2^-480, 2^480] or zero is ample).
//
// How: Shewchuk's floating-point filter (stage A of his adaptive orient2d, "Adaptive
// Precision Floating-Point Arithmetic and Fast Robust Geometric Predicates", 1997) decides
// all but near-degenerate cases; those are evaluated exactly: the determinant expands to
// six products of input coordinates, ax*by - ax*cy - ay*bx + ay*cx + bx*cy - by*cx; each
// product is split into an exact two-double sum with std::fma (p = a*b, e = fma(a, b, -p),
// exact under round-to-nearest), and the twelve doubles are summed exactly into a
// nonoverlapping expansion with Shewchuk's Grow-Expansion (Two-Sum at each step); the sign
// of an expansion is the sign of its largest-magnitude (last) nonzero component.
int orient2d(double ax, double ay, double bx, double by, double cx, double cy);

// The same determinant in plain floating point (not exact): for interpolation, never for
// decisions.
inline double orient2dApprox(double ax, double ay, double bx, double by, double cx, double cy) {
  return (ax - cx) * (by - cy) - (ay - cy) * (bx - cx);
}

}  // namespace tg::geom
