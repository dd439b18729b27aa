#include "compiler/compiler.h"

#include <cstring>
#include <functional>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include "compiler/optimizer.h"

namespace tg {
namespace {

bool fitsImm(int64_t v) { return v >= INT32_MIN && v <= INT32_MAX; }

// Per-function code buffer with stack-depth accounting and the pc -> source map.
class Emitter {
 public:
  explicit Emitter(FunctionProto& f) : f_(f) {}

  int pc() const { return static_cast<int>(f_.code.size()); }

  void at(const SrcPos& p) { pos_ = p; }

  // Emits `op` with operands; its stack effect comes from the opcode table (opcodes.h), the
  // one the verifier checks the result against. A depth below zero is a compiler bug.
  void emit(Op op, std::initializer_list<int32_t> operands) {
    markLoc();
    const int at = pc();
    f_.code.push_back(static_cast<int32_t>(op));
    for (int32_t x : operands) f_.code.push_back(x);
    const StackEffect e = opStackEffect(op, operands.begin(), static_cast<int>(operands.size()));
    if (e.pops > depth_)
      throw std::logic_error("internal compiler error: " + f_.name + " pc " + std::to_string(at) + ": " +
                             opInfo(op).name + " pops " + std::to_string(e.pops) +
                             " value(s) but the stack holds " + std::to_string(depth_));
    depth_ += static_cast<int>(e.pushes - e.pops);
    if (depth_ > f_.maxStack) f_.maxStack = depth_;
  }

  // Emits a jump-like instruction whose last operand is patched later; returns its slot.
  int emitJump(Op op, std::initializer_list<int32_t> operands) {
    emit(op, operands);
    f_.code.push_back(-1);
    return pc() - 1;
  }
  void patch(int slot) { f_.code[slot] = pc(); }
  void patchTo(int slot, int target) { f_.code[slot] = target; }

  int depth() const { return depth_; }
  void setDepth(int d) {
    depth_ = d;
    if (depth_ > f_.maxStack) f_.maxStack = depth_;
  }

 private:
  void markLoc() {
    if (pos_.line == 0) return;
    if (!f_.locs.empty()) {
      SourceLoc& last = f_.locs.back();
      if (last.line == pos_.line && last.col == pos_.col && last.file == pos_.file) return;
      if (last.pc == pc()) {
        last.file = pos_.file;
        last.line = pos_.line;
        last.col = pos_.col;
        return;
      }
    }
    f_.locs.push_back(SourceLoc{pc(), pos_.file, pos_.line, pos_.col});
  }

  FunctionProto& f_;
  SrcPos pos_;
  int depth_ = 0;
};

struct LoopCtx {
  std::vector<int> breaks;
  std::vector<int> continues;
  int tryDepth = 0;
};

class Compiler {
 public:
  Compiler(CheckedProgram& c, const LibraryInterface& lib, const std::vector<SourceText>& files,
           const CompileOptions& o)
      : c_(c), lib_(lib), files_(files), opts_(o) {}

  Program run() {
    for (const SourceText& f : files_) p_.files.push_back(SourceFile{f.path, f.text});
    for (const GlobalInfo& g : c_.globals) p_.globals.push_back(GlobalSlot{g.name, typeToString(g.type)});
    for (const SpecialInfo& s : c_.specials) {
      SpecialProto sp;
      sp.name = s.name;
      for (const FieldInfo& f : s.fields) {
        sp.fields.push_back(f.name);
        sp.fieldTypes.push_back(typeToString(f.type));
      }
      p_.specials.push_back(std::move(sp));
    }
    p_.functions.resize(c_.functions.size());
    if (opts_.optimize) foldAll();
    for (size_t i = 0; i < c_.functions.size(); ++i) compileFunction(static_cast<int>(i));
    p_.scriptFunction = c_.script;
    p_.mainFunction = c_.main;
    p_.mainTakesArgs = c_.mainTakesArgs;
    for (int t : c_.tests) p_.tests.push_back(TestProto{c_.functions[t].test->name, t});
    return std::move(p_);
  }

 private:
  // ---------- pools ----------
  int constInt(int64_t v) {
    Constant k;
    k.kind = Constant::Kind::Int;
    k.i = v;
    return addConst(k);
  }
  int constDouble(double v) {
    Constant k;
    k.kind = Constant::Kind::Double;
    k.d = v;
    return addConst(k);
  }
  int constString(const std::string& s) {
    Constant k;
    k.kind = Constant::Kind::String;
    k.s = s;
    return addConst(k);
  }
  int addConst(const Constant& k) {
    for (size_t i = 0; i < p_.constants.size(); ++i)
      if (p_.constants[i] == k) return static_cast<int>(i);
    p_.constants.push_back(k);
    return static_cast<int>(p_.constants.size() - 1);
  }
  int str(const std::string& s) { return intern(p_.strings, stringIndex_, s); }
  int typeDesc(const Type& t) { return intern(p_.types, typeIndex_, typeToString(t)); }
  int native(int sigIndex) { return intern(p_.natives, nativeIndex_, lib_.function(sigIndex).key); }
  static int intern(std::vector<std::string>& v, std::unordered_map<std::string, int>& idx,
                    const std::string& s) {
    auto it = idx.find(s);
    if (it != idx.end()) return it->second;
    v.push_back(s);
    int i = static_cast<int>(v.size() - 1);
    idx[s] = i;
    return i;
  }

  void foldAll() {
    for (FunctionInfo& f : c_.functions) {
      if (f.decl) foldBlock(f.decl->body);
      for (Stmt* s : f.body) {
        Block tmp;  // fold through a non-owning view
        foldStmt(*s);
      }
    }
    for (SpecialInfo& s : c_.specials)
      for (FieldInfo& f : s.fields)
        if (f.init) foldConstants(*f.init);
  }
  void foldStmt(Stmt& s) {
    for (Expr* e : {s.init.get(), s.target.get(), s.value.get(), s.from.get(), s.to.get(), s.by.get(), s.when.get()})
      if (e) foldConstants(*e);
    for (auto& e : s.ctorArgs) foldConstants(*e);
    for (auto& e : s.args) foldConstants(*e);
    for (auto& e : s.conds) foldConstants(*e);
    for (Block& b : s.blocks) foldBlock(b);
    foldBlock(s.elseBlock);
    foldBlock(s.body);
    for (CatchClause& c : s.catches) foldBlock(c.body);
  }

  // ---------- functions ----------
  void compileFunction(int idx) {
    FunctionInfo& fi = c_.functions[idx];
    FunctionProto& fp = p_.functions[idx];
    fp.name = fi.name;
    fp.cached = fi.cached;
    fp.returnsValue = !fi.ret.is(TypeKind::None) && !fi.ret.is(TypeKind::Invalid);
    fp.file = fi.file;
    fp.line = fi.line;
    for (const Type& t : fi.params) fp.paramTypes.push_back(typeToString(t));
    Emitter em(fp);
    em_ = &em;
    fn_ = &fi;
    tryDepth_ = 0;
    loops_.clear();
    switch (fi.kind) {
      case FunctionInfo::Kind::User: {
        fp.numParams = static_cast<int>(fi.params.size());
        if (fi.decl) em.at(fi.decl->range.begin);
        bool ended = compileBlock(fi.decl->body);
        if (!ended) {
          if (fp.returnsValue) {
            if (fi.decl) em.at(fi.decl->range.end);
            em.emit(Op::MISSING_RETURN, {});
          } else {
            em.emit(Op::RETURN_NONE, {});
          }
        }
        break;
      }
      case FunctionInfo::Kind::Script: {
        fp.numParams = 0;
        for (auto& [module, alias] : c_.imports) em.emit(Op::IMPORT_MODULE, {str(module), str(alias)});
        compileStmtList(fi.body);
        em.emit(Op::RETURN_NONE, {});
        break;
      }
      case FunctionInfo::Kind::Test: {
        fp.numParams = 0;
        compileStmtList(fi.body);
        em.emit(Op::RETURN_NONE, {});
        break;
      }
      case FunctionInfo::Kind::ParforBody: {
        // (first, last, step, captures...): the body loops over one chunk of the range,
        // so a chunk costs one call, not one per iteration. The bound is inclusive: a
        // chunk ending at the largest int has no exclusive bound.
        fp.numParams = 3 + fi.captureCount;
        if (fi.parfor) em.at(fi.parfor->range.begin);  // the loop maps to the parfor line
        Expr* when = parforWhen_.count(idx) ? parforWhen_[idx] : nullptr;
        countedLoop(0, false, true, nullptr, [&] {
          if (fi.parfor) parforPrologue(*fi.parfor);
          const JumpList skip = when ? condJumpFalse(*when) : JumpList{};  // after the prologue: it may use the vars
          compileStmtList(fi.body);
          patchAll(skip);
        });
        em.emit(Op::RETURN_NONE, {});
        break;
      }
      case FunctionInfo::Kind::Constructor: compileConstructor(fi, fp); break;
    }
    fp.numLocals = std::max(fi.numLocals, fp.numParams);
    fp.localNames = fi.localNames;
    fp.localNames.resize(fp.numLocals);
    em_ = nullptr;
  }

  void compileConstructor(FunctionInfo& fi, FunctionProto& fp) {
    Emitter& em = *em_;
    const SpecialInfo& sp = c_.specials[fi.special];
    fp.numParams = static_cast<int>(fi.params.size());
    em.at(sp.range.begin);  // constructor code maps to the special's declaration
    em.emit(Op::NEW_SPECIAL, {fi.special});
    em.emit(Op::STORE_LOCAL, {fi.selfSlot});
    for (size_t i = 0; i < sp.fields.size(); ++i) {
      const FieldInfo& f = sp.fields[i];
      if (!f.init) continue;
      em.at(f.init->range.begin);
      em.emit(Op::LOAD_LOCAL, {fi.selfSlot});
      expr(*f.init);
      em.emit(Op::FIELD_SET, {static_cast<int32_t>(i)});
    }
    em.at(sp.range.begin);
    if (fi.initFunction >= 0) {
      em.emit(Op::LOAD_LOCAL, {fi.selfSlot});
      for (int i = 0; i < fp.numParams; ++i) em.emit(Op::LOAD_LOCAL, {i});
      em.emit(Op::CALL, {fi.initFunction, fp.numParams + 1});
      em.emit(Op::POP, {});
    }
    em.emit(Op::LOAD_LOCAL, {fi.selfSlot});
    em.emit(Op::RETURN, {});
  }

  // ---------- statements ----------
  static bool endsFlow(const Stmt& s) {
    return s.kind == StmtKind::Return || s.kind == StmtKind::Break || s.kind == StmtKind::Continue ||
           s.kind == StmtKind::Throw;
  }

  // Returns true when control cannot fall off the end (for the missing-return check).
  bool compileBlock(const Block& b) {
    for (const StmtPtr& s : b) {
      stmt(*s);
      if (endsFlow(*s) && opts_.optimize) return true;  // the rest is unreachable
      if (endsFlow(*s) && s->kind == StmtKind::Return) return true;
    }
    return !b.empty() && b.back()->kind == StmtKind::Return;
  }
  void compileStmtList(const std::vector<Stmt*>& b) {
    for (Stmt* s : b) {
      stmt(*s);
      if (endsFlow(*s) && opts_.optimize) return;
    }
  }

  void stmt(const Stmt& s) {
    Emitter& em = *em_;
    em.at(s.range.begin);
    int depthBefore = em.depth();
    switch (s.kind) {
      case StmtKind::VarDecl: varDecl(s); break;
      case StmtKind::Assign: assign(s); break;
      case StmtKind::ExprStmt:
        expr(*s.value);
        em.emit(Op::POP, {});
        break;
      case StmtKind::Print:
        for (const ExprPtr& a : s.args) expr(*a);
        em.at(s.range.begin);
        em.emit(Op::PRINT, {static_cast<int32_t>(s.args.size())});
        break;
      case StmtKind::Return:
        if (fn_->decl && fn_->decl->isInit) {
          em.emit(Op::RETURN_NONE, {});
        } else if (s.value && !s.value->type.is(TypeKind::None)) {
          expr(*s.value);
          em.emit(Op::RETURN, {});
        } else {
          if (s.value) {
            expr(*s.value);
            em.emit(Op::POP, {});
          }
          em.emit(Op::RETURN_NONE, {});
        }
        break;
      case StmtKind::If: ifStmt(s); break;
      case StmtKind::While: whileStmt(s); break;
      case StmtKind::ForRange:
        if (s.parallel) parFor(s);
        else forRange(s);
        break;
      case StmtKind::ForIter: case StmtKind::ForEnumerate:
        if (s.parallel) parFor(s);
        else forIter(s);
        break;
      case StmtKind::ForZip:
        if (s.parallel) parFor(s);
        else forZip(s);
        break;
      case StmtKind::ForGrid:
        if (s.parallel) parFor(s);
        else forGrid(s);
        break;
      case StmtKind::Break: case StmtKind::Continue: jumpOut(s.kind == StmtKind::Break); break;
      case StmtKind::Throw:
        if (s.rethrow) {
          expr(*s.value);
          em.emit(Op::RETHROW, {});
        } else {
          if (!s.value) {
            em.emit(Op::PUSH_CONST, {constString("")});
          } else if (s.value->type.is(TypeKind::String)) {
            expr(*s.value);
          } else {
            em.emit(Op::PUSH_CONST, {constString("")});
            expr(*s.value);
            em.emit(Op::CONCAT, {});
          }
          em.at(s.range.begin);
          em.emit(Op::THROW, {str(s.name)});
        }
        break;
      case StmtKind::Try: tryStmt(s); break;
      case StmtKind::Block: compileBlock(s.body); break;
    }
    em.setDepth(depthBefore);
  }

  void storeVar(bool global, int slot) {
    em_->emit(global ? Op::STORE_GLOBAL : Op::STORE_LOCAL, {slot});
  }

  void varDecl(const Stmt& s) {
    Emitter& em = *em_;
    if (s.init) {
      expr(*s.init);
      if (!s.shapeExtents.empty()) {
        for (const ExprPtr& e : s.shapeExtents) expr(*e);
        em.at(s.range.begin);
        const int n = static_cast<int>(s.shapeExtents.size());
        em.emit(Op::CHECK_SHAPE, {n});
      }
    } else if (s.calleeRes == Res::Constructor) {
      for (const ExprPtr& a : s.ctorArgs) expr(*a);
      int n = static_cast<int>(s.ctorArgs.size());
      em.emit(Op::CALL, {s.calleeIndex, n});
    } else if (s.calleeRes == Res::NativeCtor) {
      for (const ExprPtr& a : s.ctorArgs) expr(*a);
      int n = static_cast<int>(s.ctorArgs.size());
      em.emit(Op::CALL_NATIVE, {native(s.calleeIndex), n});
    } else {
      em.emit(Op::PUSH_DEFAULT, {typeDesc(s.varType)});
    }
    storeVar(s.isGlobal, s.slot);
  }

  bool isLocalRef(const Expr& e, int slot) const {
    return e.kind == ExprKind::Name && e.res == Res::Local && e.slot == slot && e.conv == Conv::None;
  }

  void assign(const Stmt& s) {
    Emitter& em = *em_;
    const Expr& t = *s.target;
    const Expr& v = *s.value;
    if (t.kind == ExprKind::Name || t.kind == ExprKind::ModuleName) {
      bool global = t.res == Res::Global;
      // x = x + k  /  x = x + expr on int or double locals
      if (!global && v.kind == ExprKind::Binary && v.op == Tok::Plus && v.conv == Conv::None &&
          isLocalRef(*v.args[0], t.slot)) {
        const Expr& rhs = *v.args[1];
        if (t.type.is(TypeKind::Int) && v.type.is(TypeKind::Int)) {
          if (intLocal(rhs)) {
            em.emit(Op::ADD_LOCAL_TO_LOCAL_I, {t.slot, rhs.slot});
          } else if (rhs.kind == ExprKind::IntLit && fitsImm(rhs.ival)) {
            em.emit(Op::INC_LOCAL_I, {t.slot, static_cast<int32_t>(rhs.ival)});
          } else {
            expr(rhs);
            em.emit(Op::ADD_TO_LOCAL_I, {t.slot});
          }
          return;
        }
        if (t.type.is(TypeKind::String) && v.type.is(TypeKind::String)) {
          // s = s + x: appends in place when s holds the only reference (linear, not quadratic)
          expr(rhs);
          em.at(v.range.begin);
          em.emit(Op::CONCAT_TO_LOCAL, {t.slot});
          return;
        }
        if (t.type.is(TypeKind::Double) && v.type.is(TypeKind::Double)) {
          if (rhs.kind == ExprKind::Name && rhs.res == Res::Local && rhs.conv == Conv::None &&
              rhs.type.is(TypeKind::Double)) {
            em.emit(Op::ADD_LOCAL_TO_LOCAL_D, {t.slot, rhs.slot});
          } else {
            expr(rhs);
            em.emit(Op::ADD_TO_LOCAL_D, {t.slot});
          }
          return;
        }
      }
      // g = g + expr on an int or double global (top-level variables shared with functions)
      if (global && v.kind == ExprKind::Binary && v.op == Tok::Plus && v.conv == Conv::None &&
          v.args[0]->kind == t.kind && v.args[0]->res == Res::Global && v.args[0]->slot == t.slot &&
          v.args[0]->conv == Conv::None &&
          ((t.type.is(TypeKind::Int) && v.type.is(TypeKind::Int)) ||
           (t.type.is(TypeKind::Double) && v.type.is(TypeKind::Double)))) {
        expr(*v.args[1]);
        em.emit(t.type.is(TypeKind::Int) ? Op::ADD_TO_GLOBAL_I : Op::ADD_TO_GLOBAL_D, {t.slot});
        return;
      }
      if (!global && v.kind == ExprKind::Binary && v.op == Tok::Minus && v.conv == Conv::None &&
          isLocalRef(*v.args[0], t.slot) && t.type.is(TypeKind::Int) && v.type.is(TypeKind::Int) &&
          v.args[1]->kind == ExprKind::IntLit && fitsImm(-v.args[1]->ival)) {
        em.emit(Op::INC_LOCAL_I, {t.slot, static_cast<int32_t>(-v.args[1]->ival)});
        return;
      }
      expr(v);
      storeVar(global, t.slot);
      return;
    }
    if (t.kind == ExprKind::Index) {
      const Type& at = t.object->type;
      // a[i] = v with a local array of known element type and an int local index
      if (at.is(TypeKind::Array) && (at.elem == ElemType::Double || at.elem == ElemType::Int) &&
          t.args.size() == 1 && t.object->kind == ExprKind::Name && t.object->res == Res::Local &&
          t.object->conv == Conv::None && intLocal(*t.args[0])) {
        expr(v);
        em.at(t.range.begin);
        em.emit(at.elem == ElemType::Double ? Op::ASTORE_LL_D : Op::ASTORE_LL_I,
                {t.object->slot, t.args[0]->slot});
        return;
      }
      if ((!typedArray(at) || t.args.size() >= 2) && localRef(*t.object)) {
        // c[k] = v on a local container (or an array's a[i, j] = v): no reference count
        // traffic for the container (typed rank-1 arrays have ASTORE_*)
        for (const ExprPtr& i : t.args) expr(*i);
        expr(v);
        em.at(t.range.begin);
        if (t.args.size() == 1) em.emit(Op::INDEX_SET_L, {t.object->slot});
        else em.emit(Op::INDEX_SET_LN, {t.object->slot, static_cast<int32_t>(t.args.size())});
        return;
      }
      expr(*t.object);
      for (const ExprPtr& i : t.args) expr(*i);
      expr(v);
      int n = static_cast<int>(t.args.size());
      em.at(t.range.begin);
      const Type& ot = t.object->type;
      Op op = Op::INDEX_SET;
      if (ot.is(TypeKind::Array)) {
        if (ot.elem == ElemType::Double) op = Op::ASTORE_D;
        else if (ot.elem == ElemType::Int) op = Op::ASTORE_I;
        else if (ot.elem == ElemType::Bool) op = Op::ASTORE_B;
      }
      em.emit(op, {n});
      return;
    }
    if (t.kind == ExprKind::Field) {
      expr(*t.object);
      expr(v);
      em.at(t.range.begin);
      if (t.res == Res::SpecialField) em.emit(Op::FIELD_SET, {t.slot});
      else em.emit(Op::FIELD_SET_DYN, {str(t.name)});
    }
  }

  static bool isConstBool(const Expr& e, bool& v) {
    if (e.kind == ExprKind::BoolLit && e.conv == Conv::None) {
      v = e.bval;
      return true;
    }
    return false;
  }

  void ifStmt(const Stmt& s) {
    Emitter& em = *em_;
    std::vector<int> ends;
    for (size_t i = 0; i < s.conds.size(); ++i) {
      bool cv;
      if (opts_.optimize && isConstBool(*s.conds[i], cv)) {
        if (!cv) continue;  // dead branch
        compileBlock(s.blocks[i]);
        for (int e : ends) em.patch(e);
        return;  // later branches are dead
      }
      const JumpList next = condJumpFalse(*s.conds[i]);
      bool ended = compileBlock(s.blocks[i]);
      if (i + 1 < s.conds.size() || s.hasElse) {
        if (!ended) ends.push_back(em.emitJump(Op::JUMP, {}));
      }
      patchAll(next);
    }
    if (s.hasElse) compileBlock(s.elseBlock);
    for (int e : ends) em.patch(e);
  }

  void whileStmt(const Stmt& s) {
    Emitter& em = *em_;
    bool cv;
    if (opts_.optimize && isConstBool(*s.value, cv) && !cv) return;
    int top = em.pc();
    JumpList exit;
    if (!(isConstBool(*s.value, cv) && cv)) exit = condJumpFalse(*s.value);
    beginLoop();
    compileBlock(s.body);
    LoopCtx lc = endLoopCtx();
    for (int c : lc.continues) em.patchTo(c, top);
    em.at(s.range.begin);
    em.emit(Op::JUMP, {top});
    patchAll(exit);
    for (int b : lc.breaks) em.patch(b);
  }

  void beginLoop() {
    LoopCtx lc;
    lc.tryDepth = tryDepth_;
    loops_.push_back(std::move(lc));
  }
  LoopCtx endLoopCtx() {
    LoopCtx lc = std::move(loops_.back());
    loops_.pop_back();
    return lc;
  }

  void jumpOut(bool isBreak) {
    Emitter& em = *em_;
    if (loops_.empty()) return;
    LoopCtx& lc = loops_.back();
    for (int i = lc.tryDepth; i < tryDepth_; ++i) em.emit(Op::END_TRY, {});
    if (isBreak) lc.breaks.push_back(em.emitJump(Op::JUMP, {}));
    else lc.continues.push_back(em.emitJump(Op::JUMP, {}));
  }

  // The shape every `for` form shares: `head` (the test and the item fetch), the `when`
  // filter, the body, then `tail` (the step and the jump back, the exit patches).
  // `continue` and a filtered-out item land on the tail; `break` after it.
  void forLoop(const std::function<void()>& head, const Expr* when, const std::function<void()>& body,
               const std::function<void()>& tail) {
    Emitter& em = *em_;
    beginLoop();
    head();
    const JumpList skip = when ? condJumpFalse(*when) : JumpList{};
    body();
    LoopCtx lc = endLoopCtx();
    patchAll(skip);
    for (int c : lc.continues) em.patch(c);
    tail();
    for (int b : lc.breaks) em.patch(b);
  }

  // Counted loop over slots base (var), base+1 (limit), base+2 (step).
  void countedLoop(int base, bool dbl, bool inclusive, const Expr* when, const std::function<void()>& body) {
    Emitter& em = *em_;
    Op prep, loop;
    if (dbl) {
      prep = inclusive ? Op::FOR_PREP_INCL_D : Op::FOR_PREP_D;
      loop = inclusive ? Op::FOR_LOOP_INCL_D : Op::FOR_LOOP_D;
    } else {
      prep = inclusive ? Op::FOR_PREP_INCL : Op::FOR_PREP;
      loop = inclusive ? Op::FOR_LOOP_INCL : Op::FOR_LOOP;
    }
    int exit = -1, bodyStart = -1;
    forLoop([&] { exit = em.emitJump(prep, {base}); bodyStart = em.pc(); }, when, body, [&] {
      em.emit(loop, {base, bodyStart});
      em.patch(exit);
    });
  }

  void forRange(const Stmt& s) {
    Emitter& em = *em_;
    bool dbl = s.varType.is(TypeKind::Double);
    int base = s.tempBase;
    expr(*s.from);
    em.emit(Op::STORE_LOCAL, {base});
    expr(*s.to);
    em.emit(Op::STORE_LOCAL, {base + 1});
    if (s.by) {
      expr(*s.by);
    } else if (dbl) {
      em.emit(Op::PUSH_CONST, {constDouble(1.0)});
    } else {
      em.emit(Op::PUSH_INT, {1});
    }
    em.emit(Op::STORE_LOCAL, {base + 2});
    em.at(s.range.begin);
    countedLoop(base, dbl, s.inclusive, s.when.get(), [&] { compileBlock(s.body); });
  }

  // for x : e / for (i, x) : enumerate(e): slots base (view), base+1 (index)
  void forIter(const Stmt& s) {
    Emitter& em = *em_;
    int view = s.tempBase, index = s.tempBase + 1;
    expr(*s.value);
    em.emit(Op::ITER_PREP, {});
    em.emit(Op::STORE_LOCAL, {view});
    em.emit(Op::PUSH_INT, {0});
    em.emit(Op::STORE_LOCAL, {index});
    int top = -1, exit = -1;
    const int valueSlot = s.kind == StmtKind::ForEnumerate ? s.varSlots[1] : s.varSlots[0];
    auto head = [&] {
      top = em.pc();
      em.emit(Op::LOAD_LOCAL, {index});
      em.emit(Op::ITER_LEN, {view});
      em.emit(Op::LT_I, {});
      exit = em.emitJump(Op::JUMP_IF_FALSE, {});
      if (s.kind == StmtKind::ForEnumerate) {
        em.emit(Op::LOAD_LOCAL, {index});
        em.emit(Op::STORE_LOCAL, {s.varSlots[0]});
      }
      em.emit(Op::ITER_GET, {view, index});
      em.emit(Op::STORE_LOCAL, {valueSlot});
    };
    forLoop(head, s.when.get(), [&] { compileBlock(s.body); }, [&] {
      em.emit(Op::INC_LOCAL_I, {index, 1});
      em.emit(Op::JUMP, {top});
      em.patch(exit);
    });
  }

  // for (a, b) : zip(x, y): base (index), base+1 (unused), base+2.. (views)
  void forZip(const Stmt& s) {
    Emitter& em = *em_;
    int index = s.tempBase;
    int n = static_cast<int>(s.args.size());
    for (int i = 0; i < n; ++i) {
      expr(*s.args[i]);
      em.emit(Op::ITER_PREP, {});
      em.emit(Op::STORE_LOCAL, {s.tempBase + 2 + i});
    }
    em.emit(Op::PUSH_INT, {0});
    em.emit(Op::STORE_LOCAL, {index});
    int top = -1;
    std::vector<int> exits;
    auto head = [&] {
      top = em.pc();
      for (int i = 0; i < n; ++i) {
        em.emit(Op::LOAD_LOCAL, {index});
        em.emit(Op::ITER_LEN, {s.tempBase + 2 + i});
        em.emit(Op::LT_I, {});
        exits.push_back(em.emitJump(Op::JUMP_IF_FALSE, {}));
      }
      for (int i = 0; i < n && i < static_cast<int>(s.varSlots.size()); ++i) {
        em.emit(Op::ITER_GET, {s.tempBase + 2 + i, index});
        em.emit(Op::STORE_LOCAL, {s.varSlots[i]});
      }
    };
    forLoop(head, s.when.get(), [&] { compileBlock(s.body); }, [&] {
      em.emit(Op::INC_LOCAL_I, {index, 1});
      em.emit(Op::JUMP, {top});
      for (int e : exits) em.patch(e);
    });
  }

  // for (i, j) : grid(n, m): nested counted loops; break leaves the whole grid.
  void forGrid(const Stmt& s) {
    Emitter& em = *em_;
    int n = static_cast<int>(s.args.size());
    // extents are evaluated once, into slots after the loops' own (var, limit, step) ones:
    // FOR_PREP turns a limit slot into the loop's last value, so an inner loop's limit is
    // reloaded from its extent before each FOR_PREP
    const int extents = s.tempBase + 3 * n;
    for (int d = 0; d < n; ++d) {
      int base = s.tempBase + 3 * d;
      expr(*s.args[d]);
      em.emit(Op::STORE_LOCAL, {extents + d});
      em.emit(Op::PUSH_INT, {1});
      em.emit(Op::STORE_LOCAL, {base + 2});
    }
    std::vector<int> exits;
    std::vector<int> starts;
    auto head = [&] {
      for (int d = 0; d < n; ++d) {
        int base = s.tempBase + 3 * d;
        em.emit(Op::PUSH_INT, {0});
        em.emit(Op::STORE_LOCAL, {base});
        em.emit(Op::LOAD_LOCAL, {extents + d});
        em.emit(Op::STORE_LOCAL, {base + 1});
        exits.push_back(em.emitJump(Op::FOR_PREP, {base}));
        starts.push_back(em.pc());
      }
    };
    // one loop context for the whole grid: break leaves every level
    forLoop(head, s.when.get(), [&] { compileBlock(s.body); }, [&] {
      for (int d = n - 1; d >= 0; --d) {
        em.emit(Op::FOR_LOOP, {s.tempBase + 3 * d, starts[d]});
        em.patch(exits[d]);
      }
    });
  }

  void parFor(const Stmt& s) {
    Emitter& em = *em_;
    bool inclusive = false;
    if (s.kind == StmtKind::ForRange) {
      expr(*s.from);
      expr(*s.to);
      if (s.by) expr(*s.by);
      else em.emit(Op::PUSH_INT, {1});
      inclusive = s.inclusive;
    } else {
      // the body runs k = 0 .. count-1 over views/extents computed once here
      int n = static_cast<int>(s.kind == StmtKind::ForZip || s.kind == StmtKind::ForGrid ? s.args.size() : 1);
      int count = s.tempBase + n;
      if (s.kind == StmtKind::ForGrid) {
        for (int i = 0; i < n; ++i) {
          expr(*s.args[i]);
          em.emit(Op::STORE_LOCAL, {s.tempBase + i});
        }
        std::vector<int> empty;
        for (int i = 0; i < n; ++i) empty.push_back(em.emitJump(Op::JUMP_IF_NOT_GT_LK_I, {s.tempBase + i, 0}));
        em.emit(Op::PUSH_INT, {1});
        for (int i = 0; i < n; ++i) {
          em.emit(Op::LOAD_LOCAL, {s.tempBase + i});
          em.emit(Op::MUL_I, {});
        }
        em.emit(Op::STORE_LOCAL, {count});
        int done = em.emitJump(Op::JUMP, {});
        for (int e : empty) em.patch(e);
        em.emit(Op::PUSH_INT, {0});
        em.emit(Op::STORE_LOCAL, {count});
        em.patch(done);
      } else {
        for (int i = 0; i < n; ++i) {
          expr(s.kind == StmtKind::ForZip ? *s.args[i] : *s.value);
          em.emit(Op::ITER_PREP, {});
          em.emit(Op::STORE_LOCAL, {s.tempBase + i});
        }
        em.emit(Op::ITER_LEN, {s.tempBase});
        em.emit(Op::STORE_LOCAL, {count});
        for (int i = 1; i < n; ++i) {  // zip stops at the shortest
          int scratch = count + 1;
          em.emit(Op::ITER_LEN, {s.tempBase + i});
          em.emit(Op::STORE_LOCAL, {scratch});
          int skip = em.emitJump(Op::JUMP_IF_NOT_LT_LL_I, {scratch, count});
          em.emit(Op::LOAD_LOCAL, {scratch});
          em.emit(Op::STORE_LOCAL, {count});
          em.patch(skip);
        }
      }
      em.emit(Op::PUSH_INT, {0});
      em.emit(Op::LOAD_LOCAL, {count});
      em.emit(Op::PUSH_INT, {1});
    }
    for (int slot : s.captureSlots) em.emit(Op::LOAD_LOCAL, {slot});
    if (s.when) parforWhen_[s.parforFunction] = s.when.get();
    int n = static_cast<int>(s.captureSlots.size());
    em.at(s.range.begin);
    em.emit(Op::PARFOR, {s.parforFunction, n, inclusive ? 1 : 0});
  }

  // Top of a lifted parfor body: set the loop variables from the linear index k (slot 0).
  void parforPrologue(const Stmt& s) {
    Emitter& em = *em_;
    int firstHidden = 3 + static_cast<int>(s.captureSlots.size()) - s.parforHidden;
    switch (s.kind) {
      case StmtKind::ForIter:
        em.emit(Op::ITER_GET, {firstHidden, 0});
        em.emit(Op::STORE_LOCAL, {s.varSlots[0]});
        break;
      case StmtKind::ForEnumerate:
        em.emit(Op::LOAD_LOCAL, {0});
        em.emit(Op::STORE_LOCAL, {s.varSlots[0]});
        em.emit(Op::ITER_GET, {firstHidden, 0});
        em.emit(Op::STORE_LOCAL, {s.varSlots[1]});
        break;
      case StmtKind::ForZip:
        for (size_t i = 0; i < s.varSlots.size(); ++i) {
          em.emit(Op::ITER_GET, {firstHidden + static_cast<int>(i), 0});
          em.emit(Op::STORE_LOCAL, {s.varSlots[i]});
        }
        break;
      case StmtKind::ForGrid: {
        // row-major: the last index varies fastest
        em.emit(Op::LOAD_LOCAL, {0});
        em.emit(Op::STORE_LOCAL, {s.parforTmp});
        for (int d = static_cast<int>(s.varSlots.size()) - 1; d >= 0; --d) {
          em.emit(Op::LOAD_LOCAL, {s.parforTmp});
          em.emit(Op::LOAD_LOCAL, {firstHidden + d});
          em.emit(Op::MOD_I, {});
          em.emit(Op::STORE_LOCAL, {s.varSlots[d]});
          em.emit(Op::LOAD_LOCAL, {s.parforTmp});
          em.emit(Op::LOAD_LOCAL, {firstHidden + d});
          em.emit(Op::DIV_I, {});
          em.emit(Op::STORE_LOCAL, {s.parforTmp});
        }
        break;
      }
      default: break;
    }
  }
  int currentFunctionIndex() const { return static_cast<int>(fn_ - c_.functions.data()); }

  void tryStmt(const Stmt& s) {
    Emitter& em = *em_;
    int depth = em.depth();
    int handler = em.emitJump(Op::TRY, {});
    ++tryDepth_;
    compileBlock(s.body);
    --tryDepth_;
    em.emit(Op::END_TRY, {});
    std::vector<int> ends;
    ends.push_back(em.emitJump(Op::JUMP, {}));
    em.patch(handler);
    em.setDepth(depth + 1);  // the VM pushes the caught error
    for (const CatchClause& c : s.catches) {
      em.at(c.range.begin);
      int next = -1;
      if (!c.category.empty()) {
        em.emit(Op::ERROR_MATCH, {str(c.category)});
        next = em.emitJump(Op::JUMP_IF_FALSE, {});
      }
      em.emit(Op::STORE_LOCAL, {c.bindSlot});
      compileBlock(c.body);
      ends.push_back(em.emitJump(Op::JUMP, {}));
      em.setDepth(depth + 1);
      if (next >= 0) em.patch(next);
      if (c.category.empty()) break;  // a catch-all ends the chain
    }
    bool hasCatchAll = false;
    for (const CatchClause& c : s.catches) hasCatchAll |= c.category.empty();
    if (!hasCatchAll) em.emit(Op::RETHROW, {});
    for (int e : ends) em.patch(e);
    em.setDepth(depth);
  }

  // ---------- conditions ----------
  static bool localRef(const Expr& e) {
    return e.kind == ExprKind::Name && e.res == Res::Local && e.conv == Conv::None;
  }
  static bool intLocal(const Expr& e) {
    return e.kind == ExprKind::Name && e.res == Res::Local && e.type.is(TypeKind::Int) && e.conv == Conv::None;
  }
  // A literal whose value as a double operand is exactly `v`.
  static bool doubleConstant(const Expr& e, double& v) {
    if (e.kind == ExprKind::DoubleLit && e.conv == Conv::None) { v = e.dval; return true; }
    if (e.kind == ExprKind::IntLit && e.conv == Conv::IntToDouble) { v = static_cast<double>(e.ival); return true; }
    return false;
  }
  static bool smallIntLit(const Expr& e) {
    return e.kind == ExprKind::IntLit && e.conv == Conv::None && fitsImm(e.ival);
  }

  // Jumps taken when `c` is false, as patch slots (the caller patches them all to its
  // target); falls through when it is true.
  using JumpList = std::vector<int>;
  JumpList condJumpFalse(const Expr& c) {
    JumpList exits;
    condJump(c, false, exits);
    return exits;
  }
  void patchAll(const JumpList& jumps) {
    for (int j : jumps) em_->patch(j);
  }

  // Control-flow form of a bool condition (as Lua compiles conditions): code that jumps
  // when `c` evaluates to `jumpIf` (the slots are added to `exits`) and falls through
  // otherwise. `&&`, `||` and `!` become jumps instead of pushed bools; comparisons of an
  // int local with a small literal become one compare-and-jump.
  void condJump(const Expr& c, bool jumpIf, JumpList& exits) {
    Emitter& em = *em_;
    em.at(c.range.begin);
    const bool plainBool = c.conv == Conv::None && c.type.is(TypeKind::Bool);
    if (plainBool && c.kind == ExprKind::Unary && c.op == Tok::Bang && c.args[0]->type.is(TypeKind::Bool) &&
        c.args[0]->conv == Conv::None) {
      condJump(*c.args[0], !jumpIf, exits);
      return;
    }
    if (plainBool && c.kind == ExprKind::Binary) {
      const Expr& l = *c.args[0];
      const Expr& r = *c.args[1];
      const bool logical = (c.op == Tok::AndAnd || c.op == Tok::OrOr) && l.type.is(TypeKind::Bool) &&
                           r.type.is(TypeKind::Bool) && l.conv == Conv::None && r.conv == Conv::None;
      if (logical) {
        // a && b jumps on false if either does; on true only if both do (a || b: dual)
        const bool shortCircuitsOn = c.op == Tok::OrOr;  // the value of a that decides
        if (jumpIf == shortCircuitsOn) {
          condJump(l, jumpIf, exits);
          condJump(r, jumpIf, exits);
        } else {
          JumpList decided;
          condJump(l, shortCircuitsOn, decided);
          condJump(r, jumpIf, exits);
          patchAll(decided);
        }
        return;
      }
      if (intLocal(l) && smallIntLit(r)) {
        // JUMP_IF_NOT_<op>: jumps when the comparison is false; jumping on true is
        // jumping when the negated comparison is false
        Tok op = c.op;
        if (jumpIf) {
          switch (op) {
            case Tok::Lt: op = Tok::Ge; break;
            case Tok::Le: op = Tok::Gt; break;
            case Tok::Gt: op = Tok::Le; break;
            case Tok::Ge: op = Tok::Lt; break;
            case Tok::Eq: op = Tok::Ne; break;
            case Tok::Ne: op = Tok::Eq; break;
            default: break;
          }
        }
        Op jop = Op::NOP;
        switch (op) {
          case Tok::Lt: jop = Op::JUMP_IF_NOT_LT_LK_I; break;
          case Tok::Le: jop = Op::JUMP_IF_NOT_LE_LK_I; break;
          case Tok::Gt: jop = Op::JUMP_IF_NOT_GT_LK_I; break;
          case Tok::Ge: jop = Op::JUMP_IF_NOT_GE_LK_I; break;
          case Tok::Eq: jop = Op::JUMP_IF_NOT_EQ_LK_I; break;
          case Tok::Ne: jop = Op::JUMP_IF_NOT_NE_LK_I; break;
          default: break;
        }
        if (jop != Op::NOP) {
          exits.push_back(em.emitJump(jop, {l.slot, static_cast<int32_t>(r.ival)}));
          return;
        }
      }
      if (!jumpIf && intLocal(l) && intLocal(r) && c.op == Tok::Lt) {
        exits.push_back(em.emitJump(Op::JUMP_IF_NOT_LT_LL_I, {l.slot, r.slot}));
        return;
      }
    }
    expr(c);
    exits.push_back(em.emitJump(jumpIf ? Op::JUMP_IF_TRUE : Op::JUMP_IF_FALSE, {}));
  }

  // ---------- expressions ----------
  void applyConv(const Expr& e) {
    if (e.conv == Conv::IntToDouble) em_->emit(Op::I2D, {});
    else if (e.conv == Conv::Check) em_->emit(Op::CHECK_TYPE, {typeDesc(e.convType)});
  }

  void expr(const Expr& e) {
    Emitter& em = *em_;
    em.at(e.range.begin);
    switch (e.kind) {
      case ExprKind::IntLit:
        if (e.conv == Conv::IntToDouble) {
          em.emit(Op::PUSH_CONST, {constDouble(static_cast<double>(e.ival))});
          return;
        }
        if (fitsImm(e.ival)) em.emit(Op::PUSH_INT, {static_cast<int32_t>(e.ival)});
        else em.emit(Op::PUSH_CONST, {constInt(e.ival)});
        break;
      case ExprKind::DoubleLit: em.emit(Op::PUSH_CONST, {constDouble(e.dval)}); break;
      case ExprKind::BoolLit: em.emit(e.bval ? Op::PUSH_TRUE : Op::PUSH_FALSE, {}); break;
      case ExprKind::StringLit: em.emit(Op::PUSH_CONST, {constString(e.name)}); break;
      case ExprKind::NoneLit: em.emit(Op::PUSH_NONE, {}); break;
      case ExprKind::Name:
      case ExprKind::ModuleName:
        if (e.res == Res::Local) em.emit(Op::LOAD_LOCAL, {e.slot});
        else if (e.res == Res::Global) em.emit(Op::LOAD_GLOBAL, {e.slot});
        else if (e.res == Res::EmptyCollection) em.emit(Op::BUILD_VECTOR, {0});
        else if (e.res == Res::Constant) pushLibraryConstant(e.slot);
        else em.emit(Op::PUSH_NONE, {});
        break;
      case ExprKind::Unary: unary(e); break;
      case ExprKind::Binary: binary(e); break;
      case ExprKind::Call: case ExprKind::ModuleCall: call(e); break;
      case ExprKind::MethodCall: methodCall(e); break;
      case ExprKind::Field:
        expr(*e.object);
        em.at(e.range.begin);
        if (e.res == Res::SpecialField) em.emit(Op::FIELD_GET, {e.slot});
        else em.emit(Op::FIELD_GET_DYN, {str(e.name)});
        break;
      case ExprKind::Index: index(e); break;
      case ExprKind::Vector: case ExprKind::Matrix: literal(e); break;
      case ExprKind::TableLit: {
        for (const ExprPtr& a : e.args) expr(*a);
        int n = static_cast<int>(e.args.size() / 2);
        em.at(e.range.begin);
        em.emit(Op::BUILD_TABLE, {n});
        break;
      }
    }
    applyConv(e);
  }

  void pushLibraryConstant(int i) {
    const NativeConstSig& c = lib_.constant(i);
    switch (c.type.kind) {
      case TypeKind::Int: em_->emit(Op::PUSH_CONST, {constInt(c.ival)}); break;
      case TypeKind::Double: em_->emit(Op::PUSH_CONST, {constDouble(c.dval)}); break;
      case TypeKind::String: em_->emit(Op::PUSH_CONST, {constString(c.sval)}); break;
      case TypeKind::Bool: em_->emit(c.ival ? Op::PUSH_TRUE : Op::PUSH_FALSE, {}); break;
      default: em_->emit(Op::PUSH_NONE, {});
    }
  }

  void unary(const Expr& e) {
    Emitter& em = *em_;
    const Expr& a = *e.args[0];
    expr(a);
    em.at(e.range.begin);
    if (e.op == Tok::Minus) {
      if (e.type.is(TypeKind::Int)) em.emit(Op::NEG_I, {});
      else if (e.type.is(TypeKind::Double)) em.emit(Op::NEG_D, {});
      else em.emit(Op::UNARY, {static_cast<int32_t>(UnOp::Neg)});
    } else {
      if (e.type.is(TypeKind::Bool) && a.type.is(TypeKind::Bool)) em.emit(Op::NOT, {});
      else em.emit(Op::UNARY, {static_cast<int32_t>(UnOp::Not)});
    }
  }

  static BinOp binOpOf(Tok t) {
    switch (t) {
      case Tok::Plus: return BinOp::Add;
      case Tok::Minus: return BinOp::Sub;
      case Tok::Star: return BinOp::Mul;
      case Tok::Slash: return BinOp::Div;
      case Tok::Percent: return BinOp::Mod;
      case Tok::StarStar: return BinOp::Pow;
      case Tok::Eq: return BinOp::Eq;
      case Tok::Ne: return BinOp::Ne;
      case Tok::Lt: return BinOp::Lt;
      case Tok::Le: return BinOp::Le;
      case Tok::Gt: return BinOp::Gt;
      case Tok::Ge: return BinOp::Ge;
      case Tok::AndAnd: return BinOp::And;
      default: return BinOp::Or;
    }
  }

  // The operand's type after its implicit conversion.
  static TypeKind effKind(const Expr& e) {
    if (e.conv == Conv::IntToDouble) return TypeKind::Double;
    if (e.conv == Conv::Check) return e.convType.kind;
    return e.type.kind;
  }

  void binary(const Expr& e) {
    Emitter& em = *em_;
    const Expr& l = *e.args[0];
    const Expr& r = *e.args[1];
    TypeKind lk = effKind(l), rk = effKind(r);
    if ((e.op == Tok::AndAnd || e.op == Tok::OrOr) && lk == TypeKind::Bool && rk == TypeKind::Bool) {
      expr(l);
      int shortCut = em.emitJump(e.op == Tok::AndAnd ? Op::JUMP_IF_FALSE : Op::JUMP_IF_TRUE, {});
      expr(r);
      int end = em.emitJump(Op::JUMP, {});
      em.patch(shortCut);
      em.setDepth(em.depth() - 1);
      em.emit(e.op == Tok::AndAnd ? Op::PUSH_FALSE : Op::PUSH_TRUE, {});
      em.patch(end);
      return;
    }
    bool ints = lk == TypeKind::Int && rk == TypeKind::Int;
    bool dbls = lk == TypeKind::Double && rk == TypeKind::Double;
    // fused local forms
    if (ints && e.type.is(TypeKind::Int) && intLocal(l)) {
      if (intLocal(r) && (e.op == Tok::Plus || e.op == Tok::Minus || e.op == Tok::Star)) {
        Op op = e.op == Tok::Plus ? Op::ADD_LL_I : e.op == Tok::Minus ? Op::SUB_LL_I : Op::MUL_LL_I;
        em.emit(op, {l.slot, r.slot});
        return;
      }
      if (smallIntLit(r) && (e.op == Tok::Plus || e.op == Tok::Minus || e.op == Tok::Star)) {
        Op op = e.op == Tok::Plus ? Op::ADD_LK_I : e.op == Tok::Minus ? Op::SUB_LK_I : Op::MUL_LK_I;
        em.emit(op, {l.slot, static_cast<int32_t>(r.ival)});
        return;
      }
      if (smallIntLit(r) && e.op == Tok::Percent && r.ival != 0) {
        em.emit(Op::MOD_LK_I, {l.slot, static_cast<int32_t>(r.ival)});
        return;
      }
    }
    double k = 0;
    if (dbls && e.type.is(TypeKind::Double) && doubleConstant(r, k) &&
        (e.op == Tok::Plus || e.op == Tok::Minus || e.op == Tok::Star || e.op == Tok::Slash)) {
      // x op constant: the constant is an operand, not a push
      expr(l);
      Op op = e.op == Tok::Plus ? Op::ADD_K_D : e.op == Tok::Minus ? Op::SUB_K_D : e.op == Tok::Star ? Op::MUL_K_D : Op::DIV_K_D;
      em.emit(op, {constDouble(k)});
      return;
    }
    if (dbls && e.type.is(TypeKind::Double) && l.kind == ExprKind::Name && r.kind == ExprKind::Name &&
        l.res == Res::Local && r.res == Res::Local && l.conv == Conv::None && r.conv == Conv::None &&
        (e.op == Tok::Plus || e.op == Tok::Minus || e.op == Tok::Star)) {
      Op op = e.op == Tok::Plus ? Op::ADD_LL_D : e.op == Tok::Minus ? Op::SUB_LL_D : Op::MUL_LL_D;
      em.emit(op, {l.slot, r.slot});
      return;
    }
    expr(l);
    expr(r);
    em.at(e.range.begin);
    if (e.type.is(TypeKind::String) && e.op == Tok::Plus) {
      em.emit(Op::CONCAT, {});
      return;
    }
    Op op = Op::NOP;
    if (ints) {
      switch (e.op) {
        case Tok::Plus: op = Op::ADD_I; break;
        case Tok::Minus: op = Op::SUB_I; break;
        case Tok::Star: op = Op::MUL_I; break;
        case Tok::Slash: op = Op::DIV_I; break;
        case Tok::Percent: op = Op::MOD_I; break;
        case Tok::StarStar: op = Op::POW_I; break;
        case Tok::Lt: op = Op::LT_I; break;
        case Tok::Le: op = Op::LE_I; break;
        case Tok::Gt: op = Op::GT_I; break;
        case Tok::Ge: op = Op::GE_I; break;
        case Tok::Eq: op = Op::EQ_I; break;
        case Tok::Ne: op = Op::NE_I; break;
        default: break;
      }
    } else if (dbls) {
      switch (e.op) {
        case Tok::Plus: op = Op::ADD_D; break;
        case Tok::Minus: op = Op::SUB_D; break;
        case Tok::Star: op = Op::MUL_D; break;
        case Tok::Slash: op = Op::DIV_D; break;
        case Tok::Percent: op = Op::MOD_D; break;
        case Tok::StarStar: op = Op::POW_D; break;
        case Tok::Lt: op = Op::LT_D; break;
        case Tok::Le: op = Op::LE_D; break;
        case Tok::Gt: op = Op::GT_D; break;
        case Tok::Ge: op = Op::GE_D; break;
        case Tok::Eq: op = Op::EQ_D; break;
        case Tok::Ne: op = Op::NE_D; break;
        default: break;
      }
    } else if (lk == TypeKind::Bool && rk == TypeKind::Bool) {
      if (e.op == Tok::Eq) op = Op::EQ_B;
      else if (e.op == Tok::Ne) op = Op::NE_B;
    }
    if (op != Op::NOP) em.emit(op, {});
    else em.emit(Op::BINARY, {static_cast<int32_t>(binOpOf(e.op))});
  }

  void call(const Expr& e) {
    Emitter& em = *em_;
    for (const ExprPtr& a : e.args) expr(*a);
    int n = static_cast<int>(e.args.size());
    em.at(e.range.begin);
    switch (e.res) {
      case Res::UserFunction: case Res::Constructor: em.emit(Op::CALL, {e.slot, n}); break;
      case Res::Native: case Res::NativeCtor: em.emit(Op::CALL_NATIVE, {native(e.slot), n}); break;
      default:
        em.emit(Op::CALL_BY_NAME, {str(e.name), n});
        break;
    }
  }

  void methodCall(const Expr& e) {
    Emitter& em = *em_;
    expr(*e.object);
    for (const ExprPtr& a : e.args) expr(*a);
    int n = static_cast<int>(e.args.size());
    em.at(e.range.begin);
    switch (e.res) {
      case Res::UserFunction: em.emit(Op::CALL, {e.slot, n + 1}); break;
      case Res::Native: em.emit(Op::CALL_NATIVE, {native(e.slot), n + 1}); break;
      default: em.emit(Op::CALL_METHOD, {str(e.name), n}); break;
    }
  }

  // An array whose element type the checker knows: the typed ALOAD/ASTORE opcodes serve it.
  static bool typedArray(const Type& t) { return t.is(TypeKind::Array) && t.elem != ElemType::Unknown; }

  void index(const Expr& e) {
    Emitter& em = *em_;
    const Type& at = e.object->type;
    // a[i] with a local array of known element type and an int local index
    if (at.is(TypeKind::Array) && (at.elem == ElemType::Double || at.elem == ElemType::Int) &&
        e.args.size() == 1 && e.object->kind == ExprKind::Name && e.object->res == Res::Local &&
        e.object->conv == Conv::None && intLocal(*e.args[0])) {
      em.at(e.range.begin);
      em.emit(at.elem == ElemType::Double ? Op::ALOAD_LL_D : Op::ALOAD_LL_I, {e.object->slot, e.args[0]->slot});
      return;
    }
    if ((!typedArray(at) || e.args.size() >= 2) && localRef(*e.object)) {
      for (const ExprPtr& a : e.args) expr(*a);
      em.at(e.range.begin);
      if (e.args.size() == 1) em.emit(Op::INDEX_GET_L, {e.object->slot});
      else em.emit(Op::INDEX_GET_LN, {e.object->slot, static_cast<int32_t>(e.args.size())});
      return;
    }
    expr(*e.object);
    for (const ExprPtr& a : e.args) expr(*a);
    int n = static_cast<int>(e.args.size());
    em.at(e.range.begin);
    const Type& ot = e.object->type;
    Op op = Op::INDEX_GET;
    if (ot.is(TypeKind::Array)) {
      if (ot.elem == ElemType::Double) op = Op::ALOAD_D;
      else if (ot.elem == ElemType::Int) op = Op::ALOAD_I;
      else if (ot.elem == ElemType::Bool) op = Op::ALOAD_B;
    }
    em.emit(op, {n});
  }

  static int32_t dtypeCode(ElemType e) {
    switch (e) {
      case ElemType::Int: return 1;
      case ElemType::Bool: return 2;
      default: return 0;
    }
  }

  void literal(const Expr& e) {
    Emitter& em = *em_;
    for (const ExprPtr& a : e.args) expr(*a);
    int n = static_cast<int>(e.args.size());
    em.at(e.range.begin);
    if (e.literalAsCollection) {
      em.emit(Op::BUILD_VECTOR, {n});
      return;
    }
    if (e.rowLengths.size() == 1 && e.rowLengths[0] == -1) {
      em.emit(Op::STACK_ROWS, {n});
      return;
    }
    const Type& t = e.type;
    if (t.elem == ElemType::Unknown) em.emit(Op::BUILD_ARRAY_DYN, {n});
    else em.emit(Op::BUILD_ARRAY, {dtypeCode(t.elem), n});
    std::vector<int64_t> shape;
    if (e.kind == ExprKind::Matrix) shape = {static_cast<int64_t>(e.rowLengths.size()), e.rowLengths[0]};
    if (!e.withShape.empty()) shape = e.withShape;
    if (!shape.empty()) {
      for (int64_t d : shape) em.emit(Op::PUSH_INT, {static_cast<int32_t>(d)});
      em.emit(Op::RESHAPE, {static_cast<int32_t>(shape.size())});
    }
  }

  CheckedProgram& c_;
  const LibraryInterface& lib_;
  const std::vector<SourceText>& files_;
  CompileOptions opts_;
  Program p_;
  std::unordered_map<std::string, int> stringIndex_, typeIndex_, nativeIndex_;
  Emitter* em_ = nullptr;
  FunctionInfo* fn_ = nullptr;
  int tryDepth_ = 0;
  std::vector<LoopCtx> loops_;
  std::map<int, Expr*> parforWhen_;
};

}  // namespace

Program compileProgram(CheckedProgram& checked, const LibraryInterface& lib,
                       const std::vector<SourceText>& files, const CompileOptions& opts) {
  return Compiler(checked, lib, files, opts).run();
}

}  // namespace tg
