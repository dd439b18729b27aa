// The instruction loop: every opcode the fast path (vm/fast_path.cpp) does not own, and the
// full versions of the ones it hands back (see vm/interpreter_support.h for the split).
//
// Rule for every CASE: a named local with a destructor (Value, Ref, std::string, ...) must
// live in an inner scope that closes before NEXT, because GCC runs no destructors on the
// computed `goto *label` (the leak this would cause is tested in tests/unit/test_vm.cpp).
// Dispatch is a computed goto natively (one indirect jump per instruction, better branch
// prediction) and a plain switch under Emscripten, where it is faster.
#include <algorithm>
#include <cmath>
#include <cstring>

#include "runtime/array_ops.h"
#include "object/compare.h"
#include "object/errors.h"
#include "object/format.h"
#include "object/heap_account.h"
#include "vm/interpreter_support.h"
#include "vm/vm.h"

#if defined(__GNUC__) && !defined(__clang__) && !defined(__EMSCRIPTEN__)
#define TG_COMPUTED_GOTO 1
#else
#define TG_COMPUTED_GOTO 0
#endif

// The fast path is entered through a volatile pointer in the wasm build: Binaryen inlines
// a function with one call site at link time, and inlined into execute() it would lose
// what it is for.
#ifdef __EMSCRIPTEN__
#define TG_RUN_FAST_PATH(regs, depth) (this->*runFastPathEntry)(regs, depth)
#else
#define TG_RUN_FAST_PATH(regs, depth) runFastPath(regs, depth)
#endif

namespace tg {
namespace {

int64_t intDiv(int64_t a, int64_t b) {
  if (b == 0) throwError(errc::Value, "integer division by zero");
  return divNonZero(a, b);
}
int64_t intMod(int64_t a, int64_t b) {
  if (b == 0) throwError(errc::Value, "integer division by zero");
  return modNonZero(a, b);
}
int64_t intPow(int64_t a, int64_t b) {
  if (b < 0) throwError(errc::Value, "negative exponent " + std::to_string(b) + " in integer power (use a double base)");
  return arith::powNonNegative(a, b);
}

Value genericUnary(UnOp op, Value&& a) {
  if (a.isKind(ObjKind::Array)) return arrayUnary(op, a);
  if (op == UnOp::Neg) {
    if (a.isInt()) return Value::integer(wrapSub(0, a.asInt()));
    if (a.isDouble()) return Value::number(-a.asDouble());
    throwError(errc::Type, "unary '-' needs a number, got " + runtimeTypeName(a));
  }
  if (a.isBool()) return Value::boolean(!a.asBool());
  throwError(errc::Type, "'!' needs a bool, got " + runtimeTypeName(a));
}

// The field `name` of a special receiver of runtime type (FIELD_GET_DYN / FIELD_SET_DYN).
Value& dynamicField(const Value& obj, const std::string& name) {
  if (!obj.isKind(ObjKind::Special))
    throwError(errc::Type, "values of type " + runtimeTypeName(obj) + " have no field '" + name + "'");
  SpecialObject* so = obj.as<SpecialObject>();
  const auto& names = so->layout->fieldNames;
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throwError(errc::Type, "special '" + so->layout->name + "' has no field '" + name + "'");
  return so->fields[it - names.begin()];
}

int64_t indexArg(const Value& v) {
  if (!v.isInt()) throwError(errc::Type, "index must be int, got " + runtimeTypeName(v));
  return v.asInt();
}

int64_t arrayOffset(const ArrayObject& a, const Value* idx, int n) {
  int64_t buf[8];
  if (n > 8) throwError(errc::Bounds, "too many indices");
  for (int i = 0; i < n; ++i) buf[i] = indexArg(idx[i]);
  return a.offset(buf, n);
}

int64_t checkedIndex(int64_t i, size_t size, const char* what) {
  if (i < 0 || static_cast<size_t>(i) >= size)
    throwError(errc::Bounds, "index " + std::to_string(i) + " out of bounds for " + what + " of size " + std::to_string(size));
  return i;
}

Value indexGet(const Value& obj, const Value* idx, int n) {
  if (obj.isKind(ObjKind::Array)) {
    const ArrayObject& a = *obj.as<ArrayObject>();
    return a.get(arrayOffset(a, idx, n));
  }
  if (obj.isKind(ObjKind::Collection)) {
    const CollectionObject& c = *obj.as<CollectionObject>();
    if (n != 1) throwError(errc::Bounds, "a collection takes one index");
    return c.items[checkedIndex(indexArg(idx[0]), c.items.size(), "collection")];
  }
  if (obj.isKind(ObjKind::Table)) {
    if (n != 1) throwError(errc::Bounds, "a table takes one key");
    return obj.as<TableObject>()->at(idx[0]);
  }
  if (obj.isKind(ObjKind::String)) {
    if (n != 1) throwError(errc::Bounds, "a string takes one index");
    const std::string& s = stringOf(obj);
    return makeString(std::string(1, s[checkedIndex(indexArg(idx[0]), s.size(), "string")]));
  }
  if (obj.isNone()) throwError(errc::Type, "cannot index none");
  throwError(errc::Type, "values of type " + runtimeTypeName(obj) + " cannot be indexed");
}

void indexSet(const Value& obj, const Value* idx, int n, Value&& v) {
  if (obj.isKind(ObjKind::Array)) {
    ArrayObject& a = *obj.as<ArrayObject>();
    a.set(arrayOffset(a, idx, n), v);
    return;
  }
  if (obj.isKind(ObjKind::Collection)) {
    CollectionObject& c = *obj.as<CollectionObject>();
    if (n != 1) throwError(errc::Bounds, "a collection takes one index");
    c.items[checkedIndex(indexArg(idx[0]), c.items.size(), "collection")] = std::move(v);
    return;
  }
  if (obj.isKind(ObjKind::Table)) {
    if (n != 1) throwError(errc::Bounds, "a table takes one key");
    obj.as<TableObject>()->put(idx[0], std::move(v));
    return;
  }
  if (obj.isNone()) throwError(errc::Type, "cannot index none");
  throwError(errc::Type, "cannot assign into an element of " + runtimeTypeName(obj));
}

Value iterView(Value&& v) {
  if (v.isKind(ObjKind::Table)) {
    TableObject& t = *v.as<TableObject>();
    auto keys = makeCollection();
    keys->items.reserve(t.size());
    t.forEach([&](const Value& key, const Value&) { keys->items.push_back(key); });
    return keys.value();
  }
  if (v.isKind(ObjKind::Array) || v.isKind(ObjKind::Collection) || v.isKind(ObjKind::String)) return std::move(v);
  if (v.isKind(ObjKind::Native) && v.as<NativeObject>()->iterLength() >= 0) return std::move(v);
  if (v.isNone()) throwError(errc::Type, "cannot iterate over none");
  throwError(errc::Type, "cannot iterate over " + runtimeTypeName(v));
}

Value buildArrayDyn(Value* items, int n) {
  bool allBool = true, allInt = true, allNum = true;
  for (int i = 0; i < n; ++i) {
    if (!items[i].isBool()) allBool = false;
    if (!items[i].isInt()) allInt = false;
    if (!items[i].isNumber()) allNum = false;
  }
  if (n > 0 && !allBool && !allNum)
    throwError(errc::Type, "array elements must be numbers or bools, got " + runtimeTypeName(items[allNum ? 0 : [&] {
                             for (int i = 0; i < n; ++i)
                               if (!items[i].isNumber() && !items[i].isBool()) return i;
                             return 0;
                           }()]));
  DType dt = n > 0 && allBool ? DType::Bool : allInt && n > 0 ? DType::Int : DType::Double;
  auto a = makeArray(dt, {n});
  for (int i = 0; i < n; ++i) {
    if (dt == DType::Double) a->d[i] = items[i].toDouble();
    else if (dt == DType::Int) a->i[i] = items[i].asInt();
    else a->b[i] = items[i].asBool();
  }
  return a.value();
}

Value stackRows(Value* rows, int n) {
  int64_t len = -1;
  DType dt = DType::Bool;
  for (int r = 0; r < n; ++r) {
    if (!rows[r].isKind(ObjKind::Array) || rows[r].as<ArrayObject>()->rank() != 1)
      throwError(errc::Type, "matrix rows must be rank-1 arrays");
    const ArrayObject& a = *rows[r].as<ArrayObject>();
    if (len >= 0 && a.size() != len)
      throwError(errc::Value, "matrix rows have different lengths (" + std::to_string(len) + " and " + std::to_string(a.size()) + ")");
    len = a.size();
    if (a.dtype == DType::Double) dt = DType::Double;
    else if (a.dtype == DType::Int && dt == DType::Bool) dt = DType::Int;
  }
  auto m = makeArray(dt, {n, std::max<int64_t>(len, 0)});
  for (int r = 0; r < n; ++r) {
    const ArrayObject& a = *rows[r].as<ArrayObject>();
    for (int64_t k = 0; k < len; ++k) m->set(r * len + k, a.get(k));
  }
  return m.value();
}

// FIELD_GET/FIELD_SET's field number is an immediate of the bytecode: the instance decides.
template <class Sync>
void checkFieldIndex(const SpecialObject& so, int i, Sync sync) {
  if (TG_UNLIKELY(i < 0 || static_cast<size_t>(i) >= so.fields.size())) {
    sync();
    throwError(errc::Runtime, "invalid bytecode: special '" + so.layout->name + "' has no field #" +
                                  std::to_string(i) + " (it has " + std::to_string(so.fields.size()) + ")");
  }
}

// RESHAPE: the compiler passes a fresh array and int dims whose product is its size; the
// bytecode is checked here instead of trusted (kinds, signs, overflow of the product).
// The builders and checks of literals and declarations: cold opcodes, kept out of
// execute()'s body so its hot cases keep their registers.
Value buildArray(DType dt, Value* items, int n) {
  auto a = makeArray(dt, {n});
  for (int i = 0; i < n; ++i) a->set(i, items[i]);
  return a.value();
}

Value buildCollection(Value* items, int n) {
  auto c = makeCollection();
  c->items.reserve(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) c->items.push_back(std::move(items[i]));
  return c.value();
}

Value buildTable(Value* items, int n) {
  auto t = makeTable();
  for (int i = 0; i < n; ++i) t->put(items[2 * i], std::move(items[2 * i + 1]));
  return t.value();
}

// `array<double,{N,3}> a = ...;` with N a variable: the value must have exactly the shape.
void checkShape(const Value& value, const Value* dims, int n) {
  const ArrayObject* a = value.isKind(ObjKind::Array) ? value.as<ArrayObject>() : nullptr;
  bool same = a && a->rank() == n;
  for (int i = 0; same && i < n; ++i) same = dims[i].isInt() && a->shape[static_cast<size_t>(i)] == dims[i].asInt();
  if (same) return;
  std::string want = "[";
  for (int i = 0; i < n; ++i) want += (i ? "," : "") + (dims[i].isInt() ? std::to_string(dims[i].asInt()) : std::string("?"));
  throwError(errc::Value, "array of shape " + (a ? shapeString(a->shape) : runtimeTypeName(value)) +
                              " does not match the declared shape " + want + "]");
}

void reshapeInPlace(const Value& target, const Value* dims, int n) {
  if (!target.isKind(ObjKind::Array)) throwError(errc::Type, "cannot reshape " + runtimeTypeName(target));
  ArrayObject* a = target.as<ArrayObject>();
  std::vector<int64_t> shape;
  int64_t total = 1;
  bool overflow = false;
  for (int i = 0; i < n; ++i) {
    if (!dims[i].isInt() || dims[i].asInt() < 0)
      throwError(errc::Value, "reshape dimensions must be non-negative ints, got " + formatValue(dims[i]));
    shape.push_back(dims[i].asInt());
    overflow |= __builtin_mul_overflow(total, dims[i].asInt(), &total);
  }
  if (n == 0 || overflow || total != a->size())
    throwError(errc::Value, "cannot reshape " + std::to_string(a->size()) + " elements into " +
                                (overflow ? std::string("more than 2^63") : std::to_string(total)));
  a->shape = std::move(shape);
}

}  // namespace

// ---- shared with the fast path (declared in vm/interpreter_support.h)

// Binary operator on runtime-typed operands (strings, arrays, values from collections).
Value genericBinary(BinOp op, Value&& a, Value&& b) {
  if (a.isKind(ObjKind::Array) || b.isKind(ObjKind::Array)) {
    if (op == BinOp::Eq || op == BinOp::Ne) {
      if (!(a.isKind(ObjKind::Array) || a.isNumber() || a.isBool()) || !(b.isKind(ObjKind::Array) || b.isNumber() || b.isBool())) {
        bool eq = valuesEqual(a, b);
        return Value::boolean(op == BinOp::Eq ? eq : !eq);
      }
    }
    return arrayBinaryConsume(op, std::move(a), std::move(b));
  }
  if (a.isNumber() && b.isNumber()) {
    if (a.isInt() && b.isInt()) {
      int64_t x = a.asInt(), y = b.asInt();
      switch (op) {
        case BinOp::Add: return Value::integer(wrapAdd(x, y));
        case BinOp::Sub: return Value::integer(wrapSub(x, y));
        case BinOp::Mul: return Value::integer(wrapMul(x, y));
        case BinOp::Div: return Value::integer(intDiv(x, y));
        case BinOp::Mod: return Value::integer(intMod(x, y));
        case BinOp::Pow: return Value::integer(intPow(x, y));
        case BinOp::Eq: case BinOp::Ne: case BinOp::Lt: case BinOp::Le: case BinOp::Gt: case BinOp::Ge:
          return Value::boolean(compareScalars(op, x, y));
        default: break;
      }
    } else {
      double x = a.toDouble(), y = b.toDouble();
      switch (op) {
        case BinOp::Add: return Value::number(x + y);
        case BinOp::Sub: return Value::number(x - y);
        case BinOp::Mul: return Value::number(x * y);
        case BinOp::Div: return Value::number(x / y);
        case BinOp::Mod: return Value::number(arith::mod(x, y));
        case BinOp::Pow: return Value::number(arith::pow(x, y));
        case BinOp::Eq: case BinOp::Ne: case BinOp::Lt: case BinOp::Le: case BinOp::Gt: case BinOp::Ge:
          return Value::boolean(compareScalars(op, x, y));
        default: break;
      }
    }
  }
  if (a.isBool() && b.isBool()) {
    bool x = a.asBool(), y = b.asBool();
    switch (op) {
      case BinOp::And: return Value::boolean(x && y);
      case BinOp::Or: return Value::boolean(x || y);
      case BinOp::Eq: return Value::boolean(x == y);
      case BinOp::Ne: return Value::boolean(x != y);
      default: break;
    }
  }
  bool as = a.isKind(ObjKind::String), bs = b.isKind(ObjKind::String);
  if (op == BinOp::Add && (as || bs)) {
    std::string l = formatValue(a), r = formatValue(b);
    heap::checkAllocation(l.size() + r.size());
    return makeString(std::move(l) + r);
  }
  if (as && bs) {
    int c = stringOf(a).compare(stringOf(b));
    switch (op) {
      case BinOp::Eq: return Value::boolean(c == 0);
      case BinOp::Ne: return Value::boolean(c != 0);
      case BinOp::Lt: return Value::boolean(c < 0);
      case BinOp::Le: return Value::boolean(c <= 0);
      case BinOp::Gt: return Value::boolean(c > 0);
      case BinOp::Ge: return Value::boolean(c >= 0);
      default: break;
    }
  }
  if (op == BinOp::Eq || op == BinOp::Ne) {
    bool eq = valuesEqual(a, b);
    return Value::boolean(op == BinOp::Eq ? eq : !eq);
  }
  throwError(errc::Type, std::string("unsupported operand types for ") + binOpName(op) + ": " +
                             runtimeTypeName(a) + " and " + runtimeTypeName(b));
}

// dst = dst + rhs as strings (either side may be any value: its printed form). Strings are
// immutable, so dst's string is extended in place only when dst holds the only reference
// to it; that makes `s = s + x` loops linear instead of quadratic.
void concatInto(Value& dst, const Value& rhs) {
  auto appendText = [](std::string& out, const Value& v) {
    if (v.isKind(ObjKind::String)) {
      const std::string& r = stringOf(v);
      heap::checkAllocation(out.size() + r.size());  // a doubling string meets the limit here
      out += r;
    } else {
      out += formatValue(v);
    }
  };
  if (dst.isKind(ObjKind::String) && dst.as<StringObject>()->refs.load(std::memory_order_relaxed) == 1) {
    appendText(dst.as<StringObject>()->str, rhs);
    return;
  }
  std::string s = formatValue(dst);
  appendText(s, rhs);
  dst = makeString(std::move(s));
}

int64_t iterLength(const Value& v) {
  if (v.isKind(ObjKind::Array)) {
    const ArrayObject& a = *v.as<ArrayObject>();
    return a.rank() <= 1 ? a.size() : a.shape[0];
  }
  if (v.isKind(ObjKind::Collection)) return static_cast<int64_t>(v.as<CollectionObject>()->items.size());
  if (v.isKind(ObjKind::String)) return static_cast<int64_t>(stringOf(v).size());
  if (v.isKind(ObjKind::Native)) return v.as<NativeObject>()->iterLength();
  return 0;
}

Value iterItem(const Value& v, int64_t i) {
  // ITER_GET's index and view come from the bytecode: check both before reading
  const int64_t n = iterLength(v);
  if (!(v.isKind(ObjKind::Array) || v.isKind(ObjKind::Collection) || v.isKind(ObjKind::String) ||
        v.isKind(ObjKind::Native)))
    throwError(errc::Type, "cannot iterate over " + runtimeTypeName(v));
  if (i < 0 || i >= n)
    throwError(errc::Bounds, "iteration index " + std::to_string(i) + " out of range for length " + std::to_string(n));
  if (v.isKind(ObjKind::Array)) {
    const ArrayObject& a = *v.as<ArrayObject>();
    if (a.rank() <= 1) return a.get(i);
    std::vector<int64_t> sub(a.shape.begin() + 1, a.shape.end());
    auto row = makeArray(a.dtype, sub);
    int64_t per = row->size();
    switch (a.dtype) {
      case DType::Double: std::memcpy(row->d.data(), a.d.data() + i * per, per * sizeof(double)); break;
      case DType::Int: std::memcpy(row->i.data(), a.i.data() + i * per, per * sizeof(int64_t)); break;
      case DType::Bool: std::memcpy(row->b.data(), a.b.data() + i * per, per); break;
    }
    return row.value();
  }
  if (v.isKind(ObjKind::Collection)) return v.as<CollectionObject>()->items[i];
  if (v.isKind(ObjKind::String)) return makeString(std::string(1, stringOf(v)[i]));
  return v.as<NativeObject>()->iterItem(i);
}

TG_LOOP_ALIGN bool VM::execute(size_t entryDepth, int64_t* budget) {
#if TG_COMPUTED_GOTO
  static void* const kLabels[] = {
#define TG_LABEL(name, operands, pops, perCount, pushes, doc) &&L_##name,
      TG_OPCODES(TG_LABEL)
#undef TG_LABEL
  };
#define DISPATCH() goto* kLabels[*ip++]
#define CASE(name) L_##name:
#define NEXT DISPATCH()
#else
#define CASE(name) case Op::name:
#define NEXT break
#endif

  Value* sp = sp_;
  Frame* f = nullptr;
  const int32_t* ip = nullptr;
  const int32_t* code = nullptr;
  Value* base = nullptr;
  int tick = 4096;
  Value retVal;
#ifdef __EMSCRIPTEN__
  static bool (VM::*volatile runFastPathEntry)(FastRegs&, size_t) = &VM::runFastPath;
#endif
  bool inFast = false;   // runFastPath is running (a native it called may throw)
  bool runFull = false;  // the fast path handed back the opcode at ip: run its full version here

#define LOAD_FRAME()     \
  do {                   \
    f = &frames_.back(); \
    ip = f->ip;          \
    code = f->code;      \
    base = f->base;      \
  } while (0)

// The opcodes the fast path owns start with this: dispatched normally, they go to the fast
// path; handed back by it, they run here in full.
#define FAST_FIRST()             \
  do {                           \
    if (!runFull) goto enter_fast; \
    runFull = false;             \
  } while (0)

#define SAVE_IP() (f->ip = ip)
#define SYNC() (sp_ = sp, f->ip = ip)

  // Polls the interrupt flag and the slice budget at back-edges and calls. An interrupt
  // is reported at errIp (a back-edge: the jump, not the loop head it has jumped to,
  // whose previous instruction may be the statement before the loop); it cannot be
  // caught, so nothing resumes from there.
#define TICK_AT(errIp)                                                                  \
  do {                                                                                  \
    if (TG_UNLIKELY(--tick <= 0)) {                                                     \
      tick = 4096;                                                                      \
      if (opts_.interrupt && opts_.interrupt->load(std::memory_order_relaxed)) {        \
        ip = (errIp), SYNC();                                                           \
        throwError(errc::Interrupt, "interrupted");                                     \
      }                                                                                 \
      if (opts_.maxTicks > 0 && (ticksUsed_ += 4096) > opts_.maxTicks) {                \
        ip = (errIp), SYNC();                                                           \
        throwError(errc::Interrupt, "tick limit reached");                              \
      }                                                                                 \
      if (budget && (*budget -= 4096) <= 0) {                                           \
        SYNC();                                                                         \
        return false;                                                                   \
      }                                                                                 \
    }                                                                                   \
  } while (0)
#define TICK() TICK_AT(ip)

  const Program& P = prog_->program;
  std::vector<Value>& G = *globals_;

  // A native called by the fast path threw: it synced sp_ and the frame's ip first. (A
  // macro: a lambda capturing sp would take its address and keep it out of a register.)
#define PICK_UP_FROM_FAST_PATH() \
  do {                           \
    inFast = false;              \
    runFull = false;             \
    sp = sp_;                    \
    f = &frames_.back();         \
    ip = f->ip;                  \
  } while (0)

  // The frame's handler (if any) takes error e: the loop goes on there; otherwise `rethrow`.
  // (handleError takes a copy of sp: taking `sp`'s address would keep it out of a register.)
#define HANDLE_OR(e, rethrow)                                \
  do {                                                       \
    if (inFast) PICK_UP_FROM_FAST_PATH();                    \
    if (f) f->ip = ip;                                       \
    Value* top = sp;                                         \
    const bool handled = handleError(e, entryDepth, top);    \
    sp = top;                                                \
    if (!handled) rethrow;                                   \
  } while (0)

  for (;;) {
    try {
      if (frames_.size() <= entryDepth) {
        sp_ = sp;
        return true;
      }
      LOAD_FRAME();
#if TG_COMPUTED_GOTO
      DISPATCH();
#else
      for (;;) {
        switch (static_cast<Op>(*ip++)) {
#endif

      CASE(PUSH_DEFAULT) { *sp++ = defaultValue(prog_->types[*ip++]); NEXT; }
      CASE(STORE_GLOBAL) {
        FAST_FIRST();
        int g = *ip++;
        if (TG_UNLIKELY(inParallelIteration())) {
          SYNC();
          throwError(errc::Runtime, "cannot assign the global '" + P.globals[g].name + "' inside a parallel iteration");
        }
        G[g] = std::move(*--sp);
        NEXT;
      }
      CASE(ADD_TO_GLOBAL_I) CASE(ADD_TO_GLOBAL_D) {
        // the fast path's uncommon cases: inside a parallel iteration, or a global that
        // does not hold the static type's value (then the generic + decides)
        FAST_FIRST();
        int g = *ip++;
        SYNC();
        if (TG_UNLIKELY(inParallelIteration()))
          throwError(errc::Runtime, "cannot assign the global '" + P.globals[g].name + "' inside a parallel iteration");
        Value rhs = std::move(*--sp);
        G[g] = genericBinary(BinOp::Add, Value(G[g]), std::move(rhs));
        NEXT;
      }
      CASE(IMPORT_MODULE) {
        int m = *ip++;
        ip++;
        if (!prog_->registry->hasModule(P.strings[m])) {
          SYNC();
          throwError(errc::Runtime, "module '" + P.strings[m] + "' is not available in this runtime");
        }
        NEXT;
      }

      // ---- typed arithmetic (the fast path hands DIV_I/MOD_I/MOD_LK_I back for a zero divisor)
      CASE(DIV_I) { FAST_FIRST(); SYNC(); sp[-2].setIntRaw(intDiv(sp[-2].asInt(), sp[-1].asInt())); --sp; NEXT; }
      CASE(MOD_I) { FAST_FIRST(); SYNC(); sp[-2].setIntRaw(intMod(sp[-2].asInt(), sp[-1].asInt())); --sp; NEXT; }
      CASE(POW_I) { SYNC(); sp[-2].setIntRaw(intPow(sp[-2].asInt(), sp[-1].asInt())); --sp; NEXT; }
      CASE(MOD_LK_I) { FAST_FIRST(); sp->setIntRaw(intMod(base[ip[0]].asInt(), ip[1])); ++sp; ip += 2; NEXT; }
      // the fast path handed these back: not a rank-1 array of the type, or out of bounds
      CASE(ALOAD_LL_D) CASE(ALOAD_LL_I) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          SYNC();
          Value idx = base[ip[1]];
          Value r = indexGet(base[ip[0]], &idx, 1);
          ip += 2;
          *sp++ = std::move(r);
        }
        NEXT;
      }
      CASE(ASTORE_LL_D) CASE(ASTORE_LL_I) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          SYNC();
          Value idx = base[ip[1]];
          indexSet(base[ip[0]], &idx, 1, std::move(sp[-1]));
          *--sp = Value();
          ip += 2;
        }
        NEXT;
      }

      // ---- generic
      CASE(UNARY) {
        {  // scoped: locals must be destroyed before the dispatch jump
          UnOp op = static_cast<UnOp>(*ip++);
          SYNC();
          Value a = std::move(sp[-1]);
          sp[-1] = genericUnary(op, std::move(a));
        }
        NEXT;
      }
      CASE(TRUTH) {
        FAST_FIRST();
        if (!sp[-1].isBool()) {
          SYNC();
          throwError(errc::Type, "condition must be bool, got " + runtimeTypeName(sp[-1]));
        }
        NEXT;
      }

      // ---- control flow
      CASE(JUMP) {
        FAST_FIRST();
        const int32_t* target = code + *ip;
        const int32_t* jumpEnd = ip + 1;
        bool back = target < ip;
        ip = target;
        if (back) TICK_AT(jumpEnd);
        NEXT;
      }
// Counted loops (slots: var, limit, step; double loops also start, k). The int step stops
// when var + step overflows (that value is past any limit), so a range ending at the int
// limits terminates; a double loop's var is start + k*step, not a running sum, so
// `from 0 to 1 by 0.1` does not gain an iteration from accumulated rounding.
#define FOR_PREP_BODY(T, LT, GT)                                                        \
  {                                                                                     \
    FAST_FIRST();                                                                       \
    Value* v = base + ip[0];                                                            \
    auto step = v[2].as##T();                                                           \
    if (TG_UNLIKELY(step == 0)) {                                                       \
      SYNC();                                                                           \
      throwError(errc::Value, "for step must not be zero");                            \
    }                                                                                   \
    FOR_PREP_EXTRA_##T                                                                  \
    bool run = step > 0 ? (v[0].as##T() LT v[1].as##T()) : (v[0].as##T() GT v[1].as##T()); \
    FOR_PREP_LAST_##T                                                                   \
    ip = run ? ip + 2 : code + ip[1];                                                   \
    NEXT;                                                                               \
  }
#define FOR_PREP_EXTRA_Int
#define FOR_PREP_LAST_Double
// int loops: the limit slot holds the last value from here on (intLoopLast)
#define FOR_PREP_LAST_Int \
  if (run) v[1].setIntRaw(intLoopLast(v[0].asInt(), v[1].asInt(), step, FOR_INCLUSIVE));
#define FOR_PREP_EXTRA_Double                                                           \
  v[3] = Value::number(v[0].asDouble());                                                \
  v[4] = Value::number(0.0);
#define FOR_LOOP_BODY(T, REF, LT, GT)                                                   \
  {                                                                                     \
    FAST_FIRST();                                                                       \
    Value* v = base + ip[0];                                                            \
    auto step = v[2].as##T();                                                           \
    FOR_STEP_##T                                                                        \
    if (run) {                                                                          \
      const int32_t* loopEnd = ip + 2;                                                  \
      ip = code + ip[1];                                                                \
      TICK_AT(loopEnd);                                                                 \
    } else {                                                                            \
      ip += 2;                                                                          \
    }                                                                                   \
    NEXT;                                                                               \
  }
#define FOR_STEP_Int                                                                    \
  (void)step;                                                                           \
  const bool run = intLoopStep(v);
#define FOR_STEP_Double                                                                 \
  v[4].setDoubleRaw(v[4].asDouble() + 1.0);                                             \
  v[0].setDoubleRaw(v[3].asDouble() + v[4].asDouble() * step);                          \
  bool run = step > 0 ? (v[0].asDouble() FOR_LT v[1].asDouble()) : (v[0].asDouble() FOR_GT v[1].asDouble());
#define FOR_INCLUSIVE false
      CASE(FOR_PREP) FOR_PREP_BODY(Int, <, >)
#define FOR_LT <
#define FOR_GT >
      CASE(FOR_LOOP) FOR_LOOP_BODY(Int, intRef, <, >)
      CASE(FOR_PREP_D) FOR_PREP_BODY(Double, <, >)
      CASE(FOR_LOOP_D) FOR_LOOP_BODY(Double, doubleRef, <, >)
#undef FOR_LT
#undef FOR_GT
#define FOR_LT <=
#define FOR_GT >=
#undef FOR_INCLUSIVE
#define FOR_INCLUSIVE true
      CASE(FOR_PREP_INCL) FOR_PREP_BODY(Int, <=, >=)
      CASE(FOR_LOOP_INCL) FOR_LOOP_BODY(Int, intRef, <=, >=)
      CASE(FOR_PREP_INCL_D) FOR_PREP_BODY(Double, <=, >=)
      CASE(FOR_LOOP_INCL_D) FOR_LOOP_BODY(Double, doubleRef, <=, >=)
#undef FOR_LT
#undef FOR_GT
#undef FOR_STEP_Int
#undef FOR_STEP_Double
#undef FOR_PREP_EXTRA_Int
#undef FOR_PREP_EXTRA_Double
#undef FOR_PREP_LAST_Int
#undef FOR_PREP_LAST_Double
#undef FOR_INCLUSIVE
#undef FOR_PREP_BODY
#undef FOR_LOOP_BODY
      CASE(ITER_PREP) {
        {  // scoped: locals must be destroyed before the dispatch jump
          SYNC();
          Value v = std::move(sp[-1]);
          sp[-1] = iterView(std::move(v));
        }
        NEXT;
      }
      CASE(PARFOR) {
        int fn = ip[0], ncap = ip[1];
        bool inclusive = ip[2] != 0;
        ip += 3;
        Value* args = sp - ncap - 3;
        SYNC();
        runParfor(fn, args[0].asInt(), args[1].asInt(), inclusive, args[2].asInt(), args + 3, ncap);
        sp = popTo(args, sp);
        NEXT;
      }

      // ---- calls
      CASE(CALL) {
        FAST_FIRST();
        int fn = ip[0], n = ip[1];
        ip += 2;
        const FunctionProto& fp = P.functions[fn];
        Value* nb = sp - n;
        if (TG_UNLIKELY(fp.cached)) {
          bool hitCache = false;
          {  // scoped: `key` must be destroyed before any dispatch jump
            std::string key = cacheKeyOf(nb, n);
            auto& cache = caches_[fn];
            auto hit = cache.find(key);
            if (hit != cache.end()) {
              sp = popAndPush(nb, sp, Value(hit->second));
              hitCache = true;
            } else {
              SYNC();
              pushFrame(fn, nb, n);
              frames_.back().cacheKey = new std::string(std::move(key));
            }
          }
          if (hitCache) NEXT;
        } else {
          SAVE_IP();
          if (TG_UNLIKELY(!frameFits(fp, nb))) {
            sp_ = sp;
            stackOverflow();
          }
          frames_.push_back(Frame{&fp, fp.code.data(), fp.code.data(), nb, fn, nullptr});
        }
        f = &frames_.back();
        ip = f->ip;
        code = f->code;
        base = nb;
        sp = nb + fp.numLocals;
        TICK();
        NEXT;
      }
      CASE(CALL_METHOD) {
        {  // scoped: locals must be destroyed before the dispatch jump
          int name = ip[0], n = ip[1];
          ip += 2;
          Value* args = sp - n - 1;
          SYNC();
          Value r = callMethodDynamic(P.strings[name], args, n + 1);
          sp = popAndPush(args, sp, std::move(r));
        }
        NEXT;
      }
      CASE(CALL_BY_NAME) {
        {  // scoped: locals must be destroyed before the dispatch jump
          int name = ip[0], n = ip[1];
          ip += 2;
          Value* args = sp - n;
          SYNC();
          Value r = callByName(P.strings[name], args, n);
          sp = popAndPush(args, sp, std::move(r));
        }
        NEXT;
      }
      CASE(RETURN) {
        FAST_FIRST();
        retVal = std::move(sp[-1]);
        --sp;
        goto do_return;
      }
      CASE(RETURN_NONE) {
        FAST_FIRST();
        retVal = Value();
        goto do_return;
      }
      CASE(MISSING_RETURN) {
        SYNC();
        throwError(errc::Runtime, "function '" + f->proto->name + "' ended without returning a value");
      }

      // ---- objects
      CASE(NEW_SPECIAL) {
        {  // scoped: locals must be destroyed before the dispatch jump
          int s = *ip++;
          auto obj = make<SpecialObject>(prog_->layouts[s]);
          const std::vector<Type>& ft = prog_->specialFieldTypes[s];
          for (size_t i = 0; i < ft.size(); ++i) obj->fields[i] = defaultValue(ft[i]);
          *sp++ = obj.value();
        }
        NEXT;
      }
      CASE(FIELD_GET) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          int i = *ip++;
          if (TG_UNLIKELY(!sp[-1].isKind(ObjKind::Special))) {
            SYNC();
            throwError(errc::Type, "cannot read a field of " + runtimeTypeName(sp[-1]));
          }
          checkFieldIndex(*sp[-1].as<SpecialObject>(), i, [&] { SYNC(); });
          Value v = sp[-1].as<SpecialObject>()->fields[i];
          sp[-1] = std::move(v);
        }
        NEXT;
      }
      CASE(FIELD_SET) {
        FAST_FIRST();
        int i = *ip++;
        if (TG_UNLIKELY(!sp[-2].isKind(ObjKind::Special))) {
          SYNC();
          throwError(errc::Type, "cannot set a field of " + runtimeTypeName(sp[-2]));
        }
        checkFieldIndex(*sp[-2].as<SpecialObject>(), i, [&] { SYNC(); });
        sp[-2].as<SpecialObject>()->fields[i] = std::move(sp[-1]);
        sp[-2] = Value();
        sp -= 2;
        NEXT;
      }
      CASE(FIELD_GET_DYN) {
        {  // scoped: locals must be destroyed before the dispatch jump
          const std::string& name = P.strings[*ip++];
          SYNC();
          Value v = dynamicField(sp[-1], name);
          sp[-1] = std::move(v);
        }
        NEXT;
      }
      CASE(FIELD_SET_DYN) {
        {  // scoped: locals must be destroyed before the dispatch jump
          const std::string& name = P.strings[*ip++];
          SYNC();
          dynamicField(sp[-2], name) = std::move(sp[-1]);
          sp[-2] = Value();
          sp -= 2;
        }
        NEXT;
      }
      CASE(BUILD_ARRAY) {
        {  // scoped: locals must be destroyed before the dispatch jump
          DType dt = static_cast<DType>(ip[0]);
          int n = ip[1];
          ip += 2;
          Value* items = sp - n;
          SYNC();
          Value a = buildArray(dt, items, n);
          sp = popAndPush(items, sp, std::move(a));
        }
        NEXT;
      }
// An opcode with a count operand n that replaces its WIDTH * n operands by BUILD(items, n).
#define REPLACE_OPERANDS(WIDTH, BUILD)                 \
  {                                                    \
    {                                                  \
      const int n = *ip++;                             \
      Value* items = sp - (WIDTH) * n;                 \
      SYNC();                                          \
      Value built = BUILD(items, n);                   \
      sp = popAndPush(items, sp, std::move(built));    \
    }                                                  \
    NEXT;                                              \
  }
      CASE(BUILD_ARRAY_DYN) REPLACE_OPERANDS(1, buildArrayDyn)
      CASE(BUILD_VECTOR) REPLACE_OPERANDS(1, buildCollection)
      CASE(BUILD_TABLE) REPLACE_OPERANDS(2, buildTable)
      CASE(CHECK_SHAPE) {
        {  // scoped: locals must be destroyed before the dispatch jump
          const int n = *ip++;
          Value* dims = sp - n;
          SYNC();
          checkShape(dims[-1], dims, n);
          sp = popTo(dims, sp);  // a hostile program's extents may be objects: release them
        }
        NEXT;
      }
      CASE(RESHAPE) {
        {  // scoped: locals must be destroyed before the dispatch jump
          int n = *ip++;
          Value* dims = sp - n;
          SYNC();
          reshapeInPlace(dims[-1], dims, n);
          sp = popTo(dims, sp);
        }
        NEXT;
      }
      CASE(STACK_ROWS) REPLACE_OPERANDS(1, stackRows)
#undef REPLACE_OPERANDS
      CASE(INDEX_GET) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          int n = *ip++;
          Value* obj = sp - n - 1;
          SYNC();
          Value r = indexGet(*obj, obj + 1, n);
          sp = popAndPush(obj, sp, std::move(r));
        }
        NEXT;
      }
      CASE(INDEX_SET) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          int n = *ip++;
          Value* obj = sp - n - 2;
          SYNC();
          indexSet(*obj, obj + 1, n, std::move(sp[-1]));
          sp = popTo(obj, sp);
        }
        NEXT;
      }
      // the fast path handed these back: not a collection or dense table, a key out of
      // range, or a table that is not dense
      CASE(INDEX_GET_L) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          SYNC();
          Value r = indexGet(base[*ip++], sp - 1, 1);
          sp[-1] = std::move(r);
        }
        NEXT;
      }
      CASE(INDEX_SET_L) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          SYNC();
          indexSet(base[*ip++], sp - 2, 1, std::move(sp[-1]));
          sp = popTo(sp - 2, sp);
        }
        NEXT;
      }
      CASE(INDEX_GET_LN) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          const int slot = *ip++, n = *ip++;
          SYNC();
          Value r = indexGet(base[slot], sp - n, n);
          sp = popAndPush(sp - n, sp, std::move(r));
        }
        NEXT;
      }
      CASE(INDEX_SET_LN) {
        FAST_FIRST();
        {  // scoped: locals must be destroyed before the dispatch jump
          const int slot = *ip++, n = *ip++;
          SYNC();
          indexSet(base[slot], sp - n - 1, n, std::move(sp[-1]));
          sp = popTo(sp - n - 1, sp);
        }
        NEXT;
      }
#define ALOAD(name, DT, buf, setter)                                                     \
  CASE(name) {                                                                           \
    FAST_FIRST();                                                                        \
    int n = *ip++;                                                                       \
    Value* obj = sp - n - 1;                                                             \
    const ArrayObject* a = typedArray(*obj, DT);                                         \
    if (TG_LIKELY(a && n == 1 && a->rank() == 1 && obj[1].isInt() &&                     \
                  static_cast<uint64_t>(obj[1].asInt()) < static_cast<uint64_t>(a->shape[0]))) { \
      auto v = a->buf[obj[1].asInt()];                                                   \
      *obj = Value();                                                                    \
      obj->setter(v);                                                                    \
      sp = obj + 1;                                                                      \
      NEXT;                                                                              \
    }                                                                                    \
    if (TG_LIKELY(a && n == 2 && a->rank() == 2 && obj[1].isInt() && obj[2].isInt() &&   \
                  static_cast<uint64_t>(obj[1].asInt()) < static_cast<uint64_t>(a->shape[0]) && \
                  static_cast<uint64_t>(obj[2].asInt()) < static_cast<uint64_t>(a->shape[1]))) { \
      auto v = a->buf[obj[1].asInt() * a->shape[1] + obj[2].asInt()];                    \
      *obj = Value();                                                                    \
      obj->setter(v);                                                                    \
      sp = obj + 1;                                                                      \
      NEXT;                                                                              \
    }                                                                                    \
    SYNC();                                                                              \
    {                                                                                    \
      Value r = indexGet(*obj, obj + 1, n);                                              \
      sp = popAndPush(obj, sp, std::move(r));                                            \
    }                                                                                    \
    NEXT;                                                                                \
  }
      ALOAD(ALOAD_D, DType::Double, d, setDoubleRaw)
      ALOAD(ALOAD_I, DType::Int, i, setIntRaw)
      ALOAD(ALOAD_B, DType::Bool, b, setBoolRaw)
#undef ALOAD
#define ASTORE(name, DT, buf, CHECK, GET)                                                \
  CASE(name) {                                                                           \
    FAST_FIRST();                                                                        \
    int n = *ip++;                                                                       \
    Value* obj = sp - n - 2;                                                             \
    ArrayObject* a = typedArray(*obj, DT);                                               \
    if (TG_LIKELY(a && n == 1 && a->rank() == 1 && obj[1].isInt() && sp[-1].CHECK() &&   \
                  static_cast<uint64_t>(obj[1].asInt()) < static_cast<uint64_t>(a->shape[0]))) { \
      a->buf[obj[1].asInt()] = sp[-1].GET();                                             \
      *obj = Value();                                                                    \
      sp = obj;                                                                          \
      NEXT;                                                                              \
    }                                                                                    \
    if (TG_LIKELY(a && n == 2 && a->rank() == 2 && obj[1].isInt() && obj[2].isInt() && sp[-1].CHECK() && \
                  static_cast<uint64_t>(obj[1].asInt()) < static_cast<uint64_t>(a->shape[0]) && \
                  static_cast<uint64_t>(obj[2].asInt()) < static_cast<uint64_t>(a->shape[1]))) { \
      a->buf[obj[1].asInt() * a->shape[1] + obj[2].asInt()] = sp[-1].GET();              \
      *obj = Value();                                                                    \
      sp = obj;                                                                          \
      NEXT;                                                                              \
    }                                                                                    \
    SYNC();                                                                              \
    indexSet(*obj, obj + 1, n, std::move(sp[-1]));                                       \
    sp = popTo(obj, sp);                                                                 \
    NEXT;                                                                                \
  }
      ASTORE(ASTORE_D, DType::Double, d, isDouble, asDouble)
      ASTORE(ASTORE_I, DType::Int, i, isInt, asInt)
      ASTORE(ASTORE_B, DType::Bool, b, isBool, asBool)
#undef ASTORE

      // ---- errors
      CASE(TRY) {
        handlers_.push_back(Handler{frames_.size() - 1, sp, code + *ip++});
        NEXT;
      }
      CASE(END_TRY) {
        // the verifier proves a TRY of this frame is open; cheap to make sure
        if (TG_UNLIKELY(handlers_.empty() || handlers_.back().frame != frames_.size() - 1)) {
          SYNC();
          throwError(errc::Runtime, "invalid bytecode: END_TRY without a TRY in this function");
        }
        handlers_.pop_back();
        NEXT;
      }
      CASE(THROW) {
        const std::string& cat = P.strings[*ip++];
        SYNC();
        std::string msg = sp[-1].isKind(ObjKind::String) ? stringOf(sp[-1]) : formatValue(sp[-1]);
        *--sp = Value();
        sp_ = sp;
        throw ThrownError(make<ErrorObject>(cat, std::move(msg)));
      }
      CASE(RETHROW) {
        SYNC();
        Value e = std::move(*--sp);
        sp_ = sp;
        if (!e.isKind(ObjKind::Error)) throwError(errc::Type, "throw needs an error value, got " + runtimeTypeName(e));
        throw ThrownError(Ref<ErrorObject>(e.as<ErrorObject>()));
      }
      CASE(ERROR_MATCH) {
        const std::string& cat = P.strings[*ip++];
        bool m = sp[-1].isKind(ObjKind::Error) && sp[-1].as<ErrorObject>()->category == cat;
        sp->setBoolRaw(m);
        ++sp;
        NEXT;
      }

      // ---- output
      CASE(PRINT) {
        {  // scoped: locals must be destroyed before the dispatch jump
          int n = *ip++;
          Value* items = sp - n;
          SYNC();
          std::string line;
          for (int i = 0; i < n; ++i) {
            if (i) line += ' ';
            line += formatValue(items[i]);
          }
          line += '\n';
          sp = popTo(items, sp);
          write(line);
        }
        NEXT;
      }

      do_return: {
        for (Value* p = base; p < sp; ++p) *p = Value();
        if (TG_UNLIKELY(f->cacheKey != nullptr)) {
          caches_[f->function][*f->cacheKey] = retVal;
          delete f->cacheKey;
        }
        while (!handlers_.empty() && handlers_.back().frame >= frames_.size() - 1) handlers_.pop_back();
        frames_.pop_back();
        *base = std::move(retVal);
        sp = base + 1;
        if (frames_.size() <= entryDepth) {
          sp_ = sp;
          return true;
        }
        f = &frames_.back();
        ip = f->ip;
        code = f->code;
        base = f->base;
        NEXT;
      }
      // ---- the fast path (vm/fast_path.cpp)
#define TG_ENTER_FAST(name) CASE(name)
      TG_FAST_ONLY_OPS(TG_ENTER_FAST)
#undef TG_ENTER_FAST
      enter_fast: {
        FastRegs r{ip - 1, sp, base, code, tick};
        inFast = true;
        runFull = TG_RUN_FAST_PATH(r, entryDepth);
        inFast = false;
        ip = r.ip;
        sp = r.sp;
        base = r.base;
        code = r.code;
        tick = r.tick;
        f = &frames_.back();
        NEXT;
      }
      CASE(COUNT_) {
        SYNC();
        throwError(errc::Runtime, "invalid opcode");
      }

#if !TG_COMPUTED_GOTO
          default:
            SYNC();
            throwError(errc::Runtime, "invalid opcode");
        }
      }
#endif
    } catch (ThrownError& e) {
      HANDLE_OR(e, throw);
    } catch (std::bad_alloc&) {
      ThrownError e(make<ErrorObject>(errc::Runtime, "out of memory"));
      HANDLE_OR(e, throw e);
    } catch (std::length_error&) {
      ThrownError e(make<ErrorObject>(errc::Runtime, "out of memory (allocation too large)"));
      HANDLE_OR(e, throw e);
    }
  }
#undef HANDLE_OR
#undef TICK
#undef TICK_AT
#undef PICK_UP_FROM_FAST_PATH
#undef CASE
#undef NEXT
#undef DISPATCH
}

}  // namespace tg
