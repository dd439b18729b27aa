// AST-level optimisation run between checking and code generation (switchable with
// CompileOptions::optimize / `--no-opt`): constant folding of scalar literals and
// dead-code elimination in the code generator (see foldBlock).
#pragma once
#include "lang/ast.h"

namespace tg {

// Folds `e` in place when all its operands are literals. Integer division or modulo by a
// literal zero is left alone so that it raises at run time as usual.
void foldConstants(Expr& e);

// Folds every expression of a block, recursively. Statements are never moved, so the
// checker's Stmt pointers stay valid; dead code (constant conditions, statements after
// return/break/continue/throw) is skipped by the code generator when optimising.
void foldBlock(Block& b);

}  // namespace tg
