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
// out[k] = sin(x[k]) / cos(x[k]), bit-identical to the scalar forms. x and out must not
// overlap unless they are equal.
void sin(const double* x, double* out, size_t n);
void cos(const double* x, double* out, size_t n);

}  // namespace tg::trig
