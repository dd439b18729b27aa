// Private helpers of the array library (array_module.cpp, array_methods.cpp, linalg.cpp,
// parallel.cpp): typed buffer access and axis arithmetic.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/array_ops.h"
#include "object/errors.h"
#include "object/objects.h"

namespace tg::arr {

// f(T{}) with T the C++ element type of dtype t.
template <class F>
decltype(auto) withDType(DType t, F&& f) {
  switch (t) {
    case DType::Int: return f(int64_t{});
    case DType::Bool: return f(uint8_t{});
    case DType::Double: break;
  }
  return f(double{});
}

template <class T> constexpr DType dtypeOf();
template <> constexpr DType dtypeOf<double>() { return DType::Double; }
template <> constexpr DType dtypeOf<int64_t>() { return DType::Int; }
template <> constexpr DType dtypeOf<uint8_t>() { return DType::Bool; }

template <class T> inline Value boxed(T x);
template <> inline Value boxed<double>(double x) { return Value::number(x); }
template <> inline Value boxed<int64_t>(int64_t x) { return Value::integer(x); }
template <> inline Value boxed<uint8_t>(uint8_t x) { return Value::boolean(x != 0); }

// Normalises an axis (negative counts from the end); tgBoundsError if out of range.
inline int normAxis(int64_t axis, int rank, const char* what) {
  const int64_t a = axis < 0 ? axis + rank : axis;
  if (a < 0 || a >= rank) {
    throwError(errc::Bounds, std::string(what) + ": axis " + std::to_string(axis) +
                                 " out of range for an array of rank " + std::to_string(rank));
  }
  return static_cast<int>(a);
}

// Sizes around an axis: outer = prod(shape[:axis]), n = shape[axis], inner = prod(shape[axis+1:]).
struct AxisSplit {
  int64_t outer = 1, n = 1, inner = 1;
};
inline AxisSplit splitAt(const std::vector<int64_t>& shape, int axis) {
  AxisSplit s;
  for (int k = 0; k < axis; ++k) s.outer *= shape[static_cast<size_t>(k)];
  s.n = shape[static_cast<size_t>(axis)];
  for (size_t k = static_cast<size_t>(axis) + 1; k < shape.size(); ++k) s.inner *= shape[k];
  return s;
}

// Shape with `axis` removed; a rank-1 input gives [1] (arrays never have rank 0).
inline std::vector<int64_t> dropAxis(const std::vector<int64_t>& shape, int axis) {
  std::vector<int64_t> out;
  for (size_t k = 0; k < shape.size(); ++k) {
    if (static_cast<int>(k) != axis) out.push_back(shape[k]);
  }
  if (out.empty()) out.push_back(1);
  return out;
}

// Rank-1 int array from a vector.
inline Ref<ArrayObject> intVector(const std::vector<int64_t>& v) {
  auto a = makeArray(DType::Int, {static_cast<int64_t>(v.size())});
  a->i = v;
  return a;
}

// Natural logarithm of a positive finite double computed from + - * / only, so it gives the
// same bits on every platform (used by the seeded random generators; error below 2 ulp).
double portableLog(double x);

}  // namespace tg::arr
