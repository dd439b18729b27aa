// Hand-written lexer: source text -> tokens, with comments skipped.
#pragma once
#include <string_view>
#include <vector>

#include "lang/token.h"

namespace tg {

// Lexical errors come back as Tok::Error tokens so the parser reports them in order.
std::vector<Token> lex(std::string_view text, int32_t fileIndex);

}  // namespace tg
