// libFuzzer target for the tgLang front end (lexer, parser, semantic checks).
// tg::checkSource must return normally on every input: a crash, an uncaught exception,
// an ASan report, a leak or a hang (> -timeout seconds) is a bug.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "api/frontend_check.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view source(reinterpret_cast<const char*>(data), size);
  (void)tg::checkSource(std::string_view("fuzz.tg"), source);
  return 0;
}
