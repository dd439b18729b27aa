// Quoted, escaped forms of a string: as tgLang shows it (strings inside printed
// containers, the disassembler's constants: "a\"b\n", \xNN for other control bytes) and as
// a JSON string (\u00NN), the two sharing the common escapes.
#pragma once
#include <cstddef>
#include <string>
#include <string_view>

namespace tg {

enum class QuoteStyle { TgLang, Json };

// Appends s in double quotes; after maxChars characters, "..." stands for the rest.
void appendQuoted(std::string& out, std::string_view s, QuoteStyle style = QuoteStyle::TgLang,
                  size_t maxChars = std::string::npos);

}  // namespace tg
