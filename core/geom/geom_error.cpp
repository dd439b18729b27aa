#include "geom/geom_error.h"

namespace tg::geom {

void fail(ErrorKind kind, const std::string& message) { throw GeomError(kind, message); }

void failIndex(const char* element, long long index, long long count, const char* owner) {
  throw GeomError(ErrorKind::Bounds, std::string(element) + " " + std::to_string(index) +
                                         " out of range (the " + owner + " has " +
                                         std::to_string(count) + " " + element + "s)");
}

}  // namespace tg::geom
