// Methods on scalars: int.*, double.*, bool.*.
#include <cstdio>
#include <vector>
#include <charconv>
#include <cmath>

#include "object/format.h"
#include "util/arith.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

Value iToString(NativeContext&, Value* a, int n) {
  return makeString(std::to_string(Args(a, n, "int.toString", true).integer(0)));
}
Value iToDouble(NativeContext&, Value* a, int n) {
  return Value::number(static_cast<double>(Args(a, n, "int.toDouble", true).integer(0)));
}
Value iAbs(NativeContext&, Value* a, int n) {
  const int64_t x = Args(a, n, "int.abs", true).integer(0);
  return Value::integer(arith::abs(x));
}

Value dFloor(NativeContext&, Value* a, int n) { return Value::number(std::floor(Args(a, n, "double.floor", true).number(0))); }
Value dCeil(NativeContext&, Value* a, int n) { return Value::number(std::ceil(Args(a, n, "double.ceil", true).number(0))); }
Value dRound(NativeContext&, Value* a, int n) { return Value::number(std::round(Args(a, n, "double.round", true).number(0))); }
Value dAbs(NativeContext&, Value* a, int n) { return Value::number(std::fabs(Args(a, n, "double.abs", true).number(0))); }
Value dIsNan(NativeContext&, Value* a, int n) { return Value::boolean(std::isnan(Args(a, n, "double.isNan", true).number(0))); }
Value dIsInf(NativeContext&, Value* a, int n) { return Value::boolean(std::isinf(Args(a, n, "double.isInf", true).number(0))); }
Value dToString(NativeContext&, Value* a, int n) {
  return makeString(formatDouble(Args(a, n, "double.toString", true).number(0)));
}

Value dToInt(NativeContext&, Value* a, int n) {
  const double x = Args(a, n, "double.toInt", true).number(0);
  // [-2^63, 2^63) is exactly the range whose truncation fits int64.
  if (!(x >= -9223372036854775808.0 && x < 9223372036854775808.0)) {
    throwError(errc::Value, "cannot convert " + formatDouble(x) + " to int");
  }
  return Value::integer(static_cast<int64_t>(x));
}

Value dFormat(NativeContext&, Value* a, int n) {
  Args g(a, n, "double.format", true);
  const double x = g.number(0);
  const int64_t prec = g.integer(1);
  if (prec < 0 || prec > 100) g.fail(errc::Value, "precision must be in [0, 100], got " + std::to_string(prec));
  if (std::isnan(x)) return makeString("nan");
  if (std::isinf(x)) return makeString(x < 0 ? "-inf" : "inf");
  // snprintf, not to_chars: Emscripten 3.1.6 has no floating-point to_chars
  std::vector<char> buf(static_cast<size_t>(prec) + 400);
  int len = std::snprintf(buf.data(), buf.size(), "%.*f", static_cast<int>(prec), x);
  if (len < 0 || static_cast<size_t>(len) >= buf.size()) g.fail(errc::Value, "cannot format " + formatDouble(x));
  return makeString(std::string(buf.data(), static_cast<size_t>(len)));
}

Value bToString(NativeContext&, Value* a, int n) {
  return makeString(Args(a, n, "bool.toString", true).boolean(0) ? "true" : "false");
}

}  // namespace

void registerScalarMethods(Registry& r) {
  native::addMethods(r, "int", {
      {"toString", "() -> string", iToString, "Decimal text of the int."},
      {"toDouble", "() -> double", iToDouble, "The int as a double."},
      {"abs", "() -> int", iAbs, "Absolute value."},
  });
  native::addMethods(r, "double", {
      {"floor", "() -> double", dFloor, "Largest integral value not greater than the number."},
      {"ceil", "() -> double", dCeil, "Smallest integral value not less than the number."},
      {"round", "() -> double", dRound, "Nearest integral value, halves away from zero."},
      {"toInt", "() -> int", dToInt, "Truncates toward zero; tgValueError for nan, inf or out of range."},
      {"toString", "() -> string", dToString, "Shortest text that reads back as the same double (2.0 -> \"2\")."},
      {"abs", "() -> double", dAbs, "Absolute value."},
      {"isNan", "() -> bool", dIsNan, "Whether the number is nan."},
      {"isInf", "() -> bool", dIsInf, "Whether the number is +inf or -inf."},
      {"format", "(int) -> string", dFormat, "format(p): fixed-point text with p decimals (3.14159.format(2) -> \"3.14\")."},
  });
  native::addMethods(r, "bool", {
      {"toString", "() -> string", bToString, "\"true\" or \"false\"."},
  });
}

}  // namespace tg
