// Global built-in functions (module ""): max, min, abs.
#include <cmath>
#include <cstdint>

#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

int64_t absInt(int64_t x) {
  // Two's complement wrap for INT64_MIN instead of undefined behaviour.
  return x < 0 ? static_cast<int64_t>(0 - static_cast<uint64_t>(x)) : x;
}

Value gMaxI(NativeContext&, Value* a, int n) {
  native::Args g(a, n, "max");
  int64_t x = g.integer(0), y = g.integer(1);
  return Value::integer(x < y ? y : x);
}
Value gMaxD(NativeContext&, Value* a, int n) {
  native::Args g(a, n, "max");
  double x = g.number(0), y = g.number(1);
  return Value::number(x < y ? y : x);
}
Value gMinI(NativeContext&, Value* a, int n) {
  native::Args g(a, n, "min");
  int64_t x = g.integer(0), y = g.integer(1);
  return Value::integer(y < x ? y : x);
}
Value gMinD(NativeContext&, Value* a, int n) {
  native::Args g(a, n, "min");
  double x = g.number(0), y = g.number(1);
  return Value::number(y < x ? y : x);
}
Value gAbsI(NativeContext&, Value* a, int n) {
  return Value::integer(absInt(native::Args(a, n, "abs").integer(0)));
}
Value gAbsD(NativeContext&, Value* a, int n) {
  double x = native::Args(a, n, "abs").number(0);
  return Value::number(std::fabs(x));
}

}  // namespace

void registerGlobals(Registry& r) {
  native::addFunctions(r, "", {
      {"max", "(int, int) -> int", gMaxI, "Larger of two ints."},
      {"max", "(double, double) -> double", gMaxD, "Larger of two doubles."},
      {"min", "(int, int) -> int", gMinI, "Smaller of two ints."},
      {"min", "(double, double) -> double", gMinD, "Smaller of two doubles."},
      {"abs", "(int) -> int", gAbsI, "Absolute value of an int."},
      {"abs", "(double) -> double", gAbsD, "Absolute value of a double."},
  });
}

}  // namespace tg
