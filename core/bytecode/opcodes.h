// The TGBC instruction set: one table drives the interpreter's dispatch, the disassembler,
// the verifier and the .tgb reader. Each instruction is one int32 opcode word followed by
// its fixed number of int32 operands.
//
// Operand kinds (for the verifier and disassembler):
//   L local slot, G global slot, K constant index, S string-table index, F function index,
//   N native index, T type-descriptor index, P special index, J absolute jump target,
//   I immediate int, C count, O BinOp/UnOp code, D dtype.
//
// Stack effect (the compiler's depth accounting and the verifier both derive from it): an
// instruction pops POPS + PER_C * (its C operand) values and then pushes PUSHES. Opcodes
// that read the top without consuming it (DUP, ERROR_MATCH) pop it and push it back. Two
// effects are not in the table: a TRY's handler is entered with the depth at the TRY plus
// one (the caught error), and CALL/PARFOR's C must equal the callee's parameter count
// (PARFOR's callee takes 3 + C: first, limit, step, captures).
//
// Naming: _I/_D/_B are int/double/bool typed forms the compiler picks from static types;
// _LL/_LK are fused forms with local-slot / immediate operands.
#pragma once
#include <cstdint>

#include "util/operators.h"  // BinOp / UnOp, the operand of BINARY / UNARY

namespace tg {

// X(NAME, operand kinds, POPS, PER_C, PUSHES, description)
#define TG_OPCODES(X)                                                                      \
  X(NOP, "", 0, 0, 0, "no operation")                                                               \
  X(PUSH_NONE, "", 0, 0, 1, "push none")                                                            \
  X(PUSH_TRUE, "", 0, 0, 1, "push true")                                                            \
  X(PUSH_FALSE, "", 0, 0, 1, "push false")                                                          \
  X(PUSH_INT, "I", 0, 0, 1, "push an immediate int")                                                \
  X(PUSH_CONST, "K", 0, 0, 1, "push a constant from the pool")                                      \
  X(PUSH_DEFAULT, "T", 0, 0, 1, "push the default value of a type (0, \"\", empty container, none)")  \
  X(POP, "", 1, 0, 0, "discard the top of the stack")                                               \
  X(DUP, "", 1, 0, 2, "duplicate the top of the stack")                                             \
  X(LOAD_LOCAL, "L", 0, 0, 1, "push a local")                                                       \
  X(STORE_LOCAL, "L", 1, 0, 0, "pop into a local")                                                  \
  X(LOAD_GLOBAL, "G", 0, 0, 1, "push a global/module variable")                                     \
  X(STORE_GLOBAL, "G", 1, 0, 0, "pop into a global/module variable")                                \
  X(IMPORT_MODULE, "SS", 0, 0, 0, "check that a native module exists and bind its alias")           \
  /* typed scalar arithmetic */                                                            \
  X(ADD_I, "", 2, 0, 1, "int +")                                                                    \
  X(SUB_I, "", 2, 0, 1, "int -")                                                                    \
  X(MUL_I, "", 2, 0, 1, "int *")                                                                    \
  X(DIV_I, "", 2, 0, 1, "int / (truncating; error on zero)")                                        \
  X(MOD_I, "", 2, 0, 1, "int % (sign of dividend; error on zero)")                                  \
  X(POW_I, "", 2, 0, 1, "int ** (error on negative exponent)")                                      \
  X(NEG_I, "", 1, 0, 1, "int unary -")                                                              \
  X(ADD_D, "", 2, 0, 1, "double +")                                                                 \
  X(SUB_D, "", 2, 0, 1, "double -")                                                                 \
  X(MUL_D, "", 2, 0, 1, "double *")                                                                 \
  X(DIV_D, "", 2, 0, 1, "double /")                                                                 \
  X(MOD_D, "", 2, 0, 1, "double % (fmod)")                                                          \
  X(POW_D, "", 2, 0, 1, "double **")                                                                \
  X(NEG_D, "", 1, 0, 1, "double unary -")                                                           \
  X(I2D, "", 1, 0, 1, "convert the int on top to double")                                           \
  X(LT_I, "", 2, 0, 1, "int <")                                                                     \
  X(LE_I, "", 2, 0, 1, "int <=")                                                                    \
  X(GT_I, "", 2, 0, 1, "int >")                                                                     \
  X(GE_I, "", 2, 0, 1, "int >=")                                                                    \
  X(EQ_I, "", 2, 0, 1, "int ==")                                                                    \
  X(NE_I, "", 2, 0, 1, "int !=")                                                                    \
  X(LT_D, "", 2, 0, 1, "double <")                                                                  \
  X(LE_D, "", 2, 0, 1, "double <=")                                                                 \
  X(GT_D, "", 2, 0, 1, "double >")                                                                  \
  X(GE_D, "", 2, 0, 1, "double >=")                                                                 \
  X(EQ_D, "", 2, 0, 1, "double ==")                                                                 \
  X(NE_D, "", 2, 0, 1, "double !=")                                                                 \
  X(EQ_B, "", 2, 0, 1, "bool ==")                                                                   \
  X(NE_B, "", 2, 0, 1, "bool !=")                                                                   \
  X(NOT, "", 1, 0, 1, "bool !")                                                                     \
  /* fused local-operand forms */                                                          \
  X(ADD_LL_I, "LL", 0, 0, 1, "push local + local (int)")                                            \
  X(SUB_LL_I, "LL", 0, 0, 1, "push local - local (int)")                                            \
  X(MUL_LL_I, "LL", 0, 0, 1, "push local * local (int)")                                            \
  X(ADD_LK_I, "LI", 0, 0, 1, "push local + immediate (int)")                                        \
  X(SUB_LK_I, "LI", 0, 0, 1, "push local - immediate (int)")                                        \
  X(ADD_LL_D, "LL", 0, 0, 1, "push local + local (double)")                                         \
  X(SUB_LL_D, "LL", 0, 0, 1, "push local - local (double)")                                         \
  X(MUL_LL_D, "LL", 0, 0, 1, "push local * local (double)")                                         \
  X(INC_LOCAL_I, "LI", 0, 0, 0, "local += immediate (int), no push")                                \
  X(ADD_TO_LOCAL_I, "L", 1, 0, 0, "local += pop (int)")                                             \
  X(ADD_LOCAL_TO_LOCAL_I, "LL", 0, 0, 0, "first local += second local (int), no push")               \
  X(ADD_LOCAL_TO_LOCAL_D, "LL", 0, 0, 0, "first local += second local (double), no push")            \
  X(ALOAD_LL_D, "LL", 0, 0, 1, "push array local [int local] (double elements)")                    \
  X(ALOAD_LL_I, "LL", 0, 0, 1, "push array local [int local] (int elements)")                       \
  X(ASTORE_LL_D, "LL", 1, 0, 0, "array local [int local] = pop (double elements)")                  \
  X(ASTORE_LL_I, "LL", 1, 0, 0, "array local [int local] = pop (int elements)")                     \
  X(ADD_TO_LOCAL_D, "L", 1, 0, 0, "local += pop (double)")                                          \
  X(JUMP_IF_NOT_LT_LL_I, "LLJ", 0, 0, 0, "jump unless local < local (int)")                         \
  X(JUMP_IF_NOT_LT_LK_I, "LIJ", 0, 0, 0, "jump unless local < immediate (int)")                     \
  X(JUMP_IF_NOT_LE_LK_I, "LIJ", 0, 0, 0, "jump unless local <= immediate (int)")                    \
  X(JUMP_IF_NOT_GT_LK_I, "LIJ", 0, 0, 0, "jump unless local > immediate (int)")                     \
  X(JUMP_IF_NOT_GE_LK_I, "LIJ", 0, 0, 0, "jump unless local >= immediate (int)")                    \
  X(JUMP_IF_NOT_EQ_LK_I, "LIJ", 0, 0, 0, "jump unless local == immediate (int)")                    \
  X(JUMP_IF_NOT_NE_LK_I, "LIJ", 0, 0, 0, "jump unless local != immediate (int)")                    \
  /* dynamic operators (strings, arrays, values of statically unknown type) */            \
  X(BINARY, "O", 2, 0, 1, "generic binary operator, dispatched on runtime types")                   \
  X(UNARY, "O", 1, 0, 1, "generic unary operator")                                                  \
  X(CONCAT, "", 2, 0, 1, "string + value (printed form)")                                           \
  X(TRUTH, "", 1, 0, 1, "check that the top is a bool (runtime-typed conditions)")                  \
  /* control flow */                                                                       \
  X(JUMP, "J", 0, 0, 0, "unconditional jump")                                                       \
  X(JUMP_IF_FALSE, "J", 1, 0, 0, "pop; jump if false")                                              \
  X(JUMP_IF_TRUE, "J", 1, 0, 0, "pop; jump if true")                                                \
  X(FOR_PREP, "LJ", 0, 0, 0, "counted loop: L=var, L+1=limit, L+2=step (int); jump to J if empty")  \
  X(FOR_LOOP, "LJ", 0, 0, 0, "var += step; jump back to J while var < limit (> if step < 0)")       \
  X(FOR_PREP_INCL, "LJ", 0, 0, 0, "as FOR_PREP, limit inclusive")                                   \
  X(FOR_LOOP_INCL, "LJ", 0, 0, 0, "as FOR_LOOP, limit inclusive")                                   \
  X(FOR_PREP_D, "LJ", 0, 0, 0, "counted loop over doubles: as FOR_PREP, L+3=start, L+4=k (set here)") \
  X(FOR_LOOP_D, "LJ", 0, 0, 0, "k += 1; var = start + k*step; jump back to J while var < limit")    \
  X(FOR_PREP_INCL_D, "LJ", 0, 0, 0, "counted loop over doubles, limit inclusive")                   \
  X(FOR_LOOP_INCL_D, "LJ", 0, 0, 0, "counted loop over doubles, limit inclusive")                   \
  X(ITER_PREP, "", 1, 0, 1, "replace an iterable by its iteration view (tables: their keys)")       \
  X(ITER_LEN, "L", 0, 0, 1, "push the length of the iteration view held in local L")              \
  X(ITER_GET, "LL", 0, 0, 1, "push item #(second local) of the iteration view in the first local")  \
  X(PARFOR, "FCI", 3, 1, 0, "parallel range loop: stack lo, hi, step, C captures; I=1 inclusive; F loops over one chunk") \
  /* calls */                                                                              \
  X(CALL, "FC", 0, 1, 1, "call a bytecode function with C arguments")                               \
  X(CALL_NATIVE, "NC", 0, 1, 1, "call a registry function/method with C arguments")                 \
  X(CALL_METHOD, "SC", 1, 1, 1, "call a method by name on a receiver of runtime type")              \
  X(CALL_BY_NAME, "SC", 0, 1, 1, "call a user function named by the string table entry")            \
  X(RETURN, "", 1, 0, 0, "return the top of the stack")                                             \
  X(RETURN_NONE, "", 0, 0, 0, "return none")                                                        \
  X(MISSING_RETURN, "", 0, 0, 0, "raise: function ended without returning a value")                 \
  /* objects */                                                                            \
  X(NEW_SPECIAL, "P", 0, 0, 1, "push a fresh special instance with default fields")                 \
  X(FIELD_GET, "I", 1, 0, 1, "replace a special on top by its field #I")                            \
  X(FIELD_SET, "I", 2, 0, 0, "stack: obj, value; set field #I")                                     \
  X(FIELD_GET_DYN, "S", 1, 0, 1, "field by name on a receiver of runtime type")                     \
  X(FIELD_SET_DYN, "S", 2, 0, 0, "field by name on a receiver of runtime type")                     \
  X(BUILD_ARRAY, "DC", 0, 1, 1, "rank-1 array of dtype D from C scalars")                           \
  X(BUILD_ARRAY_DYN, "C", 0, 1, 1, "rank-1 array from C values of runtime type")                    \
  X(BUILD_VECTOR, "C", 0, 1, 1, "collection from C values")                                         \
  X(BUILD_TABLE, "C", 0, 2, 1, "table from C key/value pairs")                                      \
  X(RESHAPE, "C", 1, 1, 1, "stack: array, C dims; reshape (sizes must agree)")                      \
  X(STACK_ROWS, "C", 0, 1, 1, "matrix literal: C rank-1 arrays of equal length -> rows")            \
  X(INDEX_GET, "C", 1, 1, 1, "stack: obj, C indices; indexed read (array/collection/table/string)") \
  X(INDEX_SET, "C", 2, 1, 0, "stack: obj, C indices, value; indexed write")                         \
  X(ALOAD_D, "C", 1, 1, 1, "typed read of a double array element")                                  \
  X(ALOAD_I, "C", 1, 1, 1, "typed read of an int array element")                                    \
  X(ALOAD_B, "C", 1, 1, 1, "typed read of a bool array element")                                    \
  X(ASTORE_D, "C", 2, 1, 0, "typed write of a double array element")                                \
  X(ASTORE_I, "C", 2, 1, 0, "typed write of an int array element")                                  \
  X(ASTORE_B, "C", 2, 1, 0, "typed write of a bool array element")                                  \
  X(CHECK_TYPE, "T", 1, 0, 1, "runtime-checked conversion of the top to a static type")             \
  /* errors */                                                                             \
  X(TRY, "J", 0, 0, 0, "begin a guarded region; its handler is at J")                               \
  X(END_TRY, "", 0, 0, 0, "end the innermost guarded region")                                       \
  X(THROW, "S", 1, 0, 0, "pop a message string; raise an error of category S")                      \
  X(RETHROW, "", 1, 0, 0, "pop an error value and raise it again")                                  \
  X(ERROR_MATCH, "S", 1, 0, 2, "push whether the error on top has category S")                      \
  /* output */                                                                             \
  X(PRINT, "C", 0, 1, 0, "print C values separated by spaces, then a newline")                        \
  /* appended, so that opcode numbers of older .tgb files stay valid */                         \
  X(INDEX_GET_L, "L", 1, 0, 1, "stack: key; push local container [key] (one index)")                  \
  X(INDEX_SET_L, "L", 2, 0, 0, "stack: key, value; local container [key] = value (one index)")     \
  X(MUL_LK_I, "LI", 0, 0, 1, "push local * immediate (int)")                                        \
  X(MOD_LK_I, "LI", 0, 0, 1, "push local % immediate (int, immediate not 0)")                       \
  X(ADD_K_D, "K", 1, 0, 1, "top + constant (double)")                                               \
  X(SUB_K_D, "K", 1, 0, 1, "top - constant (double)")                                               \
  X(MUL_K_D, "K", 1, 0, 1, "top * constant (double)")                                               \
  X(DIV_K_D, "K", 1, 0, 1, "top / constant (double)")                                               \
  X(CONCAT_TO_LOCAL, "L", 1, 0, 0, "string local = local + pop (in place when the local holds the only reference)") \
  X(ADD_TO_GLOBAL_I, "G", 1, 0, 0, "global += pop (int)")                                          \
  X(ADD_TO_GLOBAL_D, "G", 1, 0, 0, "global += pop (double)")                                       \
  X(CHECK_SHAPE, "C", 1, 1, 1, "stack: array, C int extents; pops the extents, the array must have exactly that shape") \
  X(INDEX_GET_LN, "LC", 0, 1, 1, "stack: C keys; push local container [keys] (an untyped array's a[i, j])") \
  X(INDEX_SET_LN, "LC", 1, 1, 0, "stack: C keys, value; local container [keys] = value")

enum class Op : int32_t {
#define TG_OP_ENUM(name, operands, pops, perCount, pushes, doc) name,
  TG_OPCODES(TG_OP_ENUM)
#undef TG_OP_ENUM
      COUNT_
};

struct OpInfo {
  const char* name;
  const char* operands;  // one letter per operand, see the header comment
  int pops;              // stack effect, see the header comment
  int popsPerCount;
  int pushes;
  const char* doc;
};

const OpInfo& opInfo(Op op);
int opOperandCount(Op op);

// The values `op` pops and pushes, given its operand words (those of a verified
// instruction, or the emitter's); the C operand must be present when PER_C != 0.
struct StackEffect {
  int64_t pops = 0;
  int64_t pushes = 0;
};
StackEffect opStackEffect(Op op, const int32_t* operands, int numOperands);

}  // namespace tg
