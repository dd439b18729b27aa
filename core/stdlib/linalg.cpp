// Module "math/linalg": dense and sparse linear algebra through Eigen 3.4 (the only
// translation unit that includes Eigen).
//
// Dense matrices are rank-2 arrays (row-major; int arrays are converted to double);
// right-hand sides are rank-1 (one vector) or rank-2 (one column per system). Sparse
// matrices are the native type "sparseMatrix" (Eigen::SparseMatrix<double>, built from
// triplets with duplicates summed). Eigen runs single-threaded here (no OpenMP), so every
// result is deterministic.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "object/format.h"
#include "stdlib/array_internal.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;
using RowMat = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Vec = Eigen::VectorXd;
using SpMat = Eigen::SparseMatrix<double>;

struct SparseMatrixObject : NativeObject {
  static const NativeType kType;
  SparseMatrixObject() : NativeObject(kType) {}
  SpMat m;
  size_t byteSize() const override {
    return static_cast<size_t>(m.nonZeros()) * (sizeof(double) + sizeof(SpMat::StorageIndex)) +
           static_cast<size_t>(m.outerSize() + 1) * sizeof(SpMat::StorageIndex);
  }
  std::string describe() const override {
    return "sparseMatrix{rows=" + std::to_string(m.rows()) + ", cols=" + std::to_string(m.cols()) +
           ", nnz=" + std::to_string(m.nonZeros()) + "}";
  }
};

[[noreturn]] void fail(const char* cat, const char* what, const std::string& msg) {
  throwError(cat, std::string(what) + ": " + msg);
}

// A numeric rank-2 array as a dense matrix.
RowMat matrixArg(const Value& v, const char* what, const char* role) {
  const ArrayObject& a = arrayArg(v, what);
  if (a.rank() != 2) fail(errc::Value, what, std::string(role) + " must be a matrix (rank 2), got shape " + shapeString(a.shape));
  if (a.dtype == DType::Bool) fail(errc::Type, what, std::string(role) + " must be numeric, got array<bool>");
  RowMat m(a.shape[0], a.shape[1]);
  const int64_t n = a.size();
  double* p = m.data();
  if (a.dtype == DType::Double) std::copy(a.d.begin(), a.d.end(), p);
  else for (int64_t k = 0; k < n; ++k) p[k] = static_cast<double>(a.i[k]);
  return m;
}

// A right-hand side: rank 1 (as one column) or rank 2; `rows` must match.
RowMat rhsArg(const Value& v, int64_t rows, const char* what, const std::vector<int64_t>& aShape, bool& isVector) {
  const ArrayObject& b = arrayArg(v, what);
  if (b.dtype == DType::Bool) fail(errc::Type, what, "right-hand side must be numeric, got array<bool>");
  if (b.rank() != 1 && b.rank() != 2) fail(errc::Value, what, "right-hand side must have rank 1 or 2, got shape " + shapeString(b.shape));
  if (b.shape[0] != rows) {
    fail(errc::Value, what, "matrix of shape " + shapeString(aShape) + " and right-hand side of shape " +
                                shapeString(b.shape) + " do not match");
  }
  isVector = b.rank() == 1;
  const int64_t cols = isVector ? 1 : b.shape[1];
  RowMat m(rows, cols);
  const int64_t n = b.size();
  for (int64_t k = 0; k < n; ++k) m.data()[k] = b.getDouble(k);
  return m;
}

template <class Derived>
Value toArray(const Eigen::MatrixBase<Derived>& m, bool asVector) {
  const int64_t r = m.rows(), c = m.cols();
  auto out = asVector ? newArray(DType::Double, {r * c}) : newArray(DType::Double, {r, c});
  for (int64_t i = 0; i < r; ++i)
    for (int64_t j = 0; j < c; ++j) out->d[i * c + j] = m(i, j);
  return out.value();
}

void requireSquare(const RowMat& a, const char* what) {
  if (a.rows() != a.cols()) {
    fail(errc::Value, what, "needs a square matrix, got shape [" + std::to_string(a.rows()) + "," + std::to_string(a.cols()) + "]");
  }
}

// LU with a singularity test: reciprocal condition estimate at or below machine epsilon.
Eigen::PartialPivLU<Eigen::MatrixXd> luOf(const RowMat& a) {
  Eigen::PartialPivLU<Eigen::MatrixXd> lu(a);
  if (a.rows() > 0) {
    const double rc = lu.rcond();
    if (!(rc > std::numeric_limits<double>::epsilon())) throwError(errc::Value, "matrix is singular");
  }
  return lu;
}

// ============================================================================ dense

Value lSolve(NativeContext&, Value* a, int n) {
  const char* what = "linalg::solve";
  Args g(a, n, what);
  const RowMat A = matrixArg(g[0], what, "A");
  requireSquare(A, what);
  bool vec = false;
  const RowMat b = rhsArg(g[1], A.rows(), what, arrayArg(g[0], what).shape, vec);
  const auto lu = luOf(A);
  const Eigen::MatrixXd x = lu.solve(b);
  return toArray(x, vec);
}

Value lLstsq(NativeContext&, Value* a, int n) {
  const char* what = "linalg::lstsq";
  Args g(a, n, what);
  const RowMat A = matrixArg(g[0], what, "A");
  bool vec = false;
  const RowMat b = rhsArg(g[1], A.rows(), what, arrayArg(g[0], what).shape, vec);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(A);
  if (qr.rank() == A.cols()) {
    const Eigen::MatrixXd x = qr.solve(b);
    return toArray(x, vec);
  }
  // Rank-deficient: the minimum-norm least-squares solution from the SVD. (An SVD of a
  // matrix with a NaN or infinity fails, and solving with a failed one reads out of
  // bounds in Eigen: such input is an error first.)
  if (!A.allFinite() || !b.allFinite()) fail(errc::Value, what, "A and b must be finite (a NaN or infinity has no least-squares solution)");
  Eigen::BDCSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  if (svd.info() != Eigen::Success) fail(errc::Value, what, "the SVD did not converge");
  const Eigen::MatrixXd x = svd.solve(b);
  return toArray(x, vec);
}

Value lInv(NativeContext&, Value* a, int n) {
  const char* what = "linalg::inv";
  Args g(a, n, what);
  const RowMat A = matrixArg(g[0], what, "A");
  requireSquare(A, what);
  const Eigen::MatrixXd x = luOf(A).inverse();
  return toArray(x, false);
}

Value lDet(NativeContext&, Value* a, int n) {
  const char* what = "linalg::det";
  Args g(a, n, what);
  const RowMat A = matrixArg(g[0], what, "A");
  requireSquare(A, what);
  if (A.rows() == 0) return Value::number(1.0);
  return Value::number(Eigen::PartialPivLU<Eigen::MatrixXd>(A).determinant());
}

Value lEigSym(NativeContext&, Value* a, int n) {
  const char* what = "linalg::eigSym";
  Args g(a, n, what);
  const RowMat A = matrixArg(g[0], what, "A");
  requireSquare(A, what);
  const double scale = A.cwiseAbs().maxCoeff();
  if (A.size() > 0 && (A - A.transpose()).cwiseAbs().maxCoeff() > 1e-12 * (scale > 0 ? scale : 1.0)) {
    fail(errc::Value, what, "matrix is not symmetric");
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(A);
  if (es.info() != Eigen::Success) fail(errc::Value, what, "eigen decomposition did not converge");
  std::vector<Value> items;
  items.push_back(toArray(es.eigenvalues(), true));
  items.push_back(toArray(es.eigenvectors(), false));
  return makeCollection(std::move(items)).value();
}

Value lMatmul(NativeContext&, Value* a, int n) {
  const char* what = "linalg::matmul";
  Args g(a, n, what);
  const RowMat A = matrixArg(g[0], what, "A");
  const ArrayObject& bArr = arrayArg(g[1], what);
  bool vec = false;
  if (A.cols() != (bArr.rank() >= 1 ? bArr.shape[0] : -1)) {
    fail(errc::Value, what, "shapes " + shapeString(arrayArg(g[0], what).shape) + " and " + shapeString(bArr.shape) + " not aligned");
  }
  const RowMat B = rhsArg(g[1], A.cols(), what, arrayArg(g[0], what).shape, vec);
  const Eigen::MatrixXd x = A * B;
  return toArray(x, vec);
}

// ============================================================================ sparse

const NativeType SparseMatrixObject::kType{"sparseMatrix"};

SparseMatrixObject& sparseArg(const Value& v, const char* what) {
  auto* s = nativeCast<SparseMatrixObject>(v);
  if (!s) fail(errc::Type, what, "expected a sparseMatrix, got " + runtimeTypeName(v));
  return *s;
}

Vec vectorArg(const Value& v, int64_t len, const char* what, const SpMat& A) {
  const ArrayObject& b = arrayArg(v, what);
  if (b.dtype == DType::Bool) fail(errc::Type, what, "vector must be numeric, got array<bool>");
  if (b.rank() != 1 || b.size() != len) {
    fail(errc::Value, what, "sparse matrix of shape [" + std::to_string(A.rows()) + "," + std::to_string(A.cols()) +
                                "] and vector of shape " + shapeString(b.shape) + " do not match");
  }
  Vec x(len);
  for (int64_t k = 0; k < len; ++k) x[k] = b.getDouble(k);
  return x;
}

Value vecToArray(const Vec& x) {
  auto out = newArray(DType::Double, {static_cast<int64_t>(x.size())});
  for (int64_t k = 0; k < x.size(); ++k) out->d[k] = x[k];
  return out.value();
}

Value lSparse(NativeContext&, Value* a, int n) {
  const char* what = "linalg::sparse";
  Args g(a, n, what);
  const int64_t rows = g.integer(0), cols = g.integer(1);
  if (rows < 0 || cols < 0) fail(errc::Value, what, "negative size");
  const ArrayObject& I = *g.array(2);
  const ArrayObject& J = *g.array(3);
  const ArrayObject& V = *g.array(4);
  if (I.dtype != DType::Int || J.dtype != DType::Int) fail(errc::Type, what, "row and column indices must be array<int>");
  if (V.dtype == DType::Bool) fail(errc::Type, what, "values must be numeric");
  if (I.size() != J.size() || I.size() != V.size()) {
    fail(errc::Value, what, "triplet arrays differ in length: " + std::to_string(I.size()) + ", " + std::to_string(J.size()) +
                                ", " + std::to_string(V.size()));
  }
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(static_cast<size_t>(I.size()));
  for (int64_t k = 0; k < I.size(); ++k) {
    const int64_t i = I.i[k], j = J.i[k];
    if (i < 0 || i >= rows || j < 0 || j >= cols) {
      fail(errc::Bounds, what, "entry " + std::to_string(k) + " at (" + std::to_string(i) + ", " + std::to_string(j) +
                                   ") is outside a " + std::to_string(rows) + " x " + std::to_string(cols) + " matrix");
    }
    t.emplace_back(static_cast<int>(i), static_cast<int>(j), V.getDouble(k));
  }
  auto s = make<SparseMatrixObject>();
  s->m.resize(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  s->m.setFromTriplets(t.begin(), t.end());  // duplicates are summed
  s->m.makeCompressed();
  s->recharge();  // filled after construction: charge the heap for what it holds now
  return s.value();
}

void requireSquareSparse(const SpMat& A, const char* what) {
  if (A.rows() != A.cols()) {
    fail(errc::Value, what, "needs a square matrix, got " + std::to_string(A.rows()) + " x " + std::to_string(A.cols()));
  }
}

bool isSymmetric(const SpMat& A) {
  if (A.nonZeros() == 0) return true;
  auto maxAbs = [](const SpMat& m) {
    double v = 0;
    for (int k = 0; k < m.outerSize(); ++k)
      for (SpMat::InnerIterator it(m, k); it; ++it) v = std::max(v, std::fabs(it.value()));
    return v;
  };
  const SpMat At = A.transpose();
  const SpMat D = A - At;
  const double scale = maxAbs(A);
  return maxAbs(D) <= 1e-12 * (scale > 0 ? scale : 1.0);
}

Value lCg(NativeContext&, Value* a, int n) {
  const char* what = "linalg::cg";
  Args g(a, n, what);
  const SpMat& A = sparseArg(g[0], what).m;
  requireSquareSparse(A, what);
  const Vec b = vectorArg(g[1], A.rows(), what, A);
  const double tol = g.number(2);
  const int64_t maxIter = g.integer(3);
  if (!(tol > 0)) fail(errc::Value, what, "tolerance must be positive");
  if (maxIter <= 0) fail(errc::Value, what, "maxIter must be positive");
  Eigen::ConjugateGradient<SpMat, Eigen::Lower | Eigen::Upper> cg;
  cg.setTolerance(tol);
  cg.setMaxIterations(static_cast<Eigen::Index>(maxIter));
  cg.compute(A);
  const Vec x = cg.solve(b);
  if (cg.info() != Eigen::Success || !x.allFinite()) {
    fail(errc::Value, what, "did not converge in " + std::to_string(cg.iterations()) + " iterations (relative residual " +
                                formatDouble(cg.error()) + ")");
  }
  return vecToArray(x);
}

Value lCholSolve(NativeContext&, Value* a, int n) {
  const char* what = "linalg::cholSolve";
  Args g(a, n, what);
  const SpMat& A = sparseArg(g[0], what).m;
  requireSquareSparse(A, what);
  const Vec b = vectorArg(g[1], A.rows(), what, A);
  if (!isSymmetric(A)) fail(errc::Value, what, "matrix is not symmetric positive definite (not symmetric)");
  Eigen::SimplicialLDLT<SpMat> ldlt(A);
  if (ldlt.info() != Eigen::Success || (ldlt.vectorD().array() <= 0.0).any() || !ldlt.vectorD().allFinite()) {
    fail(errc::Value, what, "matrix is not symmetric positive definite");
  }
  return vecToArray(ldlt.solve(b));
}

Value lSparseSolve(NativeContext&, Value* a, int n) {
  const char* what = "linalg::sparseSolve";
  Args g(a, n, what);
  const SpMat& A = sparseArg(g[0], what).m;
  requireSquareSparse(A, what);
  const Vec b = vectorArg(g[1], A.rows(), what, A);
  Eigen::SparseLU<SpMat, Eigen::COLAMDOrdering<int>> lu;
  lu.analyzePattern(A);
  lu.factorize(A);
  if (lu.info() != Eigen::Success) throwError(errc::Value, "matrix is singular");
  const Vec x = lu.solve(b);
  if (lu.info() != Eigen::Success || !x.allFinite()) throwError(errc::Value, "matrix is singular");
  return vecToArray(x);
}

// ---------------------------------------------------------------- sparseMatrix methods

Value sMul(NativeContext&, Value* a, int n) {
  const char* what = "sparseMatrix.mul";
  Args g(a, n, what, true);
  const SpMat& A = sparseArg(g[0], what).m;
  const Vec x = vectorArg(g[1], A.cols(), what, A);
  const Vec y = A * x;
  return vecToArray(y);
}
Value sRows(NativeContext&, Value* a, int n) {
  return Value::integer(sparseArg(Args(a, n, "sparseMatrix.rows", true)[0], "sparseMatrix.rows").m.rows());
}
Value sCols(NativeContext&, Value* a, int n) {
  return Value::integer(sparseArg(Args(a, n, "sparseMatrix.cols", true)[0], "sparseMatrix.cols").m.cols());
}
Value sNnz(NativeContext&, Value* a, int n) {
  return Value::integer(sparseArg(Args(a, n, "sparseMatrix.nnz", true)[0], "sparseMatrix.nnz").m.nonZeros());
}
Value sGet(NativeContext&, Value* a, int n) {
  const char* what = "sparseMatrix.get";
  Args g(a, n, what, true);
  const SpMat& A = sparseArg(g[0], what).m;
  const int64_t i = g.integer(1), j = g.integer(2);
  if (i < 0 || i >= A.rows() || j < 0 || j >= A.cols()) {
    fail(errc::Bounds, what, "(" + std::to_string(i) + ", " + std::to_string(j) + ") is outside a " + std::to_string(A.rows()) +
                                 " x " + std::to_string(A.cols()) + " matrix");
  }
  return Value::number(A.coeff(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(j)));
}
Value sToDense(NativeContext&, Value* a, int n) {
  const char* what = "sparseMatrix.toDense";
  const SpMat& A = sparseArg(Args(a, n, what, true)[0], what).m;
  const Eigen::MatrixXd d(A);
  return toArray(d, false);
}
Value sTranspose(NativeContext&, Value* a, int n) {
  const char* what = "sparseMatrix.transpose";
  const SpMat& A = sparseArg(Args(a, n, what, true)[0], what).m;
  auto s = make<SparseMatrixObject>();
  s->m = A.transpose();
  s->m.makeCompressed();
  s->recharge();  // filled after construction: charge the heap for what it holds now
  return s.value();
}

}  // namespace

void registerLinalgModule(Registry& r) {
  const char* m = "math/linalg";
  r.addModule(m, "Linear algebra (Eigen): dense solves, least squares, inverse, determinant, symmetric eigenproblems; sparse matrices with CG and Cholesky solves.");
  native::addFunctions(r, m, {
      {"solve", "(array, array) -> any", lSolve, "solve(A, b): x with A x = b (LU; b rank 1 or 2); tgValueError \"matrix is singular\"."},
      {"lstsq", "(array, array) -> any", lLstsq, "lstsq(A, b): least-squares x minimising |A x - b| (QR; minimum-norm SVD solution if A is rank-deficient)."},
      {"inv", "(array) -> array<double,2>", lInv, "inv(A): inverse of a square matrix; tgValueError \"matrix is singular\"."},
      {"det", "(array) -> double", lDet, "det(A): determinant of a square matrix."},
      {"eigSym", "(array) -> collection", lEigSym, "eigSym(A): [eigenvalues ascending (array<double,1>), eigenvectors as columns (array<double,2>)] of a symmetric matrix."},
      {"eig", "(array) -> collection", lEigSym, "eig(A): as eigSym; A must be symmetric."},
      {"matmul", "(array, array) -> any", lMatmul, "matmul(A, B): dense matrix product (B a matrix or a vector)."},
      {"sparse", "(int, int, array<int,1>, array<int,1>, array<double,1>) -> sparseMatrix", lSparse,
       "sparse(rows, cols, I, J, V): sparse matrix with entries V[k] at (I[k], J[k]); duplicates are summed."},
      {"cg", "(sparseMatrix, array, double, int) -> array<double,1>", lCg,
       "cg(A, b, tol, maxIter): conjugate-gradient solve of a symmetric positive definite A x = b (relative residual tol)."},
      {"cholSolve", "(sparseMatrix, array) -> array<double,1>", lCholSolve,
       "cholSolve(A, b): sparse Cholesky (LDLT) solve; tgValueError if A is not symmetric positive definite."},
      {"sparseSolve", "(sparseMatrix, array) -> array<double,1>", lSparseSolve, "sparseSolve(A, b): sparse LU solve of a general square A x = b."},
  });
  r.addType({"sparseMatrix", {}, "", "A sparse matrix of doubles (Eigen, compressed column storage); immutable once built."});
  native::addMethods(r, "sparseMatrix", {
      {"mul", "(array) -> array<double,1>", sMul, "mul(x): matrix-vector product A x."},
      {"rows", "() -> int", sRows, "Number of rows."},
      {"cols", "() -> int", sCols, "Number of columns."},
      {"nnz", "() -> int", sNnz, "Number of stored (structurally non-zero) entries."},
      {"get", "(int, int) -> double", sGet, "get(i, j): entry (i, j) (0 if not stored)."},
      {"toDense", "() -> array<double,2>", sToDense, "Dense copy as a matrix."},
      {"transpose", "() -> sparseMatrix", sTranspose, "Transposed copy."},
  });
}

}  // namespace tg
