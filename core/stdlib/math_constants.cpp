// Module "math/constants".
#include <cfloat>
#include <cmath>
#include <limits>

#include "stdlib/stdlib.h"

namespace tg {

void registerMathConstants(Registry& r) {
  const char* m = "math/constants";
  r.addModule(m, "Mathematical constants (double).");
  const double pi = 3.14159265358979323846;
  auto add = [&](const char* name, double v, const char* doc) {
    r.addConstant(NativeConstant{m, name, "double", Value::number(v), doc});
  };
  add("PI", pi, "pi, the ratio of a circle's circumference to its diameter.");
  add("TWO_PI", 2.0 * pi, "2 pi, a full turn in radians.");
  add("HALF_PI", 0.5 * pi, "pi / 2, a quarter turn in radians.");
  add("E", 2.71828182845904523536, "Euler's number e, the base of the natural logarithm.");
  add("SQRT2", 1.41421356237309504880, "The square root of 2.");
  add("INF", std::numeric_limits<double>::infinity(), "Positive infinity.");
  add("NAN", std::numeric_limits<double>::quiet_NaN(), "A quiet not-a-number.");
  add("EPS", DBL_EPSILON, "Machine epsilon of double: the gap between 1 and the next double.");
}

}  // namespace tg
