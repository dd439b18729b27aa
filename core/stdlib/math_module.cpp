// Module "math": scalar functions (int and double overloads) and 3-vector cross products.
// Elementwise array overloads (math::sin(array) ...) are registered with the array library.
// Domain errors follow IEEE 754 (sqrt(-1) is nan, log(0) is -inf); nothing throws.
#include <cmath>
#include <cstdint>

#include "object/format.h"
#include "util/arith.h"
#include "util/trig.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

Value mAbsI(NativeContext&, Value* a, int n) { return Value::integer(arith::abs(Args(a, n, "math::abs").integer(0))); }
Value mAbsD(NativeContext&, Value* a, int n) { return Value::number(std::fabs(Args(a, n, "math::abs").number(0))); }
Value mMinI(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::min");
  int64_t x = g.integer(0), y = g.integer(1);
  return Value::integer(y < x ? y : x);
}
Value mMinD(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::min");
  double x = g.number(0), y = g.number(1);
  return Value::number(y < x ? y : x);
}
Value mMaxI(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::max");
  int64_t x = g.integer(0), y = g.integer(1);
  return Value::integer(x < y ? y : x);
}
Value mMaxD(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::max");
  double x = g.number(0), y = g.number(1);
  return Value::number(x < y ? y : x);
}
Value mClampI(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::clamp");
  int64_t x = g.integer(0), lo = g.integer(1), hi = g.integer(2);
  if (lo > hi) g.fail(errc::Value, "lo " + std::to_string(lo) + " > hi " + std::to_string(hi));
  return Value::integer(x < lo ? lo : (x > hi ? hi : x));
}
Value mClampD(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::clamp");
  double x = g.number(0), lo = g.number(1), hi = g.number(2);
  if (lo > hi) g.fail(errc::Value, "lo " + formatDouble(lo) + " > hi " + formatDouble(hi));
  return Value::number(x < lo ? lo : (x > hi ? hi : x));
}

// One-argument double -> double functions.
#define TG_MATH1(NAME, EXPR)                                      \
  Value m_##NAME(NativeContext&, Value* a, int n) {               \
    const double x = Args(a, n, "math::" #NAME).number(0);        \
    return Value::number(EXPR);                                   \
  }
TG_MATH1(sqrt, std::sqrt(x))
TG_MATH1(cbrt, std::cbrt(x))
TG_MATH1(sin, trig::sin(x))  // tgLang's own sin/cos: the same bits on every target
TG_MATH1(cos, trig::cos(x))
TG_MATH1(tan, std::tan(x))
TG_MATH1(asin, std::asin(x))
TG_MATH1(acos, std::acos(x))
TG_MATH1(atan, std::atan(x))
TG_MATH1(sinh, std::sinh(x))
TG_MATH1(cosh, std::cosh(x))
TG_MATH1(tanh, std::tanh(x))
TG_MATH1(exp, std::exp(x))
TG_MATH1(log, std::log(x))
TG_MATH1(log10, std::log10(x))
TG_MATH1(log2, std::log2(x))
TG_MATH1(floor, std::floor(x))
TG_MATH1(ceil, std::ceil(x))
TG_MATH1(round, std::round(x))
TG_MATH1(trunc, std::trunc(x))
#undef TG_MATH1

#define TG_MATH2(NAME, EXPR)                                      \
  Value m_##NAME(NativeContext&, Value* a, int n) {               \
    Args g(a, n, "math::" #NAME);                                 \
    const double x = g.number(0), y = g.number(1);                \
    return Value::number(EXPR);                                   \
  }
TG_MATH2(atan2, trig::atan2(x, y))
TG_MATH2(pow, std::pow(x, y))
TG_MATH2(hypot, std::hypot(x, y))
TG_MATH2(fmod, std::fmod(x, y))
#undef TG_MATH2

Value mIsNan(NativeContext&, Value* a, int n) { return Value::boolean(std::isnan(Args(a, n, "math::isnan").number(0))); }
Value mIsInf(NativeContext&, Value* a, int n) { return Value::boolean(std::isinf(Args(a, n, "math::isinf").number(0))); }
Value mIsFinite(NativeContext&, Value* a, int n) {
  return Value::boolean(std::isfinite(Args(a, n, "math::isfinite").number(0)));
}

void check3(const Args& g, const ArrayObject* x, const char* role) {
  if (x->size() != 3) {
    g.fail(errc::Value, std::string(role) + " must have 3 elements, got " + std::to_string(x->size()));
  }
}

void cross3(const ArrayObject* a, const ArrayObject* b, double out[3]) {
  const double a0 = a->getDouble(0), a1 = a->getDouble(1), a2 = a->getDouble(2);
  const double b0 = b->getDouble(0), b1 = b->getDouble(1), b2 = b->getDouble(2);
  out[0] = a1 * b2 - a2 * b1;
  out[1] = a2 * b0 - a0 * b2;
  out[2] = a0 * b1 - a1 * b0;
}

Value mCrossInPlace(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::crossInPlace");
  ArrayObject* out = g.array(0);
  ArrayObject* x = g.array(1);
  ArrayObject* y = g.array(2);
  check3(g, out, "out");
  check3(g, x, "a");
  check3(g, y, "b");
  if (out->dtype != DType::Double) g.fail(errc::Type, std::string("out must be array<double>, got array<") + dtypeName(out->dtype) + ">");
  double c[3];
  cross3(x, y, c);  // computed before writing: out may alias a or b
  for (int k = 0; k < 3; ++k) out->d[static_cast<size_t>(k)] = c[k];
  return Value();
}

Value mCross(NativeContext&, Value* a, int n) {
  Args g(a, n, "math::cross");
  ArrayObject* x = g.array(0);
  ArrayObject* y = g.array(1);
  check3(g, x, "a");
  check3(g, y, "b");
  auto out = makeArray(DType::Double, {3});
  double c[3];
  cross3(x, y, c);
  for (int k = 0; k < 3; ++k) out->d[static_cast<size_t>(k)] = c[k];
  return out.value();
}

}  // namespace

void registerMathModule(Registry& r) {
  r.addModule("math", "Scalar mathematics: elementary functions, rounding, min/max/clamp, cross products.");
  // abs, min and max are also global functions (module ""): the same natives.
  for (const char* module : {"", "math"}) {
    native::addFunctions(r, module, {
        {"abs", "(int) -> int", mAbsI, "Absolute value of an int (abs(INT64_MIN) wraps to itself)."},
        {"abs", "(double) -> double", mAbsD, "Absolute value of a double."},
        {"min", "(int, int) -> int", mMinI, "Smaller of two ints."},
        {"min", "(double, double) -> double", mMinD, "Smaller of two doubles."},
        {"max", "(int, int) -> int", mMaxI, "Larger of two ints."},
        {"max", "(double, double) -> double", mMaxD, "Larger of two doubles."},
    });
  }
  native::addFunctions(r, "math", {
      {"clamp", "(int, int, int) -> int", mClampI, "clamp(x, lo, hi): x limited to [lo, hi]; tgValueError if lo > hi."},
      {"clamp", "(double, double, double) -> double", mClampD, "clamp(x, lo, hi): x limited to [lo, hi]; tgValueError if lo > hi."},
      {"sqrt", "(double) -> double", m_sqrt, "Square root (nan for negative input)."},
      {"cbrt", "(double) -> double", m_cbrt, "Cube root."},
      {"sin", "(double) -> double", m_sin, "Sine of an angle in radians."},
      {"cos", "(double) -> double", m_cos, "Cosine of an angle in radians."},
      {"tan", "(double) -> double", m_tan, "Tangent of an angle in radians."},
      {"asin", "(double) -> double", m_asin, "Arc sine in radians, in [-pi/2, pi/2]."},
      {"acos", "(double) -> double", m_acos, "Arc cosine in radians, in [0, pi]."},
      {"atan", "(double) -> double", m_atan, "Arc tangent in radians, in [-pi/2, pi/2]."},
      {"atan2", "(double, double) -> double", m_atan2, "atan2(y, x): angle of the point (x, y) in radians, in [-pi, pi]."},
      {"sinh", "(double) -> double", m_sinh, "Hyperbolic sine."},
      {"cosh", "(double) -> double", m_cosh, "Hyperbolic cosine."},
      {"tanh", "(double) -> double", m_tanh, "Hyperbolic tangent."},
      {"exp", "(double) -> double", m_exp, "e raised to x."},
      {"log", "(double) -> double", m_log, "Natural logarithm."},
      {"log10", "(double) -> double", m_log10, "Base-10 logarithm."},
      {"log2", "(double) -> double", m_log2, "Base-2 logarithm."},
      {"floor", "(double) -> double", m_floor, "Largest integral value not greater than x."},
      {"ceil", "(double) -> double", m_ceil, "Smallest integral value not less than x."},
      {"round", "(double) -> double", m_round, "Nearest integral value, halves away from zero."},
      {"trunc", "(double) -> double", m_trunc, "Integral part of x (rounds toward zero)."},
      {"pow", "(double, double) -> double", m_pow, "pow(x, y): x raised to y."},
      {"hypot", "(double, double) -> double", m_hypot, "hypot(x, y): sqrt(x*x + y*y) without overflow."},
      {"fmod", "(double, double) -> double", m_fmod, "fmod(x, y): remainder of x / y with the sign of x."},
      {"isnan", "(double) -> bool", mIsNan, "Whether x is nan."},
      {"isinf", "(double) -> bool", mIsInf, "Whether x is +inf or -inf."},
      {"isfinite", "(double) -> bool", mIsFinite, "Whether x is neither nan nor infinite."},
      {"cross", "(array, array) -> array<double,{3}>", mCross, "Cross product a x b of two 3-element arrays."},
      {"crossInPlace", "(array, array, array) -> none", mCrossInPlace,
       "crossInPlace(out, a, b): writes a x b into the 3-element double array out (may alias a or b)."},
  });
}

}  // namespace tg
