// The one exception type of the geometry kernels. geom/ knows nothing of the VM: the
// stdlib bindings turn a GeomError into the tgLang error of the same kind (tgValueError,
// tgBoundsError, tgIOError, tgRuntimeError for out of memory), keeping the message.
#pragma once
#include <stdexcept>
#include <string>

namespace tg::geom {

enum class ErrorKind { Value, Bounds, IO, Memory };

struct GeomError : std::runtime_error {
  GeomError(ErrorKind k, const std::string& message) : std::runtime_error(message), kind(k) {}
  ErrorKind kind;
};

[[noreturn]] void fail(ErrorKind kind, const std::string& message);
// A double for a message: the shortest form that reads back the same ("0.1", "1e-09").
std::string formatNumber(double x);
// "vertex 7 out of range (the mesh has 5 vertices)"
[[noreturn]] void failIndex(const char* element, long long index, long long count, const char* owner);

}  // namespace tg::geom
