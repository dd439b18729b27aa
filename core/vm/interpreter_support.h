// What the two instruction loops share: the fast path's interface and the opcodes it
// owns (vm/fast_path.cpp), and the small inline helpers both loops use.
//
// The fast path runs the opcodes of hot loops, in their common case, in a function small
// enough that a wasm engine keeps ip, sp and the frame in registers: V8 spills them in
// VM::execute's few hundred cases (a three-opcode loop ran 1.7x faster in a small loop).
// It hands back to execute() at any other opcode, and at an uncommon case of its own
// opcodes (an error to raise, a slice that ends, a frame limit), which execute() then runs
// in full.
#pragma once
#include <cstdint>

#include "bytecode/opcodes.h"
#include "object/objects.h"
#include "object/value.h"
#include "util/arith.h"

#define TG_LIKELY(x) __builtin_expect(!!(x), 1)
#define TG_UNLIKELY(x) __builtin_expect(!!(x), 0)

// The two instruction loops start on a cache line (64 bytes): their speed depends on where
// their hot cases fall relative to the front end's fetch windows, and otherwise that moved
// with every change elsewhere in the executable (the link order put them at offset 48 of a
// line, 0.5-6% slower than at 0 across the loop workloads, 2026-12-18).
#if (defined(__GNUC__) || defined(__clang__)) && !defined(__EMSCRIPTEN__)
#define TG_LOOP_ALIGN __attribute__((aligned(64)))
#else
#define TG_LOOP_ALIGN
#endif

namespace tg {

// Opcodes only the fast path implements: it always runs them in full.
#define TG_FAST_ONLY_OPS(X)                                                                  \
  X(NOP) X(PUSH_NONE) X(PUSH_TRUE) X(PUSH_FALSE) X(PUSH_INT) X(PUSH_CONST) X(POP) X(DUP)       \
  X(LOAD_LOCAL) X(STORE_LOCAL) X(LOAD_GLOBAL)                                                \
  X(ADD_I) X(SUB_I) X(MUL_I) X(NEG_I) X(ADD_D) X(SUB_D) X(MUL_D) X(DIV_D) X(MOD_D) X(POW_D)   \
  X(NEG_D) X(I2D)                                                                            \
  X(LT_I) X(LE_I) X(GT_I) X(GE_I) X(EQ_I) X(NE_I) X(LT_D) X(LE_D) X(GT_D) X(GE_D) X(EQ_D)     \
  X(NE_D) X(EQ_B) X(NE_B) X(NOT)                                                             \
  X(ADD_LL_I) X(SUB_LL_I) X(MUL_LL_I) X(ADD_LK_I) X(SUB_LK_I) X(MUL_LK_I) X(ADD_LL_D)        \
  X(SUB_LL_D) X(MUL_LL_D) X(ADD_K_D) X(SUB_K_D) X(MUL_K_D) X(DIV_K_D) X(INC_LOCAL_I)         \
  X(ADD_TO_LOCAL_I) X(ADD_LOCAL_TO_LOCAL_I) X(ADD_LOCAL_TO_LOCAL_D) X(ADD_TO_LOCAL_D)        \
  X(JUMP_IF_NOT_LT_LL_I) X(JUMP_IF_NOT_LT_LK_I) X(JUMP_IF_NOT_LE_LK_I) X(JUMP_IF_NOT_GT_LK_I) \
  X(JUMP_IF_NOT_GE_LK_I) X(JUMP_IF_NOT_EQ_LK_I) X(JUMP_IF_NOT_NE_LK_I) X(JUMP_IF_FALSE)      \
  X(JUMP_IF_TRUE) X(CALL_NATIVE) X(BINARY) X(CHECK_TYPE) X(CONCAT) X(CONCAT_TO_LOCAL)             \
  X(ITER_LEN) X(ITER_GET)

// Opcodes the fast path runs in their common case; execute() has their full version.
#define TG_FAST_FIRST_OPS(X)                                                                 \
  X(DIV_I) X(MOD_I) X(MOD_LK_I) X(TRUTH) X(JUMP) X(FOR_PREP) X(FOR_LOOP) X(FOR_PREP_INCL)     \
  X(FOR_LOOP_INCL) X(FOR_PREP_D) X(FOR_LOOP_D) X(FOR_PREP_INCL_D) X(FOR_LOOP_INCL_D)         \
  X(ALOAD_LL_D) X(ALOAD_LL_I) X(ASTORE_LL_D) X(ASTORE_LL_I) X(INDEX_GET_L) X(INDEX_SET_L)    \
  X(FIELD_GET) X(FIELD_SET) X(CALL) X(RETURN) X(RETURN_NONE) X(STORE_GLOBAL)   \
  X(ALOAD_D) X(ALOAD_I) X(ALOAD_B) X(ASTORE_D) X(ASTORE_I) X(ASTORE_B) X(ADD_TO_GLOBAL_I)    \
  X(ADD_TO_GLOBAL_D) X(INDEX_GET) X(INDEX_SET) X(INDEX_GET_LN) X(INDEX_SET_LN)

// The interpreter registers handed between execute() and the fast path.
struct FastRegs {
  const int32_t* ip;    // at the next opcode
  Value* sp;
  Value* base;
  const int32_t* code;
  int tick;             // back-edges and calls until execute() polls (see TICK in interpreter.cpp)
};

// Runtime-typed operations both loops call (vm/interpreter.cpp). They may throw.
Value genericBinary(BinOp op, Value&& a, Value&& b);
// x op y for a comparison op (Eq ... Ge), as genericBinary compares two numbers.
template <class T>
inline bool compareScalars(BinOp op, T x, T y) {
  switch (op) {
    case BinOp::Eq: return x == y;
    case BinOp::Ne: return x != y;
    case BinOp::Lt: return x < y;
    case BinOp::Le: return x <= y;
    case BinOp::Gt: return x > y;
    default: return x >= y;
  }
}
void concatInto(Value& dst, const Value& rhs);  // dst = dst + rhs as strings, in place when dst's string is unshared
int64_t iterLength(const Value& v);             // what `for x : v` walks
Value iterItem(const Value& v, int64_t i);

// The arithmetic rules (util/arith.h: one definition for the optimiser, both loops and the
// array kernels), under the short names the loops use.
using arith::divNonZero;
using arith::modNonZero;
inline constexpr auto& wrapAdd = arith::add;
inline constexpr auto& wrapSub = arith::sub;
inline constexpr auto& wrapMul = arith::mul;

// A counted int loop's last value (the range must not be empty). FOR_PREP stores it in the
// limit slot, and FOR_LOOP goes on while the variable is short of it (var < last for a
// positive step), so var + step never overflows, even for a range ending at the int limits,
// and the loop test is one comparison. Exact at the limits: unsigned arithmetic.
inline int64_t intLoopLast(int64_t first, int64_t limit, int64_t step, bool inclusive) {
  const uint64_t f = static_cast<uint64_t>(first), l = static_cast<uint64_t>(limit);
  const uint64_t open = inclusive ? 0 : 1;
  if (step > 0) {
    const uint64_t s = static_cast<uint64_t>(step), span = l - f - open;
    return static_cast<int64_t>(f + span / s * s);
  }
  const uint64_t s = uint64_t{0} - static_cast<uint64_t>(step), span = f - l - open;
  return static_cast<int64_t>(f - span / s * s);
}
// One step of it: false at the end; the variable's tag is set too (it may hold anything).
inline bool intLoopStep(Value* v) {
  const int64_t cur = v[0].asInt(), last = v[1].asInt(), step = v[2].asInt();
  if (step > 0 ? cur >= last : cur <= last) return false;
  v[0].setIntRaw(arith::add(cur, step));
  return true;
}

inline ArrayObject* typedArray(const Value& v, DType dt) {
  if (TG_LIKELY(v.isKind(ObjKind::Array))) {
    ArrayObject* a = v.as<ArrayObject>();
    if (TG_LIKELY(a->dtype == dt)) return a;
  }
  return nullptr;
}

// The slot of obj[k] when obj is a collection with 0 <= k < size or a dense table holding
// key k; nullptr otherwise (the general path decides, and raises the errors).
inline Value* fastElement(const Value& obj, int64_t k) {
  if (obj.isKind(ObjKind::Collection)) {
    std::vector<Value>& items = obj.as<CollectionObject>()->items;
    return static_cast<uint64_t>(k) < items.size() ? &items[static_cast<size_t>(k)] : nullptr;
  }
  if (obj.isKind(ObjKind::Table)) return obj.as<TableObject>()->denseSlot(k);
  return nullptr;
}

// Element k of an array as a value, and storing v there when v already has the element
// type (false: a conversion or a type error, for the full INDEX_SET).
inline Value arrayElement(const ArrayObject& a, int64_t k) {
  const auto i = static_cast<size_t>(k);
  return a.dtype == DType::Double ? Value::number(a.d[i])
         : a.dtype == DType::Int  ? Value::integer(a.i[i])
                                  : Value::boolean(a.b[i] != 0);
}
inline bool storeArrayElement(ArrayObject& a, int64_t k, const Value& v) {
  const auto i = static_cast<size_t>(k);
  if (a.dtype == DType::Double && v.isDouble()) a.d[i] = v.asDouble();
  else if (a.dtype == DType::Int && v.isInt()) a.i[i] = v.asInt();
  else if (a.dtype == DType::Bool && v.isBool()) a.b[i] = v.asBool() ? 1 : 0;
  else return false;
  return true;
}

// The flat element offset of obj[idx[0], ..., idx[n-1]] when obj is an array of rank n
// (1 or 2) and every index is an int within its axis; -1 otherwise (the caller then runs
// the full INDEX_GET / INDEX_SET, which raises the right error).
inline int64_t arrayFlatIndex(const Value& obj, const Value* idx, int n) {
  if (!obj.isKind(ObjKind::Array)) return -1;
  const ArrayObject& a = *obj.as<ArrayObject>();
  if (static_cast<int>(a.shape.size()) != n) return -1;
  if (n == 1) {
    if (!idx[0].isInt() || static_cast<uint64_t>(idx[0].asInt()) >= static_cast<uint64_t>(a.shape[0])) return -1;
    return idx[0].asInt();
  }
  if (n == 2) {
    if (!idx[0].isInt() || !idx[1].isInt()) return -1;
    const uint64_t r = static_cast<uint64_t>(idx[0].asInt()), c = static_cast<uint64_t>(idx[1].asInt());
    if (r >= static_cast<uint64_t>(a.shape[0]) || c >= static_cast<uint64_t>(a.shape[1])) return -1;
    return static_cast<int64_t>(r) * a.shape[1] + static_cast<int64_t>(c);
  }
  return -1;
}

// The end of an opcode that consumed the operands [from, sp): clears them (slots above
// sp never hold objects) and returns the new sp; popAndPush leaves its result in `from`.
// (Always inlined: out of line, the call cost more than the clearing of its one to three
// slots, 5 million times in the hole-detection listing.)
[[gnu::always_inline]] inline Value* popTo(Value* from, Value* sp) {
  for (Value* p = from; p < sp; ++p) p->clear();
  return from;
}
[[gnu::always_inline]] inline Value* popAndPush(Value* from, Value* sp, Value&& result) {
  popTo(from, sp);
  *from = std::move(result);
  return from + 1;
}

}  // namespace tg
