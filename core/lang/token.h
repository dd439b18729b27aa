// Tokens of tgLang. Type names (int, array, surfaceMesh, ...) are ordinary identifiers:
// the parser recognises declarations by shape (`TYPE NAME`), so user specials need no
// special treatment.
#pragma once
#include <cstdint>
#include <string>

#include "lang/source.h"

namespace tg {

#define TG_KEYWORDS(X)                                                                    \
  X(Import, "import") X(As, "as") X(Module, "module") X(ExtendModule, "extendModule")      \
  X(Extend, "extend") X(Special, "special") X(Func, "func") X(Cached, "cached")           \
  X(Return, "return") X(If, "if") X(Elif, "elif") X(Else, "else") X(For, "for")           \
  X(ParFor, "parfor") X(From, "from") X(To, "to") X(Through, "through") X(By, "by")       \
  X(When, "when") X(While, "while") X(Break, "break") X(Continue, "continue")             \
  X(Throw, "throw") X(Try, "try") X(Catch, "catch") X(Test, "test") X(Print, "print")     \
  X(True, "true") X(False, "false") X(None, "none") X(With, "with")

enum class Tok : uint8_t {
  End,
  Error,  // lexical error; text holds the message
  Ident,
  Int,
  Double,
  String,
#define TG_KW_ENUM(name, text) name,
  TG_KEYWORDS(TG_KW_ENUM)
#undef TG_KW_ENUM
  // punctuation
  LParen, RParen, LBracket, RBracket, LBrace, RBrace, Comma, Semicolon, Colon, ColonColon,
  Dot, Arrow, At, Pipe, Assign,
  Plus, Minus, Star, Slash, Percent, StarStar,
  Eq, Ne, Lt, Le, Gt, Ge, AndAnd, OrOr, Bang,
};

const char* tokName(Tok t);  // for messages: "';'", "identifier", "end of file"

struct Token {
  Tok kind = Tok::End;
  std::string text;  // identifier name, decoded string literal, or error message
  int64_t ival = 0;
  double dval = 0;
  SrcPos pos;
  SrcPos end;  // last character
  // An Error token for the literal 9223372036854775808 (2^63): the parser accepts it right
  // after a unary minus, as -9223372036854775808, the smallest int.
  bool int64MinMagnitude = false;
};

}  // namespace tg
