// sin and cos computed by tgLang's own code, the same on every target.
//
// libm differs between targets (glibc natively, musl in the wasm build) and may differ in
// the last bit, and a libm call per element keeps array loops from vectorising. These
// follow fdlibm (the algorithm musl uses) for |x| < 1.6e6: reduction by pi/2 in one round
// (good to ~85 bits), with fdlibm's second and third rounds for the rare inputs whose
// remainder cancels, then fdlibm's sin/cos kernel polynomials; error within 1 ulp.
// The array forms run the same operations several lanes at a time (AVX2 natively, SIMD128
// in the wasm build) and evaluate only the kernel a block of quadrants needs, so they
// return the scalar forms' bits. Beyond 1.6e6 (and for inf/nan) both fall back to libm,
// whose exact reduction they would otherwise have to repeat.
#pragma once
#include <cstddef>

namespace tg::trig {

double sin(double x);
double cos(double x);
// atan2 from IEEE basic operations and sqrt only (correctly rounded everywhere), so it too
// gives the same bits natively and in wasm: octant reduction, a shift by pi/4, one
// argument halving (atan t = 2 atan(t / (1 + sqrt(1 + t^2)))) and an odd series to u^33;
// within a few ulp of the true value. C's rules for zeros, infinities and NaN.
double atan2(double y, double x);
// Natural logarithm from IEEE basic operations only (frexp's exact split, then the atanh
// series of the mantissa), the same bits on every target; within a few ulp. C's rules for
// 0, negatives, infinity and NaN.
double log(double x);
// out[k] = atan2(y[k], x[k]), bit-identical to the scalar form, several lanes at a time.
// out must not overlap y or x.
void atan2(const double* y, const double* x, double* out, size_t n);
// out[k] = sin(x[k]) / cos(x[k]), bit-identical to the scalar forms. x and out must not
// overlap unless they are equal.
void sin(const double* x, double* out, size_t n);
void cos(const double* x, double* out, size_t n);

// How the array forms run a block of 256 elements; both give the same bits. TwoPass: round
// 1 for every lane, noting which need refining or libm and the quadrants' parities, then
// the kernel(s) the block needs. GuessFirst: first one loop with the kernel the block's
// first element needs, checking as it goes that every lane needs that kernel and nothing
// else, and TwoPass only when that guess fails (it stops guessing after a mixed block).
// GuessFirst stores and reloads nothing per lane, which under V8 (two lanes, registers
// spilled between the passes) is ~15 % faster; natively GCC's two AVX2 passes are ~12 %
// faster than its one loop. The plain overloads take the target's faster plan; the tests
// run both on every target.
enum class BlockPlan { TwoPass, GuessFirst };
#ifdef __EMSCRIPTEN__
constexpr BlockPlan kTargetPlan = BlockPlan::GuessFirst;
#else
constexpr BlockPlan kTargetPlan = BlockPlan::TwoPass;
#endif
void sin(const double* x, double* out, size_t n, BlockPlan plan);
void cos(const double* x, double* out, size_t n, BlockPlan plan);

}  // namespace tg::trig
