#include "geom/geom_error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace tg::geom {

std::string formatNumber(double x) {
  if (std::isnan(x)) return "nan";  // (printf's sign of a nan is the platform's)
  char buf[32];
  for (int precision = 1; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, x);
    if (std::strtod(buf, nullptr) == x) break;
  }
  return buf;
}

void fail(ErrorKind kind, const std::string& message) { throw GeomError(kind, message); }

void failIndex(const char* element, long long index, long long count, const char* owner) {
  const std::string e = element;
  const std::string plural = e == "vertex" ? "vertices" : e + "s";
  throw GeomError(ErrorKind::Bounds, e + " " + std::to_string(index) + " out of range (the " + owner + " has " +
                                         std::to_string(count) + " " + (count == 1 ? e : plural) + ")");
}

}  // namespace tg::geom
