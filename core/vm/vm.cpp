// VM set-up, linking, calls from C++, errors, parfor. The instruction loop itself lives in
// vm/interpreter.cpp.
#include "vm/vm.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "bytecode/verifier.h"
#include "object/compare.h"
#include "object/errors.h"
#include "object/format.h"
#include "vm/thread_pool.h"

namespace tg {

// Natives count on being called with the arguments their signature declares (the checker
// guarantees it for compiled code, but a .tgb file could pass any count): every CALL_NATIVE
// must pass the signature's count (the receiver too, for a method; at least the fixed
// ones for a variadic native). The Program has been verified, so the code walk is safe.
// CALL_NATIVE's argument count must match the native's signature (the verifier cannot
// know it: natives are bound here). Only the natives the program names are parsed.
static void checkNativeArity(const Program& p, const Registry& r, const std::vector<int>& nativeIndex,
                             const NativeTypeTest& isNative) {
  std::vector<int> fixed(nativeIndex.size(), -1);  // -1: no signature to check against
  std::vector<bool> variadic(nativeIndex.size());
  for (size_t k = 0; k < nativeIndex.size(); ++k) {
    const NativeFunction& nf = r.functions()[static_cast<size_t>(nativeIndex[k])];
    Signature sig;
    if (!parseSignature(nf.signature, sig, isNative)) continue;
    const int self = nf.receiver.empty() || nf.name == "init" ? 0 : 1;  // `T x(args)` passes no receiver
    variadic[k] = sig.variadic;
    fixed[k] = static_cast<int>(sig.params.size()) - (sig.variadic ? 1 : 0) + self;
  }
  for (const FunctionProto& f : p.functions) {
    for (size_t pc = 0; pc < f.code.size(); pc += 1 + static_cast<size_t>(opOperandCount(static_cast<Op>(f.code[pc])))) {
      if (static_cast<Op>(f.code[pc]) != Op::CALL_NATIVE || pc + 2 >= f.code.size()) continue;
      const int k = f.code[pc + 1], given = f.code[pc + 2];
      if (k < 0 || static_cast<size_t>(k) >= nativeIndex.size()) continue;  // the verifier's job
      const int want = fixed[static_cast<size_t>(k)];
      if (want < 0) continue;
      const bool var = variadic[static_cast<size_t>(k)];
      if (var ? given >= want : given == want) continue;
      throw VerifyError("function " + f.name + " pc " + std::to_string(pc) + ": CALL_NATIVE passes " +
                            std::to_string(given) + " argument(s) to " + p.natives[static_cast<size_t>(k)] +
                            ", which takes " + (var ? "at least " : "") + std::to_string(want),
                        -1, static_cast<int>(pc));
    }
  }
}

NativeTypeTest nativeTypeTest(const Registry& r) {
  return [&r](const std::string& family) { return r.findType(family) != nullptr; };
}

std::shared_ptr<const LinkedProgram> linkProgram(Program p, const Registry& r) {
  auto lp = std::make_shared<LinkedProgram>();
  lp->registry = &r;
  std::vector<int> nativeIndex;
  for (const std::string& key : p.natives) {
    int i = r.indexOfKey(key);
    if (i < 0) throw std::runtime_error("this runtime does not provide the native '" + key + "'");
    nativeIndex.push_back(i);
    lp->natives.push_back(r.functions()[i].fn);
    const NativeFunction& nf = r.functions()[i];
    LinkedProgram::Inline in = LinkedProgram::Inline::None;
    if (nf.receiver == "collection" && nf.name == "append") in = LinkedProgram::Inline::CollectionAppend;
    else if (nf.receiver == "collection" && nf.name == "size") in = LinkedProgram::Inline::CollectionSize;
    lp->inlineNatives.push_back(in);
  }
  for (const Constant& k : p.constants) {
    switch (k.kind) {
      case Constant::Kind::Int: lp->constValues.push_back(Value::integer(k.i)); break;
      case Constant::Kind::Double: lp->constValues.push_back(Value::number(k.d)); break;
      case Constant::Kind::String: lp->constValues.push_back(makeString(k.s)); break;
    }
  }
  const NativeTypeTest isNative = nativeTypeTest(r);
  for (const std::string& d : p.types) {
    Type t;
    if (!parseTypeString(d, t, isNative)) throw std::runtime_error("malformed type descriptor '" + d + "'");
    lp->types.push_back(t);
  }
  for (const SpecialProto& s : p.specials) {
    auto l = std::make_shared<SpecialLayout>();
    l->name = s.name;
    l->fieldNames = s.fields;
    lp->layouts.push_back(l);
    std::vector<Type> ft;
    for (const std::string& d : s.fieldTypes) {
      Type t;
      if (!parseTypeString(d, t, isNative)) t = Type::of(TypeKind::Any);
      ft.push_back(t);
    }
    lp->specialFieldTypes.push_back(std::move(ft));
  }
  for (const GlobalSlot& g : p.globals) {
    Type t;
    if (!parseTypeString(g.type, t, isNative)) t = Type::of(TypeKind::Any);
    lp->globalTypes.push_back(t);
  }
  for (size_t i = 0; i < p.functions.size(); ++i) {
    const FunctionProto& fp = p.functions[i];
    lp->functionsByName[fp.name].push_back(static_cast<int>(i));
    std::vector<Type> params(static_cast<size_t>(fp.numParams), Type::of(TypeKind::Any));
    for (size_t k = 0; k < params.size() && k < fp.paramTypes.size(); ++k)
      if (!parseTypeString(fp.paramTypes[k], params[k], isNative)) params[k] = Type::of(TypeKind::Any);
    lp->functionParamTypes.push_back(std::move(params));
  }
  checkNativeArity(p, r, nativeIndex, isNative);
  lp->program = std::move(p);
  return lp;
}

const LinkedProgram::MethodIndex& LinkedProgram::methodIndex() const {
  std::call_once(methodIndexOnce_, [this] {
    auto mi = std::make_unique<MethodIndex>();
    const auto& fns = registry->functions();
    mi->params.resize(fns.size());
    mi->variadic.resize(fns.size());
    const NativeTypeTest isNative = nativeTypeTest(*registry);
    for (size_t i = 0; i < fns.size(); ++i) {
      if (fns[i].receiver.empty()) continue;  // only methods are looked up here
      Signature sig;
      if (parseSignature(fns[i].signature, sig, isNative)) {
        mi->params[i] = sig.params;
        mi->variadic[i] = sig.variadic;
      }
      mi->byKey[fns[i].receiver + "." + fns[i].name].push_back(static_cast<int>(i));
    }
    methodIndex_ = std::move(mi);
  });
  return *methodIndex_;
}

VM::VM(std::shared_ptr<const LinkedProgram> prog, VMOptions opts)
    : VM(std::move(prog), std::move(opts), nullptr, false) {}

VM::VM(std::shared_ptr<const LinkedProgram> prog, VMOptions opts,
       std::shared_ptr<std::vector<Value>> sharedGlobals, bool worker)
    : prog_(std::move(prog)), opts_(std::move(opts)), worker_(worker) {
  if (opts_.threads < 1) opts_.threads = 1;
  if (opts_.profileNatives && !worker_) nativeTimes_.resize(prog_->natives.size());
  // A zero-filled Value is `none` (ValueType::None == 0, payload 0). malloc, not calloc:
  // calloc zeroed all 16 MiB up front (glibc serves it from the heap, see
  // configureProcessHeap, and must clear reused memory; the wasm heap has no lazily
  // zeroed pages at all), which was most of a short script's run time and RSS.
  static_assert(static_cast<int>(ValueType::None) == 0, "a zeroed Value must be none");
  if (opts_.stackSlots < kStackMinSlots) opts_.stackSlots = kStackMinSlots;
  stack_ = static_cast<Value*>(std::malloc(opts_.stackSlots * sizeof(Value)));
  if (!stack_) throw std::bad_alloc();
  stackLimit_ = stack_ + opts_.stackSlots;
  stackEnd_ = stack_;
  growStack(stack_ + kStackChunk);
  sp_ = stack_;
  frames_.reserve(static_cast<size_t>(opts_.maxFrames) + 2);
  if (sharedGlobals) {
    globals_ = std::move(sharedGlobals);
  } else {
    globals_ = std::make_shared<std::vector<Value>>();
    initGlobals();
  }
  caches_.resize(prog_->program.functions.size());
}

VM::~VM() {
  flushOutput();
  // a VM destroyed while suspended (sliced runs) still owns its frames' cache keys
  for (size_t i = 0; i < frames_.size(); ++i) delete frames_[i].cacheKey;
  // release whatever objects are still referenced from the stack (after an error, say)
  for (Value* p = stack_; p < stackEnd_ && p < sp_ + 64; ++p) *p = Value();
  std::free(stack_);
}

bool VM::growStack(const Value* need) {
  if (need > stackLimit_) return false;
  if (need <= stackEnd_) return true;
  // double the zeroed part (at least to `need`): a deep recursion zeroes O(depth) in all
  const size_t have = static_cast<size_t>(stackEnd_ - stack_);
  Value* to = std::max(stack_ + 2 * have, const_cast<Value*>(need));
  if (to > stackLimit_) to = stackLimit_;
  std::memset(static_cast<void*>(stackEnd_), 0, static_cast<size_t>(to - stackEnd_) * sizeof(Value));
  stackEnd_ = to;
  return true;
}

void VM::initGlobals() {
  std::vector<Value>& g = *globals_;
  for (size_t i = g.size(); i < prog_->globalTypes.size(); ++i) g.push_back(defaultValue(prog_->globalTypes[i]));
}

void VM::replaceProgram(std::shared_ptr<const LinkedProgram> prog) {
  prog_ = std::move(prog);
  std::vector<Value>& g = *globals_;
  // a global whose type changed (REPL redeclaration) starts from its new default
  initGlobals();
  caches_.clear();
  caches_.resize(prog_->program.functions.size());
  (void)g;
}

Value VM::defaultValue(const Type& t) const {
  switch (t.kind) {
    case TypeKind::Int: return Value::integer(0);
    case TypeKind::Double: return Value::number(0.0);
    case TypeKind::Bool: return Value::boolean(false);
    case TypeKind::String: return makeString("");
    case TypeKind::Collection: return makeCollection().value();
    case TypeKind::Table: return makeTable().value();
    case TypeKind::Array: {
      DType dt = t.elem == ElemType::Int ? DType::Int : t.elem == ElemType::Bool ? DType::Bool : DType::Double;
      std::vector<int64_t> dims;
      bool known = !t.shape.empty();
      for (int64_t d : t.shape)
        if (d < 0) known = false;
      if (known) dims = t.shape;
      else dims = {0};
      return makeArray(dt, dims).value();
    }
    default: return Value::none();
  }
}

// ---------------------------------------------------------------- output

void VM::write(std::string_view text) {
  outBuf_.append(text);
  if (outBuf_.size() > (1 << 14) && !worker_) flushOutput();
}

void VM::warn(std::string_view text) {
  if (worker_) {  // a parfor worker's warning goes out with its main VM's stream
    std::cerr << text;
    return;
  }
  flushOutput();
  if (opts_.err) opts_.err(text);
  else std::cerr << text;
}

void VM::flushOutput() {
  if (outBuf_.empty() || worker_) return;
  if (opts_.out) opts_.out(outBuf_);
  else {
    std::cout << outBuf_;
    std::cout.flush();
  }
  outBuf_.clear();
}

// ---------------------------------------------------------------- calls from C++

void VM::stackOverflow() const {
  throwError(errc::Runtime, "stack overflow (" + std::to_string(frames_.size()) + " nested calls)");
}

void VM::pushFrame(int function, Value* base, int nargs) {
  const FunctionProto& fp = prog_->program.functions[function];
  if (!frameFits(fp, base)) stackOverflow();
  if (nargs != fp.numParams)
    throwError(errc::Runtime, "function '" + fp.name + "' takes " + std::to_string(fp.numParams) +
                                  " arguments, got " + std::to_string(nargs));
  frames_.push_back(Frame{&fp, fp.code.data(), fp.code.data(), base, function, nullptr});
  sp_ = base + fp.numLocals;  // the operand stack starts above the locals
}

Value VM::call(int function, std::vector<Value> args) {
  Value* base = sp_;
  if (base + args.size() + 16 > stackEnd_ && !growStack(base + args.size() + 16))
    throwError(errc::Runtime, "stack overflow");
  for (Value& a : args) *sp_++ = std::move(a);
  size_t entry = frames_.size();
  try {
    pushFrame(function, base, static_cast<int>(args.size()));
  } catch (...) {
    for (Value* p = base; p < sp_; ++p) *p = Value();
    sp_ = base;
    throw;
  }
#ifdef __EMSCRIPTEN__
  // V8 replaces a wasm function's baseline (Liftoff) code with optimised code only when
  // the function is next entered: leaving execute() every slice lets a long-running
  // program move onto the optimised interpreter loop instead of staying on the baseline.
  for (int64_t budget = kCallSlice; !execute(entry, &budget); budget = kCallSlice) {
  }
#else
  execute(entry, nullptr);
#endif
  Value r = std::move(*base);
  sp_ = base;
  return r;
}

// convert: each argument is converted to its declared parameter type on the VM stack
// (int -> double, collection -> array), as a call from tgLang code would.
Value VM::invokeFromNative(int function, const Value* args, int nargs, bool convert) {
  if (nativeDepth_ >= kMaxNativeDepth) stackOverflow();
  struct Nested {  // however the call ends
    int& depth;
    explicit Nested(int& d) : depth(d) { ++depth; }
    ~Nested() { --depth; }
  } nested(nativeDepth_);
  Value* base = sp_;
  if (base + nargs + 16 > stackEnd_ && !growStack(base + nargs + 16)) throwError(errc::Runtime, "stack overflow");
  for (int i = 0; i < nargs; ++i) *sp_++ = args[i];
  if (convert) {
    const std::vector<Type>& params = prog_->functionParamTypes[static_cast<size_t>(function)];
    try {
      for (int i = 0; i < nargs && i < static_cast<int>(params.size()); ++i)
        base[i] = checkType(std::move(base[i]), params[static_cast<size_t>(i)]);
    } catch (...) {
      for (Value* p = base; p < sp_; ++p) *p = Value();
      sp_ = base;
      throw;
    }
  }
  size_t entry = frames_.size();
  try {
    pushFrame(function, base, nargs);
  } catch (...) {
    for (Value* p = base; p < sp_; ++p) *p = Value();
    sp_ = base;
    throw;
  }
  execute(entry, nullptr);
  Value r = std::move(*base);
  sp_ = base;
  return r;
}

void VM::start(int function, std::vector<Value> args) {
  error_ = Ref<ErrorObject>();
  result_ = Value();
  Value* base = sp_;
  for (Value& a : args) *sp_++ = std::move(a);
  sliceDepth_ = frames_.size();
  pushFrame(function, base, static_cast<int>(args.size()));
}

RunState VM::resume(int64_t budget) {
  int64_t b = budget;
  struct CountUsed {  // on every way out, thrown errors included
    int64_t& total;
    const int64_t budget;
    const int64_t& left;
    ~CountUsed() {
      if (budget > 0) total += budget - left;
    }
  } countUsed{slicedTicks_, budget, b};
  try {
    bool done = execute(sliceDepth_, budget > 0 ? &b : nullptr);
    if (!done) {
      flushOutput();
      return RunState::Suspended;
    }
    Value* base = sp_ - 1;
    result_ = std::move(*base);
    sp_ = base;
    flushOutput();
    return RunState::Finished;
  } catch (ThrownError& e) {
    error_ = e.error;
    flushOutput();
    return RunState::Failed;
  }
}

int VM::resolveByName(std::string_view name, const Value* args, int nargs) const {
  auto it = prog_->functionsByName.find(std::string(name));
  if (it == prog_->functionsByName.end()) throwError(errc::Value, "no function named '" + std::string(name) + "'");
  int best = -1;
  for (int f : it->second) {
    const FunctionProto& fp = prog_->program.functions[f];
    if (fp.numParams != nargs) continue;
    const std::vector<Type>& params = prog_->functionParamTypes[static_cast<size_t>(f)];
    bool ok = true;
    for (int i = 0; i < nargs && ok; ++i) {
      const Type& t = params[static_cast<size_t>(i)];
      {
        const Value& a = args[i];
        switch (t.kind) {
          case TypeKind::Int: ok = a.isInt(); break;
          case TypeKind::Double: ok = a.isNumber(); break;
          case TypeKind::Bool: ok = a.isBool(); break;
          case TypeKind::String: ok = a.isKind(ObjKind::String); break;
          case TypeKind::Array: ok = a.isKind(ObjKind::Array) || a.isKind(ObjKind::Collection); break;
          case TypeKind::Collection: ok = a.isKind(ObjKind::Collection) || a.isKind(ObjKind::Array); break;
          case TypeKind::Table: ok = a.isKind(ObjKind::Table); break;
          default: break;
        }
      }
    }
    if (ok) {
      best = f;
      break;
    }
  }
  if (best < 0)
    throwError(errc::Type, "function '" + std::string(name) + "' does not take " + std::to_string(nargs) +
                               " argument(s) of these types");
  return best;
}

bool VM::hasFunction(std::string_view name, int nargs) const {
  auto it = prog_->functionsByName.find(std::string(name));
  if (it == prog_->functionsByName.end()) return false;
  for (int f : it->second)
    if (prog_->program.functions[f].numParams == nargs) return true;
  return false;
}

Value VM::callByName(std::string_view name, const Value* args, int nargs) {
  return invokeFromNative(resolveByName(name, args, nargs), args, nargs, true);
}

NativeContext::FunctionRef VM::resolveFunction(std::string_view name, const Value* args, int nargs) {
  const int f = resolveByName(name, args, nargs);  // raises the errors callByName would
  int sameArity = 0;
  for (int g : prog_->functionsByName.find(std::string(name))->second)
    sameArity += prog_->program.functions[static_cast<size_t>(g)].numParams == nargs;
  return FunctionRef{sameArity == 1 ? f : -1};
}

Value VM::callFunction(const FunctionRef& f, std::string_view name, const Value* args, int nargs) {
  if (f.index < 0 || prog_->program.functions[static_cast<size_t>(f.index)].numParams != nargs)
    return callByName(name, args, nargs);
  return invokeFromNative(f.index, args, nargs, true);
}

Value VM::callNativeProfiled(int k, Value* args, int n) {
  struct Timer {  // counts the call also when the native throws
    NativeTime& t;
    std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
    ~Timer() {
      ++t.calls;
      t.ns += std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start).count();
    }
  } timer{nativeTimes_[static_cast<size_t>(k)]};
  return prog_->natives[static_cast<size_t>(k)](*this, args, n);
}

Value VM::callMethodDynamic(const std::string& name, Value* args, int nargs) {
  const Value& recv = args[0];
  if (recv.isKind(ObjKind::Special)) {
    const SpecialObject* so = recv.as<SpecialObject>();
    auto it = prog_->functionsByName.find(so->layout->name + "." + name);
    if (it != prog_->functionsByName.end()) {
      for (int f : it->second)
        if (prog_->program.functions[f].numParams == nargs) {
          return invokeFromNative(f, args, nargs, true);
        }
    }
    throwError(errc::Type, "special '" + so->layout->name + "' has no method '" + name + "' taking " +
                               std::to_string(nargs - 1) + " argument(s)");
  }
  std::string recvName = runtimeTypeName(recv);
  if (recvName == "none") throwError(errc::Type, "cannot call method '" + name + "' on none");
  size_t lt = recvName.find('<');
  if (lt != std::string::npos) recvName.resize(lt);
  const LinkedProgram::MethodIndex& methods = prog_->methodIndex();
  auto it = methods.byKey.find(recvName + "." + name);
  if (it == methods.byKey.end())
    throwError(errc::Type, "values of type " + recvName + " have no method '" + name + "'");
  const auto& fns = prog_->registry->functions();
  for (int idx : it->second) {
    const std::vector<Type>& ps = methods.params[idx];
    bool variadic = methods.variadic[idx];
    int given = nargs - 1;
    size_t fixed = variadic ? ps.size() - 1 : ps.size();
    if (variadic ? given < static_cast<int>(fixed) : given != static_cast<int>(ps.size())) continue;
    bool ok = true;
    for (int i = 0; i < given && ok; ++i) {
      const Type& t = static_cast<size_t>(i) < fixed ? ps[i] : ps.back();
      const Value& a = args[i + 1];
      switch (t.kind) {
        case TypeKind::Int: ok = a.isInt(); break;
        case TypeKind::Double: case TypeKind::Number: ok = a.isNumber(); break;
        case TypeKind::Bool: ok = a.isBool(); break;
        case TypeKind::String: ok = a.isKind(ObjKind::String); break;
        case TypeKind::Array: ok = a.isKind(ObjKind::Array); break;
        case TypeKind::Collection: ok = a.isKind(ObjKind::Collection); break;
        case TypeKind::Table: ok = a.isKind(ObjKind::Table); break;
        default: break;
      }
    }
    if (!ok) continue;
    std::vector<Value> conv(args, args + nargs);
    for (int i = 0; i < given; ++i) {
      const Type& t = static_cast<size_t>(i) < fixed ? ps[i] : ps.back();
      if (t.is(TypeKind::Double) && conv[i + 1].isInt()) conv[i + 1] = Value::number(static_cast<double>(conv[i + 1].asInt()));
    }
    sp_ += 0;
    return fns[idx].fn(*this, conv.data(), nargs);
  }
  throwError(errc::Type, "method '" + recvName + "." + name + "' does not take these " +
                             std::to_string(nargs - 1) + " argument(s)");
}

std::string VM::cacheKeyOf(const Value* args, int n) const {
  std::string k;
  for (int i = 0; i < n; ++i) appendValueKey(k, args[i]);  // by value, deep (docs: cached)
  return k;
}

// ---------------------------------------------------------------- runtime type checks

static std::string describeValueType(const Value& v) {
  if (v.isKind(ObjKind::Array)) {
    const ArrayObject* a = v.as<ArrayObject>();
    std::string s = std::string("array<") + dtypeName(a->dtype) + ",{";
    for (size_t i = 0; i < a->shape.size(); ++i) s += (i ? "," : "") + std::to_string(a->shape[i]);
    return s + "}>";
  }
  return runtimeTypeName(v);
}

static Value collectionToArray(const CollectionObject& c, ElemType want) {
  bool allInt = true, allBool = true, allNum = true;
  for (const Value& v : c.items) {
    if (!v.isInt()) allInt = false;
    if (!v.isBool()) allBool = false;
    if (!v.isNumber()) allNum = false;
  }
  DType dt;
  if (want == ElemType::Double) dt = DType::Double;
  else if (want == ElemType::Int) dt = DType::Int;
  else if (want == ElemType::Bool) dt = DType::Bool;
  else if (c.items.empty()) dt = DType::Double;
  else if (allBool) dt = DType::Bool;
  else if (allInt) dt = DType::Int;
  else if (allNum) dt = DType::Double;
  else throwError(errc::Type, "cannot convert a collection with non-numeric elements to an array");
  auto arr = makeArray(dt, {static_cast<int64_t>(c.items.size())});
  for (size_t i = 0; i < c.items.size(); ++i) {
    const Value& v = c.items[i];
    if (dt == DType::Double) {
      if (!v.isNumber()) throwError(errc::Type, "cannot convert " + runtimeTypeName(v) + " element to double");
      arr->d[i] = v.toDouble();
    } else if (dt == DType::Int) {
      if (!v.isInt()) throwError(errc::Type, "cannot convert " + runtimeTypeName(v) + " element to int");
      arr->i[i] = v.asInt();
    } else {
      if (!v.isBool()) throwError(errc::Type, "cannot convert " + runtimeTypeName(v) + " element to bool");
      arr->b[i] = v.asBool();
    }
  }
  return arr.value();
}

Value VM::checkType(Value v, const Type& t) const {
  auto fail = [&]() -> Value {
    throwError(errc::Type, "cannot convert " + describeValueType(v) + " to " + typeToString(t));
  };
  switch (t.kind) {
    case TypeKind::Any: case TypeKind::Invalid: return v;
    case TypeKind::Int: return v.isInt() ? v : fail();
    case TypeKind::Double:
      if (v.isDouble()) return v;
      if (v.isInt()) return Value::number(static_cast<double>(v.asInt()));
      return fail();
    case TypeKind::Number: return v.isNumber() ? v : fail();
    case TypeKind::Bool: return v.isBool() ? v : fail();
    case TypeKind::None: return v.isNone() ? v : fail();
    case TypeKind::String: return v.isKind(ObjKind::String) || v.isNone() ? v : fail();
    case TypeKind::Table: return v.isKind(ObjKind::Table) || v.isNone() ? v : fail();
    case TypeKind::Error: return v.isKind(ObjKind::Error) || v.isNone() ? v : fail();
    case TypeKind::Collection:
      if (v.isKind(ObjKind::Collection) || v.isNone()) return v;
      if (v.isKind(ObjKind::Array)) {
        const ArrayObject* a = v.as<ArrayObject>();
        auto c = makeCollection();
        if (a->rank() == 1) {
          for (int64_t i = 0; i < a->size(); ++i) c->items.push_back(a->get(i));
        } else {
          int64_t rows = a->shape[0], per = a->size() / std::max<int64_t>(rows, 1);
          for (int64_t r = 0; r < rows; ++r) {
            std::vector<int64_t> sub(a->shape.begin() + 1, a->shape.end());
            auto row = makeArray(a->dtype, sub);
            for (int64_t k = 0; k < per; ++k) row->set(k, a->get(r * per + k));
            c->items.push_back(row.value());
          }
        }
        return c.value();
      }
      return fail();
    case TypeKind::Array: {
      if (v.isNone()) return v;
      Value arr = v;
      if (v.isKind(ObjKind::Collection)) arr = collectionToArray(*v.as<CollectionObject>(), t.elem);
      if (!arr.isKind(ObjKind::Array)) return fail();
      const ArrayObject* a = arr.as<ArrayObject>();
      ElemType have = a->dtype == DType::Double ? ElemType::Double : a->dtype == DType::Int ? ElemType::Int : ElemType::Bool;
      if (t.elem != ElemType::Unknown && t.elem != have) {
        // an empty collection/array converts to any element type
        if (a->size() == 0) return makeArray(t.elem == ElemType::Int ? DType::Int : t.elem == ElemType::Bool ? DType::Bool : DType::Double, {0}).value();
        v = arr;
        return fail();
      }
      if (t.rank >= 0 && a->rank() != t.rank) {
        v = arr;
        return fail();
      }
      for (size_t i = 0; i < t.shape.size() && i < a->shape.size(); ++i)
        if (t.shape[i] >= 0 && t.shape[i] != a->shape[i]) {
          throwError(errc::Value, "shape mismatch: expected " + typeToString(t) + ", got " + describeValueType(arr));
        }
      return arr;
    }
    case TypeKind::Special:
      if (v.isNone()) return v;
      if (v.isKind(ObjKind::Special) && v.as<SpecialObject>()->layout->name == t.name) return v;
      return fail();
    case TypeKind::Native: {
      if (v.isNone()) return v;
      if (!v.isKind(ObjKind::Native)) return fail();
      // A family name (no parameter) accepts every member: fdmGrid takes fdmGrid<2>.
      const NativeType& have = *v.as<NativeObject>()->type;
      const bool family = t.name.find('<') == std::string::npos;
      return (family ? t.name == have.family : t.name == have.name()) ? v : fail();
    }
    default: return v;
  }
}

// ---------------------------------------------------------------- errors

void VM::captureTrace(ErrorObject& e) {
  if (!e.trace.empty()) return;
  const Program& p = prog_->program;
  for (size_t i = frames_.size(); i-- > 0;) {
    const Frame& f = frames_[i];
    TraceFrame tf;
    tf.function = f.proto->name;
    int pc = static_cast<int>(f.ip - f.code) - 1;
    const SourceLoc* best = nullptr;
    for (const SourceLoc& l : f.proto->locs) {
      if (l.pc > pc) break;
      best = &l;
    }
    if (best) {
      if (best->file >= 0 && best->file < static_cast<int>(p.files.size())) tf.file = p.files[best->file].path;
      tf.line = best->line;
      tf.col = best->col;
    }
    e.trace.push_back(std::move(tf));
  }
}

std::string VM::formatError(const ErrorObject& e, const Program& p) {
  std::string out;
  if (!e.trace.empty() && e.trace[0].line > 0)
    out += e.trace[0].file + ":" + std::to_string(e.trace[0].line) + ":" + std::to_string(e.trace[0].col) + ": ";
  out += e.category + ": " + e.message + "\n";
  // A run of identical frames (deep recursion) prints three times and then a count, as
  // Python does: a stack overflow's trace is not 10000 lines.
  constexpr int kShownRepeats = 3;
  int repeats = 0;
  auto endRun = [&] {
    if (repeats > kShownRepeats) {
      const int more = repeats - kShownRepeats;
      out += "  [Previous line repeated " + std::to_string(more) + " more time" + (more == 1 ? "" : "s") + "]\n";
    }
    repeats = 0;
  };
  for (size_t k = 0; k < e.trace.size(); ++k) {
    const TraceFrame& f = e.trace[k];
    if (k > 0) {
      const TraceFrame& prev = e.trace[k - 1];
      const bool same = f.function == prev.function && f.file == prev.file && f.line == prev.line && f.col == prev.col;
      if (!same) endRun();
    }
    if (++repeats > kShownRepeats) continue;
    out += "  at " + f.function;
    if (f.line > 0) out += " (" + f.file + ":" + std::to_string(f.line) + ":" + std::to_string(f.col) + ")";
    out += "\n";
    if (f.line > 0) {
      for (const SourceFile& sf : p.files) {
        if (sf.path != f.file) continue;
        size_t pos = 0;
        for (int l = 1; l < f.line && pos != std::string::npos; ++l) {
          pos = sf.text.find('\n', pos);
          if (pos != std::string::npos) ++pos;
        }
        if (pos == std::string::npos) break;
        size_t end = sf.text.find('\n', pos);
        std::string line = sf.text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
        size_t first = line.find_first_not_of(" \t");
        if (first != std::string::npos) out += "    " + std::to_string(f.line) + " | " + line.substr(first) + "\n";
        break;
      }
    }
  }
  endRun();
  return out;
}

bool VM::handleError(ThrownError& ex, size_t entryDepth, Value*& sp) {
  ErrorObject& e = *ex.error;
  captureTrace(e);
  bool catchable = e.category != errc::Interrupt;
  if (catchable && !handlers_.empty() && handlers_.back().frame >= entryDepth) {
    Handler h = handlers_.back();
    handlers_.pop_back();
    for (Value* p = h.sp; p < sp; ++p) *p = Value();
    for (size_t i = frames_.size(); i-- > h.frame + 1;) delete frames_[i].cacheKey;
    frames_.resize(h.frame + 1);
    sp = h.sp;
    *sp++ = ex.error.value();
    frames_.back().ip = h.target;
    return true;
  }
  // not ours: unwind this execute's frames and let the caller see it
  Value* base = frames_.size() > entryDepth ? frames_[entryDepth].base : sp;
  for (Value* p = base; p < sp; ++p) *p = Value();
  while (!handlers_.empty() && handlers_.back().frame >= entryDepth) handlers_.pop_back();
  for (size_t i = frames_.size(); i-- > entryDepth;) delete frames_[i].cacheKey;
  frames_.resize(entryDepth);
  sp = base;
  sp_ = base;
  return false;
}

// ---------------------------------------------------------------- parallelism

void VM::parallelFor(int64_t n, const std::function<void(NativeContext&, int64_t, int64_t)>& body) {
  flushOutput();
  int T = opts_.threads;
  if (T <= 1 || n < 2) {
    struct Serial {  // restores the count however body ends
      int& depth;
      explicit Serial(int& d) : depth(d) { ++depth; }
      ~Serial() { --depth; }
    } serial(serialParallel_);
    body(*this, 0, n);
    return;
  }
  if (T > n) T = static_cast<int>(n);
  std::vector<std::unique_ptr<VM>> workers;
  for (int k = 0; k < T; ++k) {
    VMOptions wo;
    wo.threads = 1;
    wo.maxFrames = opts_.maxFrames;
    wo.stackSlots = std::max<size_t>(opts_.stackSlots / 8, 1 << 14);
    wo.scriptPath = opts_.scriptPath;
    wo.interrupt = opts_.interrupt;
    wo.maxTicks = opts_.maxTicks;
    workers.push_back(std::unique_ptr<VM>(new VM(prog_, wo, globals_, true)));
  }
  std::vector<std::exception_ptr> errors(T);
  auto runChunk = [&](int k) {
    int64_t b = n * k / T, e = n * (k + 1) / T;
    try {
      body(*workers[k], b, e);
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  {
    SharedObjectsScope shared;
    runOnPool(T, runChunk);
  }
  // output of each chunk in chunk order, then the error of the lowest failing chunk
  for (int k = 0; k < T; ++k) {
    outBuf_ += workers[k]->outBuf_;
    workers[k]->outBuf_.clear();
  }
  for (int k = 0; k < T; ++k)
    if (errors[k]) std::rethrow_exception(errors[k]);
}

void VM::runParfor(int function, int64_t lo, int64_t hi, bool inclusive, int64_t step, const Value* caps,
                   int ncap) {
  if (step == 0) throwError(errc::Value, "for step must not be zero");
  // Iteration count in unsigned arithmetic: hi - lo and the values near the int limits must
  // not wrap (a range ending at 9223372036854775807 used to run no iteration).
  const bool up = step > 0;
  if (up ? (inclusive ? hi < lo : hi <= lo) : (inclusive ? hi > lo : hi >= lo)) return;
  const uint64_t span = up ? static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo)
                           : static_cast<uint64_t>(lo) - static_cast<uint64_t>(hi);
  const uint64_t ustep = up ? static_cast<uint64_t>(step) : uint64_t{0} - static_cast<uint64_t>(step);
  const uint64_t ucount = (inclusive ? span : span - 1) / ustep + 1;
  if (ucount > static_cast<uint64_t>(INT64_MAX)) throwError(errc::Value, "parfor range has too many iterations");
  const auto count = static_cast<int64_t>(ucount);
  // lo + k*step for 0 <= k < count is a value of the range, so it fits; computed modulo 2^64
  // because k*step alone may not
  auto at = [lo, step](int64_t k) {
    return arith::add(lo, arith::mul(k, step));
  };
  std::vector<Value> capture(caps, caps + ncap);
  parallelFor(count, [&](NativeContext& ctx, int64_t b, int64_t e) {
    // one call per chunk: the body function loops from its first through its last value
    VM& vm = static_cast<VM&>(ctx);
    std::vector<Value> args(3 + ncap);
    args[0] = Value::integer(at(b));
    args[1] = Value::integer(at(e - 1));
    args[2] = Value::integer(step);
    for (int i = 0; i < ncap; ++i) args[3 + i] = capture[i];
    vm.invokeFromNative(function, args.data(), 3 + ncap);
  });
}

}  // namespace tg
