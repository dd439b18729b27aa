#include "bytecode/verifier.h"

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
