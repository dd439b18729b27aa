#include "lang/symbols.h"

#include <climits>

namespace tg {

namespace {

constexpr ScopeSpan kWholeFile{SrcPos{0, 1, 1}, SrcPos{0, INT32_MAX, INT32_MAX}};

// The position of the '}' closing the '{' at tokens[open] (end of file if none).
SrcPos closeOf(const std::vector<Token>& tokens, size_t open) {
  int depth = 0;
  for (size_t i = open; i < tokens.size(); ++i) {
    if (tokens[i].kind == Tok::LBrace) ++depth;
    if (tokens[i].kind == Tok::RBrace && --depth == 0) return tokens[i].pos;
  }
  return kWholeFile.end;
}

// First token at or after p.
size_t tokenAt(const std::vector<Token>& tokens, const SrcPos& p) {
  size_t i = 0;
  while (i < tokens.size() && tokens[i].kind != Tok::End && !posLessEq(p, tokens[i].pos)) ++i;
  return i;
}

}  // namespace

ScopeSpan scopeOf(const Symbol& s, const std::vector<Token>& tokens) {
  const SrcPos at = s.nameRange.begin;
  ScopeSpan span{at, kWholeFile.end};
  switch (s.kind) {
    case SymbolKind::Local: {
      // the innermost '{' still open at the declaration
      std::vector<size_t> open;
      for (size_t i = 0; i < tokens.size() && tokens[i].kind != Tok::End && !posLessEq(at, tokens[i].pos); ++i) {
        if (tokens[i].kind == Tok::LBrace) open.push_back(i);
        if (tokens[i].kind == Tok::RBrace && !open.empty()) open.pop_back();
      }
      if (!open.empty()) span.end = closeOf(tokens, open.back());
      return span;
    }
    case SymbolKind::Parameter: case SymbolKind::LoopVariable: case SymbolKind::CatchBinding: {
      // the block the header opens: for parameters after the list's ')' (a later
      // parameter's type may hold braces, array<double,{3}>)
      size_t i = tokenAt(tokens, at);
      int parens = 0;
      bool pastList = s.kind != SymbolKind::Parameter;
      for (; i < tokens.size() && tokens[i].kind != Tok::End; ++i) {
        const Tok k = tokens[i].kind;
        if (k == Tok::LParen) ++parens;
        if (k == Tok::RParen && --parens <= 0) pastList = true;  // self: declared at the name, before the list
        if (k == Tok::LBrace && pastList && parens <= 0) return ScopeSpan{at, closeOf(tokens, i)};
        if (k == Tok::Semicolon || k == Tok::RBrace) break;  // no block follows: a broken header
      }
      span.end = at;
      return span;
    }
    default:
      return kWholeFile;
  }
}

}  // namespace tg
