// parfor lowering: the body of a `parfor` becomes a function of its own that the VM runs
// over chunks of the range, with the outer locals it names passed in as captures.
#include <set>

#include "lang/checker_internal.h"

namespace tg::check {

// parfor: the body becomes its own function (loop variable + captured outer locals as
// parameters) that the VM runs over fixed, contiguous chunks of the range.
void Checker::checkParFor(Stmt& s) {
  // Every form is lowered to a range over a linear index k (slot 0 of the lifted body):
  // iteration forms read item k of views computed once outside, grid decodes k into its
  // indices. The views/extents are passed to the body after the captured locals.
  const size_t nOps = s.args.size();
  std::vector<Type> elemTypes;
  int hidden = 0;
  switch (s.kind) {
    case StmtKind::ForRange:
      checkExpr(*s.from, nullptr);
      checkExpr(*s.to, nullptr);
      if (s.by) checkExpr(*s.by, nullptr);
      for (Expr* e : {s.from.get(), s.to.get(), s.by.get()})
        if (e) coerce(*e, T(TypeKind::Int), "a parfor bound");
      break;
    case StmtKind::ForIter: case StmtKind::ForEnumerate:
      checkExpr(*s.value, nullptr);
      elemTypes.push_back(iterElemType(*s.value));
      s.tempBase = newTemps(2);  // view, count
      hidden = 1;
      break;
    case StmtKind::ForZip:
      for (ExprPtr& a : s.args) {
        checkExpr(*a, nullptr);
        elemTypes.push_back(iterElemType(*a));
      }
      s.tempBase = newTemps(static_cast<int>(nOps) + 2);  // views, count, scratch
      hidden = static_cast<int>(nOps);
      break;
    case StmtKind::ForGrid:
      for (ExprPtr& a : s.args) {
        checkExpr(*a, nullptr);
        requireInt(*a, "a grid extent");
      }
      s.tempBase = newTemps(static_cast<int>(nOps) + 1);  // extents, count
      hidden = static_cast<int>(nOps);
      break;
    default: break;
  }
  FunctionInfo fi;
  fi.kind = FunctionInfo::Kind::ParforBody;
  fi.name = out_.functions[ctx_->function].name + ".parfor@" + std::to_string(s.range.begin.line);
  fi.ret = T(TypeKind::None);
  fi.file = curFile_;
  fi.line = s.range.begin.line;
  fi.parfor = &s;
  for (StmtPtr& st : s.body) fi.body.push_back(st.get());
  int idx = addFunction(std::move(fi));
  s.parforFunction = idx;

  // Captures: every outer local the body names.
  std::set<std::string> names;
  collectNames(s.body, names);
  if (s.when) collectNamesExpr(*s.when, names);
  FuncCtx c;
  c.function = idx;
  c.ret = T(TypeKind::None);
  c.parent = ctx_;
  c.isParfor = true;
  c.loopDepth = 1;  // `continue` ends the iteration
  c.module = ctx_->module;
  FuncCtx* outer = ctx_;
  ctx_ = &c;
  pushScope();
  bool range = s.kind == StmtKind::ForRange;
  int loopSlot = newSlot(range ? s.vars[0] : "");  // slots 0, 1, 2: index, limit, step
  newTemps(2);
  if (range) ctx_->scopes.back()[s.vars[0]] = Local{loopSlot, T(TypeKind::Int)};
  std::set<std::string> loopVars(s.vars.begin(), s.vars.end());
  for (const std::string& n : names) {
    if (loopVars.count(n)) continue;
    Local* ol = lookupLocalIn(outer, n);
    if (!ol) continue;
    int inner = newSlot(n);
    ctx_->scopes.back()[n] = Local{inner, ol->type, ol->topLevel};
    ctx_->capturedInner.insert(inner);
    s.captureSlots.push_back(ol->slot);
  }
  for (int j = 0; j < hidden; ++j) {
    newSlot("");
    s.captureSlots.push_back(s.tempBase + j);
  }
  s.parforHidden = hidden;
  out_.functions[idx].captureCount = static_cast<int>(s.captureSlots.size());
  out_.functions[idx].params = {T(TypeKind::Int), T(TypeKind::Int), T(TypeKind::Int)};
  // the loop variables, set from k at the top of each iteration
  switch (s.kind) {
    case StmtKind::ForIter:
      s.varSlots = {declareLocal(s.vars[0], elemTypes[0], s.varRanges[0])};
      break;
    case StmtKind::ForEnumerate:
      s.varSlots = {declareLocal(s.vars[0], T(TypeKind::Int), s.varRanges[0]),
                    declareLocal(s.vars.size() > 1 ? s.vars[1] : "_", elemTypes[0],
                                 s.varRanges.size() > 1 ? s.varRanges[1] : s.range)};
      break;
    case StmtKind::ForZip:
      for (size_t i = 0; i < s.vars.size() && i < elemTypes.size(); ++i)
        s.varSlots.push_back(declareLocal(s.vars[i], elemTypes[i], s.varRanges[i]));
      break;
    case StmtKind::ForGrid:
      for (size_t i = 0; i < s.vars.size() && i < nOps; ++i)
        s.varSlots.push_back(declareLocal(s.vars[i], T(TypeKind::Int), s.varRanges[i]));
      s.parforTmp = newSlot("");
      break;
    default: break;
  }
  if (s.when) {
    checkExpr(*s.when, nullptr);
    requireBool(*s.when, "a when filter");
  }
  pushScope();
  for (StmtPtr& st : s.body) checkStmt(*st);
  popScope();
  popScope();
  ctx_ = outer;
}

static void collectNamesStmt(const Stmt& s, std::set<std::string>& out);

void collectNames(const Block& b, std::set<std::string>& out) {
  for (const StmtPtr& s : b) collectNamesStmt(*s, out);
}

static void collectNamesStmt(const Stmt& s, std::set<std::string>& out) {
  for (const Expr* e : {s.init.get(), s.target.get(), s.value.get(), s.from.get(), s.to.get(),
                        s.by.get(), s.when.get()})
    if (e) collectNamesExpr(*e, out);
  for (auto& e : s.ctorArgs) collectNamesExpr(*e, out);
  for (auto& e : s.args) collectNamesExpr(*e, out);
  for (auto& e : s.conds) collectNamesExpr(*e, out);
  for (auto& b : s.blocks) collectNames(b, out);
  collectNames(s.elseBlock, out);
  collectNames(s.body, out);
  for (auto& c : s.catches) collectNames(c.body, out);
  for (const std::string& d : s.declType.shapeDims) out.insert(d);
}

void collectNamesExpr(const Expr& e, std::set<std::string>& out) {
  if (e.kind == ExprKind::Name) out.insert(e.name);
  if (e.object) collectNamesExpr(*e.object, out);
  for (auto& a : e.args) collectNamesExpr(*a, out);
}

}  // namespace tg::check
