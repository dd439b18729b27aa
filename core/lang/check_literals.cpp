// Typing of [..] literals: a collection, a 1-D array, a matrix (`[1, 2 @ 3, 4]` or stacked
// rows) or a shaped array (`[..] with (2, 3)`), decided by the elements and what is expected.
#include <string>

#include "lang/checker_internal.h"

namespace tg::check {

Type Checker::literalType(Expr& e, const Type* expected) {
  bool wantCollection = expected && (expected->is(TypeKind::Collection) || expected->is(TypeKind::Any));
  bool wantArray = expected && expected->is(TypeKind::Array);
  const Type* elemHint = nullptr;
  Type hint;
  if (wantArray && expected->elem != ElemType::Unknown) {
    hint = scalarOfElem(expected->elem);
    elemHint = &hint;
  }
  for (ExprPtr& a : e.args) checkExpr(*a, wantCollection ? nullptr : elemHint);
  if (e.kind == ExprKind::Matrix || !e.withShape.empty()) wantCollection = false;
  bool allScalar = !e.args.empty();
  bool allBool = true, allInt = true, anyDyn = false, allRank1 = !e.args.empty();
  ElemType rowElem = ElemType::Unknown;
  int64_t rowLen = -1;
  for (ExprPtr& a : e.args) {
    const Type& t = a->type;
    if (isInvalid(t)) return T(TypeKind::Invalid);
    if (!t.isScalar()) allScalar = false;
    if (t.is(TypeKind::Any)) anyDyn = true;
    if (!t.is(TypeKind::Bool)) allBool = false;
    if (!t.is(TypeKind::Int)) allInt = false;
    if (!(t.is(TypeKind::Array) && t.rank == 1 && t.elem != ElemType::Unknown)) allRank1 = false;
    else {
      rowElem = rowElem == ElemType::Unknown ? t.elem : promote(rowElem, t.elem);
      int64_t len = t.shape.size() == 1 ? t.shape[0] : -1;
      if (rowLen == -1) rowLen = len;
      else if (len != rowLen) rowLen = -2;
    }
  }
  if (e.args.empty()) {
    if (wantArray) {
      Type t = Type::array(expected->elem == ElemType::Unknown ? ElemType::Double : expected->elem, 1);
      t.shape = {0};
      return t;
    }
    e.literalAsCollection = true;
    return T(TypeKind::Collection);
  }
  if (wantCollection || (!wantArray && !allScalar && !(allRank1 && e.kind == ExprKind::Vector && e.withShape.empty() && !anyDyn && !wantCollection))) {
    if (e.kind == ExprKind::Matrix || !e.withShape.empty()) {
      err(kType, e.range, "a matrix or shaped literal needs int, double or bool elements");
      return T(TypeKind::Invalid);
    }
    e.literalAsCollection = true;
    return T(TypeKind::Collection);
  }
  if (allRank1 && e.kind == ExprKind::Vector && e.withShape.empty()) {
    // [rowA, rowB]: rows of equal length stacked into a matrix
    Type t = Type::array(rowElem, 2);
    if (rowLen >= 0) t.shape = {static_cast<int64_t>(e.args.size()), rowLen};
    e.rowLengths = {-1};  // marks a row stack for the compiler
    return t;
  }
  ElemType el;
  if (anyDyn) {
    el = wantArray && expected->elem != ElemType::Unknown ? expected->elem : ElemType::Unknown;
  } else if (allBool) {
    el = ElemType::Bool;
  } else if (allInt && !(wantArray && expected->elem == ElemType::Double)) {
    el = ElemType::Int;
  } else {
    el = ElemType::Double;
    for (ExprPtr& a : e.args) {
      if (a->type.is(TypeKind::Bool)) {
        err(kType, a->range, "cannot mix bool and numbers in an array literal");
        return T(TypeKind::Invalid);
      }
    }
  }
  if (!anyDyn) {
    for (ExprPtr& a : e.args)
      if (el == ElemType::Double && a->type.is(TypeKind::Int)) a->conv = Conv::IntToDouble;
  } else if (el != ElemType::Unknown) {
    for (ExprPtr& a : e.args) {
      Conv c;
      Type ct;
      if (assignable(scalarOfElem(el), a->type, c, ct)) {
        a->conv = c;
        if (c == Conv::Check) a->convType = ct;
      }
    }
  }
  Type t = Type::array(el, 1);
  t.shape = {static_cast<int64_t>(e.args.size())};
  if (e.kind == ExprKind::Matrix) {
    t.rank = 2;
    t.shape = {static_cast<int64_t>(e.rowLengths.size()), static_cast<int64_t>(e.rowLengths[0])};
  }
  if (!e.withShape.empty()) {
    int64_t n = 1;
    bool overflow = false;
    for (int64_t d : e.withShape) overflow = __builtin_mul_overflow(n, d, &n) || overflow;
    if (overflow)  // a wrapped product could equal the literal's count
      err(kType, e.range, "shape has too many elements (more than 9223372036854775807)");
    else if (n != static_cast<int64_t>(e.args.size()))
      err(kType, e.range, "shape (" + std::to_string(n) + " elements) does not match the " +
                              std::to_string(e.args.size()) + " elements of the literal");
    t.rank = static_cast<int>(e.withShape.size());
    t.shape = e.withShape;
  }
  return t;
}

}  // namespace tg::check
