// The one exception type of vis/: writing a scene that breaks docs/tgvis.md's rules
// (InvalidScene), failing to write or read a file (IO), or decoding bytes that are not a
// valid .tgvis file (Malformed). The message says what and where; the stdlib bindings turn
// the kinds into tgValueError / tgIOError / tgValueError, keeping the message.
#pragma once
#include <stdexcept>
#include <string>

namespace tg::vis {

enum class TgvisErrorKind { InvalidScene, IO, Malformed };

struct TgvisError : std::runtime_error {
  TgvisError(TgvisErrorKind k, const std::string& message) : std::runtime_error(message), kind(k) {}
  TgvisErrorKind kind;
};

}  // namespace tg::vis
