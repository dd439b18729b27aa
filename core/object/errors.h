// Runtime errors: natives and the VM raise a tgLang error by throwing ThrownError, which the
// interpreter turns into an unwind to the nearest matching `catch` (vm/interpreter.cpp).
#pragma once
#include <exception>
#include <string>
#include <string_view>

#include "object/objects.h"

namespace tg {

// The built-in categories. Any identifier ending in "Error" is a valid user category.
namespace errc {
inline constexpr const char* Bounds = "tgBoundsError";
inline constexpr const char* Type = "tgTypeError";
inline constexpr const char* Value = "tgValueError";
inline constexpr const char* IO = "tgIOError";
inline constexpr const char* Runtime = "tgRuntimeError";
inline constexpr const char* Assertion = "tgAssertionError";
inline constexpr const char* Interrupt = "tgInterrupt";  // Stop from the host; not catchable
}  // namespace errc

struct ThrownError : std::exception {
  explicit ThrownError(Ref<ErrorObject> e) : error(std::move(e)) {}
  Ref<ErrorObject> error;
  const char* what() const noexcept override { return error->message.c_str(); }
};

[[noreturn]] void throwError(std::string_view category, std::string message);

}  // namespace tg
