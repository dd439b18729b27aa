#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3")  // the array loops want the full vectoriser (see array_ops.cpp)
#endif
#include "runtime/trig.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

namespace tg::trig {

namespace {

constexpr double kMediumMax = 1.6e6;  // fdlibm's 3-part reduction is exact below 2^20 * pi/2

// pi/2 = P1 + P2 + P3 + P3t: three 33-bit parts and a tail (fdlibm's __rem_pio2 constants),
// so n * part is exact for n < 2^20.
constexpr double kInvPio2 = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_3 = 2.02226624871116645580e-21;
constexpr double kPio2_3t = 8.47842766036889956997e-32;
constexpr double kToInt = 6755399441055744.0;  // 1.5 * 2^52: x + kToInt - kToInt rounds to an integer

inline uint64_t bitsOf(double d) {
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
inline double fromBits(uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}

// fdlibm __kernel_sin(x, y, 1) and __kernel_cos(x, y) on [-pi/4, pi/4], x + y the argument.
inline double kernelSin(double x, double y) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const double z = x * x, w = z * z;
  const double r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const double v = z * x;
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
inline double kernelCos(double x, double y) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const double z = x * x, w = z * z;
  const double r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const double hz = 0.5 * z, one = 1.0 - hz;
  return one + (((1.0 - one) - hz) + (z * r - x * y));
}

#ifdef __EMSCRIPTEN__
constexpr bool kSelectByMask = false;
#else
constexpr bool kSelectByMask = true;
#endif

// s + e == a + b exactly (Knuth's TwoSum: no precondition on the magnitudes).
inline void twoSum(double a, double b, double& s, double& e) {
  s = a + b;
  const double bb = s - a;
  e = (a - (s - bb)) + (b - bb);
}

// sin(x + shift * pi/2) for |x| < kMediumMax: shift 0 is sin, 1 is cos. Computed for |x|
// (sin is odd, cos even), which also keeps the sign of sin(-0).
inline double medium(double signedX, uint64_t shift) {
  constexpr uint64_t kSign = uint64_t{1} << 63;
  const uint64_t flip = shift == 0 ? bitsOf(signedX) & kSign : 0;
  const double x = std::fabs(signedX);
  const double t = x * kInvPio2 + kToInt;
  const uint64_t q = bitsOf(t) + shift;  // the low bits of t's mantissa hold n = round(x * 2/pi)
  const double fn = t - kToInt;
  // y0 + y1 = x - n*pi/2 with pi/2 = P1 + P2 + P3 + P3t: n*P1, n*P2 and n*P3 are exact
  // (33-bit parts, |n| < 2^20), x - n*P1 is exact (Sterbenz) and the TwoSums keep the rest
  // exact, so this carries the ~150 bits of fdlibm's third round without its branches.
  const double r1 = x - fn * kPio2_1;
  double h1, e1, h2, e2;
  twoSum(r1, -(fn * kPio2_2), h1, e1);
  twoSum(h1, -(fn * kPio2_3), h2, e2);
  const double tail = (e1 + e2) - fn * kPio2_3t;
  const double y0 = h2 + tail;
  const double y1 = (h2 - y0) + tail;
  // quadrant n mod 4: sin, cos, -sin, -cos. Vector code computes both kernels and
  // selects by mask; scalar code (the wasm build has no vector path) branches to one.
  uint64_t bits;
  if constexpr (kSelectByMask) {
    const uint64_t odd = uint64_t{0} - (q & 1);
    bits = (bitsOf(kernelSin(y0, y1)) & ~odd) | (bitsOf(kernelCos(y0, y1)) & odd);
  } else {
    bits = bitsOf((q & 1) ? kernelCos(y0, y1) : kernelSin(y0, y1));
  }
  return fromBits(bits ^ ((q & 2) << 62) ^ flip);
}

inline bool isMedium(double x) { return std::fabs(x) < kMediumMax; }  // false for nan

// On x86-64 Linux also an AVX2 clone, picked at load time: the same IEEE operations four
// lanes wide (no FMA contraction), so the bits do not depend on which clone runs.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void map(const double* x, double* out, size_t n, uint64_t shift, double (*libm)(double)) {
  constexpr size_t kBlock = 256;
  double copy[kBlock];  // when out is x, the inputs of a block are copied first
  for (size_t b = 0; b < n; b += kBlock) {
    const size_t m = std::min(kBlock, n - b);
    const double* in = x + b;
    if (x == out) in = static_cast<const double*>(std::memcpy(copy, x + b, m * sizeof(double)));
    for (size_t k = 0; k < m; ++k) out[b + k] = medium(in[k], shift);  // vectorised natively
    for (size_t k = 0; k < m; ++k)
      if (!isMedium(in[k])) out[b + k] = libm(in[k]);
  }
}

}  // namespace

double sin(double x) { return isMedium(x) ? medium(x, 0) : std::sin(x); }
double cos(double x) { return isMedium(x) ? medium(x, 1) : std::cos(x); }

void sin(const double* x, double* out, size_t n) { map(x, out, n, 0, [](double v) { return std::sin(v); }); }
void cos(const double* x, double* out, size_t n) { map(x, out, n, 1, [](double v) { return std::cos(v); }); }

}  // namespace tg::trig
