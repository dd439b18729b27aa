// What the checker resolved, by source position, for editor services (api/language_services):
// every user declaration (locals, parameters, globals, functions, specials, fields) and every
// use of a name with what it refers to. The checker fills it only when asked
// (CheckInput::symbols), so builds pay nothing for it.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "lang/source.h"
#include "lang/token.h"
#include "types/types.h"

namespace tg {

enum class SymbolKind : uint8_t {
  Local,         // declared by a statement inside a block
  Parameter,     // includes `self`
  LoopVariable,  // for/parfor variables
  CatchBinding,  // catch ... as e
  Global,        // top-level or module variable (also one the compiler keeps as a script local)
  Function,      // top-level or module function
  Method,        // function of a special
  Special,
  Field,
};

struct Symbol {
  SymbolKind kind = SymbolKind::Local;
  std::string name;       // as declared; module members qualified ("geom::area")
  std::string container;  // the special of a method or field; "" otherwise
  Type type;              // variables and fields: their type; functions: the return type
  SrcRange nameRange;     // where the name is written (nameRange.begin.file: the file)
  int function = -1;      // Function/Method: index in CheckedProgram::functions
};

// A written name and what it means.
struct SymbolRef {
  enum class Target : uint8_t { Symbol, NativeFunction, NativeConstant, NativeType };
  Target target = Target::Symbol;
  int index = -1;      // Symbol: index in SymbolIndex::symbols; Native*: library index
  std::string name;    // NativeType: the family
  SrcRange range;      // the name as written
};

struct SymbolIndex {
  std::vector<Symbol> symbols;
  std::vector<SymbolRef> refs;
};

// Where each local can be seen, from the file's braces: a local declared by a statement
// lives to the end of its block; a parameter, loop variable or catch binding (declared in a
// header) from its name to the end of the block the header opens. An unclosed brace ends
// at the end of the file. `tokens` are the file's tokens (lex()).
struct ScopeSpan {
  SrcPos begin;
  SrcPos end;  // inclusive; {INT32_MAX, ...} for "to the end of the file"
};
ScopeSpan scopeOf(const Symbol& s, const std::vector<Token>& tokens);

// a <= b in reading order (line, then column); files are not compared
inline bool posLessEq(const SrcPos& a, const SrcPos& b) {
  return a.line < b.line || (a.line == b.line && a.col <= b.col);
}
inline bool rangeContains(const SrcRange& r, const SrcPos& p) {
  return posLessEq(r.begin, p) && posLessEq(p, r.end);
}

}  // namespace tg
