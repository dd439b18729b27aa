// The fast path (see vm/interpreter_support.h): the opcodes of hot loops, in their common
// case, in a loop small enough for a wasm engine to keep its registers in registers.
// `HAND_BACK()` returns to execute() with the current opcode unrun, for its full version;
// an opcode that is not ours returns to execute() too. Natives are called from here, so
// before a call that may throw or re-enter the VM, sp_ and the frame's ip are synced, as
// execute()'s SYNC() does; execute() picks them up if the call throws.
#include <cmath>
#include <cstring>

#include "vm/interpreter_support.h"
#include "vm/vm.h"

namespace tg {

TG_LOOP_ALIGN bool VM::runFastPath(FastRegs& r, size_t entryDepth) {
  const int32_t* ip = r.ip;
  Value* sp = r.sp;
  Value* base = r.base;
  const int32_t* code = r.code;
  int tick = r.tick;
  const Value* K = prog_->constValues.data();
  const int32_t* at = ip;  // the opcode being run, to hand back unrun
  bool handedBack = false;

#define HAND_BACK() goto hand_back
// Before a call that may throw or re-enter the VM (execute()'s SYNC).
#define SYNC_FOR_CALL() (sp_ = sp, frames_.back().ip = ip)
// A loop's back-edge or a call: execute() polls the interrupt flag and the slice budget
// when the count runs out, so the last one is handed back.
#define COUNT_TICK()          \
  do {                        \
    if (tick <= 1) HAND_BACK(); \
    --tick;                   \
  } while (0)

  for (;;) {
    at = ip;
    switch (static_cast<Op>(*ip++)) {
      case Op::NOP: break;
      case Op::PUSH_NONE: sp->setNoneRaw(); ++sp; break;  // slots above sp hold no object
      case Op::PUSH_TRUE: sp->setBoolRaw(true); ++sp; break;
      case Op::PUSH_FALSE: sp->setBoolRaw(false); ++sp; break;
      case Op::PUSH_INT: sp->setIntRaw(*ip++); ++sp; break;
      case Op::PUSH_CONST: sp->copyIntoEmpty(K[*ip++]); ++sp; break;
      case Op::POP: *--sp = Value(); break;
      case Op::DUP: sp->copyIntoEmpty(sp[-1]); ++sp; break;
      case Op::LOAD_LOCAL: sp->copyIntoEmpty(base[*ip++]); ++sp; break;
      case Op::STORE_LOCAL: base[*ip++] = std::move(*--sp); break;
      case Op::LOAD_GLOBAL: sp->copyIntoEmpty((*globals_)[*ip++]); ++sp; break;
      case Op::STORE_GLOBAL:  // top-level code shared with functions; workers may not assign
        if (TG_UNLIKELY(inParallelIteration())) HAND_BACK();
        (*globals_)[*ip++] = std::move(*--sp);
        break;
      case Op::ADD_TO_GLOBAL_I: {
        Value& g = (*globals_)[*ip];
        if (TG_UNLIKELY(inParallelIteration() || !g.isInt())) HAND_BACK();
        --sp;
        g.intRef() = wrapAdd(g.asInt(), sp->asInt());
        ++ip;
        break;
      }
      case Op::ADD_TO_GLOBAL_D: {
        Value& g = (*globals_)[*ip];
        if (TG_UNLIKELY(inParallelIteration() || !g.isDouble())) HAND_BACK();
        --sp;
        g.doubleRef() = g.asDouble() + sp->asDouble();
        ++ip;
        break;
      }

      // ---- typed int and double
      case Op::ADD_I: sp[-2].setIntRaw(wrapAdd(sp[-2].asInt(), sp[-1].asInt())); --sp; break;
      case Op::SUB_I: sp[-2].setIntRaw(wrapSub(sp[-2].asInt(), sp[-1].asInt())); --sp; break;
      case Op::MUL_I: sp[-2].setIntRaw(wrapMul(sp[-2].asInt(), sp[-1].asInt())); --sp; break;
      case Op::DIV_I:
        if (sp[-1].asInt() == 0) HAND_BACK();
        sp[-2].setIntRaw(divNonZero(sp[-2].asInt(), sp[-1].asInt()));
        --sp;
        break;
      case Op::MOD_I:
        if (sp[-1].asInt() == 0) HAND_BACK();
        sp[-2].setIntRaw(modNonZero(sp[-2].asInt(), sp[-1].asInt()));
        --sp;
        break;
      case Op::NEG_I: sp[-1].setIntRaw(wrapSub(0, sp[-1].asInt())); break;
      case Op::ADD_D: sp[-2].setDoubleRaw(sp[-2].asDouble() + sp[-1].asDouble()); --sp; break;
      case Op::SUB_D: sp[-2].setDoubleRaw(sp[-2].asDouble() - sp[-1].asDouble()); --sp; break;
      case Op::MUL_D: sp[-2].setDoubleRaw(sp[-2].asDouble() * sp[-1].asDouble()); --sp; break;
      case Op::DIV_D: sp[-2].setDoubleRaw(sp[-2].asDouble() / sp[-1].asDouble()); --sp; break;
      case Op::MOD_D: sp[-2].setDoubleRaw(arith::mod(sp[-2].asDouble(), sp[-1].asDouble())); --sp; break;
      case Op::POW_D: sp[-2].setDoubleRaw(arith::pow(sp[-2].asDouble(), sp[-1].asDouble())); --sp; break;
      case Op::NEG_D: sp[-1].setDoubleRaw(-sp[-1].asDouble()); break;
      case Op::I2D: sp[-1].setDoubleRaw(static_cast<double>(sp[-1].asInt())); break;
#define CMP(name, T, op)                                  \
  case Op::name:                                          \
    sp[-2].setBoolRaw(sp[-2].as##T() op sp[-1].as##T()); \
    --sp;                                                 \
    break;
      CMP(LT_I, Int, <) CMP(LE_I, Int, <=) CMP(GT_I, Int, >) CMP(GE_I, Int, >=) CMP(EQ_I, Int, ==) CMP(NE_I, Int, !=)
      CMP(LT_D, Double, <) CMP(LE_D, Double, <=) CMP(GT_D, Double, >) CMP(GE_D, Double, >=)
      CMP(EQ_D, Double, ==) CMP(NE_D, Double, !=) CMP(EQ_B, Bool, ==) CMP(NE_B, Bool, !=)
#undef CMP
      case Op::NOT: sp[-1].setBoolRaw(!sp[-1].asBool()); break;
      case Op::TRUTH:
        if (!sp[-1].isBool()) HAND_BACK();  // execute() raises the type error
        break;

      // ---- fused: operands in locals or in the instruction
      case Op::ADD_LL_I: sp->setIntRaw(wrapAdd(base[ip[0]].asInt(), base[ip[1]].asInt())); ++sp; ip += 2; break;
      case Op::SUB_LL_I: sp->setIntRaw(wrapSub(base[ip[0]].asInt(), base[ip[1]].asInt())); ++sp; ip += 2; break;
      case Op::MUL_LL_I: sp->setIntRaw(wrapMul(base[ip[0]].asInt(), base[ip[1]].asInt())); ++sp; ip += 2; break;
      case Op::ADD_LK_I: sp->setIntRaw(wrapAdd(base[ip[0]].asInt(), ip[1])); ++sp; ip += 2; break;
      case Op::SUB_LK_I: sp->setIntRaw(wrapSub(base[ip[0]].asInt(), ip[1])); ++sp; ip += 2; break;
      case Op::MUL_LK_I: sp->setIntRaw(wrapMul(base[ip[0]].asInt(), ip[1])); ++sp; ip += 2; break;
      case Op::MOD_LK_I:
        if (ip[1] == 0) HAND_BACK();
        sp->setIntRaw(modNonZero(base[ip[0]].asInt(), ip[1]));
        ++sp;
        ip += 2;
        break;
      case Op::ADD_LL_D: sp->setDoubleRaw(base[ip[0]].asDouble() + base[ip[1]].asDouble()); ++sp; ip += 2; break;
      case Op::SUB_LL_D: sp->setDoubleRaw(base[ip[0]].asDouble() - base[ip[1]].asDouble()); ++sp; ip += 2; break;
      case Op::MUL_LL_D: sp->setDoubleRaw(base[ip[0]].asDouble() * base[ip[1]].asDouble()); ++sp; ip += 2; break;
      case Op::ADD_K_D: sp[-1].setDoubleRaw(sp[-1].asDouble() + K[*ip++].asDouble()); break;
      case Op::SUB_K_D: sp[-1].setDoubleRaw(sp[-1].asDouble() - K[*ip++].asDouble()); break;
      case Op::MUL_K_D: sp[-1].setDoubleRaw(sp[-1].asDouble() * K[*ip++].asDouble()); break;
      case Op::DIV_K_D: sp[-1].setDoubleRaw(sp[-1].asDouble() / K[*ip++].asDouble()); break;
      case Op::INC_LOCAL_I: base[ip[0]].addIntRaw(ip[1]); ip += 2; break;
      case Op::ADD_TO_LOCAL_I: --sp; base[*ip].addIntRaw(sp->asInt()); ++ip; break;
      case Op::ADD_TO_LOCAL_D: --sp; base[*ip].addDoubleRaw(sp->asDouble()); ++ip; break;
      case Op::ADD_LOCAL_TO_LOCAL_I: base[ip[0]].setIntRaw(wrapAdd(base[ip[0]].asInt(), base[ip[1]].asInt())); ip += 2; break;
      case Op::ADD_LOCAL_TO_LOCAL_D: base[ip[0]].addDoubleRaw(base[ip[1]].asDouble()); ip += 2; break;

      // ---- elements: rank-1 typed arrays, collections and dense tables held in locals
      // (rank 1 tested as shape.size() == 1, not rank() == 1: rank()'s int cast kept the
      // compiler from comparing the vector's byte length directly, one shift per access)
#define ALOAD_LL(name, DT, buf, setter)                                                        \
  case Op::name: {                                                                             \
    const ArrayObject* a = typedArray(base[ip[0]], DT);                                        \
    const int64_t k = base[ip[1]].asInt();                                                     \
    if (!(a && a->shape.size() == 1 && static_cast<uint64_t>(k) < static_cast<uint64_t>(a->shape[0]))) \
      HAND_BACK();                                                                             \
    sp->setter(a->buf[k]);                                                                     \
    ++sp;                                                                                      \
    ip += 2;                                                                                   \
    break;                                                                                     \
  }
      ALOAD_LL(ALOAD_LL_D, DType::Double, d, setDoubleRaw)
      ALOAD_LL(ALOAD_LL_I, DType::Int, i, setIntRaw)
#undef ALOAD_LL
#define ASTORE_LL(name, DT, buf, CHECK, GET)                                                   \
  case Op::name: {                                                                             \
    ArrayObject* a = typedArray(base[ip[0]], DT);                                              \
    const int64_t k = base[ip[1]].asInt();                                                     \
    if (!(a && a->shape.size() == 1 && sp[-1].CHECK() &&                                             \
          static_cast<uint64_t>(k) < static_cast<uint64_t>(a->shape[0])))                      \
      HAND_BACK();                                                                             \
    a->buf[k] = sp[-1].GET();                                                                  \
    --sp;                                                                                      \
    ip += 2;                                                                                   \
    break;                                                                                     \
  }
      ASTORE_LL(ASTORE_LL_D, DType::Double, d, isDouble, asDouble)
      ASTORE_LL(ASTORE_LL_I, DType::Int, i, isInt, asInt)
#undef ASTORE_LL
// One index into a rank-1 typed array on the stack (held in a global, a field, ...):
// [array, index] -> [element] and [array, index, value] -> [].
#define ALOAD_1(name, DT, buf, setter)                                                        \
  case Op::name: {                                                                            \
    if (ip[0] != 1) HAND_BACK();                                                              \
    const ArrayObject* a = typedArray(sp[-2], DT);                                            \
    if (!(a && a->shape.size() == 1 && sp[-1].isInt() &&                                            \
          static_cast<uint64_t>(sp[-1].asInt()) < static_cast<uint64_t>(a->shape[0])))       \
      HAND_BACK();                                                                            \
    const auto v = a->buf[sp[-1].asInt()];                                                    \
    --sp;                                                                                     \
    sp[-1] = Value();                                                                         \
    sp[-1].setter(v);                                                                         \
    ++ip;                                                                                     \
    break;                                                                                    \
  }
      ALOAD_1(ALOAD_D, DType::Double, d, setDoubleRaw)
      ALOAD_1(ALOAD_I, DType::Int, i, setIntRaw)
      ALOAD_1(ALOAD_B, DType::Bool, b, setBoolRaw)
#undef ALOAD_1
#define ASTORE_1(name, DT, buf, CHECK, GET)                                                   \
  case Op::name: {                                                                            \
    if (ip[0] != 1) HAND_BACK();                                                              \
    ArrayObject* a = typedArray(sp[-3], DT);                                                  \
    if (!(a && a->shape.size() == 1 && sp[-2].isInt() && sp[-1].CHECK() &&                          \
          static_cast<uint64_t>(sp[-2].asInt()) < static_cast<uint64_t>(a->shape[0])))       \
      HAND_BACK();                                                                            \
    a->buf[sp[-2].asInt()] = sp[-1].GET();                                                    \
    sp -= 3;                                                                                  \
    *sp = Value();                                                                            \
    ++ip;                                                                                     \
    break;                                                                                    \
  }
      ASTORE_1(ASTORE_D, DType::Double, d, isDouble, asDouble)
      ASTORE_1(ASTORE_I, DType::Int, i, isInt, asInt)
      ASTORE_1(ASTORE_B, DType::Bool, b, isBool, asBool)
#undef ASTORE_1
      // a container in a local (collection, dense table, untyped array) at int keys
      case Op::INDEX_GET_L: {
        const Value& obj = base[*ip];
        if (!sp[-1].isInt()) HAND_BACK();
        if (const Value* e = fastElement(obj, sp[-1].asInt())) {
          sp[-1] = *e;  // the key was an int: nothing to release
        } else {
          const int64_t k = arrayFlatIndex(obj, sp - 1, 1);
          if (k < 0) HAND_BACK();
          sp[-1] = arrayElement(*obj.as<ArrayObject>(), k);
        }
        ++ip;
        break;
      }
      case Op::INDEX_SET_L: {
        const Value& obj = base[*ip];
        if (!sp[-2].isInt()) HAND_BACK();
        const int64_t k = sp[-2].asInt();
        if (Value* slot = fastElement(obj, k)) {
          *slot = std::move(sp[-1]);
        } else if (obj.isKind(ObjKind::Array)) {
          const int64_t flat = arrayFlatIndex(obj, sp - 2, 1);
          if (flat < 0 || !storeArrayElement(*obj.as<ArrayObject>(), flat, sp[-1])) HAND_BACK();
        } else {
          if (!obj.isKind(ObjKind::Table)) HAND_BACK();
          frames_.back().ip = ip + 1;  // appending may run out of memory
          sp_ = sp;
          if (!obj.as<TableObject>()->appendDense(k, sp[-1])) HAND_BACK();
        }
        sp = popTo(sp - 2, sp);
        ++ip;
        break;
      }
      case Op::INDEX_GET_LN: {  // an untyped array in a local at n int keys (checked: ints)
        const int n = ip[1];
        const int64_t k = arrayFlatIndex(base[ip[0]], sp - n, n);
        if (k < 0) HAND_BACK();
        sp -= n;
        *sp = arrayElement(*base[ip[0]].as<ArrayObject>(), k);
        ++sp;
        ip += 2;
        break;
      }
      case Op::INDEX_SET_LN: {
        const int n = ip[1];
        const int64_t k = arrayFlatIndex(base[ip[0]], sp - n - 1, n);
        if (k < 0 || !storeArrayElement(*base[ip[0]].as<ArrayObject>(), k, sp[-1])) HAND_BACK();
        sp = popTo(sp - n - 1, sp);
        ip += 2;
        break;
      }
      case Op::FIELD_GET: {
        // the field number is an immediate: checked against the instance (execute() raises)
        if (!sp[-1].isKind(ObjKind::Special) ||
            static_cast<uint32_t>(*ip) >= sp[-1].as<SpecialObject>()->fields.size())
          HAND_BACK();
        Value v = sp[-1].as<SpecialObject>()->fields[*ip++];
        sp[-1] = std::move(v);
        break;
      }
      case Op::FIELD_SET:
        if (!sp[-2].isKind(ObjKind::Special) ||
            static_cast<uint32_t>(*ip) >= sp[-2].as<SpecialObject>()->fields.size())
          HAND_BACK();
        sp[-2].as<SpecialObject>()->fields[*ip++] = std::move(sp[-1]);
        sp[-2] = Value();
        sp -= 2;
        break;

      // ---- control flow
#define JCMP(name, op)                                    \
  case Op::name:                                          \
    ip = base[ip[0]].asInt() op ip[1] ? ip + 3 : code + ip[2]; \
    break;
      JCMP(JUMP_IF_NOT_LT_LK_I, <) JCMP(JUMP_IF_NOT_LE_LK_I, <=) JCMP(JUMP_IF_NOT_GT_LK_I, >)
      JCMP(JUMP_IF_NOT_GE_LK_I, >=) JCMP(JUMP_IF_NOT_EQ_LK_I, ==) JCMP(JUMP_IF_NOT_NE_LK_I, !=)
#undef JCMP
      case Op::JUMP_IF_NOT_LT_LL_I:
        ip = base[ip[0]].asInt() < base[ip[1]].asInt() ? ip + 3 : code + ip[2];
        break;
      case Op::JUMP: {
        const int32_t* target = code + *ip;
        if (target < ip) COUNT_TICK();
        ip = target;
        break;
      }
      case Op::JUMP_IF_FALSE: --sp; ip = sp->asBool() ? ip + 1 : code + *ip; break;
      case Op::JUMP_IF_TRUE: --sp; ip = sp->asBool() ? code + *ip : ip + 1; break;
// Counted loops: the same steps as execute's (interpreter.cpp): an int step that overflows
// ends the loop, a double var is start + k*step.
#define FOR_PREP(name, T, LT, GT, EXTRA)                                                        \
  case Op::name: {                                                                              \
    Value* v = base + ip[0];                                                                    \
    const auto step = v[2].as##T();                                                             \
    if (step == 0) HAND_BACK();                                                                 \
    EXTRA                                                                                       \
    const bool run = step > 0 ? (v[0].as##T() LT v[1].as##T()) : (v[0].as##T() GT v[1].as##T()); \
    ip = run ? ip + 2 : code + ip[1];                                                           \
    break;                                                                                      \
  }
// int loops: the limit slot holds the last value from here on (intLoopLast)
#define FOR_PREP_I(name, LT, GT, INCL)                                                          \
  case Op::name: {                                                                              \
    Value* v = base + ip[0];                                                                    \
    const int64_t step = v[2].asInt();                                                          \
    if (step == 0) HAND_BACK();                                                                 \
    const bool run = step > 0 ? (v[0].asInt() LT v[1].asInt()) : (v[0].asInt() GT v[1].asInt()); \
    if (run) v[1].setIntRaw(intLoopLast(v[0].asInt(), v[1].asInt(), step, INCL));              \
    ip = run ? ip + 2 : code + ip[1];                                                           \
    break;                                                                                      \
  }
#define FOR_LOOP_I(name)                                                                        \
  case Op::name: {                                                                              \
    COUNT_TICK();                                                                               \
    ip = intLoopStep(base + ip[0]) ? code + ip[1] : ip + 2;                                     \
    break;                                                                                      \
  }
#define FOR_LOOP_D(name, LT, GT)                                                                \
  case Op::name: {                                                                              \
    COUNT_TICK();                                                                               \
    Value* v = base + ip[0];                                                                    \
    const double step = v[2].asDouble();                                                        \
    v[4].setDoubleRaw(v[4].asDouble() + 1.0); /* tags set: the slots may hold anything */         \
    v[0].setDoubleRaw(v[3].asDouble() + v[4].asDouble() * step);                                \
    const bool run = step > 0 ? (v[0].asDouble() LT v[1].asDouble()) : (v[0].asDouble() GT v[1].asDouble()); \
    ip = run ? code + ip[1] : ip + 2;                                                           \
    break;                                                                                      \
  }
#define FOR_D_START v[3] = Value::number(v[0].asDouble()); v[4] = Value::number(0.0);
      FOR_PREP_I(FOR_PREP, <, >, false) FOR_LOOP_I(FOR_LOOP)
      FOR_PREP_I(FOR_PREP_INCL, <=, >=, true) FOR_LOOP_I(FOR_LOOP_INCL)
      FOR_PREP(FOR_PREP_D, Double, <, >, FOR_D_START) FOR_LOOP_D(FOR_LOOP_D, <, >)
      FOR_PREP(FOR_PREP_INCL_D, Double, <=, >=, FOR_D_START) FOR_LOOP_D(FOR_LOOP_INCL_D, <=, >=)
#undef FOR_PREP
#undef FOR_PREP_I
#undef FOR_LOOP_I
#undef FOR_LOOP_D
#undef FOR_D_START

      // ---- calls: tgLang functions without a result cache, and natives
      case Op::CALL: {
        const int fn = ip[0], n = ip[1];
        const FunctionProto& fp = prog_->program.functions[fn];
        Value* nb = sp - n;
        if (fp.cached || !frameFitsNow(fp, nb))
          HAND_BACK();  // execute() caches, or raises the stack overflow
        COUNT_TICK();
        frames_.back().ip = ip + 2;
        frames_.push_back(Frame{&fp, fp.code.data(), fp.code.data(), nb, fn, nullptr});
        code = fp.code.data();
        ip = code;
        base = nb;
        sp = nb + fp.numLocals;
        break;
      }
      case Op::RETURN:
      case Op::RETURN_NONE: {
        const size_t depth = frames_.size();
        // execute() returns from the entry frame, stores cached results and drops the
        // handlers of a try block the return leaves
        if (depth - 1 <= entryDepth || frames_.back().cacheKey != nullptr ||
            (!handlers_.empty() && handlers_.back().frame >= depth - 1))
          HAND_BACK();
        Value result;
        if (static_cast<Op>(*at) == Op::RETURN) result = std::move(*--sp);
        for (Value* p = base; p < sp; ++p) *p = Value();
        frames_.pop_back();
        *base = std::move(result);
        sp = base + 1;
        const Frame& caller = frames_.back();
        ip = caller.ip;
        code = caller.code;
        base = caller.base;
        break;
      }
      case Op::CALL_NATIVE: {
        const int k = ip[0], n = ip[1];
        ip += 2;
        Value* args = sp - n;
        // collection.append and size, inline when the receiver is a collection
        const LinkedProgram::Inline in = prog_->inlineNatives[k];
        if (in != LinkedProgram::Inline::None && args[0].isKind(ObjKind::Collection)) {
          std::vector<Value>& items = args[0].as<CollectionObject>()->items;
          if (in == LinkedProgram::Inline::CollectionAppend && n == 2 && items.size() < items.capacity()) {
            items.push_back(std::move(args[1]));
            args[0] = Value();
            sp = args + 1;  // the result: none (args[1] was moved from)
            break;
          }
          if (in == LinkedProgram::Inline::CollectionSize && n == 1) {
            args[0] = Value::integer(static_cast<int64_t>(items.size()));
            sp = args + 1;
            break;
          }
        }
        SYNC_FOR_CALL();  // natives may throw or call back into the VM
        Value result = __builtin_expect(!nativeTimes_.empty(), 0) ? callNativeProfiled(k, args, n)
                                                                  : prog_->natives[k](*this, args, n);
        sp = popAndPush(args, sp, std::move(result));
        break;
      }

      // ---- runtime-typed values and `for x : v`; the calls may throw
      case Op::BINARY: {
        const BinOp op = static_cast<BinOp>(*ip++);
        // two ints or two doubles (an untyped array's elements): genericBinary's results
        // without the call
        Value& x0 = sp[-2];
        const Value& y0 = sp[-1];
        if (x0.isInt() && y0.isInt() && op <= BinOp::Mul) {
          const int64_t x = x0.asInt(), y = y0.asInt();
          x0.setIntRaw(op == BinOp::Add ? wrapAdd(x, y) : op == BinOp::Sub ? wrapSub(x, y) : wrapMul(x, y));
          --sp;
          break;
        }
        if (x0.isInt() && y0.isInt() && op >= BinOp::Eq && op <= BinOp::Ge) {
          x0.setBoolRaw(compareScalars(op, x0.asInt(), y0.asInt()));
          --sp;
          break;
        }
        if (x0.isDouble() && y0.isDouble() && op <= BinOp::Div) {
          const double x = x0.asDouble(), y = y0.asDouble();
          x0.setDoubleRaw(op == BinOp::Add ? x + y : op == BinOp::Sub ? x - y : op == BinOp::Mul ? x * y : x / y);
          --sp;
          break;
        }
        if (x0.isDouble() && y0.isDouble() && op >= BinOp::Eq && op <= BinOp::Ge) {
          x0.setBoolRaw(compareScalars(op, x0.asDouble(), y0.asDouble()));
          --sp;
          break;
        }
        SYNC_FOR_CALL();
        Value b = std::move(sp[-1]);
        Value a = std::move(sp[-2]);
        --sp;
        sp[-1] = genericBinary(op, std::move(a), std::move(b));
        break;
      }
      case Op::INDEX_GET: {
        // an untyped array (declared `array`) read at in-range int indices: the element
        // inline; anything else (other containers, errors) runs the full version
        const int n = *ip;
        Value* obj = sp - n - 1;
        const int64_t k = arrayFlatIndex(*obj, obj + 1, n);
        if (k < 0) HAND_BACK();
        sp = popAndPush(obj, sp, arrayElement(*obj->as<ArrayObject>(), k));
        ++ip;
        break;
      }
      case Op::INDEX_SET: {
        const int n = *ip;
        Value* obj = sp - n - 2;
        const int64_t k = arrayFlatIndex(*obj, obj + 1, n);
        if (k < 0) HAND_BACK();
        // only stores of the element's own type; conversions and type errors: full version
        if (!storeArrayElement(*obj->as<ArrayObject>(), k, sp[-1])) HAND_BACK();
        sp = popTo(obj, sp);
        ++ip;
        break;
      }
      case Op::CHECK_TYPE: {
        const Type& t = prog_->types[*ip];
        // the common outcome, a scalar already of its type, without a call
        if ((t.kind == TypeKind::Int && sp[-1].isInt()) || (t.kind == TypeKind::Double && sp[-1].isDouble()) ||
            (t.kind == TypeKind::Bool && sp[-1].isBool())) {
          ++ip;
          break;
        }
        ++ip;
        SYNC_FOR_CALL();
        Value v = std::move(sp[-1]);
        sp[-1] = checkType(std::move(v), t);
        break;
      }
      case Op::CONCAT:
        SYNC_FOR_CALL();
        concatInto(sp[-2], sp[-1]);  // a temporary left operand (a + b + c) grows in place
        *--sp = Value();
        break;
      case Op::CONCAT_TO_LOCAL:
        SYNC_FOR_CALL();
        concatInto(base[*ip++], sp[-1]);
        *--sp = Value();
        break;
      case Op::ITER_LEN: {
        const Value& v = base[*ip++];
        int64_t n;
        if (v.isKind(ObjKind::Collection)) {
          n = static_cast<int64_t>(v.as<CollectionObject>()->items.size());
        } else {
          SYNC_FOR_CALL();
          n = iterLength(v);
        }
        sp->setIntRaw(n);
        ++sp;
        break;
      }
      case Op::ITER_GET: {
        const Value& v = base[ip[0]];
        // the compiled loop keeps 0 <= i < the length, but the bytecode is not trusted with it
        const int64_t i = base[ip[1]].asInt();
        ip += 2;
        if (v.isKind(ObjKind::Collection) &&
            static_cast<uint64_t>(i) < v.as<CollectionObject>()->items.size()) {
          sp->copyIntoEmpty(v.as<CollectionObject>()->items[static_cast<size_t>(i)]);
        } else if (const ArrayObject* a = typedArray(v, DType::Double);
                   a && a->shape.size() == 1 && static_cast<uint64_t>(i) < static_cast<uint64_t>(a->shape[0])) {
          sp->setDoubleRaw(a->d[static_cast<size_t>(i)]);
        } else {
          SYNC_FOR_CALL();
          *sp = iterItem(v, i);  // checks the kind and the index
        }
        ++sp;
        break;
      }

      default:  // not ours
        ip = at;
        goto leave;
    }
  }
#undef COUNT_TICK
#undef SYNC_FOR_CALL
#undef HAND_BACK

hand_back:
  ip = at;
  handedBack = true;
leave:
  r.ip = ip;
  r.sp = sp;
  r.base = base;
  r.code = code;
  r.tick = tick;
  return handedBack;
}

}  // namespace tg
