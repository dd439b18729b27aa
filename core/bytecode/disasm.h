// Human-readable listing of a TGBC Program (for `tglang disasm`, debugging and tests).
// Safe on unverified programs: out-of-range operands print as "?".
//
// Layout:
//   ; constants / strings / types / natives / specials / globals / tests / entry points
//   func NAME params=N locals=M stack=S
//     ; flags / parameter types / definition site
//     0000  PUSH_CONST          K3 (2.5)
//     0002  JUMP_IF_FALSE       -> 0042
// With withSource, the source line (`  12 | for i from 0 to n {`) is printed before the
// first instruction whose location (locs + files[].text) is on a different line.
#pragma once
#include <string>

#include "bytecode/bytecode.h"

namespace tg {

std::string disassemble(const Program& program, bool withSource);

}  // namespace tg
