// parfor lowering: the body of a `parfor` becomes a function of its own (ParforBody) that
// the VM runs over fixed, contiguous chunks of the range, with the outer locals it names
// passed in as captures.
#include <set>
#include <string>
#include <vector>

#include "lang/checker_internal.h"

namespace tg::check {

void Checker::checkParFor(Stmt& s) {
  // Every form is lowered to a range over a linear index k (slot 0 of the lifted body):
  // iteration forms read item k of views computed once outside, grid decodes k into its
  // indices.
  const std::vector<Type> items = checkLoopOperands(s);
  if (s.kind == StmtKind::ForRange)
    for (Expr* e : {s.from.get(), s.to.get(), s.by.get()})
      if (e) coerce(*e, T(TypeKind::Int), "a parfor bound");
  const int hidden = parforViews(s);
  const int body = addParforBody(s);

  FuncCtx c;
  c.function = body;
  c.ret = T(TypeKind::None);
  c.parent = ctx_;
  c.isParfor = true;
  c.loopDepth = 1;  // `continue` ends the iteration
  c.module = ctx_->module;
  FuncCtx* outer = ctx_;
  ctx_ = &c;
  pushScope();
  declareParforParams(s, *outer, hidden);
  // the loop variables, set from k at the top of each iteration
  if (s.kind == StmtKind::ForGrid) {
    for (size_t i = 0; i < s.vars.size() && i < s.args.size(); ++i)
      s.varSlots.push_back(declareLocal(s.vars[i], T(TypeKind::Int), s.varRanges[i], SymbolKind::LoopVariable));
    s.parforTmp = newSlot("");
  } else {
    declareItemVars(s, items);
  }
  if (s.when) {
    checkExpr(*s.when, nullptr);
    requireBool(*s.when, "a when filter");
  }
  checkBlock(s.body);
  popScope();
  ctx_ = outer;
}

// Temporaries of the enclosing function for what the body reads item k from: the views
// of the iterated values or the grid's extents. Returns how many the body is passed.
int Checker::parforViews(Stmt& s) {
  const int nOps = static_cast<int>(s.args.size());
  switch (s.kind) {
    case StmtKind::ForIter: case StmtKind::ForEnumerate:
      s.tempBase = newTemps(2);  // view, count
      return 1;
    case StmtKind::ForZip:
      s.tempBase = newTemps(nOps + 2);  // views, count, scratch
      return nOps;
    case StmtKind::ForGrid:
      s.tempBase = newTemps(nOps + 1);  // extents, count
      return nOps;
    default: return 0;
  }
}

int Checker::addParforBody(Stmt& s) {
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
  return idx;
}

// The body's first slots, in the order PARFOR passes them: index, limit, step; then a
// copy of every outer local the body names (its captures); then the hidden views/extents.
void Checker::declareParforParams(Stmt& s, FuncCtx& outer, int hidden) {
  std::set<std::string> names;
  collectNames(s.body, names);
  if (s.when) collectNamesExpr(*s.when, names);
  const bool range = s.kind == StmtKind::ForRange;
  int loopSlot = newSlot(range ? s.vars[0] : "");
  newTemps(2);
  if (range) {
    ctx_->scopes.back()[s.vars[0]] = Local{loopSlot, T(TypeKind::Int)};
    bindLoopSymbol(s, 0, T(TypeKind::Int));
  }
  std::set<std::string> loopVars(s.vars.begin(), s.vars.end());
  for (const std::string& n : names) {
    if (loopVars.count(n)) continue;
    Local* ol = lookupLocalIn(&outer, n);
    if (!ol) continue;
    int inner = newSlot(n);
    ctx_->scopes.back()[n] = Local{inner, ol->type, ol->topLevel, ol->symbol};
    ctx_->capturedInner.insert(inner);
    s.captureSlots.push_back(ol->slot);
  }
  for (int j = 0; j < hidden; ++j) {
    newSlot("");
    s.captureSlots.push_back(s.tempBase + j);
  }
  s.parforHidden = hidden;
  out_.functions[ctx_->function].captureCount = static_cast<int>(s.captureSlots.size());
  out_.functions[ctx_->function].params = {T(TypeKind::Int), T(TypeKind::Int), T(TypeKind::Int)};
}

// Iterations run at the same time, so the body may assign only its own locals and array
// elements: an outer variable or a global assigned by every iteration would race.
void Checker::reportParforAssign(const Expr& tgt, bool global) {
  if (global)  // (a top-level variable kept as a script local is a global to the user)
    err(kType, tgt.range, "a parfor body cannot assign the global '" + tgt.name + "'");
  else
    err(kType, tgt.range, "a parfor body cannot assign '" + tgt.name +
                              "' of the enclosing function (iterations would race); write to an array element instead");
}

namespace {

void collectNamesStmt(const Stmt& s, std::set<std::string>& out) {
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

}  // namespace

void collectNames(const Block& b, std::set<std::string>& out) {
  for (const StmtPtr& s : b) collectNamesStmt(*s, out);
}

void collectNamesExpr(const Expr& e, std::set<std::string>& out) {
  if (e.kind == ExprKind::Name) out.insert(e.name);
  if (e.object) collectNamesExpr(*e.object, out);
  for (auto& a : e.args) collectNamesExpr(*a, out);
}

}  // namespace tg::check
