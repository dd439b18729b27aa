// Unit tests: elementwise array operators (runtime/array_ops): broadcasting, dtype
// promotion, integer semantics, comparisons and logic, errors, temporary elision.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "array_test_support.h"

using namespace tg;
using namespace tg::arraytest;

namespace {

TEST(ArrayOps, SameShapeDouble) {
  Value a = darr({2, 2}, {1, 2, 3, 4});
  Value b = darr({2, 2}, {10, 20, 30, 40});
  Value r = arrayBinary(BinOp::Add, a, b);
  EXPECT_EQ(A(r).dtype, DType::Double);
  EXPECT_EQ(A(r).shape, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(A(r).d, (std::vector<double>{11, 22, 33, 44}));
  EXPECT_EQ(A(arrayBinary(BinOp::Sub, b, a)).d, (std::vector<double>{9, 18, 27, 36}));
  EXPECT_EQ(A(arrayBinary(BinOp::Mul, a, b)).d, (std::vector<double>{10, 40, 90, 160}));
  EXPECT_EQ(A(arrayBinary(BinOp::Div, b, a)).d, (std::vector<double>{10, 10, 10, 10}));
  EXPECT_EQ(A(arrayBinary(BinOp::Pow, a, D(2.0))).d, (std::vector<double>{1, 4, 9, 16}));
  EXPECT_EQ(A(arrayBinary(BinOp::Pow, a, D(0.5))).d[3], 2.0);
  EXPECT_EQ(A(arrayBinary(BinOp::Mod, darr({3}, {5.5, -5.5, 7}), D(2.0))).d, (std::vector<double>{1.5, -1.5, 1}));
  // operands untouched
  EXPECT_EQ(A(a).d, (std::vector<double>{1, 2, 3, 4}));
}

TEST(ArrayOps, ScalarOnEitherSide) {
  Value a = darr({3}, {1, 2, 4});
  EXPECT_EQ(A(arrayBinary(BinOp::Sub, D(10), a)).d, (std::vector<double>{9, 8, 6}));
  EXPECT_EQ(A(arrayBinary(BinOp::Sub, a, D(1))).d, (std::vector<double>{0, 1, 3}));
  EXPECT_EQ(A(arrayBinary(BinOp::Div, D(8), a)).d, (std::vector<double>{8, 4, 2}));
  EXPECT_EQ(A(arrayBinary(BinOp::Pow, D(2), a)).d, (std::vector<double>{2, 4, 16}));
  // int scalar with double array -> double
  Value r = arrayBinary(BinOp::Mul, a, I(3));
  EXPECT_EQ(A(r).dtype, DType::Double);
  EXPECT_EQ(A(r).d, (std::vector<double>{3, 6, 12}));
}

TEST(ArrayOps, BroadcastShapes) {
  EXPECT_EQ(broadcastShapes({2, 3}, {3}), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(broadcastShapes({2, 1}, {1, 3}), (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(broadcastShapes({4, 1, 5}, {3, 1}), (std::vector<int64_t>{4, 3, 5}));
  EXPECT_EQ(broadcastShapes({1}, {7}), (std::vector<int64_t>{7}));
  EXPECT_EQ(broadcastShapes({0, 3}, {1, 3}), (std::vector<int64_t>{0, 3}));
  std::string msg = errorOf([] { broadcastShapes({2, 3}, {4}); }, errc::Value);
  EXPECT_EQ(msg, "operands could not be broadcast together with shapes [2,3] and [4]");
}

TEST(ArrayOps, BroadcastRowAndColumn) {
  Value m = darr({2, 3}, {1, 2, 3, 4, 5, 6});
  Value row = darr({3}, {10, 20, 30});
  Value col = darr({2, 1}, {100, 200});
  Value r1 = arrayBinary(BinOp::Add, m, row);
  EXPECT_EQ(A(r1).shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(A(r1).d, (std::vector<double>{11, 22, 33, 14, 25, 36}));
  Value r2 = arrayBinary(BinOp::Add, m, col);
  EXPECT_EQ(A(r2).d, (std::vector<double>{101, 102, 103, 204, 205, 206}));
  // outer product by broadcasting [2,1] x [3]
  Value r3 = arrayBinary(BinOp::Mul, col, row);
  EXPECT_EQ(A(r3).shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(A(r3).d, (std::vector<double>{1000, 2000, 3000, 2000, 4000, 6000}));
  // row on the left
  Value r4 = arrayBinary(BinOp::Sub, row, m);
  EXPECT_EQ(A(r4).d, (std::vector<double>{9, 18, 27, 6, 15, 24}));
}

TEST(ArrayOps, Broadcast3D) {
  // [2,1,3] + [4,1] -> [2,4,3]
  std::vector<double> av(6), bv(4);
  for (int k = 0; k < 6; ++k) av[k] = k;
  for (int k = 0; k < 4; ++k) bv[k] = 100 * k;
  Value a = darr({2, 1, 3}, av);
  Value b = darr({4, 1}, bv);
  Value r = arrayBinary(BinOp::Add, a, b);
  ASSERT_EQ(A(r).shape, (std::vector<int64_t>{2, 4, 3}));
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 3; ++k) EXPECT_EQ(A(r).d[(i * 4 + j) * 3 + k], (i * 3 + k) + 100 * j);
}

TEST(ArrayOps, BroadcastSizeOneArrayActsLikeScalar) {
  Value a = iarr({1}, {5});
  Value b = iarr({2, 2}, {1, 2, 3, 4});
  Value r = arrayBinary(BinOp::Sub, a, b);
  EXPECT_EQ(A(r).shape, (std::vector<int64_t>{2, 2}));
  EXPECT_EQ(A(r).i, (std::vector<int64_t>{4, 3, 2, 1}));
}

TEST(ArrayOps, BroadcastErrorNamesBothShapes) {
  Value a = darr({2, 3}, {1, 2, 3, 4, 5, 6});
  Value b = darr({4}, {1, 2, 3, 4});
  std::string msg = errorOf([&] { arrayBinary(BinOp::Add, a, b); }, errc::Value);
  EXPECT_EQ(msg, "operands could not be broadcast together with shapes [2,3] and [4]");
  msg = errorOf([&] { arrayBinary(BinOp::Lt, b, a); }, errc::Value);
  EXPECT_EQ(msg, "operands could not be broadcast together with shapes [4] and [2,3]");
}

TEST(ArrayOps, EmptyArrays) {
  Value e = darr({0}, {});
  Value r = arrayBinary(BinOp::Add, e, D(1));
  EXPECT_EQ(A(r).size(), 0);
  Value e2 = darr({0, 3}, {});
  Value r2 = arrayBinary(BinOp::Mul, e2, darr({3}, {1, 2, 3}));
  EXPECT_EQ(A(r2).shape, (std::vector<int64_t>{0, 3}));
  // integer division by a zero scalar does not fail on an empty array
  EXPECT_EQ(A(arrayBinary(BinOp::Div, iarr({0}, {}), I(0))).size(), 0);
}

TEST(ArrayOps, IntArithmeticStaysInt) {
  Value a = iarr({4}, {7, -7, 9, 2});
  Value b = iarr({4}, {2, 2, -4, 3});
  Value s = arrayBinary(BinOp::Add, a, b);
  EXPECT_EQ(A(s).dtype, DType::Int);
  EXPECT_EQ(A(s).i, (std::vector<int64_t>{9, -5, 5, 5}));
  // `/` truncates toward zero, `%` has the sign of the dividend
  EXPECT_EQ(A(arrayBinary(BinOp::Div, a, b)).i, (std::vector<int64_t>{3, -3, -2, 0}));
  EXPECT_EQ(A(arrayBinary(BinOp::Mod, a, b)).i, (std::vector<int64_t>{1, -1, 1, 2}));
  EXPECT_EQ(A(arrayBinary(BinOp::Pow, a, I(2))).i, (std::vector<int64_t>{49, 49, 81, 4}));
  EXPECT_EQ(A(arrayBinary(BinOp::Pow, I(2), iarr({3}, {0, 10, 62}))).i,
            (std::vector<int64_t>{1, 1024, int64_t{1} << 62}));
  // overflow wraps (no UB)
  Value big = iarr({1}, {std::numeric_limits<int64_t>::max()});
  EXPECT_EQ(A(arrayBinary(BinOp::Add, big, I(1))).i[0], std::numeric_limits<int64_t>::min());
  Value mn = iarr({1}, {std::numeric_limits<int64_t>::min()});
  EXPECT_EQ(A(arrayBinary(BinOp::Div, mn, I(-1))).i[0], std::numeric_limits<int64_t>::min());
  EXPECT_EQ(A(arrayBinary(BinOp::Mod, mn, I(-1))).i[0], 0);
}

TEST(ArrayOps, IntDivisionByZero) {
  Value a = iarr({3}, {1, 2, 3});
  EXPECT_EQ(errorOf([&] { arrayBinary(BinOp::Div, a, I(0)); }, errc::Value), "integer division by zero");
  EXPECT_EQ(errorOf([&] { arrayBinary(BinOp::Mod, a, iarr({3}, {1, 0, 1})); }, errc::Value), "integer division by zero");
  errorOf([&] { arrayBinary(BinOp::Pow, a, I(-1)); }, errc::Value);
  // mixed int/double -> double division: no error, IEEE result
  Value r = arrayBinary(BinOp::Div, a, D(0.0));
  EXPECT_TRUE(std::isinf(A(r).d[0]));
}

TEST(ArrayOps, MixedPromotesToDouble) {
  Value a = iarr({3}, {1, 2, 3});
  Value b = darr({3}, {0.5, 0.5, 0.5});
  Value r = arrayBinary(BinOp::Add, a, b);
  EXPECT_EQ(A(r).dtype, DType::Double);
  EXPECT_EQ(A(r).d, (std::vector<double>{1.5, 2.5, 3.5}));
  Value q = arrayBinary(BinOp::Div, a, D(2.0));
  EXPECT_EQ(A(q).d, (std::vector<double>{0.5, 1, 1.5}));
  Value q2 = arrayBinary(BinOp::Div, D(1.0), a);
  EXPECT_EQ(A(q2).dtype, DType::Double);
  EXPECT_EQ(A(arrayBinary(BinOp::Pow, a, D(2.0))).dtype, DType::Double);
}

TEST(ArrayOps, Comparisons) {
  Value a = darr({4}, {1, 2, 3, 4});
  Value r = arrayBinary(BinOp::Gt, a, D(2.5));
  EXPECT_EQ(A(r).dtype, DType::Bool);
  EXPECT_EQ(A(r).b, (std::vector<uint8_t>{0, 0, 1, 1}));
  EXPECT_EQ(A(arrayBinary(BinOp::Le, a, I(2))).b, (std::vector<uint8_t>{1, 1, 0, 0}));
  EXPECT_EQ(A(arrayBinary(BinOp::Eq, iarr({3}, {1, 2, 3}), darr({3}, {1, 2.5, 3}))).b, (std::vector<uint8_t>{1, 0, 1}));
  EXPECT_EQ(A(arrayBinary(BinOp::Ne, iarr({3}, {1, 2, 3}), I(2))).b, (std::vector<uint8_t>{1, 0, 1}));
  EXPECT_EQ(A(arrayBinary(BinOp::Ge, D(2), a)).b, (std::vector<uint8_t>{1, 1, 0, 0}));
  EXPECT_EQ(A(arrayBinary(BinOp::Lt, a, darr({2, 1}, {2, 3}))).shape, (std::vector<int64_t>{2, 4}));
  // nan compares unequal to everything
  EXPECT_EQ(A(arrayBinary(BinOp::Eq, darr({1}, {NAN}), D(NAN))).b[0], 0);
  // int comparisons are exact beyond 2^53
  Value big = iarr({1}, {(int64_t{1} << 60) + 1});
  EXPECT_EQ(A(arrayBinary(BinOp::Eq, big, I(int64_t{1} << 60))).b[0], 0);
  // bool == bool
  Value m = barr({3}, {1, 0, 1});
  EXPECT_EQ(A(arrayBinary(BinOp::Eq, m, B(true))).b, (std::vector<uint8_t>{1, 0, 1}));
}

TEST(ArrayOps, LogicAndNot) {
  Value p = barr({4}, {1, 1, 0, 0});
  Value q = barr({4}, {1, 0, 1, 0});
  EXPECT_EQ(A(arrayBinary(BinOp::And, p, q)).b, (std::vector<uint8_t>{1, 0, 0, 0}));
  EXPECT_EQ(A(arrayBinary(BinOp::Or, p, q)).b, (std::vector<uint8_t>{1, 1, 1, 0}));
  EXPECT_EQ(A(arrayBinary(BinOp::And, p, B(true))).b, (std::vector<uint8_t>{1, 1, 0, 0}));
  EXPECT_EQ(A(arrayUnary(UnOp::Not, p)).b, (std::vector<uint8_t>{0, 0, 1, 1}));
}

TEST(ArrayOps, Negation) {
  Value r = arrayUnary(UnOp::Neg, darr({2}, {1.5, -2}));
  EXPECT_EQ(A(r).d, (std::vector<double>{-1.5, 2}));
  Value ri = arrayUnary(UnOp::Neg, iarr({2}, {3, std::numeric_limits<int64_t>::min()}));
  EXPECT_EQ(A(ri).dtype, DType::Int);
  EXPECT_EQ(A(ri).i, (std::vector<int64_t>{-3, std::numeric_limits<int64_t>::min()}));
}

TEST(ArrayOps, TypeErrors) {
  Value m = barr({2}, {1, 0});
  Value d = darr({2}, {1, 2});
  EXPECT_EQ(errorOf([&] { arrayBinary(BinOp::Add, m, d); }, errc::Type),
            "operator + not supported between array<bool> and array<double>");
  EXPECT_EQ(errorOf([&] { arrayBinary(BinOp::Add, d, B(true)); }, errc::Type),
            "operator + not supported between array<double> and bool");
  errorOf([&] { arrayBinary(BinOp::And, d, d); }, errc::Type);
  errorOf([&] { arrayBinary(BinOp::Lt, m, m); }, errc::Type);
  errorOf([&] { arrayBinary(BinOp::Eq, m, d); }, errc::Type);
  errorOf([&] { arrayBinary(BinOp::Add, d, S("x")); }, errc::Type);
  errorOf([&] { arrayUnary(UnOp::Not, d); }, errc::Type);
  errorOf([&] { arrayUnary(UnOp::Neg, m); }, errc::Type);
}

TEST(ArrayOps, PowTwoIsExactSquare) {
  Value a = darr({4}, {1.1, -3.7, 1e200, 0.3});
  Value r = arrayBinary(BinOp::Pow, a, D(2.0));
  for (int k = 0; k < 4; ++k) EXPECT_EQ(A(r).d[k], std::pow(A(a).d[k], 2.0));
}

TEST(ArrayOps, ConsumeReusesUniqueTemporaries) {
  Value x = darr({3}, {1, 2, 3});
  Value t = arrayBinary(BinOp::Mul, x, D(2.0));  // refs == 1: a temporary
  ArrayObject* tObj = t.as<ArrayObject>();
  Value r = arrayBinaryConsume(BinOp::Add, std::move(t), D(1.0));
  EXPECT_EQ(r.as<ArrayObject>(), tObj);  // buffer reused
  EXPECT_EQ(A(r).d, (std::vector<double>{3, 5, 7}));
  // a shared operand is never overwritten
  Value shared = x;
  Value r2 = arrayBinaryConsume(BinOp::Add, std::move(shared), D(1.0));
  EXPECT_NE(r2.as<ArrayObject>(), x.as<ArrayObject>());
  EXPECT_EQ(A(x).d, (std::vector<double>{1, 2, 3}));
  // right operand reuse, and no reuse when the shape differs (broadcast target)
  Value u = arrayBinary(BinOp::Mul, x, D(1.0));
  ArrayObject* uObj = u.as<ArrayObject>();
  Value r3 = arrayBinaryConsume(BinOp::Sub, D(10.0), std::move(u));
  EXPECT_EQ(r3.as<ArrayObject>(), uObj);
  EXPECT_EQ(A(r3).d, (std::vector<double>{9, 8, 7}));
  Value small = darr({3}, {1, 1, 1});
  Value r4 = arrayBinaryConsume(BinOp::Add, std::move(small), darr({2, 3}, {0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(A(r4).shape, (std::vector<int64_t>{2, 3}));
  EXPECT_EQ(A(r4).d, (std::vector<double>{1, 1, 1, 2, 2, 2}));
  // dtype change (comparison) allocates
  Value c = arrayBinary(BinOp::Mul, x, D(1.0));
  Value r5 = arrayBinaryConsume(BinOp::Gt, std::move(c), D(1.5));
  EXPECT_EQ(A(r5).dtype, DType::Bool);
  EXPECT_EQ(A(r5).b, (std::vector<uint8_t>{0, 1, 1}));
}

TEST(ArrayOps, ChainedExpressionMatchesScalarMath) {
  const int n = 1000;
  std::vector<double> xs(n);
  for (int k = 0; k < n; ++k) xs[k] = k * 1e-3;
  Value x = darr({n}, xs);
  std::vector<double> sv(n);
  for (int k = 0; k < n; ++k) sv[k] = std::sin(xs[k]);
  Value s = darr({n}, sv);
  Value y = arrayBinaryConsume(BinOp::Add,
                               arrayBinaryConsume(BinOp::Add, arrayBinary(BinOp::Pow, s, D(2.0)),
                                                  arrayBinary(BinOp::Mul, x, D(2.0))),
                               D(1.0));
  for (int k = 0; k < n; ++k) EXPECT_EQ(A(y).d[k], (sv[k] * sv[k] + xs[k] * 2.0) + 1.0);
}

TEST(ArrayOps, StridedInnerBroadcast) {
  // [3,1] op [1,4] needs both operands strided in the inner loop region
  Value a = iarr({3, 1}, {1, 2, 3});
  Value b = iarr({1, 4}, {10, 20, 30, 40});
  Value r = arrayBinary(BinOp::Mul, a, b);
  ASSERT_EQ(A(r).shape, (std::vector<int64_t>{3, 4}));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 4; ++j) EXPECT_EQ(A(r).i[i * 4 + j], (i + 1) * 10 * (j + 1));
  // broadcast in the middle axis: [2,1,2] + [2,3,2]
  Value c = iarr({2, 1, 2}, {1, 2, 3, 4});
  std::vector<int64_t> dv(12);
  for (int k = 0; k < 12; ++k) dv[k] = 100 * k;
  Value d = iarr({2, 3, 2}, dv);
  Value r2 = arrayBinary(BinOp::Add, c, d);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 2; ++k) EXPECT_EQ(A(r2).i[(i * 3 + j) * 2 + k], (i * 2 + k + 1) + 100 * ((i * 3 + j) * 2 + k));
}

}  // namespace
