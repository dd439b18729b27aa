#include "geom/predicates.h"

#include <cmath>

// The exact stage relies on Two-Sum being exact: no contraction of a*b+c into an fma
// where the code did not write one (GCC does not contract in ISO C++ mode; clang is told).
#if defined(__clang__)
#pragma clang fp contract(off)
#endif

namespace tg::geom {

namespace {

int sign(double v) { return v > 0 ? 1 : (v < 0 ? -1 : 0); }

// Knuth's Two-Sum: a + b == x + y exactly, x = fl(a + b).
inline void twoSum(double a, double b, double& x, double& y) {
  x = a + b;
  const double bv = x - a;
  const double av = x - bv;
  y = (a - av) + (b - bv);
}

// h (length n, nonoverlapping, increasing magnitude) += b, exactly (Shewchuk's
// Grow-Expansion); h gets one more component.
inline void growExpansion(double* h, int& n, double b) {
  double q = b;
  for (int i = 0; i < n; ++i) {
    double x, y;
    twoSum(q, h[i], x, y);
    h[i] = y;
    q = x;
  }
  h[n++] = q;
}

int orient2dExact(double ax, double ay, double bx, double by, double cx, double cy) {
  const double f[6][2] = {{ax, by}, {-ax, cy}, {-ay, bx}, {ay, cx}, {bx, cy}, {-by, cx}};
  double h[12];
  int n = 0;
  for (const auto& ab : f) {
    const double p = ab[0] * ab[1];
    const double e = std::fma(ab[0], ab[1], -p);
    growExpansion(h, n, e);
    growExpansion(h, n, p);
  }
  for (int i = n - 1; i >= 0; --i)
    if (h[i] != 0) return sign(h[i]);
  return 0;
}

}  // namespace

int orient2d(double ax, double ay, double bx, double by, double cx, double cy) {
  const double detleft = (ax - cx) * (by - cy);
  const double detright = (ay - cy) * (bx - cx);
  const double det = detleft - detright;
  double detsum;
  if (detleft > 0) {
    if (detright <= 0) return sign(det);
    detsum = detleft + detright;
  } else if (detleft < 0) {
    if (detright >= 0) return sign(det);
    detsum = -detleft - detright;
  } else {
    return sign(det);
  }
  const double epsilon = 0x1.0p-53;  // half an ulp of 1
  const double ccwerrboundA = (3.0 + 16.0 * epsilon) * epsilon;
  const double errbound = ccwerrboundA * detsum;
  if (det >= errbound || -det >= errbound) return sign(det);
  return orient2dExact(ax, ay, bx, by, cx, cy);
}

}  // namespace tg::geom
