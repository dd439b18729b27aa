#include "api/frontend_check.h"

#include <string>

#include "api/engine.h"

namespace tg {

std::vector<Diagnostic> checkSource(std::string_view path, std::string_view source) {
  BuildOptions opts;
  // Imports are not followed from in-memory sources: the fuzzer must not touch files.
  opts.readFile = [](const std::string&, std::string&) { return false; };
  return buildSource(std::string(path), std::string(source), opts).diagnostics;
}

}  // namespace tg
