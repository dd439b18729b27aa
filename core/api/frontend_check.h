// Front end only (lex, parse, check, compile; never run): what `tglang check` and the
// fuzz target call. Must not crash on any input.
#pragma once
#include <string_view>
#include <vector>

#include "lang/source.h"

namespace tg {

std::vector<Diagnostic> checkSource(std::string_view path, std::string_view source);

}  // namespace tg
