// Methods on receiver "array" (element access, shape manipulation, slicing and masking,
// resizing, reductions with optional axis, products, conversions, BLAS-style in-place
// updates) and the elementwise array overloads of module "math" (math::sin(array) ...).
//
// Every method is one C++ loop over the row-major buffer; nothing dispatches into the VM
// per element. Reductions run in a fixed order (pairwise for double sums), so results are
// reproducible. Index and axis errors are tgBoundsError; shape and value errors are
// tgValueError naming the shapes; dtype errors are tgTypeError.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("O3")  // see runtime/array_ops.cpp
#endif
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "object/format.h"
#include "util/trig.h"
#include "util/arith.h"
#include "stdlib/array_internal.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

// Receiver access: Args in method mode; args[0] is the array.
struct M {
  Args g;
  ArrayObject& self;
  M(Value* a, int n, const char* what) : g(a, n, what, true), self(*g.array(0)) {}
};

[[noreturn]] void fail(const char* cat, const char* what, const std::string& msg) {
  throwError(cat, std::string(what) + ": " + msg);
}

std::string typeText(const ArrayObject& a) { return std::string("array<") + dtypeName(a.dtype) + ">"; }

void requireDType(const ArrayObject& a, DType t, const char* what) {
  if (a.dtype != t) {
    fail(errc::Type, what, std::string("needs an array<") + dtypeName(t) + ">, got " + typeText(a));
  }
}
void requireNumeric(const ArrayObject& a, const char* what) {
  if (a.dtype == DType::Bool) fail(errc::Type, what, "not defined for array<bool>");
}
void requireRank(const ArrayObject& a, int r, const char* what) {
  if (a.rank() != r) {
    fail(errc::Value, what, "needs a rank-" + std::to_string(r) + " array, got shape " + shapeString(a.shape));
  }
}
void requireNonEmpty(const ArrayObject& a, const char* what) {
  if (a.size() == 0) fail(errc::Value, what, "empty array of shape " + shapeString(a.shape));
}

int64_t intArg(const Value& v, const char* what, const char* role) {
  if (!v.isInt()) fail(errc::Type, what, std::string(role) + " must be int, got " + runtimeTypeName(v));
  return v.asInt();
}

// Pairwise sum of p[0..n) (fixed split points: deterministic, O(log n) rounding growth).
template <class F>
double pairwise(const double* p, int64_t n, F f) {
  if (n <= 128) {
    double s = 0.0;
    for (int64_t k = 0; k < n; ++k) s += f(p[k]);
    return s;
  }
  const int64_t m = (n / 2) & ~int64_t{7};
  return pairwise(p, m, f) + pairwise(p + m, n - m, f);
}
double sumD(const double* p, int64_t n) { return pairwise(p, n, [](double x) { return x; }); }


// ============================================================================ access

std::vector<int64_t> indexList(Value* a, int from, int to, const char* what) {
  std::vector<int64_t> idx;
  for (int k = from; k < to; ++k) idx.push_back(intArg(a[k], what, "index"));
  return idx;
}

Value mGet(NativeContext&, Value* a, int n) {
  M m(a, n, "array.get");
  const auto idx = indexList(a, 1, n, "array.get");
  return m.self.get(m.self.offset(idx.data(), static_cast<int>(idx.size())));
}

Value mSet(NativeContext&, Value* a, int n) {
  M m(a, n, "array.set");
  if (n < 2) fail(errc::Runtime, "array.set", "expected indices and a value");
  const auto idx = indexList(a, 1, n - 1, "array.set");
  m.self.set(m.self.offset(idx.data(), static_cast<int>(idx.size())), a[n - 1]);
  return Value();
}

Value mGetFlat(NativeContext&, Value* a, int n) {
  M m(a, n, "array.getFlat");
  return m.self.get(m.g.integer(1));
}

Value mSetFlat(NativeContext&, Value* a, int n) {
  M m(a, n, "array.setFlat");
  m.self.set(m.g.integer(1), m.g[2]);
  return Value();
}

Value mSize(NativeContext&, Value* a, int n) { return Value::integer(M(a, n, "array.size").self.size()); }
Value mRank(NativeContext&, Value* a, int n) { return Value::integer(M(a, n, "array.rank").self.rank()); }
Value mShape(NativeContext&, Value* a, int n) { return arr::intVector(M(a, n, "array.shape").self.shape).value(); }
Value mDType(NativeContext&, Value* a, int n) { return makeString(dtypeName(M(a, n, "array.dtype").self.dtype)); }
Value mCopy(NativeContext&, Value* a, int n) { return copyArray(M(a, n, "array.copy").self).value(); }

// ============================================================================ shape

Value mReshape(NativeContext&, Value* a, int n) {
  M m(a, n, "array.reshape");
  const char* what = "array.reshape";
  std::vector<int64_t> dims;
  const Value& dv = m.g[1];
  std::vector<Value> items;
  if (isArray(dv)) {
    const ArrayObject& d = *dv.as<ArrayObject>();
    if (d.rank() != 1 || d.dtype != DType::Int) fail(errc::Type, what, "dimensions must be an array<int,1>");
    for (int64_t k = 0; k < d.size(); ++k) items.push_back(d.get(k));
  } else if (dv.isKind(ObjKind::Collection)) {
    items = dv.as<CollectionObject>()->items;
  } else {
    fail(errc::Type, what, "dimensions must be an array<int,1>, got " + runtimeTypeName(dv));
  }
  if (items.empty()) fail(errc::Value, what, "an array needs at least one dimension");
  int infer = -1;
  int64_t known = 1;
  for (size_t k = 0; k < items.size(); ++k) {
    const int64_t x = intArg(items[k], what, "dimension");
    if (x == -1) {
      if (infer >= 0) fail(errc::Value, what, "only one dimension may be -1");
      infer = static_cast<int>(k);
    } else if (x < 0) {
      fail(errc::Value, what, "negative dimension " + std::to_string(x));
    }
    dims.push_back(x);
  }
  {  // checked product of the given extents (the inferred one counts as 1)
    std::vector<int64_t> given = dims;
    if (infer >= 0) given[static_cast<size_t>(infer)] = 1;
    known = shapeElementCount(given);
  }
  const int64_t total = m.self.size();
  if (infer >= 0) {
    if (known == 0 || total % known != 0) {
      fail(errc::Value, what, "cannot reshape an array of shape " + shapeString(m.self.shape) + " into " + shapeString(dims));
    }
    dims[infer] = total / known;
    known = total;
  }
  if (known != total) {
    fail(errc::Value, what, "cannot reshape an array of shape " + shapeString(m.self.shape) + " (size " +
                                std::to_string(total) + ") into shape " + shapeString(dims));
  }
  auto out = copyArray(m.self);
  out->shape = dims;
  return out.value();
}

Value mFlatten(NativeContext&, Value* a, int n) {
  M m(a, n, "array.flatten");
  auto out = copyArray(m.self);
  out->shape = {m.self.size()};
  return out.value();
}

Value mTranspose(NativeContext&, Value* a, int n) {
  M m(a, n, "array.transpose");
  const ArrayObject& x = m.self;
  const int r = x.rank();
  if (r <= 1) return copyArray(x).value();
  std::vector<int64_t> shape(x.shape.rbegin(), x.shape.rend());
  auto out = newArray(x.dtype, shape);
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* s = bufferOf<T>(x).cdata();
    T* o = bufferOf<T>(*out).data();
    if (r == 2) {
      const int64_t R = x.shape[0], C = x.shape[1];
      constexpr int64_t B = 32;  // cache blocking
      for (int64_t i0 = 0; i0 < R; i0 += B)
        for (int64_t j0 = 0; j0 < C; j0 += B)
          for (int64_t i = i0; i < std::min(R, i0 + B); ++i)
            for (int64_t j = j0; j < std::min(C, j0 + B); ++j) o[j * R + i] = s[i * C + j];
      return;
    }
    // N-d: out[i_{r-1}, ..., i_0] = x[i_0, ..., i_{r-1}]; walk out in order.
    std::vector<int64_t> inStride(r);
    int64_t acc = 1;
    for (int k = r - 1; k >= 0; --k) { inStride[k] = acc; acc *= x.shape[k]; }
    // out axis k corresponds to input axis r-1-k
    std::vector<int64_t> idx(r, 0);
    int64_t off = 0;
    const int64_t total = x.size();
    for (int64_t f = 0; f < total; ++f) {
      o[f] = s[off];
      for (int k = r - 1; k >= 0; --k) {
        const int in = r - 1 - k;
        ++idx[k];
        off += inStride[in];
        if (idx[k] < shape[k]) break;
        off -= inStride[in] * shape[k];
        idx[k] = 0;
      }
    }
  });
  return out.value();
}

// Elements along `axis` with indices start, start+step, ... < stop (negative start/stop count
// from the end; both are clamped to [0, size]; step > 0).
Value sliceImpl(const ArrayObject& x, int64_t axisArg, int64_t start, int64_t stop, int64_t step) {
  const char* what = "array.slice";
  const int axis = arr::normAxis(axisArg, x.rank(), what);
  if (step <= 0) fail(errc::Value, what, "step must be positive, got " + std::to_string(step));
  const arr::AxisSplit s = arr::splitAt(x.shape, axis);
  auto clampIdx = [&](int64_t v) {
    if (v < 0) v += s.n;
    return std::clamp<int64_t>(v, 0, s.n);
  };
  start = clampIdx(start);
  stop = clampIdx(stop);
  const int64_t count = stop > start ? (stop - start + step - 1) / step : 0;
  std::vector<int64_t> shape = x.shape;
  shape[axis] = count;
  auto out = newArray(x.dtype, shape);
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* src = bufferOf<T>(x).cdata();
    T* o = bufferOf<T>(*out).data();
    for (int64_t r = 0; r < s.outer; ++r) {
      for (int64_t c = 0; c < count; ++c) {
        const T* from = src + (r * s.n + start + c * step) * s.inner;
        std::copy(from, from + s.inner, o + (r * count + c) * s.inner);
      }
    }
  });
  return out.value();
}

Value mSlice(NativeContext&, Value* a, int n) {
  M m(a, n, "array.slice");
  return sliceImpl(m.self, m.g.integer(1), m.g.integer(2), m.g.integer(3), m.g.integer(4));
}
Value mSlice3(NativeContext&, Value* a, int n) {
  M m(a, n, "array.slice");
  return sliceImpl(m.self, m.g.integer(1), m.g.integer(2), m.g.integer(3), 1);
}

void checkIndex(int64_t i, int64_t size, int axis, const char* what) {
  if (i < 0 || i >= size) {
    fail(errc::Bounds, what, "index " + std::to_string(i) + " out of bounds for axis " + std::to_string(axis) +
                                 " with size " + std::to_string(size));
  }
}

Value mRow(NativeContext&, Value* a, int n) {
  M m(a, n, "array.row");
  const ArrayObject& x = m.self;
  if (x.rank() < 2) fail(errc::Value, "array.row", "needs an array of rank >= 2, got shape " + shapeString(x.shape));
  const int64_t i = m.g.integer(1);
  checkIndex(i, x.shape[0], 0, "array.row");
  std::vector<int64_t> shape(x.shape.begin() + 1, x.shape.end());
  auto out = newArray(x.dtype, shape);
  const int64_t len = out->size();
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* s = bufferOf<T>(x).cdata() + i * len;
    std::copy(s, s + len, bufferOf<T>(*out).data());
  });
  return out.value();
}

Value mCol(NativeContext&, Value* a, int n) {
  M m(a, n, "array.col");
  const ArrayObject& x = m.self;
  requireRank(x, 2, "array.col");
  const int64_t j = m.g.integer(1);
  checkIndex(j, x.shape[1], 1, "array.col");
  const int64_t R = x.shape[0], C = x.shape[1];
  auto out = newArray(x.dtype, {R});
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* s = bufferOf<T>(x).cdata();
    T* o = bufferOf<T>(*out).data();
    for (int64_t i = 0; i < R; ++i) o[i] = s[i * C + j];
  });
  return out.value();
}

// Copies `src` (converted as by set) into a row/column of x.
Value mSetRow(NativeContext&, Value* a, int n) {
  M m(a, n, "array.setRow");
  ArrayObject& x = m.self;
  if (x.rank() < 2) fail(errc::Value, "array.setRow", "needs an array of rank >= 2, got shape " + shapeString(x.shape));
  const int64_t i = m.g.integer(1);
  checkIndex(i, x.shape[0], 0, "array.setRow");
  const ArrayObject& src = *m.g.array(2);
  const int64_t len = x.size() / std::max<int64_t>(x.shape[0], 1);
  if (src.size() != len) {
    fail(errc::Value, "array.setRow", "row of shape " + shapeString(std::vector<int64_t>(x.shape.begin() + 1, x.shape.end())) +
                                          " cannot take an array of shape " + shapeString(src.shape));
  }
  for (int64_t k = 0; k < len; ++k) x.set(i * len + k, src.get(k));
  return Value();
}

Value mSetCol(NativeContext&, Value* a, int n) {
  M m(a, n, "array.setCol");
  ArrayObject& x = m.self;
  requireRank(x, 2, "array.setCol");
  const int64_t j = m.g.integer(1);
  checkIndex(j, x.shape[1], 1, "array.setCol");
  const ArrayObject& src = *m.g.array(2);
  if (src.size() != x.shape[0]) {
    fail(errc::Value, "array.setCol", "column of " + std::to_string(x.shape[0]) + " elements cannot take an array of shape " +
                                          shapeString(src.shape));
  }
  for (int64_t i = 0; i < x.shape[0]; ++i) x.set(i * x.shape[1] + j, src.get(i));
  return Value();
}

// ============================================================================ masking

const ArrayObject& maskArg(const ArrayObject& self, const Value& v, const char* what) {
  const ArrayObject& mask = arrayArg(v, what);
  if (mask.dtype != DType::Bool) fail(errc::Type, what, "mask must be array<bool>, got " + typeText(mask));
  if (mask.shape != self.shape) {
    fail(errc::Value, what, "mask of shape " + shapeString(mask.shape) + " does not match array of shape " +
                                shapeString(self.shape));
  }
  return mask;
}

Value whereOf(const ArrayObject& mask) {
  std::vector<int64_t> idx;
  const int64_t n = mask.size();
  for (int64_t k = 0; k < n; ++k) {
    if (mask.b[k]) idx.push_back(k);
  }
  return arr::intVector(idx).value();
}

Value mWhere(NativeContext&, Value* a, int n) {
  M m(a, n, "array.where");
  return whereOf(maskArg(m.self, m.g[1], "array.where"));
}
Value mWhere0(NativeContext&, Value* a, int n) {
  M m(a, n, "array.where");
  requireDType(m.self, DType::Bool, "array.where");
  return whereOf(m.self);
}

Value mSelect(NativeContext&, Value* a, int n) {
  M m(a, n, "array.select");
  const ArrayObject& x = m.self;
  const ArrayObject& mask = maskArg(x, m.g[1], "array.select");
  const int64_t total = x.size();
  int64_t cnt = 0;
  for (int64_t k = 0; k < total; ++k) cnt += mask.b[k] ? 1 : 0;
  auto out = newArray(x.dtype, {cnt});
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* s = bufferOf<T>(x).cdata();
    T* o = bufferOf<T>(*out).data();
    for (int64_t k = 0, j = 0; k < total; ++k) {
      if (mask.b[k]) o[j++] = s[k];
    }
  });
  return out.value();
}

Value mTake(NativeContext&, Value* a, int n) {
  M m(a, n, "array.take");
  const ArrayObject& x = m.self;
  const ArrayObject& idx = arrayArg(m.g[1], "array.take");
  if (idx.dtype != DType::Int) fail(errc::Type, "array.take", "indices must be array<int>, got " + typeText(idx));
  const int64_t total = x.size(), cnt = idx.size();
  for (int64_t k = 0; k < cnt; ++k) {
    if (idx.i[k] < 0 || idx.i[k] >= total) {
      fail(errc::Bounds, "array.take", "index " + std::to_string(idx.i[k]) + " out of bounds for array of size " +
                                           std::to_string(total));
    }
  }
  auto out = newArray(x.dtype, idx.shape);
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* s = bufferOf<T>(x).cdata();
    T* o = bufferOf<T>(*out).data();
    for (int64_t k = 0; k < cnt; ++k) o[k] = s[idx.i[k]];
  });
  return out.value();
}

// ============================================================================ resizing

void requireRank1(const ArrayObject& x, const char* what) {
  if (x.rank() != 1) fail(errc::Value, what, "only rank-1 arrays can be resized, got shape " + shapeString(x.shape));
}

Value mAppend(NativeContext&, Value* a, int n) {
  M m(a, n, "array.append");
  ArrayObject& x = m.self;
  requireRank1(x, "array.append");
  const Value& v = m.g[1];
  const int64_t k = x.size();
  // Check the dtype before growing, so a failed append leaves the array unchanged.
  const bool ok = x.dtype == DType::Double ? v.isNumber() : x.dtype == DType::Int ? v.isInt() : v.isBool();
  if (!ok) {
    fail(errc::Type, "array.append", "cannot append " + runtimeTypeName(v) + " to " + typeText(x));
  }
  x.resizeFlat(k + 1);
  x.set(k, v);
  return Value();
}

Value mExtend(NativeContext&, Value* a, int n) {
  M m(a, n, "array.appendAll");
  ArrayObject& x = m.self;
  requireRank1(x, "array.appendAll");
  const ArrayObject& y = arrayArg(m.g[1], "array.appendAll");
  const bool ok = x.dtype == y.dtype || (x.dtype == DType::Double && y.dtype == DType::Int);
  if (!ok) fail(errc::Type, "array.appendAll", "cannot append " + typeText(y) + " to " + typeText(x));
  Ref<ArrayObject> conv = convertArray(y, x.dtype);  // also guards x.extend(x)
  const int64_t k = x.size(), add = conv->size();
  x.resizeFlat(k + add);
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    std::copy(bufferOf<T>(*conv).begin(), bufferOf<T>(*conv).end(), bufferOf<T>(x).begin() + k);
  });
  return Value();
}

Value mResize(NativeContext&, Value* a, int n) {
  M m(a, n, "array.resize");
  requireRank1(m.self, "array.resize");
  const int64_t len = m.g.integer(1);
  if (len < 0) fail(errc::Value, "array.resize", "size must be >= 0, got " + std::to_string(len));
  m.self.resizeFlat(len);
  return Value();
}

Value mFill(NativeContext&, Value* a, int n) {
  M m(a, n, "array.fill");
  ArrayObject& x = m.self;
  const Value& v = m.g[1];
  switch (x.dtype) {
    case DType::Double:
      if (!v.isNumber()) break;
      std::fill(x.d.begin(), x.d.end(), v.toDouble());
      return Value();
    case DType::Int:
      if (!v.isInt()) break;
      std::fill(x.i.begin(), x.i.end(), v.asInt());
      return Value();
    case DType::Bool:
      if (!v.isBool()) break;
      std::fill(x.b.begin(), x.b.end(), v.asBool() ? 1 : 0);
      return Value();
  }
  fail(errc::Type, "array.fill", "cannot fill " + typeText(x) + " with " + runtimeTypeName(v));
}

// ============================================================================ reductions

Value mSum(NativeContext&, Value* a, int n) {
  M m(a, n, "array.sum");
  const ArrayObject& x = m.self;
  if (x.dtype == DType::Double) return Value::number(sumD(x.d.data(), x.size()));
  if (x.dtype == DType::Int) {
    int64_t s = 0;
    for (int64_t v : std::as_const(x.i)) s = arith::add(s, v);
    return Value::integer(s);
  }
  fail(errc::Type, "array.sum", "not defined for array<bool> (use count())");
}

Value mCount(NativeContext&, Value* a, int n) {
  M m(a, n, "array.count");
  const ArrayObject& x = m.self;
  int64_t c = 0;
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    for (T v : std::as_const(bufferOf<T>(x))) c += v != T{0} ? 1 : 0;
  });
  return Value::integer(c);
}

Value mMean(NativeContext&, Value* a, int n) {
  M m(a, n, "array.mean");
  const ArrayObject& x = m.self;
  requireNumeric(x, "array.mean");
  requireNonEmpty(x, "array.mean");
  double s = 0;
  if (x.dtype == DType::Double) {
    s = sumD(x.d.data(), x.size());
  } else {
    for (int64_t v : std::as_const(x.i)) s += static_cast<double>(v);
  }
  return Value::number(s / static_cast<double>(x.size()));
}

// Index of the extreme element (first occurrence; a nan wins, as in NumPy).
template <class T, bool Max>
int64_t argExtreme(const T* p, int64_t n, int64_t stride = 1) {
  int64_t best = 0;
  T bv = p[0];
  for (int64_t k = 1; k < n; ++k) {
    const T v = p[k * stride];
    if constexpr (std::is_same_v<T, double>) {
      if (std::isnan(bv)) break;
      if (std::isnan(v)) { best = k; bv = v; break; }
    }
    if (Max ? (v > bv) : (v < bv)) { best = k; bv = v; }
  }
  return best;
}

template <bool Max, bool Arg>
Value extremeAll(Value* a, int n, const char* what) {
  M m(a, n, what);
  const ArrayObject& x = m.self;
  requireNonEmpty(x, what);
  return arr::withDType(x.dtype, [&](auto tag) -> Value {
    using T = decltype(tag);
    const T* p = bufferOf<T>(x).cdata();
    const int64_t k = argExtreme<T, Max>(p, x.size());
    if constexpr (Arg) return Value::integer(k);
    else return arr::boxed<T>(p[k]);
  });
}

Value mMin(NativeContext&, Value* a, int n) { return extremeAll<false, false>(a, n, "array.min"); }
Value mMax(NativeContext&, Value* a, int n) { return extremeAll<true, false>(a, n, "array.max"); }
Value mArgmin(NativeContext&, Value* a, int n) { return extremeAll<false, true>(a, n, "array.argmin"); }
Value mArgmax(NativeContext&, Value* a, int n) { return extremeAll<true, true>(a, n, "array.argmax"); }

Value mNorm(NativeContext&, Value* a, int n) {
  M m(a, n, "array.norm");
  const ArrayObject& x = m.self;
  requireNumeric(x, "array.norm");
  if (x.dtype == DType::Double) {
    return Value::number(std::sqrt(pairwise(x.d.data(), x.size(), [](double v) { return v * v; })));
  }
  double s = 0;
  for (int64_t v : std::as_const(x.i)) s += static_cast<double>(v) * static_cast<double>(v);
  return Value::number(std::sqrt(s));
}

Value mAny(NativeContext&, Value* a, int n) {
  M m(a, n, "array.any");
  requireDType(m.self, DType::Bool, "array.any");
  for (uint8_t v : std::as_const(m.self.b)) if (v) return Value::boolean(true);
  return Value::boolean(false);
}
Value mAll(NativeContext&, Value* a, int n) {
  M m(a, n, "array.all");
  requireDType(m.self, DType::Bool, "array.all");
  for (uint8_t v : std::as_const(m.self.b)) if (!v) return Value::boolean(false);
  return Value::boolean(true);
}

// ---------------------------------------------------------------- along an axis

enum class Red { Sum, Mean, Min, Max, ArgMin, ArgMax, Norm };

Value reduceAxis(Value* a, int n, const char* what, Red op) {
  M m(a, n, what);
  const ArrayObject& x = m.self;
  const int axis = arr::normAxis(m.g.integer(1), x.rank(), what);
  const arr::AxisSplit s = arr::splitAt(x.shape, axis);
  const std::vector<int64_t> shape = arr::dropAxis(x.shape, axis);
  const bool extreme = op == Red::Min || op == Red::Max || op == Red::ArgMin || op == Red::ArgMax;
  if (extreme && s.n == 0) fail(errc::Value, what, "axis " + std::to_string(axis) + " of shape " + shapeString(x.shape) + " is empty");
  if (op == Red::Mean && s.n == 0) fail(errc::Value, what, "axis " + std::to_string(axis) + " of shape " + shapeString(x.shape) + " is empty");
  if (x.dtype == DType::Bool && !extreme) fail(errc::Type, what, "not defined for array<bool>");
  if (extreme) {
    const bool isArg = op == Red::ArgMin || op == Red::ArgMax;
    const bool isMax = op == Red::Max || op == Red::ArgMax;
    auto out = newArray(isArg ? DType::Int : x.dtype, shape);
    arr::withDType(x.dtype, [&](auto tag) {
      using T = decltype(tag);
      const T* p = bufferOf<T>(x).cdata();
      for (int64_t o = 0; o < s.outer; ++o) {
        for (int64_t j = 0; j < s.inner; ++j) {
          const T* base = p + o * s.n * s.inner + j;
          const int64_t k = isMax ? argExtreme<T, true>(base, s.n, s.inner) : argExtreme<T, false>(base, s.n, s.inner);
          const int64_t at = o * s.inner + j;
          if (isArg) out->i[at] = k;
          else bufferOf<T>(*out)[at] = base[k * s.inner];
        }
      }
    });
    return out.value();
  }
  if (op == Red::Sum && x.dtype == DType::Int) {
    auto out = newArray(DType::Int, shape);
    for (int64_t o = 0; o < s.outer; ++o)
      for (int64_t k = 0; k < s.n; ++k) {
        const int64_t* row = x.i.cdata() + (o * s.n + k) * s.inner;
        int64_t* acc = out->i.data() + o * s.inner;
        for (int64_t j = 0; j < s.inner; ++j) acc[j] = arith::add(acc[j], row[j]);
      }
    return out.value();
  }
  // double accumulation in index order along the axis
  auto out = newArray(DType::Double, shape);
  double* acc0 = out->d.data();
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* p = bufferOf<T>(x).cdata();
    for (int64_t o = 0; o < s.outer; ++o)
      for (int64_t k = 0; k < s.n; ++k) {
        const T* row = p + (o * s.n + k) * s.inner;
        double* acc = acc0 + o * s.inner;
        if (op == Red::Norm) {
          for (int64_t j = 0; j < s.inner; ++j) acc[j] += static_cast<double>(row[j]) * static_cast<double>(row[j]);
        } else {
          for (int64_t j = 0; j < s.inner; ++j) acc[j] += static_cast<double>(row[j]);
        }
      }
  });
  const int64_t cnt = out->size();
  if (op == Red::Mean) {
    for (int64_t k = 0; k < cnt; ++k) acc0[k] /= static_cast<double>(s.n);
  } else if (op == Red::Norm) {
    for (int64_t k = 0; k < cnt; ++k) acc0[k] = std::sqrt(acc0[k]);
  }
  return out.value();
}

Value mSumAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.sum", Red::Sum); }
Value mMeanAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.mean", Red::Mean); }
Value mMinAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.min", Red::Min); }
Value mMaxAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.max", Red::Max); }
Value mArgminAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.argmin", Red::ArgMin); }
Value mArgmaxAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.argmax", Red::ArgMax); }
Value mNormAx(NativeContext&, Value* a, int n) { return reduceAxis(a, n, "array.norm", Red::Norm); }

// cumsum over the flattened array (rank-1 result) or along an axis (same shape).
Value cumsumImpl(const ArrayObject& x, int axis, bool flat) {
  const char* what = "array.cumsum";
  requireNumeric(x, what);
  std::vector<int64_t> shape = flat ? std::vector<int64_t>{x.size()} : x.shape;
  arr::AxisSplit s;
  if (flat) { s.outer = 1; s.n = x.size(); s.inner = 1; }
  else s = arr::splitAt(x.shape, axis);
  auto out = newArray(x.dtype, shape);
  arr::withDType(x.dtype, [&](auto tag) {
    using T = decltype(tag);
    if constexpr (!std::is_same_v<T, uint8_t>) {
      const T* p = bufferOf<T>(x).cdata();
      T* o = bufferOf<T>(*out).data();
      for (int64_t r = 0; r < s.outer; ++r)
        for (int64_t k = 0; k < s.n; ++k) {
          const int64_t at = (r * s.n + k) * s.inner;
          for (int64_t j = 0; j < s.inner; ++j) {
            const T prev = k == 0 ? T{0} : o[at - s.inner + j];
            if constexpr (std::is_same_v<T, int64_t>) o[at + j] = arith::add(prev, p[at + j]);
            else o[at + j] = prev + p[at + j];
          }
        }
    }
  });
  return out.value();
}

Value mCumsum(NativeContext&, Value* a, int n) {
  M m(a, n, "array.cumsum");
  return cumsumImpl(m.self, 0, true);
}
Value mCumsumAx(NativeContext&, Value* a, int n) {
  M m(a, n, "array.cumsum");
  return cumsumImpl(m.self, arr::normAxis(m.g.integer(1), m.self.rank(), "array.cumsum"), false);
}

// ============================================================================ products

Value mDot(NativeContext&, Value* a, int n) {
  M m(a, n, "array.dot");
  const ArrayObject& x = m.self;
  const ArrayObject& y = arrayArg(m.g[1], "array.dot");
  requireNumeric(x, "array.dot");
  requireNumeric(y, "array.dot");
  if (x.rank() != 1 || y.rank() != 1) {
    fail(errc::Value, "array.dot", "needs two rank-1 arrays, got shapes " + shapeString(x.shape) + " and " +
                                       shapeString(y.shape) + " (use matmul for matrices)");
  }
  if (x.size() != y.size()) {
    fail(errc::Value, "array.dot", "shapes " + shapeString(x.shape) + " and " + shapeString(y.shape) + " not aligned");
  }
  double s = 0;
  const int64_t len = x.size();
  if (x.dtype == DType::Double && y.dtype == DType::Double) {
    const double* p = x.d.cdata();
    const double* q = y.d.cdata();
    for (int64_t k = 0; k < len; ++k) s += p[k] * q[k];
  } else {
    for (int64_t k = 0; k < len; ++k) s += x.getDouble(k) * y.getDouble(k);
  }
  return Value::number(s);
}

Value mMatmul(NativeContext&, Value* a, int n) {
  M m(a, n, "array.matmul");
  const ArrayObject& x = m.self;
  const ArrayObject& y = arrayArg(m.g[1], "array.matmul");
  requireNumeric(x, "array.matmul");
  requireNumeric(y, "array.matmul");
  if (x.rank() < 1 || x.rank() > 2 || y.rank() < 1 || y.rank() > 2 || (x.rank() == 1 && y.rank() == 1)) {
    fail(errc::Value, "array.matmul", "needs matrices (or a matrix and a vector), got shapes " + shapeString(x.shape) +
                                          " and " + shapeString(y.shape) + " (use dot for two vectors)");
  }
  // View as (R x K) * (K x C).
  const int64_t R = x.rank() == 2 ? x.shape[0] : 1, K = x.rank() == 2 ? x.shape[1] : x.shape[0];
  const int64_t K2 = y.shape[0], C = y.rank() == 2 ? y.shape[1] : 1;
  if (K != K2) {
    fail(errc::Value, "array.matmul", "shapes " + shapeString(x.shape) + " and " + shapeString(y.shape) +
                                          " not aligned: " + std::to_string(K) + " (dim 1) != " + std::to_string(K2) + " (dim 0)");
  }
  std::vector<int64_t> shape;
  if (x.rank() == 2) shape.push_back(R);
  if (y.rank() == 2) shape.push_back(C);
  const bool ints = x.dtype == DType::Int && y.dtype == DType::Int;
  auto out = newArray(ints ? DType::Int : DType::Double, shape);
  if (ints) {
    for (int64_t i = 0; i < R; ++i)
      for (int64_t k = 0; k < K; ++k) {
        const int64_t xv = x.i[i * K + k];
        for (int64_t j = 0; j < C; ++j) out->i[i * C + j] = arith::add(out->i[i * C + j], arith::mul(xv, y.i[k * C + j]));
      }
    return out.value();
  }
  Ref<ArrayObject> xd = x.dtype == DType::Double ? Ref<ArrayObject>(const_cast<ArrayObject*>(&x)) : convertArray(x, DType::Double);
  Ref<ArrayObject> yd = y.dtype == DType::Double ? Ref<ArrayObject>(const_cast<ArrayObject*>(&y)) : convertArray(y, DType::Double);
  const double* A = xd->d.cdata();
  const double* B = yd->d.cdata();
  double* O = out->d.data();
  for (int64_t i = 0; i < R; ++i)
    for (int64_t k = 0; k < K; ++k) {
      const double av = A[i * K + k];
      const double* brow = B + k * C;
      double* orow = O + i * C;
      for (int64_t j = 0; j < C; ++j) orow[j] += av * brow[j];
    }
  return out.value();
}

// ============================================================================ conversion

Value mAstype(NativeContext&, Value* a, int n) {
  M m(a, n, "array.astype");
  return convertArray(m.self, parseDType(m.g.str(1))).value();
}

Value nestedCollection(const ArrayObject& x, size_t axis, int64_t& flat) {
  const int64_t len = x.shape[axis];
  std::vector<Value> items;
  items.reserve(static_cast<size_t>(len));
  for (int64_t k = 0; k < len; ++k) {
    if (axis + 1 == x.shape.size()) items.push_back(x.get(flat++));
    else items.push_back(nestedCollection(x, axis + 1, flat));
  }
  return makeCollection(std::move(items)).value();
}

Value mToCollection(NativeContext&, Value* a, int n) {
  M m(a, n, "array.toCollection");
  int64_t flat = 0;
  return nestedCollection(m.self, 0, flat);
}

Value mEquals(NativeContext&, Value* a, int n) {
  M m(a, n, "array.equals");
  const ArrayObject& x = m.self;
  const ArrayObject& y = arrayArg(m.g[1], "array.equals");
  if (x.shape != y.shape) return Value::boolean(false);
  if ((x.dtype == DType::Bool) != (y.dtype == DType::Bool)) return Value::boolean(false);
  const int64_t len = x.size();
  if (x.dtype == DType::Bool) return Value::boolean(x.b == y.b);
  if (x.dtype == DType::Int && y.dtype == DType::Int) return Value::boolean(x.i == y.i);
  for (int64_t k = 0; k < len; ++k) {
    if (x.getDouble(k) != y.getDouble(k)) return Value::boolean(false);
  }
  return Value::boolean(true);
}

Value mAllClose(NativeContext&, Value* a, int n) {
  M m(a, n, "array.allClose");
  const ArrayObject& x = m.self;
  const ArrayObject& y = arrayArg(m.g[1], "array.allClose");
  const double tol = m.g.number(2);
  requireNumeric(x, "array.allClose");
  requireNumeric(y, "array.allClose");
  if (x.shape != y.shape) return Value::boolean(false);
  const int64_t len = x.size();
  for (int64_t k = 0; k < len; ++k) {
    if (!(std::fabs(x.getDouble(k) - y.getDouble(k)) <= tol)) return Value::boolean(false);
  }
  return Value::boolean(true);
}

// ============================================================================ BLAS-style

// Checks that `y` broadcasts to x's shape (x is updated in place).
void requireBroadcastInto(const ArrayObject& x, const ArrayObject& y, const char* what) {
  bool ok = y.rank() <= x.rank();
  for (int k = 0; ok && k < y.rank(); ++k) {
    const int64_t dy = y.shape[static_cast<size_t>(y.rank() - 1 - k)];
    const int64_t dx = x.shape[static_cast<size_t>(x.rank() - 1 - k)];
    ok = dy == dx || dy == 1;
  }
  if (!ok) {
    fail(errc::Value, what, "cannot update an array of shape " + shapeString(x.shape) + " in place with shape " +
                                shapeString(y.shape));
  }
}

Value mAxpy(NativeContext&, Value* a, int n) {
  M m(a, n, "array.axpy");
  const ArrayObject& y = m.self;
  const double alpha = m.g.number(1);
  const ArrayObject& x = arrayArg(m.g[2], "array.axpy");
  requireNumeric(y, "array.axpy");
  requireNumeric(x, "array.axpy");
  if (x.shape == y.shape && x.dtype == DType::Double && y.dtype == DType::Double) {
    auto out = newArray(DType::Double, y.shape);
    const int64_t len = y.size();
    const double* py = y.d.cdata();
    const double* px = x.d.cdata();
    double* o = out->d.data();
    for (int64_t k = 0; k < len; ++k) o[k] = py[k] + alpha * px[k];
    return out.value();
  }
  Value scaled = arrayBinary(BinOp::Mul, Value::number(alpha), m.g[2]);
  return arrayBinary(BinOp::Add, a[0], scaled);
}

Value mAxpyInPlace(NativeContext&, Value* a, int n) {
  M m(a, n, "array.axpyInPlace");
  ArrayObject& y = m.self;
  const double alpha = m.g.number(1);
  const ArrayObject& x = arrayArg(m.g[2], "array.axpyInPlace");
  requireDType(y, DType::Double, "array.axpyInPlace");
  requireNumeric(x, "array.axpyInPlace");
  requireBroadcastInto(y, x, "array.axpyInPlace");
  const int64_t len = y.size();
  double* py = y.d.data();
  if (x.shape == y.shape && x.dtype == DType::Double) {
    const double* px = x.d.cdata();
    for (int64_t k = 0; k < len; ++k) py[k] += alpha * px[k];
    return Value();
  }
  Value upd = arrayBinary(BinOp::Mul, Value::number(alpha), m.g[2]);
  Value res = arrayBinary(BinOp::Add, a[0], upd);
  y.d.swap(res.as<ArrayObject>()->d);
  return Value();
}

Value mScaleInPlace(NativeContext&, Value* a, int n) {
  M m(a, n, "array.scaleInPlace");
  ArrayObject& x = m.self;
  const Value& f = m.g[1];
  if (x.dtype == DType::Double && f.isNumber()) {
    const double s = f.toDouble();
    for (double& v : x.d) v *= s;
    return Value();
  }
  if (x.dtype == DType::Int && f.isInt()) {
    const int64_t s = f.asInt();
    for (int64_t& v : x.i) v = arith::mul(v, s);
    return Value();
  }
  fail(errc::Type, "array.scaleInPlace", "cannot scale " + typeText(x) + " by " + runtimeTypeName(f) + " in place");
}

// self = self op other, in place (other: array broadcasting to self's shape, or a scalar).
Value inPlace(Value* a, int n, BinOp op, const char* what) {
  M m(a, n, what);
  ArrayObject& x = m.self;
  const Value& other = m.g[1];
  requireNumeric(x, what);
  DType ot;
  if (isArray(other)) {
    const ArrayObject& y = *other.as<ArrayObject>();
    requireNumeric(y, what);
    requireBroadcastInto(x, y, what);
    ot = y.dtype;
  } else if (other.isInt()) {
    ot = DType::Int;
  } else if (other.isDouble()) {
    ot = DType::Double;
  } else {
    fail(errc::Type, what, "expected an array or a number, got " + runtimeTypeName(other));
  }
  if (x.dtype == DType::Int && ot == DType::Double) {
    fail(errc::Type, what, "cannot update array<int> in place with double values");
  }
  // Fast path: double self with a same-shape double array or a scalar.
  if (x.dtype == DType::Double && op != BinOp::Mod) {
    const int64_t len = x.size();
    double* p = x.d.data();
    const ArrayObject* y = isArray(other) ? other.as<ArrayObject>() : nullptr;
    if (!y || (y->dtype == DType::Double && y->shape == x.shape)) {
      if (!y) {
        const double s = other.toDouble();
        switch (op) {
          case BinOp::Add: for (int64_t k = 0; k < len; ++k) p[k] += s; break;
          case BinOp::Sub: for (int64_t k = 0; k < len; ++k) p[k] -= s; break;
          case BinOp::Mul: for (int64_t k = 0; k < len; ++k) p[k] *= s; break;
          default: for (int64_t k = 0; k < len; ++k) p[k] /= s; break;
        }
      } else {
        const double* q = y->d.cdata();
        switch (op) {
          case BinOp::Add: for (int64_t k = 0; k < len; ++k) p[k] += q[k]; break;
          case BinOp::Sub: for (int64_t k = 0; k < len; ++k) p[k] -= q[k]; break;
          case BinOp::Mul: for (int64_t k = 0; k < len; ++k) p[k] *= q[k]; break;
          default: for (int64_t k = 0; k < len; ++k) p[k] /= q[k]; break;
        }
      }
      return Value();
    }
  }
  Value res = arrayBinary(op, a[0], other);
  ArrayObject& r = *res.as<ArrayObject>();
  if (x.dtype == DType::Double) x.d.swap(r.d);
  else x.i.swap(r.i);
  return Value();
}

Value mAddInPlace(NativeContext&, Value* a, int n) { return inPlace(a, n, BinOp::Add, "array.addInPlace"); }
Value mSubInPlace(NativeContext&, Value* a, int n) { return inPlace(a, n, BinOp::Sub, "array.subInPlace"); }
Value mMulInPlace(NativeContext&, Value* a, int n) { return inPlace(a, n, BinOp::Mul, "array.mulInPlace"); }
Value mDivInPlace(NativeContext&, Value* a, int n) { return inPlace(a, n, BinOp::Div, "array.divInPlace"); }

// ============================================================================ math overloads

// Elementwise maps over at least four 2^15-element chunks are spread over the workers.
constexpr int64_t kChunk = 1 << 15;
bool worthSplitting(const NativeContext& ctx, int64_t len) { return len >= 4 * kChunk && ctx.threadCount() > 1; }

// Runs body(lo, hi) over [0, len) in those fixed chunks on the context's workers, or as one
// call when that is not worth it. Callers compute each element independently, so the
// result does not depend on the split.
template <class Body>
void forChunks(NativeContext& ctx, int64_t len, const Body& body) {
  if (!worthSplitting(ctx, len)) {
    body(int64_t{0}, len);
    return;
  }
  ctx.parallelFor((len + kChunk - 1) / kChunk, [&](NativeContext&, int64_t b, int64_t e) {
    body(b * kChunk, std::min(len, e * kChunk));
  });
}

// Elementwise double -> double map, in parallel chunks for large arrays.
template <class F>
Value mapToDouble(NativeContext& ctx, Value* a, int n, const char* what, F f) {
  Args g(a, n, what);
  const ArrayObject& x = *g.array(0);
  requireNumeric(x, what);
  const int64_t len = x.size();
  if (worthSplitting(ctx, len)) {
    auto out = newArray(DType::Double, x.shape);
    double* o = out->d.data();
    const bool dbl = x.dtype == DType::Double;
    const double* pd = x.d.cdata();
    const int64_t* pi = x.i.cdata();
    forChunks(ctx, len, [&](int64_t lo, int64_t hi) {
      if (dbl) {
        for (int64_t k = lo; k < hi; ++k) o[k] = f(pd[k]);
      } else {
        for (int64_t k = lo; k < hi; ++k) o[k] = f(static_cast<double>(pi[k]));
      }
    });
    return out.value();
  }
  if (x.dtype == DType::Double) {
    const double* p = x.d.cdata();
    return generateArray<double>(DType::Double, x.shape, [p, f](int64_t k) { return f(p[k]); }).value();
  }
  const int64_t* p = x.i.cdata();
  return generateArray<double>(DType::Double, x.shape, [p, f](int64_t k) { return f(static_cast<double>(p[k])); }).value();
}

// The same for a function that maps whole blocks, out[0..m) = f(x[0..m)) (the vectorised
// kernels of util/trig.h); int arrays are converted into the result first.
Value mapToDoubleBlocks(NativeContext& ctx, Value* a, int n, const char* what,
                        void (*block)(const double*, double*, size_t)) {
  Args g(a, n, what);
  const ArrayObject& x = *g.array(0);
  requireNumeric(x, what);
  const int64_t len = x.size();
  auto out = newArray(DType::Double, x.shape);
  double* o = out->d.data();
  const double* src = x.d.cdata();
  if (x.dtype != DType::Double) {
    for (int64_t k = 0; k < len; ++k) o[k] = static_cast<double>(x.i[k]);
    src = o;  // the block functions allow out == x
  }
  forChunks(ctx, len, [&](int64_t lo, int64_t hi) { block(src + lo, o + lo, static_cast<size_t>(hi - lo)); });
  return out.value();
}

Value am_sin(NativeContext& ctx, Value* a, int n) {
  return mapToDoubleBlocks(ctx, a, n, "math::sin", [](const double* x, double* o, size_t m) { trig::sin(x, o, m); });
}
Value am_cos(NativeContext& ctx, Value* a, int n) {
  return mapToDoubleBlocks(ctx, a, n, "math::cos", [](const double* x, double* o, size_t m) { trig::cos(x, o, m); });
}

#define TG_AMATH1(NAME, EXPR)                                                            \
  Value am_##NAME(NativeContext& ctx, Value* a, int n) {                                 \
    return mapToDouble(ctx, a, n, "math::" #NAME, [](double x) { return EXPR; });        \
  }
TG_AMATH1(tan, std::tan(x))
TG_AMATH1(asin, std::asin(x))
TG_AMATH1(acos, std::acos(x))
TG_AMATH1(atan, std::atan(x))
TG_AMATH1(sinh, std::sinh(x))
TG_AMATH1(cosh, std::cosh(x))
TG_AMATH1(tanh, std::tanh(x))
TG_AMATH1(exp, std::exp(x))
TG_AMATH1(log, std::log(x))
TG_AMATH1(log10, std::log10(x))
TG_AMATH1(log2, std::log2(x))
TG_AMATH1(sqrt, std::sqrt(x))
TG_AMATH1(cbrt, std::cbrt(x))
#undef TG_AMATH1

// abs/floor/ceil/round/trunc keep the dtype (identity on ints, except abs).
template <class FD, class FI>
Value mapSameType(Value* a, int n, const char* what, FD fd, FI fi) {
  Args g(a, n, what);
  const ArrayObject& x = *g.array(0);
  requireNumeric(x, what);
  if (x.dtype == DType::Double) {
    const double* p = x.d.cdata();
    return generateArray<double>(DType::Double, x.shape, [p, fd](int64_t k) { return fd(p[k]); }).value();
  }
  const int64_t* p = x.i.cdata();
  return generateArray<int64_t>(DType::Int, x.shape, [p, fi](int64_t k) { return fi(p[k]); }).value();
}


int64_t idI(int64_t v) { return v; }

Value am_abs(NativeContext&, Value* a, int n) { return mapSameType(a, n, "math::abs", [](double x) { return std::fabs(x); }, arith::abs); }
Value am_floor(NativeContext&, Value* a, int n) { return mapSameType(a, n, "math::floor", [](double x) { return std::floor(x); }, idI); }
Value am_ceil(NativeContext&, Value* a, int n) { return mapSameType(a, n, "math::ceil", [](double x) { return std::ceil(x); }, idI); }
Value am_round(NativeContext&, Value* a, int n) { return mapSameType(a, n, "math::round", [](double x) { return std::round(x); }, idI); }
Value am_trunc(NativeContext&, Value* a, int n) { return mapSameType(a, n, "math::trunc", [](double x) { return std::trunc(x); }, idI); }

template <class F>
Value mapToBool(Value* a, int n, const char* what, F f) {
  Args g(a, n, what);
  const ArrayObject& x = *g.array(0);
  requireNumeric(x, what);
  auto out = newArray(DType::Bool, x.shape);
  const int64_t len = x.size();
  for (int64_t k = 0; k < len; ++k) out->b[k] = f(x.getDouble(k)) ? 1 : 0;
  return out.value();
}

Value am_isnan(NativeContext&, Value* a, int n) { return mapToBool(a, n, "math::isnan", [](double x) { return std::isnan(x); }); }
Value am_isinf(NativeContext&, Value* a, int n) { return mapToBool(a, n, "math::isinf", [](double x) { return std::isinf(x); }); }
Value am_isfinite(NativeContext&, Value* a, int n) { return mapToBool(a, n, "math::isfinite", [](double x) { return std::isfinite(x); }); }

// One operand of a binary elementwise math function, as an array of T or a T scalar.
template <class T>
struct Operand {
  Ref<ArrayObject> arr;  // null for a scalar
  T scalar{};
};

template <class T>
Operand<T> operandOf(const Value& v, const char* what) {
  Operand<T> o;
  if (isArray(v)) {
    const ArrayObject& x = *v.as<ArrayObject>();
    requireNumeric(x, what);
    o.arr = x.dtype == arr::dtypeOf<T>() ? Ref<ArrayObject>(const_cast<ArrayObject*>(&x)) : convertArray(x, arr::dtypeOf<T>());
    return o;
  }
  if (!v.isNumber()) fail(errc::Type, what, "expected an array or a number, got " + runtimeTypeName(v));
  if constexpr (std::is_same_v<T, double>) o.scalar = v.toDouble();
  else o.scalar = v.asInt();
  return o;
}

// out = f(x, y) elementwise with broadcasting; T is the computation and result type.
template <class T, class F>
Value binaryTyped(const Value& xv, const Value& yv, const char* what, F f) {
  const Operand<T> X = operandOf<T>(xv, what), Y = operandOf<T>(yv, what);
  const ArrayObject* ax = X.arr.get();
  const ArrayObject* ay = Y.arr.get();
  if (!ax && !ay) fail(errc::Type, what, "expected at least one array");
  const std::vector<int64_t> shape = ax && ay ? broadcastShapes(ax->shape, ay->shape) : ax ? ax->shape : ay->shape;
  auto out = newArray(arr::dtypeOf<T>(), shape);
  const int64_t len = out->size();
  T* o = bufferOf<T>(*out).data();
  const T* px = ax ? bufferOf<T>(*ax).cdata() : &X.scalar;
  const T* py = ay ? bufferOf<T>(*ay).cdata() : &Y.scalar;
  const bool fx = ax && ax->shape == shape, fy = ay && ay->shape == shape;
  const bool onex = !ax || ax->size() == 1, oney = !ay || ay->size() == 1;
  if ((fx || onex) && (fy || oney)) {
    if (fx && fy) {
      for (int64_t k = 0; k < len; ++k) o[k] = f(px[k], py[k]);
    } else if (fx) {
      const T s = *py;
      for (int64_t k = 0; k < len; ++k) o[k] = f(px[k], s);
    } else if (fy) {
      const T s = *px;
      for (int64_t k = 0; k < len; ++k) o[k] = f(s, py[k]);
    } else {
      for (int64_t k = 0; k < len; ++k) o[k] = f(*px, *py);
    }
    return out.value();
  }
  // General broadcast: walk the result in order with per-operand strides (0 on broadcast axes).
  const size_t r = shape.size();
  auto strides = [&](const ArrayObject& t) {
    std::vector<int64_t> st(r, 0);
    int64_t acc = 1;
    const size_t off = r - t.shape.size();
    for (size_t k = r; k-- > off;) {
      st[k] = t.shape[k - off] == 1 ? 0 : acc;
      acc *= t.shape[k - off];
    }
    return st;
  };
  const std::vector<int64_t> sx = strides(*ax), sy = strides(*ay);
  std::vector<int64_t> idx(r, 0);
  int64_t ox = 0, oy = 0;
  for (int64_t k = 0; k < len; ++k) {
    o[k] = f(px[ox], py[oy]);
    for (size_t q = r; q-- > 0;) {
      ++idx[q];
      ox += sx[q];
      oy += sy[q];
      if (idx[q] < shape[q]) break;
      ox -= sx[q] * shape[q];
      oy -= sy[q] * shape[q];
      idx[q] = 0;
    }
  }
  return out.value();
}

template <class F>
Value binaryDouble(Value* a, int n, const char* what, F f) {
  Args g(a, n, what);
  return binaryTyped<double>(g[0], g[1], what, f);
}

Value am_pow(NativeContext& ctx, Value* a, int n) {
  if (n >= 2 && isArray(a[0]) && !isArray(a[1]) && a[1].isNumber()) {
    const double y = a[1].toDouble();
    if (y == 2.0) return mapToDouble(ctx, a, n, "math::pow", [](double x) { return x * x; });
    return mapToDouble(ctx, a, n, "math::pow", [y](double x) { return std::pow(x, y); });
  }
  return binaryDouble(a, n, "math::pow", [](double x, double y) { return std::pow(x, y); });
}
Value am_atan2(NativeContext&, Value* a, int n) {
  return binaryDouble(a, n, "math::atan2", [](double y, double x) { return std::atan2(y, x); });
}
Value am_hypot(NativeContext&, Value* a, int n) {
  return binaryDouble(a, n, "math::hypot", [](double x, double y) { return std::hypot(x, y); });
}

bool isIntOperand(const Value& v) {
  return isArray(v) ? v.as<ArrayObject>()->dtype == DType::Int : v.isInt();
}

// min/max: int with int stays int; a nan operand gives nan (as NumPy's minimum/maximum).
template <bool Max>
Value minMax(Value* a, int n, const char* what) {
  Args g(a, n, what);
  if (isIntOperand(g[0]) && isIntOperand(g[1])) {
    return binaryTyped<int64_t>(g[0], g[1], what, [](int64_t p, int64_t q) {
      return Max ? (p < q ? q : p) : (q < p ? q : p);
    });
  }
  return binaryTyped<double>(g[0], g[1], what, [](double p, double q) {
    if (std::isnan(p) || std::isnan(q)) return std::numeric_limits<double>::quiet_NaN();
    return Max ? (p < q ? q : p) : (q < p ? q : p);
  });
}

Value am_min(NativeContext&, Value* a, int n) { return minMax<false>(a, n, "math::min"); }
Value am_max(NativeContext&, Value* a, int n) { return minMax<true>(a, n, "math::max"); }

Value am_clamp(NativeContext& ctx, Value* a, int n) {
  Args g(a, n, "math::clamp");
  const double lo = g.number(1), hi = g.number(2);
  if (lo > hi) g.fail(errc::Value, "lo " + formatDouble(lo) + " > hi " + formatDouble(hi));
  return mapToDouble(ctx, a, n, "math::clamp", [lo, hi](double x) { return x < lo ? lo : (x > hi ? hi : x); });
}

}  // namespace

void registerArrayMethods(Registry& r) {
  native::addMethods(r, "array", {
      // access
      {"get", "(any...) -> elem", mGet, "get(i, j, ...): the element at a full index tuple (tgBoundsError if out of range)."},
      {"set", "(any...) -> none", mSet, "set(i, j, ..., value): stores value (converted to the dtype) at a full index tuple."},
      {"getFlat", "(int) -> elem", mGetFlat, "getFlat(k): the element at row-major position k."},
      {"setFlat", "(int, any) -> none", mSetFlat, "setFlat(k, value): stores value at row-major position k."},
      {"size", "() -> int", mSize, "Number of elements."},
      {"shape", "() -> array<int,1>", mShape, "The extent of each axis."},
      {"rank", "() -> int", mRank, "Number of axes."},
      {"dtype", "() -> string", mDType, "Element type: \"double\", \"int\" or \"bool\"."},
      {"copy", "() -> self", mCopy, "An independent copy."},
      // shape
      {"reshape", "(array<int,1>) -> array", mReshape, "Copy with a new shape of the same size (one extent may be -1: inferred)."},
      {"flatten", "() -> array", mFlatten, "Rank-1 copy in row-major order."},
      {"transpose", "() -> array", mTranspose, "Transposed copy (axes reversed; a rank-1 array is copied)."},
      {"slice", "(int, int, int, int) -> array", mSlice, "slice(axis, start, stop, step): copy of indices start, start+step, ... < stop along axis (negative start/stop count from the end)."},
      {"slice", "(int, int, int) -> array", mSlice3, "slice(axis, start, stop): copy of indices start..stop-1 along axis."},
      {"row", "(int) -> array", mRow, "row(i): copy of a[i, ...] (rank >= 2), one rank lower."},
      {"col", "(int) -> array", mCol, "col(j): copy of column j of a matrix as a rank-1 array."},
      {"setRow", "(int, array) -> none", mSetRow, "setRow(i, values): overwrites a[i, ...] with values (same number of elements)."},
      {"setCol", "(int, array) -> none", mSetCol, "setCol(j, values): overwrites column j of a matrix."},
      // masking
      {"where", "(array<bool>) -> array<int,1>", mWhere, "where(mask): flat indices k where mask (same shape as the array) is true."},
      {"where", "() -> array<int,1>", mWhere0, "where(): flat indices of the true elements of a bool array."},
      {"select", "(array<bool>) -> array", mSelect, "select(mask): rank-1 array of the elements where mask (same shape) is true."},
      {"take", "(array<int>) -> array", mTake, "take(indices): elements at the given flat indices, shaped like indices."},
      // resizing
      {"append", "(any) -> none", mAppend, "append(value): adds one element at the end of a rank-1 array (value must fit the dtype)."},
      {"appendAll", "(array) -> none", mExtend, "appendAll(values): appends all elements of values to a rank-1 array."},
      {"resize", "(int) -> none", mResize, "resize(n): grows (with zeros) or shrinks a rank-1 array to n elements."},
      {"fill", "(any) -> none", mFill, "fill(value): sets every element to value."},
      // reductions
      {"sum", "() -> elem", mSum, "Sum of all elements (int for int arrays; pairwise summation for doubles)."},
      {"sum", "(int) -> array", mSumAx, "sum(axis): sums along axis (the axis is removed)."},
      {"count", "() -> int", mCount, "Number of true (non-zero) elements."},
      {"mean", "() -> double", mMean, "Arithmetic mean of all elements (tgValueError if empty)."},
      {"mean", "(int) -> array<double>", mMeanAx, "mean(axis): means along axis."},
      {"min", "() -> elem", mMin, "Smallest element (nan if any is nan; tgValueError if empty)."},
      {"min", "(int) -> array", mMinAx, "min(axis): minima along axis."},
      {"max", "() -> elem", mMax, "Largest element (nan if any is nan; tgValueError if empty)."},
      {"max", "(int) -> array", mMaxAx, "max(axis): maxima along axis."},
      {"argmin", "() -> int", mArgmin, "Flat index of the first smallest element."},
      {"argmin", "(int) -> array<int>", mArgminAx, "argmin(axis): indices of the minima along axis."},
      {"argmax", "() -> int", mArgmax, "Flat index of the first largest element."},
      {"argmax", "(int) -> array<int>", mArgmaxAx, "argmax(axis): indices of the maxima along axis."},
      {"norm", "() -> double", mNorm, "Euclidean (2-)norm of all elements."},
      {"norm", "(int) -> array<double>", mNormAx, "norm(axis): 2-norms along axis."},
      {"cumsum", "() -> array", mCumsum, "Running sums of the flattened array (rank-1 result)."},
      {"cumsum", "(int) -> array", mCumsumAx, "cumsum(axis): running sums along axis (same shape)."},
      {"any", "() -> bool", mAny, "Whether any element of a bool array is true."},
      {"all", "() -> bool", mAll, "Whether every element of a bool array is true."},
      // products
      {"dot", "(array) -> double", mDot, "dot(b): inner product of two rank-1 arrays of equal length."},
      {"matmul", "(array) -> array", mMatmul, "matmul(b): matrix product (matrix x matrix, matrix x vector or vector x matrix)."},
      // conversion and comparison
      {"astype", "(string) -> array", mAstype, "astype(dtype): converted copy (double -> int truncates toward zero)."},
      {"toCollection", "() -> collection", mToCollection, "The elements as a (nested, for rank > 1) collection."},
      {"equals", "(array) -> bool", mEquals, "equals(b): same shape and equal elements."},
      {"allClose", "(array, double) -> bool", mAllClose, "allClose(b, tol): same shape and |a - b| <= tol everywhere."},
      // BLAS-style
      {"axpy", "(double, array) -> array", mAxpy, "axpy(alpha, x): new array self + alpha * x."},
      {"axpyInPlace", "(double, array) -> none", mAxpyInPlace, "axpyInPlace(alpha, x): self += alpha * x (self must be array<double>)."},
      {"scaleInPlace", "(number) -> none", mScaleInPlace, "scaleInPlace(s): self *= s."},
      {"addInPlace", "(array) -> none", mAddInPlace, "addInPlace(x): self += x (x broadcasts to self's shape)."},
      {"addInPlace", "(number) -> none", mAddInPlace, "addInPlace(s): self += s."},
      {"subInPlace", "(array) -> none", mSubInPlace, "subInPlace(x): self -= x (x broadcasts to self's shape)."},
      {"subInPlace", "(number) -> none", mSubInPlace, "subInPlace(s): self -= s."},
      {"mulInPlace", "(array) -> none", mMulInPlace, "mulInPlace(x): self *= x elementwise (x broadcasts to self's shape)."},
      {"mulInPlace", "(number) -> none", mMulInPlace, "mulInPlace(s): self *= s."},
      {"divInPlace", "(array) -> none", mDivInPlace, "divInPlace(x): self /= x elementwise (int arrays: truncating, error on zero)."},
      {"divInPlace", "(number) -> none", mDivInPlace, "divInPlace(s): self /= s."},
  });

  // Elementwise array overloads of module "math" (the scalar ones live in math_module.cpp).
  native::addFunctions(r, "math", {
      {"sin", "(array) -> array<double>", am_sin, "Elementwise sine."},
      {"cos", "(array) -> array<double>", am_cos, "Elementwise cosine."},
      {"tan", "(array) -> array<double>", am_tan, "Elementwise tangent."},
      {"asin", "(array) -> array<double>", am_asin, "Elementwise arc sine."},
      {"acos", "(array) -> array<double>", am_acos, "Elementwise arc cosine."},
      {"atan", "(array) -> array<double>", am_atan, "Elementwise arc tangent."},
      {"sinh", "(array) -> array<double>", am_sinh, "Elementwise hyperbolic sine."},
      {"cosh", "(array) -> array<double>", am_cosh, "Elementwise hyperbolic cosine."},
      {"tanh", "(array) -> array<double>", am_tanh, "Elementwise hyperbolic tangent."},
      {"exp", "(array) -> array<double>", am_exp, "Elementwise e**x."},
      {"log", "(array) -> array<double>", am_log, "Elementwise natural logarithm."},
      {"log10", "(array) -> array<double>", am_log10, "Elementwise base-10 logarithm."},
      {"log2", "(array) -> array<double>", am_log2, "Elementwise base-2 logarithm."},
      {"sqrt", "(array) -> array<double>", am_sqrt, "Elementwise square root."},
      {"cbrt", "(array) -> array<double>", am_cbrt, "Elementwise cube root."},
      {"abs", "(array) -> array", am_abs, "Elementwise absolute value (keeps the dtype)."},
      {"floor", "(array) -> array", am_floor, "Elementwise floor (int arrays unchanged)."},
      {"ceil", "(array) -> array", am_ceil, "Elementwise ceiling (int arrays unchanged)."},
      {"round", "(array) -> array", am_round, "Elementwise rounding, halves away from zero (int arrays unchanged)."},
      {"trunc", "(array) -> array", am_trunc, "Elementwise truncation toward zero (int arrays unchanged)."},
      {"isnan", "(array) -> array<bool>", am_isnan, "Elementwise nan test."},
      {"isinf", "(array) -> array<bool>", am_isinf, "Elementwise infinity test."},
      {"isfinite", "(array) -> array<bool>", am_isfinite, "Elementwise finiteness test."},
      {"pow", "(array, double) -> array<double>", am_pow, "pow(a, y): elementwise a ** y."},
      {"pow", "(array, array) -> any", am_pow, "pow(a, b): elementwise a ** b with broadcasting."},
      {"atan2", "(array, array) -> any", am_atan2, "atan2(y, x) elementwise with broadcasting."},
      {"hypot", "(array, array) -> any", am_hypot, "hypot(x, y) elementwise with broadcasting."},
      {"min", "(array, array) -> any", am_min, "Elementwise minimum with broadcasting (int if both int)."},
      {"min", "(array, number) -> any", am_min, "Elementwise minimum of an array and a number."},
      {"min", "(number, array) -> array", am_min, "Elementwise minimum of a number and an array."},
      {"max", "(array, array) -> any", am_max, "Elementwise maximum with broadcasting (int if both int)."},
      {"max", "(array, number) -> any", am_max, "Elementwise maximum of an array and a number."},
      {"max", "(number, array) -> array", am_max, "Elementwise maximum of a number and an array."},
      {"clamp", "(array, double, double) -> array<double>", am_clamp, "clamp(a, lo, hi): elements limited to [lo, hi]."},
  });
}

}  // namespace tg
