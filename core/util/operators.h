// Operator codes shared by the bytecode (the operand of BINARY / UNARY) and the runtime's
// array kernels, which know nothing of bytecode.
#pragma once
#include <cstdint>

namespace tg {

enum class BinOp : int32_t { Add, Sub, Mul, Div, Mod, Pow, Eq, Ne, Lt, Le, Gt, Ge, And, Or };
enum class UnOp : int32_t { Neg, Not };
const char* binOpName(BinOp op);

}  // namespace tg
