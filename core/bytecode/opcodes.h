// The TGBC instruction set: one table drives the interpreter's dispatch, the disassembler,
// the verifier and the .tgb reader. Each instruction is one int32 opcode word followed by
// its fixed number of int32 operands.
//
// Operand kinds (for the verifier and disassembler):
//   L local slot, G global slot, K constant index, S string-table index, F function index,
//   N native index, T type-descriptor index, P special index, J absolute jump target,
//   I immediate int, C count, O BinOp/UnOp code, D dtype.
//
// Naming: _I/_D/_B are int/double/bool typed forms the compiler picks from static types;
// _LL/_LK are fused forms with local-slot / immediate operands.
#pragma once
#include <cstdint>

#include "util/operators.h"  // BinOp / UnOp, the operand of BINARY / UNARY

namespace tg {

// X(NAME, operand kinds, description)
#define TG_OPCODES(X)                                                                      \
  X(NOP, "", "no operation")                                                               \
  X(PUSH_NONE, "", "push none")                                                            \
  X(PUSH_TRUE, "", "push true")                                                            \
  X(PUSH_FALSE, "", "push false")                                                          \
  X(PUSH_INT, "I", "push an immediate int")                                                \
  X(PUSH_CONST, "K", "push a constant from the pool")                                      \
  X(PUSH_DEFAULT, "T", "push the default value of a type (0, \"\", empty container, none)")  \
  X(POP, "", "discard the top of the stack")                                               \
  X(DUP, "", "duplicate the top of the stack")                                             \
  X(LOAD_LOCAL, "L", "push a local")                                                       \
  X(STORE_LOCAL, "L", "pop into a local")                                                  \
  X(LOAD_GLOBAL, "G", "push a global/module variable")                                     \
  X(STORE_GLOBAL, "G", "pop into a global/module variable")                                \
  X(IMPORT_MODULE, "SS", "check that a native module exists and bind its alias")           \
  /* typed scalar arithmetic */                                                            \
  X(ADD_I, "", "int +")                                                                    \
  X(SUB_I, "", "int -")                                                                    \
  X(MUL_I, "", "int *")                                                                    \
  X(DIV_I, "", "int / (truncating; error on zero)")                                        \
  X(MOD_I, "", "int % (sign of dividend; error on zero)")                                  \
  X(POW_I, "", "int ** (error on negative exponent)")                                      \
  X(NEG_I, "", "int unary -")                                                              \
  X(ADD_D, "", "double +")                                                                 \
  X(SUB_D, "", "double -")                                                                 \
  X(MUL_D, "", "double *")                                                                 \
  X(DIV_D, "", "double /")                                                                 \
  X(MOD_D, "", "double % (fmod)")                                                          \
  X(POW_D, "", "double **")                                                                \
  X(NEG_D, "", "double unary -")                                                           \
  X(I2D, "", "convert the int on top to double")                                           \
  X(LT_I, "", "int <")                                                                     \
  X(LE_I, "", "int <=")                                                                    \
  X(GT_I, "", "int >")                                                                     \
  X(GE_I, "", "int >=")                                                                    \
  X(EQ_I, "", "int ==")                                                                    \
  X(NE_I, "", "int !=")                                                                    \
  X(LT_D, "", "double <")                                                                  \
  X(LE_D, "", "double <=")                                                                 \
  X(GT_D, "", "double >")                                                                  \
  X(GE_D, "", "double >=")                                                                 \
  X(EQ_D, "", "double ==")                                                                 \
  X(NE_D, "", "double !=")                                                                 \
  X(EQ_B, "", "bool ==")                                                                   \
  X(NE_B, "", "bool !=")                                                                   \
  X(NOT, "", "bool !")                                                                     \
  /* fused local-operand forms */                                                          \
  X(ADD_LL_I, "LL", "push local + local (int)")                                            \
  X(SUB_LL_I, "LL", "push local - local (int)")                                            \
  X(MUL_LL_I, "LL", "push local * local (int)")                                            \
  X(ADD_LK_I, "LI", "push local + immediate (int)")                                        \
  X(SUB_LK_I, "LI", "push local - immediate (int)")                                        \
  X(ADD_LL_D, "LL", "push local + local (double)")                                         \
  X(SUB_LL_D, "LL", "push local - local (double)")                                         \
  X(MUL_LL_D, "LL", "push local * local (double)")                                         \
  X(INC_LOCAL_I, "LI", "local += immediate (int), no push")                                \
  X(ADD_TO_LOCAL_I, "L", "local += pop (int)")                                             \
  X(ADD_LOCAL_TO_LOCAL_I, "LL", "first local += second local (int), no push")               \
  X(ADD_LOCAL_TO_LOCAL_D, "LL", "first local += second local (double), no push")            \
  X(ALOAD_LL_D, "LL", "push array local [int local] (double elements)")                    \
  X(ALOAD_LL_I, "LL", "push array local [int local] (int elements)")                       \
  X(ASTORE_LL_D, "LL", "array local [int local] = pop (double elements)")                  \
  X(ASTORE_LL_I, "LL", "array local [int local] = pop (int elements)")                     \
  X(ADD_TO_LOCAL_D, "L", "local += pop (double)")                                          \
  X(JUMP_IF_NOT_LT_LL_I, "LLJ", "jump unless local < local (int)")                         \
  X(JUMP_IF_NOT_LT_LK_I, "LIJ", "jump unless local < immediate (int)")                     \
  X(JUMP_IF_NOT_LE_LK_I, "LIJ", "jump unless local <= immediate (int)")                    \
  X(JUMP_IF_NOT_GT_LK_I, "LIJ", "jump unless local > immediate (int)")                     \
  X(JUMP_IF_NOT_GE_LK_I, "LIJ", "jump unless local >= immediate (int)")                    \
  X(JUMP_IF_NOT_EQ_LK_I, "LIJ", "jump unless local == immediate (int)")                    \
  X(JUMP_IF_NOT_NE_LK_I, "LIJ", "jump unless local != immediate (int)")                    \
  /* dynamic operators (strings, arrays, values of statically unknown type) */            \
  X(BINARY, "O", "generic binary operator, dispatched on runtime types")                   \
  X(UNARY, "O", "generic unary operator")                                                  \
  X(CONCAT, "", "string + value (printed form)")                                           \
  X(TRUTH, "", "check that the top is a bool (runtime-typed conditions)")                  \
  /* control flow */                                                                       \
  X(JUMP, "J", "unconditional jump")                                                       \
  X(JUMP_IF_FALSE, "J", "pop; jump if false")                                              \
  X(JUMP_IF_TRUE, "J", "pop; jump if true")                                                \
  X(FOR_PREP, "LJ", "counted loop: L=var, L+1=limit, L+2=step (int); jump to J if empty")  \
  X(FOR_LOOP, "LJ", "var += step; jump back to J while var < limit (> if step < 0)")       \
  X(FOR_PREP_INCL, "LJ", "as FOR_PREP, limit inclusive")                                   \
  X(FOR_LOOP_INCL, "LJ", "as FOR_LOOP, limit inclusive")                                   \
  X(FOR_PREP_D, "LJ", "counted loop over doubles: as FOR_PREP, L+3=start, L+4=k (set here)") \
  X(FOR_LOOP_D, "LJ", "k += 1; var = start + k*step; jump back to J while var < limit")    \
  X(FOR_PREP_INCL_D, "LJ", "counted loop over doubles, limit inclusive")                   \
  X(FOR_LOOP_INCL_D, "LJ", "counted loop over doubles, limit inclusive")                   \
  X(ITER_PREP, "", "replace an iterable by its iteration view (tables: their keys)")       \
  X(ITER_LEN, "L", "push the length of the iteration view held in local L")              \
  X(ITER_GET, "LL", "push item #(second local) of the iteration view in the first local")  \
  X(PARFOR, "FCI", "parallel range loop: stack lo, hi, step, C captures; I=1 inclusive; F loops over one chunk") \
  /* calls */                                                                              \
  X(CALL, "FC", "call a bytecode function with C arguments")                               \
  X(CALL_NATIVE, "NC", "call a registry function/method with C arguments")                 \
  X(CALL_METHOD, "SC", "call a method by name on a receiver of runtime type")              \
  X(CALL_BY_NAME, "SC", "call a user function named by the string table entry")            \
  X(RETURN, "", "return the top of the stack")                                             \
  X(RETURN_NONE, "", "return none")                                                        \
  X(MISSING_RETURN, "", "raise: function ended without returning a value")                 \
  /* objects */                                                                            \
  X(NEW_SPECIAL, "P", "push a fresh special instance with default fields")                 \
  X(FIELD_GET, "I", "replace a special on top by its field #I")                            \
  X(FIELD_SET, "I", "stack: obj, value; set field #I")                                     \
  X(FIELD_GET_DYN, "S", "field by name on a receiver of runtime type")                     \
  X(FIELD_SET_DYN, "S", "field by name on a receiver of runtime type")                     \
  X(BUILD_ARRAY, "DC", "rank-1 array of dtype D from C scalars")                           \
  X(BUILD_ARRAY_DYN, "C", "rank-1 array from C values of runtime type")                    \
  X(BUILD_VECTOR, "C", "collection from C values")                                         \
  X(BUILD_TABLE, "C", "table from C key/value pairs")                                      \
  X(RESHAPE, "C", "stack: array, C dims; reshape (sizes must agree)")                      \
  X(STACK_ROWS, "C", "matrix literal: C rank-1 arrays of equal length -> rows")            \
  X(INDEX_GET, "C", "stack: obj, C indices; indexed read (array/collection/table/string)") \
  X(INDEX_SET, "C", "stack: obj, C indices, value; indexed write")                         \
  X(ALOAD_D, "C", "typed read of a double array element")                                  \
  X(ALOAD_I, "C", "typed read of an int array element")                                    \
  X(ALOAD_B, "C", "typed read of a bool array element")                                    \
  X(ASTORE_D, "C", "typed write of a double array element")                                \
  X(ASTORE_I, "C", "typed write of an int array element")                                  \
  X(ASTORE_B, "C", "typed write of a bool array element")                                  \
  X(CHECK_TYPE, "T", "runtime-checked conversion of the top to a static type")             \
  /* errors */                                                                             \
  X(TRY, "J", "begin a guarded region; its handler is at J")                               \
  X(END_TRY, "", "end the innermost guarded region")                                       \
  X(THROW, "S", "pop a message string; raise an error of category S")                      \
  X(RETHROW, "", "pop an error value and raise it again")                                  \
  X(ERROR_MATCH, "S", "push whether the error on top has category S")                      \
  /* output */                                                                             \
  X(PRINT, "C", "print C values separated by spaces, then a newline")                        \
  /* appended, so that opcode numbers of older .tgb files stay valid */                         \
  X(INDEX_GET_L, "L", "stack: key; push local container [key] (one index)")                  \
  X(INDEX_SET_L, "L", "stack: key, value; local container [key] = value (one index)")     \
  X(MUL_LK_I, "LI", "push local * immediate (int)")                                        \
  X(MOD_LK_I, "LI", "push local % immediate (int, immediate not 0)")                       \
  X(ADD_K_D, "K", "top + constant (double)")                                               \
  X(SUB_K_D, "K", "top - constant (double)")                                               \
  X(MUL_K_D, "K", "top * constant (double)")                                               \
  X(DIV_K_D, "K", "top / constant (double)")                                               \
  X(CONCAT_TO_LOCAL, "L", "string local = local + pop (in place when the local holds the only reference)") \
  X(ADD_TO_GLOBAL_I, "G", "global += pop (int)")                                          \
  X(ADD_TO_GLOBAL_D, "G", "global += pop (double)")                                          \
  X(CHECK_SHAPE, "C", "pop C int extents; the array now on top must have exactly that shape")

enum class Op : int32_t {
#define TG_OP_ENUM(name, operands, doc) name,
  TG_OPCODES(TG_OP_ENUM)
#undef TG_OP_ENUM
      COUNT_
};

struct OpInfo {
  const char* name;
  const char* operands;  // one letter per operand, see the header comment
  const char* doc;
};

const OpInfo& opInfo(Op op);
int opOperandCount(Op op);


}  // namespace tg
