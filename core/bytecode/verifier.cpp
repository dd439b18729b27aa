#include "bytecode/verifier.h"

#include <algorithm>
#include <cstring>
#include <deque>
#include <vector>

namespace tg {

namespace {

bool isForLoopOp(Op op) {
  switch (op) {
    case Op::FOR_PREP:
    case Op::FOR_LOOP:
    case Op::FOR_PREP_INCL:
    case Op::FOR_LOOP_INCL:
    case Op::FOR_PREP_D:
    case Op::FOR_LOOP_D:
    case Op::FOR_PREP_INCL_D:
    case Op::FOR_LOOP_INCL_D: return true;
    default: return false;
  }
}

// var, limit, step; double loops also keep start and the iteration count k.
int forLoopSlots(Op op) {
  return op == Op::FOR_PREP_D || op == Op::FOR_LOOP_D || op == Op::FOR_PREP_INCL_D ||
                 op == Op::FOR_LOOP_INCL_D
             ? 5
             : 3;
}

constexpr int32_t kNumBinOps = static_cast<int32_t>(BinOp::Or) + 1;
constexpr int32_t kNumUnOps = static_cast<int32_t>(UnOp::Not) + 1;
constexpr int32_t kNumDtypes = 3;

class FunctionVerifier {
 public:
  FunctionVerifier(const Program& p, int index) : p_(p), index_(index), f_(p.functions[index]) {
    label_ = "function " + (f_.name.empty() ? "#" + std::to_string(index) : f_.name);
  }

  void run() {
    header();
    const size_t n = f_.code.size();
    if (n > static_cast<size_t>(INT32_MAX)) fail("code too large");
    // Pass 1: instruction boundaries.
    std::vector<bool> start(n + 1, false);
    start[n] = true;
    for (size_t pc = 0; pc < n;) {
      const int32_t word = f_.code[pc];
      if (word < 0 || word >= static_cast<int32_t>(Op::COUNT_))
        failAt(pc, "invalid opcode " + std::to_string(word));
      const Op op = static_cast<Op>(word);
      const size_t count = static_cast<size_t>(opOperandCount(op));
      if (count > n - pc - 1)
        failAt(pc, std::string(opInfo(op).name) + " needs " + std::to_string(count) +
                       " operand(s) but only " + std::to_string(n - pc - 1) +
                       " word(s) remain in the code");
      start[pc] = true;
      pc += 1 + count;
    }
    // Pass 2: operands.
    for (size_t pc = 0; pc < n;) {
      const Op op = static_cast<Op>(f_.code[pc]);
      const OpInfo& info = opInfo(op);
      const char* kinds = info.operands;
      for (size_t k = 0; kinds[k]; ++k) operand(pc, op, k, kinds[k], f_.code[pc + 1 + k], start);
      if (isForLoopOp(op)) {
        const int64_t base = f_.code[pc + 1];
        const int64_t last = base + forLoopSlots(op) - 1;
        if (last >= f_.numLocals)
          failAt(pc, std::string(info.name) + " uses locals L" + std::to_string(base) + "..L" +
                         std::to_string(last) + " but the function has " +
                         std::to_string(f_.numLocals) + " local(s)");
      }
      pc += 1 + opOperandCount(op);
    }
    flow();
    locs();
  }

 private:
  const Program& p_;
  int index_;
  const FunctionProto& f_;
  std::string label_;

  [[noreturn]] void fail(const std::string& msg) const {
    throw VerifyError(label_ + ": " + msg, index_, -1);
  }
  [[noreturn]] void failAt(size_t pc, const std::string& msg) const {
    throw VerifyError(label_ + " pc " + std::to_string(pc) + ": " + msg, index_,
                      static_cast<int>(pc));
  }

  void header() const {
    if (f_.numParams < 0) fail("negative numParams " + std::to_string(f_.numParams));
    if (f_.numLocals > kMaxLocals)
      fail("numLocals " + std::to_string(f_.numLocals) + " exceeds the limit " +
           std::to_string(kMaxLocals));
    if (f_.numParams > f_.numLocals)
      fail("numParams " + std::to_string(f_.numParams) + " > numLocals " +
           std::to_string(f_.numLocals));
    if (f_.maxStack < 0 || f_.maxStack > kMaxStack)
      fail("maxStack " + std::to_string(f_.maxStack) + " out of range 0.." +
           std::to_string(kMaxStack));
    const bool fileOk = p_.files.empty() ? f_.file == 0
                                         : (f_.file >= 0 && static_cast<size_t>(f_.file) < p_.files.size());
    if (!fileOk)
      fail("file index " + std::to_string(f_.file) + " out of range (" +
           std::to_string(p_.files.size()) + " file(s))");
    if (f_.line < 0) fail("negative line " + std::to_string(f_.line));
  }

  void index(size_t pc, const char* what, char kind, int32_t v, size_t size) const {
    if (v < 0 || static_cast<size_t>(v) >= size)
      failAt(pc, std::string(what) + " operand " + kind + std::to_string(v) +
                     " out of range (" + std::to_string(size) + " entr" +
                     (size == 1 ? "y" : "ies") + ")");
  }

  void operand(size_t pc, Op op, size_t k, char kind, int32_t v,
               const std::vector<bool>& start) const {
    const std::string opName = opInfo(op).name;
    switch (kind) {
      case 'L':
        if (v < 0 || v >= f_.numLocals)
          failAt(pc, opName + ": local L" + std::to_string(v) + " out of range (function has " +
                         std::to_string(f_.numLocals) + " local(s))");
        break;
      case 'G': index(pc, (opName + ": global").c_str(), 'G', v, p_.globals.size()); break;
      case 'K': index(pc, (opName + ": constant").c_str(), 'K', v, p_.constants.size()); break;
      case 'S': index(pc, (opName + ": string").c_str(), 'S', v, p_.strings.size()); break;
      case 'F': index(pc, (opName + ": function").c_str(), 'F', v, p_.functions.size()); break;
      case 'N': index(pc, (opName + ": native").c_str(), 'N', v, p_.natives.size()); break;
      case 'T': index(pc, (opName + ": type").c_str(), 'T', v, p_.types.size()); break;
      case 'P': index(pc, (opName + ": special").c_str(), 'P', v, p_.specials.size()); break;
      case 'J':
        if (v < 0 || static_cast<size_t>(v) >= start.size() || !start[static_cast<size_t>(v)])
          failAt(pc, opName + ": jump target " + std::to_string(v) +
                         " is not an instruction start (code size " +
                         std::to_string(f_.code.size()) + ")");
        break;
      case 'I': break;
      case 'C':
        if (v < 0 || v > kMaxCount)
          failAt(pc, opName + ": count " + std::to_string(v) + " out of range 0.." +
                         std::to_string(kMaxCount));
        break;
      case 'O': {
        const int32_t limit = op == Op::UNARY ? kNumUnOps : kNumBinOps;
        if (v < 0 || v >= limit)
          failAt(pc, opName + ": invalid " + (op == Op::UNARY ? "unary" : "binary") +
                         " operator code " + std::to_string(v));
        break;
      }
      case 'D':
        if (v < 0 || v >= kNumDtypes)
          failAt(pc, opName + ": invalid dtype " + std::to_string(v));
        break;
      default:
        failAt(pc, opName + ": unknown operand kind '" + std::string(1, kind) + "' (operand " +
                       std::to_string(k) + ")");
    }
  }


  // ---- pass 3: abstract interpretation over every path from pc 0.
  //
  // The state at an instruction start is the operand-stack depth, the number of open TRY
  // regions of this frame, and the kinds of the top kKindWindow slots where the bytecode
  // fixes them (a PUSH_INT, the result of ADD_I, ...; Any otherwise, e.g. a LOAD_LOCAL or a
  // call's result). Every path must reach an instruction with the same depth and try
  // depth; kinds merge to Any. Typed opcodes whose operand kind is known to be wrong are
  // rejected; those on Any operands are made memory-safe by the VM instead (see
  // docs/architecture.md, "The verifier").
  enum class Kind : uint8_t { Any, Int, Double, Bool, None, String, Object };
  static constexpr int kKindWindow = 8;
  struct State {
    int64_t depth = -1;  // -1: not reached yet
    int32_t tryDepth = 0;
    Kind kinds[kKindWindow] = {};  // kinds[0] is the top of the stack
  };

  static const char* kindName(Kind k) {
    switch (k) {
      case Kind::Any: return "a value";
      case Kind::Int: return "an int";
      case Kind::Double: return "a double";
      case Kind::Bool: return "a bool";
      case Kind::None: return "none";
      case Kind::String: return "a string";
      case Kind::Object: return "an object";
    }
    return "?";
  }

  Kind constKind(int32_t k) const {
    switch (p_.constants[static_cast<size_t>(k)].kind) {
      case Constant::Kind::Int: return Kind::Int;
      case Constant::Kind::Double: return Kind::Double;
      case Constant::Kind::String: return Kind::String;
    }
    return Kind::Any;
  }

  // Operand `i` from the top (0 = top) must be of kind `want` unless unknown.
  void need(size_t pc, const State& s, int i, Kind want) const {
    const Kind k = i < kKindWindow ? s.kinds[i] : Kind::Any;
    if (k != Kind::Any && k != want)
      failAt(pc, std::string(opInfo(static_cast<Op>(f_.code[pc])).name) + " needs " + kindName(want) +
                     (i == 0 ? " on top of the stack" : " at stack slot top-" + std::to_string(i)) +
                     " but finds " + kindName(k));
  }

  // Checks the typed operands of the instruction at pc; returns the kind of what it pushes
  // (for one push; DUP and ERROR_MATCH are handled by the caller).
  Kind typedOperands(size_t pc, Op op, const State& s) const {
    const int32_t* a = &f_.code[pc + 1];
    switch (op) {
      case Op::ADD_I: case Op::SUB_I: case Op::MUL_I: case Op::DIV_I: case Op::MOD_I: case Op::POW_I:
        need(pc, s, 0, Kind::Int); need(pc, s, 1, Kind::Int); return Kind::Int;
      case Op::LT_I: case Op::LE_I: case Op::GT_I: case Op::GE_I: case Op::EQ_I: case Op::NE_I:
        need(pc, s, 0, Kind::Int); need(pc, s, 1, Kind::Int); return Kind::Bool;
      case Op::ADD_D: case Op::SUB_D: case Op::MUL_D: case Op::DIV_D: case Op::MOD_D: case Op::POW_D:
        need(pc, s, 0, Kind::Double); need(pc, s, 1, Kind::Double); return Kind::Double;
      case Op::LT_D: case Op::LE_D: case Op::GT_D: case Op::GE_D: case Op::EQ_D: case Op::NE_D:
        need(pc, s, 0, Kind::Double); need(pc, s, 1, Kind::Double); return Kind::Bool;
      case Op::EQ_B: case Op::NE_B: need(pc, s, 0, Kind::Bool); need(pc, s, 1, Kind::Bool); return Kind::Bool;
      case Op::NEG_I: need(pc, s, 0, Kind::Int); return Kind::Int;
      case Op::NEG_D: need(pc, s, 0, Kind::Double); return Kind::Double;
      case Op::I2D: need(pc, s, 0, Kind::Int); return Kind::Double;
      case Op::NOT: need(pc, s, 0, Kind::Bool); return Kind::Bool;
      case Op::JUMP_IF_FALSE: case Op::JUMP_IF_TRUE: need(pc, s, 0, Kind::Bool); return Kind::Any;
      case Op::ADD_TO_LOCAL_I: need(pc, s, 0, Kind::Int); return Kind::Any;
      case Op::ADD_TO_LOCAL_D: need(pc, s, 0, Kind::Double); return Kind::Any;
      case Op::ADD_K_D: case Op::SUB_K_D: case Op::MUL_K_D: case Op::DIV_K_D:
        if (constKind(a[0]) != Kind::Double)
          failAt(pc, std::string(opInfo(op).name) + ": constant K" + std::to_string(a[0]) +
                         " is not a double");
        need(pc, s, 0, Kind::Double);
        return Kind::Double;
      case Op::PUSH_INT: case Op::ADD_LL_I: case Op::SUB_LL_I: case Op::MUL_LL_I: case Op::ADD_LK_I:
      case Op::SUB_LK_I: case Op::MUL_LK_I: case Op::MOD_LK_I: case Op::ITER_LEN: return Kind::Int;
      case Op::ADD_LL_D: case Op::SUB_LL_D: case Op::MUL_LL_D: return Kind::Double;
      case Op::PUSH_TRUE: case Op::PUSH_FALSE: case Op::TRUTH: return Kind::Bool;
      case Op::PUSH_NONE: return Kind::None;
      case Op::PUSH_CONST: return constKind(a[0]);
      case Op::CONCAT: return Kind::String;
      case Op::NEW_SPECIAL: case Op::BUILD_ARRAY: case Op::BUILD_ARRAY_DYN: case Op::BUILD_VECTOR:
      case Op::BUILD_TABLE: case Op::STACK_ROWS: return Kind::Object;
      default: return Kind::Any;
    }
  }

  static bool ticks(Op op) {  // the opcodes whose jumps poll the interrupt flag and the budget
    switch (op) {
      case Op::JUMP: case Op::FOR_LOOP: case Op::FOR_LOOP_INCL: case Op::FOR_LOOP_D:
      case Op::FOR_LOOP_INCL_D: return true;
      default: return false;
    }
  }

  static bool endsFlow(Op op) {  // no fall-through successor
    switch (op) {
      case Op::JUMP: case Op::RETURN: case Op::RETURN_NONE: case Op::MISSING_RETURN:
      case Op::THROW: case Op::RETHROW: return true;
      default: return false;
    }
  }

  void flow() {
    const size_t n = f_.code.size();
    if (n == 0) fail("empty code (a function must end in a return)");
    std::vector<State> at(n);
    std::deque<size_t> work;
    auto merge = [&](size_t from, size_t to, const State& s) {
      if (to == n) failAt(from, "control falls off the end of the code");
      State& t = at[to];
      if (t.depth < 0) {
        t = s;
        work.push_back(to);
        return;
      }
      if (t.depth != s.depth)
        failAt(from, "stack depth " + std::to_string(s.depth) + " on this path to pc " + std::to_string(to) +
                         ", " + std::to_string(t.depth) + " on another");
      if (t.tryDepth != s.tryDepth)
        failAt(from, std::to_string(s.tryDepth) + " open try region(s) on this path to pc " + std::to_string(to) +
                         ", " + std::to_string(t.tryDepth) + " on another");
      bool changed = false;
      for (int i = 0; i < kKindWindow; ++i)
        if (t.kinds[i] != s.kinds[i] && t.kinds[i] != Kind::Any) {
          t.kinds[i] = Kind::Any;
          changed = true;
        }
      if (changed) work.push_back(to);
    };
    at[0].depth = 0;
    work.push_back(0);
    while (!work.empty()) {
      const size_t pc = work.front();
      work.pop_front();
      const State s = at[pc];
      const Op op = static_cast<Op>(f_.code[pc]);
      const OpInfo& info = opInfo(op);
      const int nops = opOperandCount(op);
      const int32_t* a = &f_.code[pc + 1];
      const StackEffect e = opStackEffect(op, a, nops);
      if (s.depth < e.pops)
        failAt(pc, std::string("stack underflow: ") + info.name + " pops " + std::to_string(e.pops) +
                       " value(s) but the stack holds " + std::to_string(s.depth));
      const Kind pushed = typedOperands(pc, op, s);
      State out = s;
      out.depth = s.depth - e.pops + e.pushes;
      if (out.depth > f_.maxStack)
        failAt(pc, std::string("stack overflow: ") + info.name + " leaves " + std::to_string(out.depth) +
                       " value(s) on the stack, above the function's maxStack " + std::to_string(f_.maxStack));
      // the kinds window: drop the pops, push the results
      Kind shifted[kKindWindow];
      for (int i = 0; i < kKindWindow; ++i) {
        const int64_t from = i - e.pushes + e.pops;  // index in s.kinds of new slot i
        shifted[i] = i < e.pushes ? Kind::Any : (from < kKindWindow ? s.kinds[from] : Kind::Any);
      }
      if (e.pushes == 1) shifted[0] = pushed;
      if (op == Op::DUP) shifted[0] = shifted[1] = s.kinds[0];
      if (op == Op::ERROR_MATCH) {
        shifted[0] = Kind::Bool;
        shifted[1] = s.kinds[0];
      }
      std::memcpy(out.kinds, shifted, sizeof shifted);

      switch (op) {
        case Op::CALL: {
          const FunctionProto& callee = p_.functions[static_cast<size_t>(a[0])];
          if (a[1] != callee.numParams)
            failAt(pc, "CALL passes " + std::to_string(a[1]) + " argument(s) to " + callee.name + ", which takes " +
                           std::to_string(callee.numParams));
          break;
        }
        case Op::PARFOR: {
          const FunctionProto& body = p_.functions[static_cast<size_t>(a[0])];
          if (static_cast<int64_t>(a[1]) + 3 != body.numParams)
            failAt(pc, "PARFOR passes 3 + " + std::to_string(a[1]) + " argument(s) to " + body.name +
                           ", which takes " + std::to_string(body.numParams));
          break;
        }
        case Op::END_TRY:
          if (s.tryDepth < 1) failAt(pc, "END_TRY without an open TRY in this function");
          out.tryDepth = s.tryDepth - 1;
          break;
        default: break;
      }

      // jump targets (verified to be instruction starts or the end of the code)
      for (int k = 0; k < nops; ++k) {
        if (info.operands[k] != 'J') continue;
        const size_t target = static_cast<size_t>(a[k]);
        if (target <= pc && !ticks(op))
          failAt(pc, std::string(info.name) + " jumps back to pc " + std::to_string(target) +
                         " (only JUMP and FOR_LOOP may close a loop: they poll for interrupts)");
        if (op == Op::TRY) {
          State h = s;  // the VM enters the handler with the caught error pushed, the region closed
          h.depth = s.depth + 1;
          if (h.depth > f_.maxStack)
            failAt(pc, "stack overflow: the handler at pc " + std::to_string(target) + " starts with " +
                           std::to_string(h.depth) + " value(s), above the function's maxStack " +
                           std::to_string(f_.maxStack));
          std::memmove(h.kinds + 1, s.kinds, sizeof(Kind) * (kKindWindow - 1));
          h.kinds[0] = Kind::Object;
          merge(pc, target, h);
        } else {
          merge(pc, target, out);
        }
      }
      if (op == Op::TRY) {
        if (s.tryDepth >= kMaxCount) failAt(pc, "TRY regions nested deeper than " + std::to_string(kMaxCount));
        out.tryDepth = s.tryDepth + 1;
      }
      if (op != Op::JUMP && !endsFlow(op)) merge(pc, pc + 1 + static_cast<size_t>(nops), out);
    }
  }

  void locs() const {
    for (size_t i = 0; i < f_.locs.size(); ++i) {
      const SourceLoc& l = f_.locs[i];
      const std::string where = "locs[" + std::to_string(i) + "]";
      if (l.pc < 0 || static_cast<size_t>(l.pc) > f_.code.size())
        fail(where + ": pc " + std::to_string(l.pc) + " outside the code (size " +
             std::to_string(f_.code.size()) + ")");
      if (i > 0 && l.pc < f_.locs[i - 1].pc)
        fail(where + ": pc " + std::to_string(l.pc) + " not sorted (previous entry has pc " +
             std::to_string(f_.locs[i - 1].pc) + ")");
      if (l.file < 0 || static_cast<size_t>(l.file) >= p_.files.size())
        fail(where + ": file index " + std::to_string(l.file) + " out of range (" +
             std::to_string(p_.files.size()) + " file(s))");
      if (l.line < 0 || l.col < 0)
        fail(where + ": negative line/column " + std::to_string(l.line) + ":" +
             std::to_string(l.col));
    }
  }
};

[[noreturn]] void failProgram(const std::string& msg) { throw VerifyError("program: " + msg); }

bool validFunction(const Program& p, int32_t f) {
  return f >= 0 && static_cast<size_t>(f) < p.functions.size();
}

}  // namespace

void verifyProgram(const Program& p) {
  for (size_t i = 0; i < p.constants.size(); ++i) {
    const auto k = static_cast<int>(p.constants[i].kind);
    if (k < 0 || k > static_cast<int>(Constant::Kind::String))
      failProgram("constant K" + std::to_string(i) + " has invalid kind " + std::to_string(k));
  }
  for (size_t i = 0; i < p.specials.size(); ++i) {
    const SpecialProto& s = p.specials[i];
    if (s.fieldTypes.size() != s.fields.size())
      failProgram("special P" + std::to_string(i) + " (" + s.name + ") has " +
                  std::to_string(s.fields.size()) + " field(s) but " +
                  std::to_string(s.fieldTypes.size()) + " field type(s)");
  }
  if (p.functions.size() > static_cast<size_t>(INT32_MAX)) failProgram("too many functions");
  for (size_t i = 0; i < p.functions.size(); ++i)
    FunctionVerifier(p, static_cast<int>(i)).run();
  if (!validFunction(p, p.scriptFunction))
    failProgram("scriptFunction " + std::to_string(p.scriptFunction) + " out of range (" +
                std::to_string(p.functions.size()) + " function(s))");
  if (p.mainFunction != -1 && !validFunction(p, p.mainFunction))
    failProgram("mainFunction " + std::to_string(p.mainFunction) + " out of range (" +
                std::to_string(p.functions.size()) + " function(s))");
  for (size_t i = 0; i < p.tests.size(); ++i)
    if (!validFunction(p, p.tests[i].function))
      failProgram("test \"" + p.tests[i].name + "\" function " +
                  std::to_string(p.tests[i].function) + " out of range (" +
                  std::to_string(p.functions.size()) + " function(s))");
}

}  // namespace tg
