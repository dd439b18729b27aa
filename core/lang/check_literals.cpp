// Typing of literals. [..] is a collection, a 1-D array, a matrix (`[1, 2 @ 3, 4]` or
// stacked rows) or a shaped array (`[..] with (2, 3)`), decided by its elements and by what
// the code around it expects; {..} is a table.
#include <string>
#include <vector>

#include "lang/checker_internal.h"

namespace tg::check {

namespace {

// What the checked elements of a literal are.
struct Elements {
  bool anyInvalid = false;
  bool allScalar = true;
  bool allBool = true;
  bool allInt = true;
  bool anyDyn = false;   // an `any` element: its dtype is known only at run time
  bool allRows = true;   // all 1-D arrays of a known dtype: [rowA, rowB] stacks them
  ElemType rowElem = ElemType::Unknown;
  int64_t rowLen = -1;   // the rows' common length; -1 unknown, -2 they differ
};

Elements summarize(const std::vector<ExprPtr>& args) {
  Elements s;
  s.allScalar = s.allRows = !args.empty();
  for (const ExprPtr& a : args) {
    const Type& t = a->type;
    if (isInvalid(t)) s.anyInvalid = true;
    if (!t.isScalar()) s.allScalar = false;
    if (t.is(TypeKind::Any)) s.anyDyn = true;
    if (!t.is(TypeKind::Bool)) s.allBool = false;
    if (!t.is(TypeKind::Int)) s.allInt = false;
    if (!(t.is(TypeKind::Array) && t.rank == 1 && t.elem != ElemType::Unknown)) {
      s.allRows = false;
    } else {
      s.rowElem = s.rowElem == ElemType::Unknown ? t.elem : promote(s.rowElem, t.elem);
      int64_t len = t.shape.size() == 1 ? t.shape[0] : -1;
      if (s.rowLen == -1) s.rowLen = len;
      else if (len != s.rowLen) s.rowLen = -2;
    }
  }
  return s;
}

}  // namespace

Type Checker::literalType(Expr& e, const LiteralContext& want) {
  // the dtype asked for is the hint of nested literals
  const Type elemHint = scalarOfElem(want.arrayElem);
  for (ExprPtr& a : e.args) checkExpr(*a, want.arrayElem != ElemType::Unknown ? &elemHint : nullptr);
  const Elements elems = summarize(e.args);
  if (elems.anyInvalid) return T(TypeKind::Invalid);
  if (e.args.empty()) {
    if (want.wantArray) {
      Type t = Type::array(want.arrayElem == ElemType::Unknown ? ElemType::Double : want.arrayElem, 1);
      t.shape = {0};
      return t;
    }
    e.literalAsCollection = true;
    return T(TypeKind::Collection);
  }
  // a matrix or a shape makes an array, whatever is expected
  const bool shaped = e.kind == ExprKind::Matrix || !e.withShape.empty();
  const bool rowStack = elems.allRows && !shaped;
  if ((want.wantCollection && !shaped) || (!want.wantArray && !elems.allScalar && !rowStack)) {
    if (shaped) {
      err(kType, e.range, "a matrix or shaped literal needs int, double or bool elements");
      return T(TypeKind::Invalid);
    }
    e.literalAsCollection = true;
    return T(TypeKind::Collection);
  }
  if (rowStack) {
    // [rowA, rowB]: rows of equal length stacked into a matrix
    Type t = Type::array(elems.rowElem, 2);
    if (elems.rowLen >= 0) t.shape = {static_cast<int64_t>(e.args.size()), elems.rowLen};
    e.rowLengths = {-1};  // marks a row stack for the compiler
    return t;
  }
  ElemType dtype;
  if (elems.anyDyn) {
    dtype = want.arrayElem;  // Unknown unless asked for: the elements are checked at run time
  } else if (elems.allBool) {
    dtype = ElemType::Bool;
  } else if (elems.allInt && want.arrayElem != ElemType::Double) {
    dtype = ElemType::Int;
  } else {
    dtype = ElemType::Double;
    for (ExprPtr& a : e.args) {
      if (a->type.is(TypeKind::Bool)) {
        err(kType, a->range, "cannot mix bool and numbers in an array literal");
        return T(TypeKind::Invalid);
      }
    }
  }
  if (!elems.anyDyn) {
    if (dtype == ElemType::Double)
      for (ExprPtr& a : e.args)
        if (a->type.is(TypeKind::Int)) a->conv = Conv::IntToDouble;
  } else if (dtype != ElemType::Unknown) {  // `any` elements are checked against the dtype
    for (ExprPtr& a : e.args) convert(*a, scalarOfElem(dtype));
  }
  Type t = Type::array(dtype, 1);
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

// {k: v, ..}: args alternate key, value
Type Checker::tableLiteralType(Expr& e) {
  for (size_t i = 0; i < e.args.size(); ++i) {
    checkExpr(*e.args[i], nullptr);
    if (i % 2 == 0) checkTableKey(*e.args[i]);
  }
  return T(TypeKind::Table);
}

}  // namespace tg::check
