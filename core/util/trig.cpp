#include "util/trig.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

// The scalar and vector forms must round identically: no a * b + c contracted to an FMA.
#ifdef __clang__
#pragma clang fp contract(off)
#endif
// The vector helpers are always inlined, so how a non-AVX call would pass 32-byte vectors
// never matters.
#if defined(__clang__)
#pragma clang diagnostic ignored "-Wpsabi"
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace tg::trig {

namespace {

constexpr double kMediumMax = 1.6e6;  // fdlibm's three rounds are enough below 2^20 * pi/2

// fdlibm's __rem_pio2 constants: pi/2 = P1 + P1t (round 1), = P1 + P2 + P2t (round 2),
// = P1 + P2 + P3 + P3t (round 3). P1, P2, P3 have 33 bits, so n * Pk is exact for n < 2^20.
constexpr double kInvPio2 = 6.36619772367581382433e-01;
constexpr double kPio2_1 = 1.57079632673412561417e+00;
constexpr double kPio2_1t = 6.07710050650619224932e-11;
constexpr double kPio2_2 = 6.07710050630396597660e-11;
constexpr double kPio2_2t = 2.02226624879595063154e-21;
constexpr double kPio2_3 = 2.02226624871116645580e-21;
constexpr double kPio2_3t = 8.47842766036889956997e-32;
constexpr double kToInt = 6755399441055744.0;  // 1.5 * 2^52: x + kToInt - kToInt rounds to an integer
constexpr uint64_t kSign = uint64_t{1} << 63;

// Lanes of the vector form: GCC/Clang vector extensions, so one source serves AVX2 (4 lanes;
// SSE2 runs them as two halves) and wasm SIMD128 (2 lanes; the wasm build compiles this
// file with -msimd128).
#ifdef __EMSCRIPTEN__
constexpr int kLanes = 2;
#else
constexpr int kLanes = 4;
#endif
typedef double VD __attribute__((vector_size(8 * kLanes)));
typedef uint64_t VU __attribute__((vector_size(8 * kLanes)));
typedef int64_t VI __attribute__((vector_size(8 * kLanes)));

#define TG_INLINE inline __attribute__((always_inline))

TG_INLINE uint64_t bitsOf(double d) {
  uint64_t u;
  std::memcpy(&u, &d, sizeof u);
  return u;
}
TG_INLINE double fromBits(uint64_t u) {
  double d;
  std::memcpy(&d, &u, sizeof d);
  return d;
}
// (a C-style cast between vector types of one size reinterprets the bits)
TG_INLINE VU bitsOf(VD d) { return (VU)d; }
TG_INLINE VD fromBits(VU u) { return (VD)u; }
template <class T>
TG_INLINE T load(const void* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
TG_INLINE void store(void* p, T v) {
  std::memcpy(p, &v, sizeof v);
}
TG_INLINE int64_t biasedExponent(uint64_t bits) { return static_cast<int64_t>((bits >> 52) & 0x7ff); }
TG_INLINE VI biasedExponent(VU bits) { return (VI)((bits >> 52) & 0x7ff); }

// fdlibm __kernel_sin(x, y, 1) and __kernel_cos(x, y) on [-pi/4, pi/4], x + y the argument.
// D is double or a vector of doubles: the same operations in the same order either way.
template <class D>
TG_INLINE D kernelSin(D x, D y) {
  constexpr double S1 = -1.66666666666666324348e-01, S2 = 8.33333333332248946124e-03,
                   S3 = -1.98412698298579493134e-04, S4 = 2.75573137070700676789e-06,
                   S5 = -2.50507602534068634195e-08, S6 = 1.58969099521155010221e-10;
  const D z = x * x, w = z * z;
  const D r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
  const D v = z * x;
  return x - ((z * (0.5 * y - v * r) - y) - v * S1);
}
template <class D>
TG_INLINE D kernelCos(D x, D y) {
  constexpr double C1 = 4.16666666666666019037e-02, C2 = -1.38888888888741095749e-03,
                   C3 = 2.48015872894767294178e-05, C4 = -2.75573143513906633035e-07,
                   C5 = 2.08757232129817482790e-09, C6 = -1.13596475577881948265e-11;
  const D z = x * x, w = z * z;
  const D r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
  const D hz = 0.5 * z, one = 1.0 - hz;
  return one + (((1.0 - one) - hz) + (z * r - x * y));
}

// Round 1 of fdlibm's medium reduction of ax = |x|: n = round(ax * 2/pi) (in the low bits
// of t's mantissa), r - w = ax - n*pi/2 good to about 85 bits, y0 = r - w. Unless the
// remainder cancelled (the exponent `gap` between ax and y0 above 16), y0 + (r - y0) - w
// is the reduced argument; otherwise refine() runs rounds 2 and 3.
template <class D>
struct Round1 {
  D t, fn, r, w, y0;
};
template <class D>
TG_INLINE Round1<D> round1(D ax) {
  Round1<D> s;
  s.t = ax * kInvPio2 + kToInt;
  s.fn = s.t - kToInt;
  s.r = ax - s.fn * kPio2_1;  // exact: n * P1 has 53 bits and cancels against ax (Sterbenz)
  s.w = s.fn * kPio2_1t;
  s.y0 = s.r - s.w;
  return s;
}

// Rounds 2 and 3 (fdlibm's, for the rare inputs next to a multiple of pi/2); scalar only,
// as they are data-dependent.
void refine(double ax, Round1<double>& s) {
  const int64_t ex = biasedExponent(bitsOf(ax));
  double t = s.r;
  s.w = s.fn * kPio2_2;
  s.r = t - s.w;
  s.w = s.fn * kPio2_2t - ((t - s.r) - s.w);
  s.y0 = s.r - s.w;
  if (ex - biasedExponent(bitsOf(s.y0)) > 49) {
    t = s.r;
    s.w = s.fn * kPio2_3;
    s.r = t - s.w;
    s.w = s.fn * kPio2_3t - ((t - s.r) - s.w);
    s.y0 = s.r - s.w;
  }
}

TG_INLINE bool needsRefining(double ax, double y0) {
  return biasedExponent(bitsOf(ax)) - biasedExponent(bitsOf(y0)) > 16;
}

// The reduced argument y0 + y1 of |x| and the quadrant q (low two bits; `shift` 1 turns sin
// into cos: cos(x) = sin(x + pi/2)).
TG_INLINE void reduce(double ax, uint64_t shift, double& y0, double& y1, uint64_t& q) {
  Round1<double> s = round1(ax);
  if (needsRefining(ax, s.y0)) refine(ax, s);
  y0 = s.y0;
  y1 = (s.r - s.y0) - s.w;
  q = bitsOf(s.t) + shift;
}

// sin(x + shift * pi/2) for |x| < kMediumMax from the reduced |x|: quadrant q mod 4 gives
// sin, cos, -sin, -cos; sin is odd (the sign of x comes back, which keeps sin(-0) = -0),
// cos even.
TG_INLINE uint64_t signOf(double x, uint64_t shift) { return shift == 0 ? bitsOf(x) & kSign : 0; }
TG_INLINE double finish(double k, uint64_t q, uint64_t flip) { return fromBits(bitsOf(k) ^ ((q & 2) << 62) ^ flip); }

double medium(double x, uint64_t shift) {
  double y0, y1;
  uint64_t q;
  reduce(std::fabs(x), shift, y0, y1, q);
  return finish((q & 1) ? kernelCos(y0, y1) : kernelSin(y0, y1), q, signOf(x, shift));
}

TG_INLINE bool isMedium(double x) { return std::fabs(x) < kMediumMax; }  // false for nan

double scalar(double x, uint64_t shift, double (*libm)(double)) { return isMedium(x) ? medium(x, shift) : libm(x); }

// Which kernel a block of lanes needs: when every quadrant in it has the same parity
// (nearly always for sampled curves and grids) only one kernel runs, else both and a
// select. The result bits are the same either way.
enum class Kernels { Sin, Cos, Both };

template <Kernels K>
TG_INLINE void kernelPass(const double* x, double* out, const double* y0s, const double* y1s, const uint64_t* qs,
                          size_t m, bool anyLarge, double (*libm)(double)) {
  const VD absMask = fromBits(VU{} + ~kSign);
  for (size_t k = 0; k < m; k += kLanes) {
    const VD y0 = load<VD>(y0s + k), y1 = load<VD>(y1s + k);
    const VU q = load<VU>(qs + k);
    VU bits;
    if constexpr (K == Kernels::Sin) {
      bits = bitsOf(kernelSin(y0, y1));
    } else if constexpr (K == Kernels::Cos) {
      bits = bitsOf(kernelCos(y0, y1));
    } else {
      const VU odd = VU{} - (q & 1);
      bits = (bitsOf(kernelSin(y0, y1)) & ~odd) | (bitsOf(kernelCos(y0, y1)) & odd);
    }
    VD r = fromBits(bits ^ ((q & 2) << 62) ^ (q & kSign));
    if (anyLarge) {  // large, inf or nan lanes: libm's exact reduction
      const VD in = load<VD>(x + k);  // read before the store: x may be out
      const VD ax = fromBits(bitsOf(in) & bitsOf(absMask));
      for (int l = 0; l < kLanes; ++l)
        if (!(ax[l] < kMediumMax)) r[l] = libm(in[l]);
    }
    store(out + k, r);
  }
}

// The block plan GuessFirst: one loop for a block whose lanes all need kernel K and none
// needs refining or libm (nearly every block of a sampled curve or grid): round 1, the
// kernel and the sign, with no per-lane notes stored. Returns whether every lane met that
// guess; if not, `out` holds garbage for the two passes to overwrite. The checks are
// conservative (a lane may fail one the two passes would not refine), never the reverse.
template <Kernels K, uint64_t kShift>
TG_INLINE bool guessedPass(const double* in, double* out, size_t m) {
  const VU absMask = VU{} + ~kSign;
  VU qOr{}, qAnd = VU{} + ~uint64_t{0}, gapOr{};
  for (size_t k = 0; k < m; k += kLanes) {
    const VU xBits = bitsOf(load<VD>(in + k));
    const VU axBits = xBits & absMask;
    const Round1<VD> s = round1(fromBits(axBits));
    const VU q = bitsOf(s.t) + kShift;
    qOr |= q;
    if constexpr (K == Kernels::Cos) qAnd &= q;
    // No lane to refine (exponent gap at most 15) while every difference of the bits of
    // |x| and |y0| is below 16 << 52: an OR over the lanes shows it, in plain bit
    // operations (SIMD128 has no unsigned 64-bit compare). A negative difference (|y0| a
    // few ulps above |x|) sets the top bits too, so it fails safe.
    gapOr |= axBits - (bitsOf(s.y0) & absMask);
    const VD y1 = (s.r - s.y0) - s.w;
    const VU bits = K == Kernels::Sin ? bitsOf(kernelSin(s.y0, y1)) : bitsOf(kernelCos(s.y0, y1));
    const VU sign = kShift == 0 ? (xBits & kSign) : VU{};
    store(out + k, fromBits(bits ^ ((q & 2) << 62) ^ sign));
  }
  uint64_t o = 0, a = ~uint64_t{0}, gaps = 0;
  for (int l = 0; l < kLanes; ++l) {
    o |= qOr[l];
    a &= qAnd[l];
    gaps |= gapOr[l];
  }
  // Every t = kToInt + n with n < 2^19 (no lane large, inf or nan: those change t's high
  // bits; the gap test below would catch all but nan too), every exponent gap at most 15
  // (no lane to refine), every parity K's.
  constexpr uint64_t kHigh = ~((uint64_t{1} << 19) - 1);
  const bool parityMet = K == Kernels::Cos ? (a & 1) == 1 : (o & 1) == 0;
  return (o & kHigh) == (bitsOf(kToInt) & kHigh) && (gaps >> 56) == 0 && parityMet;
}
template <uint64_t kShift>
TG_INLINE bool guessedBlock(const double* in, double* out, size_t m, bool odd) {
  return odd ? guessedPass<Kernels::Cos, kShift>(in, out, m) : guessedPass<Kernels::Sin, kShift>(in, out, m);
}

// On x86-64 Linux also an AVX2 clone, picked at load time: the same IEEE operations four
// lanes wide in one register (no FMA), so the bits do not depend on which clone runs.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
void map(const double* x, double* out, size_t n, uint64_t shift, double (*libm)(double), BlockPlan plan) {
  constexpr size_t kBlock = 256;
  alignas(64) double y0s[kBlock], y1s[kBlock], guessed[kBlock];
  alignas(64) uint64_t qs[kBlock];
  const VD absMask = fromBits(VU{} + ~kSign);
  bool guess = plan == BlockPlan::GuessFirst;  // off after a mixed block, on after a uniform one
  size_t b = 0;
  for (size_t m; b + kLanes <= n; b += m) {
    m = std::min(kBlock, (n - b) / kLanes * kLanes);  // whole vectors: a short block is the last
    const double* in = x + b;
    if (guess) {  // the kernel of the block's first lane
      double* dst = out == x ? guessed : out + b;  // in place, a failed guess must keep x
      const bool odd = (bitsOf(round1(std::fabs(in[0])).t) + shift) & 1;
      if (shift == 0 ? guessedBlock<0>(in, dst, m, odd) : guessedBlock<1>(in, dst, m, odd)) {
        if (dst == guessed) std::memcpy(out + b, guessed, m * sizeof(double));
        continue;
      }
    }
    // Round 1 for every lane; note which lanes need refining or libm and the quadrants'
    // parities. (Large lanes make these notes noise, which only costs time: those lanes are
    // redone in the end.) The sign sin must get back rides in q's top bit, free as t > 0.
    VU refineAny{}, large{}, qOr{}, qAnd = VU{} + ~uint64_t{0};
    for (size_t k = 0; k < m; k += kLanes) {
      const VU xBits = bitsOf(load<VD>(in + k));
      const VD ax = fromBits(xBits & bitsOf(absMask));
      const Round1<VD> s = round1(ax);
      const VU q = bitsOf(s.t) + shift;
      refineAny |= (VU)(biasedExponent(bitsOf(ax)) - biasedExponent(bitsOf(s.y0)) > 16);
      large |= ~(VU)(ax < kMediumMax);
      qOr |= q;
      qAnd &= q;
      store(y0s + k, s.y0);
      store(y1s + k, (s.r - s.y0) - s.w);
      store(qs + k, shift == 0 ? q | (xBits & kSign) : q);
    }
    uint64_t anyRefine = 0, anyLarge = 0, parityOr = 0, parityAnd = 1;
    for (int l = 0; l < kLanes; ++l) {
      anyRefine |= refineAny[l];
      anyLarge |= large[l];
      parityOr |= qOr[l] & 1;
      parityAnd &= qAnd[l] & 1;
    }
    if (anyRefine) {
      for (size_t k = 0; k < m; ++k) {
        const double ax = std::fabs(in[k]);
        if (ax < kMediumMax && needsRefining(ax, y0s[k])) {
          reduce(ax, shift, y0s[k], y1s[k], qs[k]);
          qs[k] |= signOf(in[k], shift);
        }
      }
    }
    const bool mixed = parityOr != parityAnd;
    guess = plan == BlockPlan::GuessFirst && !mixed;
    if (mixed) kernelPass<Kernels::Both>(in, out + b, y0s, y1s, qs, m, anyLarge, libm);
    else if (parityAnd) kernelPass<Kernels::Cos>(in, out + b, y0s, y1s, qs, m, anyLarge, libm);
    else kernelPass<Kernels::Sin>(in, out + b, y0s, y1s, qs, m, anyLarge, libm);
  }
  for (; b < n; ++b) out[b] = scalar(x[b], shift, libm);  // the last few, fewer than a vector
}

double libmSin(double v) { return std::sin(v); }
double libmCos(double v) { return std::cos(v); }

}  // namespace

double sin(double x) { return scalar(x, 0, libmSin); }
double cos(double x) { return scalar(x, 1, libmCos); }

void sin(const double* x, double* out, size_t n, BlockPlan plan) { map(x, out, n, 0, libmSin, plan); }
void cos(const double* x, double* out, size_t n, BlockPlan plan) { map(x, out, n, 1, libmCos, plan); }
void sin(const double* x, double* out, size_t n) { sin(x, out, n, kTargetPlan); }
void cos(const double* x, double* out, size_t n) { cos(x, out, n, kTargetPlan); }

namespace {

// The series' coefficients (-1)^k / (2k + 1), divided once at compile time (a correctly
// rounded division either way, so the same doubles as dividing in the loop).
constexpr auto kAtanCoeff = [] {
  std::array<double, 17> c{};
  for (int k = 0; k < 17; ++k) c[static_cast<size_t>(k)] = ((k & 1) ? -1.0 : 1.0) / static_cast<double>(2 * k + 1);
  return c;
}();
constexpr double kPi = 3.14159265358979323846, kPi2 = 1.57079632679489661923, kPi4 = 0.78539816339744830962;
constexpr double kTanPi8 = 0.41421356237309503;

// 2 atan(u) / 2u's series in u^2 for |u| <= 0.199; D is double or a vector.
template <class D>
TG_INLINE D atanSeries(D u2) {
  D s = u2 * 0.0;
  for (int k = 16; k >= 0; --k) s = s * u2 + kAtanCoeff[static_cast<size_t>(k)];
  return s;
}

// atan(t) for 0 <= t <= 1.
double atanUnit(double t) {
  double base = 0.0;
  if (t > kTanPi8) {  // tan(pi/8): atan t = pi/4 + atan((t - 1) / (t + 1))
    base = kPi4;
    t = (t - 1.0) / (t + 1.0);
  }
  const double u = t / (1.0 + std::sqrt(1.0 + t * t));  // |u| <= 0.199
  return base + 2.0 * u * atanSeries(u * u);
}

TG_INLINE VD sqrtLanes(VD v) {
  for (int l = 0; l < kLanes; ++l) v[l] = std::sqrt(v[l]);
  return v;
}

// atan2 of kLanes pairs with the scalar form's operations, selects for its branches. Lanes
// that are nan, both zero or both infinite (the scalar form's special cases) come back
// flagged in `special` for the caller to redo.
TG_INLINE VD atan2Lanes(VD y, VD x, VU& special) {
  const VU absMask = VU{} + ~kSign;
  const VD ax = fromBits(bitsOf(x) & absMask), ay = fromBits(bitsOf(y) & absMask);
  const VD inf = VD{} + INFINITY;
  special = (VU)((x != x) | (y != y) | ((ax == 0.0) & (ay == 0.0)) | ((ax == inf) & (ay == inf)));
  const auto low = ay <= ax;  // octant: atan(ay / ax), else pi/2 - atan(ax / ay)
  VD t = (low ? ay : ax) / (low ? ax : ay);
  const auto shifted = t > kTanPi8;
  const VD base = shifted ? VD{} + kPi4 : VD{};
  t = shifted ? (t - 1.0) / (t + 1.0) : t;
  const VD u = t / (1.0 + sqrtLanes(1.0 + t * t));
  const VD unitAtan = base + 2.0 * u * atanSeries(u * u);
  VD r = low ? unitAtan : kPi2 - unitAtan;
  r = (VI)bitsOf(x) < 0 ? kPi - r : r;
  return fromBits((bitsOf(r) & absMask) | (bitsOf(y) & kSign));
}

}  // namespace

double atan2(double y, double x) {
  if (std::isnan(x) || std::isnan(y)) return x + y;
  const double ax = std::fabs(x), ay = std::fabs(y);
  double r;
  if (ax == 0.0 && ay == 0.0) r = 0.0;
  else if (std::isinf(ax) && std::isinf(ay)) r = kPi2 / 2.0;
  else if (ay <= ax) r = atanUnit(ay / ax);
  else r = kPi2 - atanUnit(ax / ay);
  if (std::signbit(x)) r = kPi - r;
  return std::copysign(r, y);
}

namespace {

bool isAtan2Special(double y, double x) {
  return std::isnan(x) || std::isnan(y) || (x == 0.0 && y == 0.0) || (std::isinf(x) && std::isinf(y));
}

// The whole vectors of the array form; whether a lane was special (its result is garbage).
// Calls nothing: a call out of the AVX2 clone would run SSE code with the upper halves
// dirty (and leave them so), which slowed every later scalar kernel 2x.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__)
__attribute__((target_clones("avx2", "default")))
#endif
bool atan2Vectors(const double* y, const double* x, double* out, size_t n) {
  VU specialAny{};
  for (size_t k = 0; k + kLanes <= n; k += kLanes) {
    VU special;
    store(out + k, atan2Lanes(load<VD>(y + k), load<VD>(x + k), special));
    specialAny |= special;
  }
  uint64_t any = 0;
  for (int l = 0; l < kLanes; ++l) any |= specialAny[l];
  return any != 0;
}

}  // namespace

double log(double x) {
  if (std::isnan(x)) return x + x;
  if (x < 0) return std::numeric_limits<double>::quiet_NaN();
  if (x == 0) return -std::numeric_limits<double>::infinity();
  if (std::isinf(x)) return x;
  int e;
  double m = std::frexp(x, &e);  // x = m 2^e, m in [0.5, 1): exact
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    --e;
  }
  // m in [sqrt(1/2), sqrt(2)): log m = 2 atanh(s) = 2 (s + s^3/3 + s^5/5 + ...), |s| <= 0.172
  const double s = (m - 1.0) / (m + 1.0), s2 = s * s;
  double t = 0.0;
  for (int k = 12; k >= 0; --k) t = t * s2 + 1.0 / static_cast<double>(2 * k + 1);
  constexpr double kLn2Hi = 6.93147180369123816490e-01, kLn2Lo = 1.90821492927058770002e-10;  // fdlibm's split of ln 2
  const double de = static_cast<double>(e);
  return de * kLn2Hi + (2.0 * s * t + de * kLn2Lo);
}

void atan2(const double* y, const double* x, double* out, size_t n) {
  const size_t whole = n / kLanes * kLanes;
  if (atan2Vectors(y, x, out, whole))
    for (size_t k = 0; k < whole; ++k)
      if (isAtan2Special(y[k], x[k])) out[k] = atan2(y[k], x[k]);
  for (size_t k = whole; k < n; ++k) out[k] = atan2(y[k], x[k]);
}

}  // namespace tg::trig
