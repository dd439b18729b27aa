#include "geom/geom_error.h"

namespace tg::geom {

void fail(ErrorKind kind, const std::string& message) { throw GeomError(kind, message); }

namespace {

// "vertex" -> "vertices", "index" -> "indices", "face" -> "faces"
std::string plural(const std::string& word) {
  if (word.size() >= 2 && word.compare(word.size() - 2, 2, "ex") == 0)
    return word.substr(0, word.size() - 2) + "ices";
  return word + "s";
}

}  // namespace

void failIndex(const char* element, long long index, long long count, const char* owner) {
  throw GeomError(ErrorKind::Bounds, std::string(element) + " " + std::to_string(index) +
                                         " out of range (the " + owner + " has " +
                                         std::to_string(count) + " " + plural(element) + ")");
}

}  // namespace tg::geom
