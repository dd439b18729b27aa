// The quoted, escaped form of a string as tgLang shows it (strings inside printed
// containers, the disassembler's constants): "a\"b\n" with \xNN for other control bytes.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace tg {

// Appends s in double quotes; after maxChars characters, "..." stands for the rest.
void appendQuoted(std::string& out, std::string_view s, size_t maxChars = std::string::npos);

}  // namespace tg
