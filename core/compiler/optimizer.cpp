#include "compiler/optimizer.h"

#include <cmath>

#include "util/arith.h"

namespace tg {
namespace {

bool isLit(const Expr& e) {
  return e.kind == ExprKind::IntLit || e.kind == ExprKind::DoubleLit || e.kind == ExprKind::BoolLit ||
         e.kind == ExprKind::StringLit;
}

// The literal's value after its own implicit conversion.
bool asDouble(const Expr& e, double& out) {
  if (e.kind == ExprKind::DoubleLit) { out = e.dval; return true; }
  if (e.kind == ExprKind::IntLit && e.conv == Conv::IntToDouble) { out = static_cast<double>(e.ival); return true; }
  return false;
}


void becomeInt(Expr& e, int64_t v) {
  e.kind = ExprKind::IntLit;
  e.ival = v;
  e.args.clear();
}
void becomeDouble(Expr& e, double v) {
  e.kind = ExprKind::DoubleLit;
  e.dval = v;
  e.args.clear();
}
void becomeBool(Expr& e, bool v) {
  e.kind = ExprKind::BoolLit;
  e.bval = v;
  e.args.clear();
}

}  // namespace

void foldConstants(Expr& e) {
  if (e.object) foldConstants(*e.object);
  for (ExprPtr& a : e.args) foldConstants(*a);
  if (e.kind == ExprKind::Unary && isLit(*e.args[0]) && e.args[0]->conv == Conv::None) {
    Expr& a = *e.args[0];
    if (e.op == Tok::Minus && a.kind == ExprKind::IntLit && e.type.is(TypeKind::Int)) becomeInt(e, arith::neg(a.ival));
    else if (e.op == Tok::Minus && a.kind == ExprKind::DoubleLit) becomeDouble(e, -a.dval);
    else if (e.op == Tok::Bang && a.kind == ExprKind::BoolLit) becomeBool(e, !a.bval);
    return;
  }
  if (e.kind != ExprKind::Binary || !isLit(*e.args[0]) || !isLit(*e.args[1])) return;
  Expr& l = *e.args[0];
  Expr& r = *e.args[1];
  Tok op = e.op;
  if (l.kind == ExprKind::IntLit && r.kind == ExprKind::IntLit && l.conv == Conv::None &&
      r.conv == Conv::None) {
    int64_t a = l.ival, b = r.ival;
    switch (op) {
      case Tok::Plus: return becomeInt(e, arith::add(a, b));
      case Tok::Minus: return becomeInt(e, arith::sub(a, b));
      case Tok::Star: return becomeInt(e, arith::mul(a, b));
      case Tok::Slash:
        if (b == 0) return;  // the VM raises "division by zero" at run time, with its location
        return becomeInt(e, arith::divNonZero(a, b));
      case Tok::Percent:
        if (b == 0) return;
        return becomeInt(e, arith::modNonZero(a, b));
      case Tok::StarStar:
        if (b < 0) return;  // the VM's error
        return becomeInt(e, arith::powNonNegative(a, b));
      case Tok::Lt: return becomeBool(e, a < b);
      case Tok::Le: return becomeBool(e, a <= b);
      case Tok::Gt: return becomeBool(e, a > b);
      case Tok::Ge: return becomeBool(e, a >= b);
      case Tok::Eq: return becomeBool(e, a == b);
      case Tok::Ne: return becomeBool(e, a != b);
      default: return;
    }
  }
  double a, b;
  if (asDouble(l, a) && asDouble(r, b)) {
    switch (op) {
      case Tok::Plus: return becomeDouble(e, a + b);
      case Tok::Minus: return becomeDouble(e, a - b);
      case Tok::Star: return becomeDouble(e, a * b);
      case Tok::Slash: return becomeDouble(e, a / b);
      case Tok::Percent: return becomeDouble(e, arith::mod(a, b));
      case Tok::StarStar: return becomeDouble(e, arith::pow(a, b));
      case Tok::Lt: return becomeBool(e, a < b);
      case Tok::Le: return becomeBool(e, a <= b);
      case Tok::Gt: return becomeBool(e, a > b);
      case Tok::Ge: return becomeBool(e, a >= b);
      case Tok::Eq: return becomeBool(e, a == b);
      case Tok::Ne: return becomeBool(e, a != b);
      default: return;
    }
  }
  if (l.kind == ExprKind::BoolLit && r.kind == ExprKind::BoolLit) {
    switch (op) {
      case Tok::AndAnd: return becomeBool(e, l.bval && r.bval);
      case Tok::OrOr: return becomeBool(e, l.bval || r.bval);
      case Tok::Eq: return becomeBool(e, l.bval == r.bval);
      case Tok::Ne: return becomeBool(e, l.bval != r.bval);
      default: return;
    }
  }
  if (l.kind == ExprKind::StringLit && r.kind == ExprKind::StringLit && op == Tok::Plus) {
    std::string s = l.name + r.name;
    e.kind = ExprKind::StringLit;
    e.name = std::move(s);
    e.args.clear();
  }
}

namespace {

void foldStmtExprs(Stmt& s) {
  for (Expr* e : {s.init.get(), s.target.get(), s.value.get(), s.from.get(), s.to.get(), s.by.get(),
                  s.when.get()})
    if (e) foldConstants(*e);
  for (auto& e : s.ctorArgs) foldConstants(*e);
  for (auto& e : s.args) foldConstants(*e);
  for (auto& e : s.conds) foldConstants(*e);
}

}  // namespace

void foldBlock(Block& b) {
  for (StmtPtr& sp : b) {
    Stmt& s = *sp;
    foldStmtExprs(s);
    for (Block& bb : s.blocks) foldBlock(bb);
    foldBlock(s.elseBlock);
    foldBlock(s.body);
    for (CatchClause& c : s.catches) foldBlock(c.body);
  }
}

}  // namespace tg
