// Module "data/array": array creation (zeros, ones, full, linspace, arange, eye,
// fromCollection), seeded random arrays and joining (concat, stack).
//
// Random arrays use xoshiro256** seeded through splitmix64, uniform doubles from the top
// 53 bits, and normal deviates from the polar Box-Muller method with a logarithm computed
// here from + - * / only: the same seed gives the same bits natively and in wasm, whatever
// the C++ standard library.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

// No fused multiply-add in the generators: the same bits on every target.
#if defined(__clang__)
#pragma STDC FP_CONTRACT OFF
#elif defined(__GNUC__)
#pragma GCC optimize("fp-contract=off")
#endif

#include "stdlib/array_internal.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

// ============================================================================ creation

Ref<ArrayObject> filled(DType t, std::vector<int64_t> dims, const Value& v, const Args& g) {
  auto a = newArray(t, std::move(dims));
  switch (t) {
    case DType::Double:
      if (!v.isNumber()) g.fail(errc::Type, "fill value for a double array must be a number, got " + runtimeTypeName(v));
      std::fill(a->d.begin(), a->d.end(), v.toDouble());
      break;
    case DType::Int:
      if (v.isDouble() && std::floor(v.asDouble()) == v.asDouble() && std::fabs(v.asDouble()) < 9.0e15) {
        std::fill(a->i.begin(), a->i.end(), static_cast<int64_t>(v.asDouble()));
        break;
      }
      if (!v.isInt()) g.fail(errc::Type, "fill value for an int array must be an int, got " + runtimeTypeName(v));
      std::fill(a->i.begin(), a->i.end(), v.asInt());
      break;
    case DType::Bool:
      if (!v.isBool()) g.fail(errc::Type, "fill value for a bool array must be a bool, got " + runtimeTypeName(v));
      std::fill(a->b.begin(), a->b.end(), v.asBool() ? 1 : 0);
      break;
  }
  return a;
}

Value aZeros(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::zeros");
  return newArray(parseDType(g.str(0)), dimsArg(g[1], "arrays::zeros")).value();
}

Value aOnes(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::ones");
  const DType t = parseDType(g.str(0));
  Value one = t == DType::Bool ? Value::boolean(true) : Value::integer(1);
  return filled(t, dimsArg(g[1], "arrays::ones"), one, g).value();
}

Value aFull(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::full");
  return filled(parseDType(g.str(0)), dimsArg(g[1], "arrays::full"), g[2], g).value();
}

Value aLinspace(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::linspace");
  const double lo = g.number(0), hi = g.number(1);
  const int64_t count = g.integer(2);
  if (count < 0) g.fail(errc::Value, "number of samples must be >= 0, got " + std::to_string(count));
  auto out = newArray(DType::Double, {count});
  double* o = out->d.data();
  if (count == 1) {
    o[0] = lo;
  } else if (count > 1) {
    // NumPy's formula: start + k*step, with the last sample exactly `hi`.
    const double step = (hi - lo) / static_cast<double>(count - 1);
    for (int64_t k = 0; k < count; ++k) o[k] = lo + static_cast<double>(k) * step;
    o[count - 1] = hi;
  }
  return out.value();
}

Value aArangeD(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::arange");
  const double start = g.number(0), stop = g.number(1), step = g.number(2);
  if (step == 0.0 || !std::isfinite(step)) g.fail(errc::Value, "step must be finite and non-zero");
  if (!std::isfinite(start) || !std::isfinite(stop)) g.fail(errc::Value, "start and stop must be finite");
  double len = std::ceil((stop - start) / step);
  if (!(len > 0)) len = 0;
  if (len > 4.0e9) g.fail(errc::Value, "too many elements");
  const auto count = static_cast<int64_t>(len);
  auto out = newArray(DType::Double, {count});
  for (int64_t k = 0; k < count; ++k) out->d[k] = start + static_cast<double>(k) * step;
  return out.value();
}

Value arangeInt(const Args& g, int64_t start, int64_t stop, int64_t step) {
  if (step == 0) g.fail(errc::Value, "step must be non-zero");
  int64_t count = 0;
  if (step > 0 && stop > start) count = (stop - start + step - 1) / step;
  if (step < 0 && stop < start) count = (start - stop + (-step) - 1) / (-step);
  auto out = newArray(DType::Int, {count});
  for (int64_t k = 0; k < count; ++k) out->i[k] = start + k * step;
  return out.value();
}

Value aArangeI3(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::arange");
  return arangeInt(g, g.integer(0), g.integer(1), g.integer(2));
}
Value aArangeI2(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::arange");
  return arangeInt(g, g.integer(0), g.integer(1), 1);
}
Value aArangeI1(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::arange");
  return arangeInt(g, 0, g.integer(0), 1);
}

Value aEye(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::eye");
  const int64_t m = g.integer(0);
  if (m < 0) g.fail(errc::Value, "size must be >= 0, got " + std::to_string(m));
  auto out = newArray(DType::Double, {m, m});
  for (int64_t k = 0; k < m; ++k) out->d[k * m + k] = 1.0;
  return out.value();
}

// ---------------------------------------------------------------- fromCollection

struct Gather {
  std::vector<int64_t> shape;
  bool shapeKnown = false;
  bool anyDouble = false, anyInt = false, anyBool = false;
  std::vector<Value> leaves;  // scalars, row-major
};

[[noreturn]] void ragged(const Args& g) {
  g.fail(errc::Value, "nested collections must be rectangular (ragged rows or mixed depths)");
}

void checkShape(Gather& st, const std::vector<int64_t>& s, const Args& g) {
  if (!st.shapeKnown) {
    st.shape = s;
    st.shapeKnown = true;
  } else if (st.shape != s) {
    ragged(g);
  }
}

// Walks v at nesting depth `depth`; `prefix` is the shape seen above.
void gather(Gather& st, const Value& v, std::vector<int64_t>& prefix, const Args& g, int depth) {
  if (depth > 64) g.fail(errc::Value, "collection nested too deeply");
  if (v.isKind(ObjKind::Collection)) {
    const auto& items = v.as<CollectionObject>()->items;
    prefix.push_back(static_cast<int64_t>(items.size()));
    if (items.empty()) {
      checkShape(st, prefix, g);
    }
    for (const Value& x : items) gather(st, x, prefix, g, depth + 1);
    prefix.pop_back();
    return;
  }
  if (isArray(v)) {
    const ArrayObject& a = *v.as<ArrayObject>();
    std::vector<int64_t> s = prefix;
    s.insert(s.end(), a.shape.begin(), a.shape.end());
    checkShape(st, s, g);
    for (int64_t k = 0; k < a.size(); ++k) st.leaves.push_back(a.get(k));
    (a.dtype == DType::Double ? st.anyDouble : a.dtype == DType::Int ? st.anyInt : st.anyBool) = true;
    return;
  }
  if (v.isDouble()) st.anyDouble = true;
  else if (v.isInt()) st.anyInt = true;
  else if (v.isBool()) st.anyBool = true;
  else g.fail(errc::Type, "elements must be int, double or bool, got " + runtimeTypeName(v));
  checkShape(st, prefix, g);
  st.leaves.push_back(v);
}

Value aFromCollection(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::fromCollection");
  CollectionObject* c = g.collection(0);
  Gather st;
  std::vector<int64_t> prefix;
  gather(st, a[0], prefix, g, 0);
  (void)c;
  if (st.anyBool && (st.anyDouble || st.anyInt)) {
    g.fail(errc::Type, "cannot mix bool and numeric elements in one array");
  }
  const DType t = st.anyDouble ? DType::Double : st.anyBool ? DType::Bool : st.anyInt ? DType::Int : DType::Double;
  auto out = newArray(t, st.shape);
  for (size_t k = 0; k < st.leaves.size(); ++k) out->set(static_cast<int64_t>(k), st.leaves[k]);
  return out.value();
}

// ============================================================================ random

struct Xoshiro256 {
  uint64_t s[4];
  static uint64_t splitmix(uint64_t& x) {
    uint64_t z = (x += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  explicit Xoshiro256(int64_t seed) {
    uint64_t x = static_cast<uint64_t>(seed);
    for (auto& w : s) w = splitmix(x);
  }
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t next() {
    const uint64_t result = rotl(s[1] * 5, 7) * 9;
    const uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
};

Value aRandom(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::random");
  auto out = newArray(DType::Double, dimsArg(g[0], "arrays::random"));
  Xoshiro256 rng(g.integer(1));
  for (double& x : out->d) x = rng.uniform();
  return out.value();
}

Value aRandomNormal(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::randomNormal");
  auto out = newArray(DType::Double, dimsArg(g[0], "arrays::randomNormal"));
  Xoshiro256 rng(g.integer(1));
  const size_t count = out->d.size();
  size_t k = 0;
  while (k < count) {
    const double u = 2.0 * rng.uniform() - 1.0;
    const double v = 2.0 * rng.uniform() - 1.0;
    const double s = u * u + v * v;
    if (s >= 1.0 || s == 0.0) continue;
    const double f = std::sqrt(-2.0 * arr::portableLog(s) / s);  // sqrt is exact IEEE everywhere
    out->d[k++] = u * f;
    if (k < count) out->d[k++] = v * f;
  }
  return out.value();
}

Value aRandomInt(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::randomInt");
  auto out = newArray(DType::Int, dimsArg(g[0], "arrays::randomInt"));
  const int64_t lo = g.integer(1), hi = g.integer(2);
  if (hi <= lo) g.fail(errc::Value, "empty range [" + std::to_string(lo) + ", " + std::to_string(hi) + ")");
  Xoshiro256 rng(g.integer(3));
  const uint64_t range = static_cast<uint64_t>(hi) - static_cast<uint64_t>(lo);
  // Unbiased: reject the top partial block of 2^64 mod range values.
  const uint64_t limit = range == 0 ? 0 : (0 - range) % range;
  for (int64_t& x : out->i) {
    uint64_t r;
    do { r = rng.next(); } while (r < limit);
    x = static_cast<int64_t>(static_cast<uint64_t>(lo) + r % range);
  }
  return out.value();
}

// ============================================================================ joining

DType joinType(const std::vector<const ArrayObject*>& parts, const Args& g) {
  bool anyD = false, anyI = false, anyB = false;
  for (const ArrayObject* p : parts) {
    (p->dtype == DType::Double ? anyD : p->dtype == DType::Int ? anyI : anyB) = true;
  }
  if (anyB && (anyD || anyI)) g.fail(errc::Type, "cannot join bool arrays with numeric arrays");
  return anyD ? DType::Double : anyI ? DType::Int : DType::Bool;
}

// Copies part `p` (converted to out's dtype) into out: rows of `block` elements from p go to
// out at offsets o*outRow + at.
void copyBlocks(ArrayObject& out, const ArrayObject& p, int64_t outer, int64_t block, int64_t outRow,
                int64_t at) {
  Ref<ArrayObject> conv;
  const ArrayObject* src = &p;
  if (p.dtype != out.dtype) {
    conv = convertArray(p, out.dtype);
    src = conv.get();
  }
  arr::withDType(out.dtype, [&](auto tag) {
    using T = decltype(tag);
    const T* s = bufferOf<T>(*src).cdata();
    T* o = bufferOf<T>(out).data();
    for (int64_t r = 0; r < outer; ++r) {
      std::copy(s + r * block, s + (r + 1) * block, o + r * outRow + at);
    }
  });
}

Value concatImpl(const Args& g, const ArrayObject& x, const ArrayObject& y, int64_t axisArg) {
  if (x.rank() != y.rank()) {
    g.fail(errc::Value, "cannot concatenate arrays of shapes " + shapeString(x.shape) + " and " +
                            shapeString(y.shape) + " (different ranks)");
  }
  const int axis = arr::normAxis(axisArg, x.rank(), "arrays::concat");
  for (int k = 0; k < x.rank(); ++k) {
    if (k != axis && x.shape[k] != y.shape[k]) {
      g.fail(errc::Value, "cannot concatenate arrays of shapes " + shapeString(x.shape) + " and " +
                              shapeString(y.shape) + " along axis " + std::to_string(axis));
    }
  }
  // The result has a's dtype (int values widen into a double array), so the static type of
  // concat(a, b, axis) is a's.
  const bool fits = x.dtype == y.dtype || (x.dtype == DType::Double && y.dtype == DType::Int);
  if (!fits) {
    g.fail(errc::Type, std::string("cannot concatenate array<") + dtypeName(y.dtype) + "> onto array<" +
                           dtypeName(x.dtype) + "> (convert with astype)");
  }
  const DType t = x.dtype;
  std::vector<int64_t> shape = x.shape;
  shape[axis] = x.shape[axis] + y.shape[axis];
  auto out = newArray(t, shape);
  const arr::AxisSplit sx = arr::splitAt(x.shape, axis), sy = arr::splitAt(y.shape, axis);
  const int64_t bx = sx.n * sx.inner, by = sy.n * sy.inner;
  copyBlocks(*out, x, sx.outer, bx, bx + by, 0);
  copyBlocks(*out, y, sy.outer, by, bx + by, bx);
  return out.value();
}

Value aConcat(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::concat");
  return concatImpl(g, *g.array(0), *g.array(1), g.integer(2));
}
Value aConcat0(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::concat");
  return concatImpl(g, *g.array(0), *g.array(1), 0);
}

Value stackImpl(const Args& g, const CollectionObject& c, int64_t axisArg) {
  if (c.items.empty()) g.fail(errc::Value, "need at least one array to stack");
  std::vector<const ArrayObject*> parts;
  for (size_t k = 0; k < c.items.size(); ++k) {
    if (!isArray(c.items[k])) {
      g.fail(errc::Type, "element " + std::to_string(k) + " is " + runtimeTypeName(c.items[k]) + ", not an array");
    }
    parts.push_back(c.items[k].as<ArrayObject>());
    if (parts.back()->shape != parts[0]->shape) {
      g.fail(errc::Value, "all arrays must have the same shape to stack: " + shapeString(parts[0]->shape) +
                              " and " + shapeString(parts.back()->shape));
    }
  }
  const std::vector<int64_t>& s0 = parts[0]->shape;
  const int axis = arr::normAxis(axisArg, static_cast<int>(s0.size()) + 1, "arrays::stack");
  std::vector<int64_t> shape = s0;
  const auto m = static_cast<int64_t>(parts.size());
  shape.insert(shape.begin() + axis, m);
  auto out = newArray(joinType(parts, g), shape);
  int64_t outer = 1, inner = 1;
  for (int k = 0; k < axis; ++k) outer *= s0[k];
  for (size_t k = static_cast<size_t>(axis); k < s0.size(); ++k) inner *= s0[k];
  for (int64_t p = 0; p < m; ++p) copyBlocks(*out, *parts[p], outer, inner, m * inner, p * inner);
  return out.value();
}

Value aStack(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::stack");
  return stackImpl(g, *g.collection(0), g.integer(1));
}
Value aStack0(NativeContext&, Value* a, int n) {
  Args g(a, n, "arrays::stack");
  return stackImpl(g, *g.collection(0), 0);
}

}  // namespace

// Natural logarithm of a positive finite double from IEEE + - * / only (so it is the same
// everywhere); error below 2 ulp. x = m * 2^e with m in [sqrt(1/2), sqrt(2)),
// log(m) = 2 atanh(f), f = (m-1)/(m+1), |f| < 0.1716.
double arr::portableLog(double x) {
  int e = 0;
  double m = std::frexp(x, &e);  // exact: m in [0.5, 1)
  if (m < 0.70710678118654752440) {
    m *= 2.0;
    e -= 1;
  }
  const double f = (m - 1.0) / (m + 1.0);
  const double f2 = f * f;
  // atanh series: f + f^3/3 + ... + f^25/25 (f^2 < 0.0295: the next term is below 2^-64).
  double p = 1.0 / 25.0;
  for (int k = 23; k >= 1; k -= 2) p = p * f2 + 1.0 / static_cast<double>(k);
  const double logm = 2.0 * f * p;
  constexpr double ln2Hi = 6.93147180369123816490e-01;  // ln 2 rounded to 32 bits
  constexpr double ln2Lo = 1.90821492927058770002e-10;  // ln 2 - ln2Hi
  const double de = static_cast<double>(e);
  return de * ln2Hi + (logm + de * ln2Lo);
}

void registerArrayModule(Registry& r) {
  const char* m = "data/array";
  r.addModule(m, "N-d arrays: creation, seeded random arrays, concatenation and stacking.");
  native::addFunctions(r, m, {
      {"zeros", "(string, array<int,1>) -> array", aZeros, "zeros(dtype, dims): array of \"double\", \"int\" or \"bool\" zeros (false) of shape dims."},
      {"zeros", "(string, int) -> array", aZeros, "zeros(dtype, n): rank-1 array of n zeros."},
      {"ones", "(string, array<int,1>) -> array", aOnes, "ones(dtype, dims): array of ones (true for bool) of shape dims."},
      {"ones", "(string, int) -> array", aOnes, "ones(dtype, n): rank-1 array of n ones."},
      {"full", "(string, array<int,1>, any) -> array", aFull, "full(dtype, dims, value): array of shape dims with every element value."},
      {"full", "(string, int, any) -> array", aFull, "full(dtype, n, value): rank-1 array of n copies of value."},
      {"linspace", "(double, double, int) -> array<double,1>", aLinspace, "linspace(a, b, n): n evenly spaced doubles from a to b inclusive."},
      {"arange", "(double, double, double) -> array<double,1>", aArangeD, "arange(start, stop, step): doubles start + k*step below stop (above it for step < 0)."},
      {"arange", "(int, int, int) -> array<int,1>", aArangeI3, "arange(start, stop, step): ints start + k*step below stop (above it for step < 0)."},
      {"arange", "(int, int) -> array<int,1>", aArangeI2, "arange(start, stop): ints start, start+1, ..., stop-1."},
      {"arange", "(int) -> array<int,1>", aArangeI1, "arange(n): ints 0, 1, ..., n-1."},
      {"eye", "(int) -> array<double,2>", aEye, "eye(n): n x n identity matrix."},
      {"fromCollection", "(collection) -> array", aFromCollection, "Array from a (nested) collection of numbers or bools; dtype inferred, nesting gives the shape."},
      {"random", "(array<int,1>, int) -> any", aRandom, "random(dims, seed): uniform doubles in [0, 1), the same for a seed on every platform."},
      {"randomNormal", "(array<int,1>, int) -> any", aRandomNormal, "randomNormal(dims, seed): standard normal doubles (polar Box-Muller), reproducible per seed."},
      {"randomInt", "(array<int,1>, int, int, int) -> any", aRandomInt, "randomInt(dims, lo, hi, seed): uniform ints in [lo, hi), reproducible per seed."},
      {"concat", "(array, array, int) -> array", aConcat, "concat(a, b, axis): a and b joined along axis (other sizes must agree; the result has a's dtype, int b may join a double a)."},
      {"concat", "(array, array) -> array", aConcat0, "concat(a, b): a and b joined along axis 0."},
      {"stack", "(collection, int) -> array", aStack, "stack(arrays, axis): equal-shaped arrays stacked along a new axis."},
      {"stack", "(collection) -> array", aStack0, "stack(arrays): equal-shaped arrays stacked along a new axis 0."},
  });
}

}  // namespace tg
