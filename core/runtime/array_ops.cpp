// Elementwise array operators with NumPy broadcasting (see array_ops.h for the rules).
//
// Every operator runs one typed C++ loop over contiguous buffers: same-shape and
// array-scalar operands take a flat loop (vectorisable), other broadcasts a loop over the
// coalesced outer axes with a flat inner loop. No Value is boxed per element.
#if defined(__GNUC__) && !defined(__clang__)
// -O2 in GCC 12 only vectorises loops that need no epilogue; these loops want the full
// vectoriser. (Clang vectorises them at -O2 already.)
#pragma GCC optimize("O3")
#endif
#include "runtime/array_ops.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>

#include "object/errors.h"
#include "object/huge_pages.h"
#include "util/arith.h"

namespace tg {

// ============================================================================ helpers

namespace {

template <class T>
void sizeBuffer(ArrayBuffer<T>& v, size_t n) {
  v.reserve(n);
  v.resize(n);
}

}  // namespace

void reserveArrayBuffer(ArrayObject& a, size_t n) {
  switch (a.dtype) {
    case DType::Double: a.d.reserve(n); break;
    case DType::Int: a.i.reserve(n); break;
    case DType::Bool: a.b.reserve(n); break;
  }
}

Ref<ArrayObject> newArray(DType t, const std::vector<int64_t>& shape) {
  auto a = makeArray(t, {0});
  for (int64_t x : shape) {
    if (x < 0) return makeArray(t, shape);  // raises the standard negative-dimension error
  }
  const auto n = static_cast<size_t>(shapeProduct(shape));
  a->shape = shape;
  switch (t) {
    case DType::Double: sizeBuffer(a->d, n); break;
    case DType::Int: sizeBuffer(a->i, n); break;
    case DType::Bool: sizeBuffer(a->b, n); break;
  }
  return a;
}

bool isArray(const Value& v) { return v.isKind(ObjKind::Array); }

std::string describeArray(const ArrayObject& a) {
  return std::string("array<") + dtypeName(a.dtype) + "> of shape " + shapeString(a.shape);
}

int64_t shapeProduct(const std::vector<int64_t>& shape) { return shapeElementCount(shape); }

std::vector<int64_t> broadcastShapes(const std::vector<int64_t>& a, const std::vector<int64_t>& b) {
  if (a == b) return a;
  const size_t r = std::max(a.size(), b.size());
  std::vector<int64_t> out(r, 1);
  for (size_t k = 0; k < r; ++k) {
    const int64_t da = k < r - a.size() ? 1 : a[k - (r - a.size())];
    const int64_t db = k < r - b.size() ? 1 : b[k - (r - b.size())];
    if (da == db || db == 1) {
      out[k] = da;
    } else if (da == 1) {
      out[k] = db;
    } else {
      throwError(errc::Value, "operands could not be broadcast together with shapes " +
                                  shapeString(a) + " and " + shapeString(b));
    }
  }
  return out;
}

DType parseDType(const std::string& name) {
  if (name == "double") return DType::Double;
  if (name == "int") return DType::Int;
  if (name == "bool") return DType::Bool;
  throwError(errc::Value, "unknown dtype \"" + name + "\" (expected \"double\", \"int\" or \"bool\")");
}

ArrayObject& arrayArg(const Value& v, const char* what) {
  if (!isArray(v)) {
    throwError(errc::Type, std::string(what) + ": expected an array, got " + runtimeTypeName(v));
  }
  return *v.as<ArrayObject>();
}

std::vector<int64_t> dimsArg(const Value& v, const char* what) {
  std::vector<int64_t> dims;
  auto push = [&](const Value& x) {
    int64_t n = 0;
    if (x.isInt()) {
      n = x.asInt();
    } else if (x.isDouble() && std::floor(x.asDouble()) == x.asDouble() &&
               std::fabs(x.asDouble()) < 9.0e15) {
      n = static_cast<int64_t>(x.asDouble());
    } else {
      throwError(errc::Type, std::string(what) + ": dimensions must be ints, got " +
                                 runtimeTypeName(x));
    }
    if (n < 0) {
      throwError(errc::Value, std::string(what) + ": negative dimension " + std::to_string(n));
    }
    dims.push_back(n);
  };
  if (isArray(v)) {
    const ArrayObject& a = *v.as<ArrayObject>();
    if (a.rank() != 1) {
      throwError(errc::Value, std::string(what) + ": dimensions must be a rank-1 array, got " +
                                  describeArray(a));
    }
    if (a.dtype == DType::Bool) {
      throwError(errc::Type, std::string(what) + ": dimensions must be ints, got array<bool>");
    }
    for (int64_t k = 0; k < a.size(); ++k) push(a.get(k));
  } else if (v.isKind(ObjKind::Collection)) {
    for (const Value& x : v.as<CollectionObject>()->items) push(x);
  } else if (v.isInt()) {
    push(v);
  } else {
    throwError(errc::Type, std::string(what) + ": expected dimensions as array<int,1>, got " +
                               runtimeTypeName(v));
  }
  if (dims.empty()) {
    throwError(errc::Value, std::string(what) + ": an array needs at least one dimension");
  }
  return dims;
}

Ref<ArrayObject> copyArray(const ArrayObject& a) {
  auto out = makeArray(a.dtype, {0});
  out->shape = a.shape;
  switch (a.dtype) {
    case DType::Double: out->d.reserve(a.d.size()); out->d.assign(a.d.begin(), a.d.end()); break;
    case DType::Int: out->i.reserve(a.i.size()); out->i.assign(a.i.begin(), a.i.end()); break;
    case DType::Bool: out->b.reserve(a.b.size()); out->b.assign(a.b.begin(), a.b.end()); break;
  }
  return out;
}

Ref<ArrayObject> convertArray(const ArrayObject& a, DType t) {
  if (a.dtype == t) return copyArray(a);
  auto out = newArray(t, a.shape);
  const int64_t n = a.size();
  switch (t) {
    case DType::Double:
      if (a.dtype == DType::Int) {
        for (int64_t k = 0; k < n; ++k) out->d[k] = static_cast<double>(a.i[k]);
      } else {
        for (int64_t k = 0; k < n; ++k) out->d[k] = a.b[k] ? 1.0 : 0.0;
      }
      break;
    case DType::Int:
      if (a.dtype == DType::Double) {
        for (int64_t k = 0; k < n; ++k) {
          const double x = a.d[k];
          if (!(std::fabs(x) < 9.2e18)) {
            throwError(errc::Value, "cannot convert " + std::string(std::isnan(x) ? "nan" : "inf") +
                                        " or out-of-range double to int");
          }
          out->i[k] = static_cast<int64_t>(x);
        }
      } else {
        for (int64_t k = 0; k < n; ++k) out->i[k] = a.b[k] ? 1 : 0;
      }
      break;
    case DType::Bool:
      if (a.dtype == DType::Double) {
        for (int64_t k = 0; k < n; ++k) out->b[k] = a.d[k] != 0.0 ? 1 : 0;
      } else {
        for (int64_t k = 0; k < n; ++k) out->b[k] = a.i[k] != 0 ? 1 : 0;
      }
      break;
  }
  return out;
}

// ============================================================================ kernels

namespace {


// One operand: an array or a scalar held in a one-element buffer (stride 0).
struct Side {
  const ArrayObject* arr = nullptr;
  DType dt = DType::Double;
  double sd = 0;
  int64_t si = 0;
  uint8_t sb = 0;
  const std::vector<int64_t>* shape = nullptr;

  template <class T> const T* ptr() const;
  int64_t size() const { return arr ? arr->size() : 1; }
  std::string typeText() const {
    if (arr) return std::string("array<") + dtypeName(dt) + ">";
    return dtypeName(dt);
  }
};
template <> const double* Side::ptr<double>() const { return arr ? arr->d.data() : &sd; }
template <> const int64_t* Side::ptr<int64_t>() const { return arr ? arr->i.data() : &si; }
template <> const uint8_t* Side::ptr<uint8_t>() const { return arr ? arr->b.data() : &sb; }

const std::vector<int64_t> kScalarShape{};

Side sideOf(const Value& v, BinOp op, const Value& other, bool left) {
  Side s;
  if (isArray(v)) {
    s.arr = v.as<ArrayObject>();
    s.dt = s.arr->dtype;
    s.shape = &s.arr->shape;
    return s;
  }
  s.shape = &kScalarShape;
  if (v.isDouble()) { s.dt = DType::Double; s.sd = v.asDouble(); return s; }
  if (v.isInt()) { s.dt = DType::Int; s.si = v.asInt(); return s; }
  if (v.isBool()) { s.dt = DType::Bool; s.sb = v.asBool() ? 1 : 0; return s; }
  const std::string l = left ? runtimeTypeName(v) : runtimeTypeName(other);
  const std::string r = left ? runtimeTypeName(other) : runtimeTypeName(v);
  throwError(errc::Type, std::string("operator ") + binOpName(op) + " not supported between " +
                             l + " and " + r);
}

template <class F>
decltype(auto) withType(DType t, F&& f) {
  switch (t) {
    case DType::Int: return f(int64_t{});
    case DType::Bool: return f(uint8_t{});
    case DType::Double: break;
  }
  return f(double{});
}


// Flat loop; sa/sb are 1 (walk) or 0 (repeat element 0).
template <class TO, class TA, class TB, class F>
void flatLoop(TO* o, const TA* a, int64_t sa, const TB* b, int64_t sb, int64_t n, F f) {
  if (sa && sb) {
    for (int64_t k = 0; k < n; ++k) o[k] = f(a[k], b[k]);
  } else if (sa) {
    const TB y = *b;
    for (int64_t k = 0; k < n; ++k) o[k] = f(a[k], y);
  } else if (sb) {
    const TA x = *a;
    for (int64_t k = 0; k < n; ++k) o[k] = f(x, b[k]);
  } else {
    const TO v = f(*a, *b);
    for (int64_t k = 0; k < n; ++k) o[k] = v;
  }
}

// Broadcast iteration plan over coalesced axes: the output is contiguous; sa/sb are the
// operands' element strides per axis (0 on broadcast axes).
struct Plan {
  std::vector<int64_t> dims, sa, sb;
};

void stridesFor(const std::vector<int64_t>& in, const std::vector<int64_t>& out,
                std::vector<int64_t>& st) {
  const size_t r = out.size(), off = r - in.size();
  st.assign(r, 0);
  int64_t acc = 1;
  for (size_t k = r; k-- > off;) {
    const int64_t d = in[k - off];
    st[k] = (d == 1 && out[k] != 1) ? 0 : acc;
    acc *= d;
  }
}

Plan makePlan(const std::vector<int64_t>& out, const std::vector<int64_t>& a,
              const std::vector<int64_t>& b) {
  std::vector<int64_t> sa, sb;
  stridesFor(a, out, sa);
  stridesFor(b, out, sb);
  Plan p;
  // Drop size-1 axes, then merge an axis into its inner neighbour when both operands are
  // contiguous across the pair.
  for (size_t k = 0; k < out.size(); ++k) {
    if (out[k] == 1) continue;
    if (!p.dims.empty()) {
      const int64_t inner = out[k];
      if (p.sa.back() == sa[k] * inner && p.sb.back() == sb[k] * inner) {
        p.dims.back() *= inner;
        p.sa.back() = sa[k];
        p.sb.back() = sb[k];
        continue;
      }
    }
    p.dims.push_back(out[k]);
    p.sa.push_back(sa[k]);
    p.sb.push_back(sb[k]);
  }
  if (p.dims.empty()) {
    p.dims.push_back(1);
    p.sa.push_back(0);
    p.sb.push_back(0);
  }
  return p;
}

template <class TO, class TA, class TB, class F>
void stridedLoop(TO* o, const TA* a, const TB* b, const Plan& p, F f) {
  const size_t r = p.dims.size();
  const int64_t inner = p.dims[r - 1], ia = p.sa[r - 1], ib = p.sb[r - 1];
  int64_t outer = 1;
  for (size_t k = 0; k + 1 < r; ++k) outer *= p.dims[k];
  std::vector<int64_t> idx(r, 0);
  int64_t oa = 0, ob = 0;
  for (int64_t it = 0; it < outer; ++it) {
    TO* orow = o + it * inner;
    const TA* arow = a + oa;
    const TB* brow = b + ob;
    if ((ia == 1 || ia == 0) && (ib == 1 || ib == 0)) {
      flatLoop(orow, arow, ia, brow, ib, inner, f);
    } else {
      for (int64_t k = 0; k < inner; ++k) orow[k] = f(arow[k * ia], brow[k * ib]);
    }
    // advance the outer multi-index (axes 0..r-2)
    for (size_t k = r - 1; k-- > 0;) {
      ++idx[k];
      oa += p.sa[k];
      ob += p.sb[k];
      if (idx[k] < p.dims[k]) break;
      oa -= p.sa[k] * p.dims[k];
      ob -= p.sb[k] * p.dims[k];
      idx[k] = 0;
    }
  }
}

// Runs f over the broadcast of A and B into `out`: shaped `shape`, and either sized (an
// operand reused for the result) or `fresh` (empty, capacity reserved).
template <class TO, class TA, class TB, class F>
void runKernel(ArrayObject& out, bool fresh, const Side& A, const Side& B,
               const std::vector<int64_t>& shape, F f) {
  ArrayBuffer<TO>& buf = bufferOf<TO>(out);
  const TA* a = A.ptr<TA>();
  const TB* b = B.ptr<TB>();
  const int64_t n = shapeProduct(shape);
  if (n == 0) return;
  const bool aFull = A.arr && *A.shape == shape;
  const bool bFull = B.arr && *B.shape == shape;
  const bool aOne = A.size() == 1;
  const bool bOne = B.size() == 1;
  if ((aFull || aOne) && (bFull || bOne)) {
    if (fresh) {  // write each element once, straight into the reserved buffer
      if (aFull && bFull) {
        auto g = [=](int64_t k) -> TO { return f(a[k], b[k]); };
        buf.assign(GenIter<TO, decltype(g)>{&g, 0}, GenIter<TO, decltype(g)>{&g, static_cast<std::ptrdiff_t>(n)});
      } else if (aFull) {
        const TB y = *b;
        auto g = [=](int64_t k) -> TO { return f(a[k], y); };
        buf.assign(GenIter<TO, decltype(g)>{&g, 0}, GenIter<TO, decltype(g)>{&g, static_cast<std::ptrdiff_t>(n)});
      } else if (bFull) {
        const TA x = *a;
        auto g = [=](int64_t k) -> TO { return f(x, b[k]); };
        buf.assign(GenIter<TO, decltype(g)>{&g, 0}, GenIter<TO, decltype(g)>{&g, static_cast<std::ptrdiff_t>(n)});
      } else {
        buf.assign(static_cast<size_t>(n), f(*a, *b));
      }
      return;
    }
    flatLoop(buf.data(), a, aFull ? 1 : 0, b, bFull ? 1 : 0, n, f);
    return;
  }
  if (fresh) buf.resize(static_cast<size_t>(n));
  stridedLoop(buf.data(), a, b, makePlan(shape, *A.shape, *B.shape), f);
}

// Checks of the right operand of int / % ** before the loop (so the loop never throws).
void checkIntDivisor(const Side& B, const std::vector<int64_t>& shape, BinOp op) {
  if (shapeProduct(shape) == 0) return;
  const int64_t* b = B.ptr<int64_t>();
  const int64_t n = B.size();
  for (int64_t k = 0; k < n; ++k) {
    if (op == BinOp::Pow) {
      if (b[k] < 0) {
        throwError(errc::Value, "negative exponent " + std::to_string(b[k]) +
                                    " in integer power (use a double base)");
      }
    } else if (b[k] == 0) {
      throwError(errc::Value, "integer division by zero");
    }
  }
}

bool isNumericType(DType t) { return t == DType::Double || t == DType::Int; }

[[noreturn]] void unsupported(BinOp op, const Side& A, const Side& B) {
  throwError(errc::Type, std::string("operator ") + binOpName(op) + " not supported between " +
                             A.typeText() + " and " + B.typeText());
}

// Result dtype of op on A, B (or tgTypeError).
DType resultType(BinOp op, const Side& A, const Side& B) {
  switch (op) {
    case BinOp::Add: case BinOp::Sub: case BinOp::Mul: case BinOp::Div: case BinOp::Mod:
    case BinOp::Pow:
      if (!isNumericType(A.dt) || !isNumericType(B.dt)) unsupported(op, A, B);
      return (A.dt == DType::Int && B.dt == DType::Int) ? DType::Int : DType::Double;
    case BinOp::Eq: case BinOp::Ne:
      if (isNumericType(A.dt) != isNumericType(B.dt)) unsupported(op, A, B);
      return DType::Bool;
    case BinOp::Lt: case BinOp::Le: case BinOp::Gt: case BinOp::Ge:
      if (!isNumericType(A.dt) || !isNumericType(B.dt)) unsupported(op, A, B);
      return DType::Bool;
    case BinOp::And: case BinOp::Or:
      if (A.dt != DType::Bool || B.dt != DType::Bool) unsupported(op, A, B);
      return DType::Bool;
  }
  unsupported(op, A, B);
}

// Common comparison type: both int -> int64, both bool -> uint8, else double.
template <class TA, class TB>
using CmpT = std::conditional_t<std::is_same_v<TA, TB>, TA, double>;

template <class TA, class TB>
void compute(ArrayObject& out, bool fresh, BinOp op, const Side& A, const Side& B,
             const std::vector<int64_t>& shape) {
  constexpr bool numeric = !std::is_same_v<TA, uint8_t> && !std::is_same_v<TB, uint8_t>;
  if (out.dtype == DType::Double) {
    if constexpr (numeric) {
      auto D = [](auto x) { return static_cast<double>(x); };
      switch (op) {
        case BinOp::Add: return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) { return D(x) + D(y); });
        case BinOp::Sub: return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) { return D(x) - D(y); });
        case BinOp::Mul: return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) { return D(x) * D(y); });
        case BinOp::Div: return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) { return D(x) / D(y); });
        case BinOp::Mod: return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) { return arith::mod(D(x), D(y)); });
        case BinOp::Pow:
          if (!B.arr && D(*B.ptr<TB>()) == 2.0) {  // x ** 2.0 is x*x (pow(x,2) is exact too)
            return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB) { return D(x) * D(x); });
          }
          return runKernel<double, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) { return arith::pow(D(x), D(y)); });
        default: break;
      }
    }
  } else if (out.dtype == DType::Int) {
    if constexpr (std::is_same_v<TA, int64_t> && std::is_same_v<TB, int64_t>) {
      switch (op) {
        case BinOp::Add: return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, arith::add);
        case BinOp::Sub: return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, arith::sub);
        case BinOp::Mul: return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, arith::mul);
        case BinOp::Div:
          return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, arith::divNonZero);
        case BinOp::Mod:
          return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, arith::modNonZero);
        case BinOp::Pow:
          if (!B.arr && B.si == 2) {
            return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, [](int64_t x, int64_t) { return arith::mul(x, x); });
          }
          return runKernel<int64_t, TA, TB>(out, fresh, A, B, shape, arith::powNonNegative);
        default: break;
      }
    }
  } else {
    using C = CmpT<TA, TB>;
    auto K = [](auto x) { return static_cast<C>(x); };
    switch (op) {
      case BinOp::Eq: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) -> uint8_t { return K(x) == K(y); });
      case BinOp::Ne: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) -> uint8_t { return K(x) != K(y); });
      case BinOp::Lt: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) -> uint8_t { return K(x) < K(y); });
      case BinOp::Le: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) -> uint8_t { return K(x) <= K(y); });
      case BinOp::Gt: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) -> uint8_t { return K(x) > K(y); });
      case BinOp::Ge: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [=](TA x, TB y) -> uint8_t { return K(x) >= K(y); });
      case BinOp::And: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [](TA x, TB y) -> uint8_t { return (x != 0) & (y != 0); });
      case BinOp::Or: return runKernel<uint8_t, TA, TB>(out, fresh, A, B, shape, [](TA x, TB y) -> uint8_t { return (x != 0) | (y != 0); });
      default: break;
    }
  }
  unsupported(op, A, B);
}

Value binaryImpl(BinOp op, const Value& a, const Value& b, Value* reuseA, Value* reuseB) {
  const Side A = sideOf(a, op, b, true);
  const Side B = sideOf(b, op, a, false);
  if (!A.arr && !B.arr) {
    throwError(errc::Type, std::string("arrayBinary: no array operand for ") + binOpName(op));
  }
  const DType rt = resultType(op, A, B);
  std::vector<int64_t> shape = !A.arr ? B.arr->shape
                               : !B.arr ? A.arr->shape
                                        : broadcastShapes(A.arr->shape, B.arr->shape);
  if (rt == DType::Int && (op == BinOp::Div || op == BinOp::Mod || op == BinOp::Pow)) {
    checkIntDivisor(B, shape, op);
  }
  // Temporary elision: write into a uniquely referenced operand of the result's shape/dtype.
  Ref<ArrayObject> out;
  for (Value* r : {reuseA, reuseB}) {
    if (out || !r || !isArray(*r)) continue;
    ArrayObject* cand = r->as<ArrayObject>();
    if (cand->refs.load(std::memory_order_acquire) == 1 && cand->dtype == rt && cand->shape == shape) {
      out = Ref<ArrayObject>(cand);
    }
  }
  const bool fresh = !out;
  if (fresh) {
    out = makeArray(rt, {0});
    out->shape = shape;
    reserveArrayBuffer(*out, static_cast<size_t>(shapeProduct(shape)));
  }
  withType(A.dt, [&](auto ta) {
    withType(B.dt, [&](auto tb) {
      compute<decltype(ta), decltype(tb)>(*out, fresh, op, A, B, shape);
    });
  });
  return out.value();
}

}  // namespace

Value arrayBinary(BinOp op, const Value& a, const Value& b) {
  return binaryImpl(op, a, b, nullptr, nullptr);
}

Value arrayBinaryConsume(BinOp op, Value&& a, Value&& b) {
  Value ra = std::move(a), rb = std::move(b);
  return binaryImpl(op, ra, rb, &ra, &rb);
}

Value arrayUnary(UnOp op, const Value& v) {
  ArrayObject& a = arrayArg(v, op == UnOp::Neg ? "unary -" : "unary !");
  if (op == UnOp::Neg) {
    if (a.dtype == DType::Double) {
      const double* x = a.d.cdata();
      return generateArray<double>(DType::Double, a.shape, [x](int64_t k) { return -x[k]; }).value();
    }
    if (a.dtype == DType::Int) {
      const int64_t* x = a.i.cdata();
      return generateArray<int64_t>(DType::Int, a.shape, [x](int64_t k) { return arith::neg(x[k]); }).value();
    }
    throwError(errc::Type, "operator - not supported for array<bool> (use !)");
  }
  if (a.dtype != DType::Bool) {
    throwError(errc::Type, std::string("operator ! not supported for array<") + dtypeName(a.dtype) + ">");
  }
  const uint8_t* x = a.b.cdata();
  return generateArray<uint8_t>(DType::Bool, a.shape, [x](int64_t k) -> uint8_t { return x[k] ? 0 : 1; }).value();
}

}  // namespace tg
