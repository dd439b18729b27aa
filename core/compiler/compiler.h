// Code generation: the checked AST -> a TGBC Program. Reads only the checker's annotations;
// picks typed and fused opcodes from the static types.
#pragma once
#include <vector>

#include "bytecode/bytecode.h"
#include "lang/checker.h"
#include "lang/source.h"

namespace tg {

struct CompileOptions {
  bool optimize = true;  // constant folding and dead-code elimination
};

Program compileProgram(CheckedProgram& checked, const LibraryInterface& lib,
                       const std::vector<SourceText>& files, const CompileOptions& opts);

}  // namespace tg
