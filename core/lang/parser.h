// Recursive-descent parser for the whole grammar of appendix B plus the constructs the
// listings use (NOTES.md). Recovers at statement boundaries so one run reports every
// syntax error.
#pragma once
#include <vector>

#include "lang/ast.h"
#include "lang/token.h"

namespace tg {

FileAst parseFile(const std::vector<Token>& tokens, int32_t fileIndex, DiagnosticSink& diags);

}  // namespace tg
