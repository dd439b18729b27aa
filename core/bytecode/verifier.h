// Verification of a TGBC Program (run on every decoded .tgb, and by the engine on every
// freshly compiled program). A verified program can be linked and interpreted without
// crashing the VM, whatever its bytes (docs/architecture.md, "The verifier", lists what is
// proven here and what the VM checks at run time):
//   - every function's code is a sequence of opcode words (in range) each followed by
//     exactly its operand count, filling the stream;
//   - operands are valid by kind (opcodes.h): L < numLocals, G/K/S/F/N/T/P index their
//     tables, J is an instruction start of the same function or code.size(),
//     0 <= C <= 65535, O is a BinOp code (UnOp for UNARY), 0 <= D <= 2; for the
//     FOR_PREP/FOR_LOOP family L + 2 < numLocals;
//   - on every path from pc 0 (abstract interpretation with the opcode table's stack
//     effects): the stack depth is the same at each instruction whatever the path, never
//     below what an instruction pops and never above maxStack (a TRY handler starts one
//     above its TRY); END_TRY closes a TRY of the same function, and the number of open
//     TRY regions agrees between paths; control never runs off the end of the code; only
//     JUMP and FOR_LOOP* jump backwards (they poll interrupts and the slice budget); CALL
//     passes the callee's numParams, PARFOR 3 + C; typed opcodes get operands of their
//     kind wherever the bytecode fixes it (a constant, a typed result), ADD_K_D-style
//     constants are doubles;
//   - 0 <= numParams <= numLocals <= kMaxLocals, 0 <= maxStack <= kMaxStack;
//   - locs sorted by pc, pc within the code, file index valid, line/col >= 0;
//   - function file index valid (0 allowed when the program has no files);
//   - constant kinds valid; specials have one field type per field;
//   - scriptFunction valid, mainFunction -1 or valid, test function indices valid.
// Messages: "function NAME pc N: message" for instructions, "function NAME: message" for
// function headers, "program: message" otherwise.
#pragma once
#include <string>

#include "bytecode/bytecode.h"
#include "bytecode/tgb.h"

namespace tg {

class VerifyError : public TgbError {
 public:
  explicit VerifyError(const std::string& message, int functionIndex = -1, int pcIndex = -1)
      : TgbError(message), function(functionIndex), pc(pcIndex) {}
  int function;  // -1 if not about a function
  int pc;        // -1 if not about an instruction
};

constexpr int32_t kMaxLocals = 1 << 20;
constexpr int32_t kMaxStack = 1 << 20;
constexpr int32_t kMaxCount = 65535;

void verifyProgram(const Program& program);

}  // namespace tg
