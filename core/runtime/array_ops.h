// Elementwise operators on N-d arrays (the VM's BINARY/UNARY opcodes call these when an
// operand is an array), with NumPy broadcasting, and the small array helpers the array,
// math, linalg and parallel natives share.
//
// Operator rules (the scalar language rules, applied per element):
//   + - * / % **  on int/double arrays and int/double scalars; int op int -> int (`/`
//                 truncates, `/` and `%` by zero raise tgValueError "integer division by
//                 zero", `**` with a negative int exponent raises tgValueError; + - * wrap
//                 on overflow), any double operand -> double (`%` is fmod).
//   == !=         numeric with numeric, or bool with bool -> array<bool>
//   < <= > >=     numeric with numeric -> array<bool>
//   && ||         bool with bool -> array<bool>
//   - (unary)     int/double arrays; ! (unary) bool arrays.
// Anything else (bool arithmetic, strings, ...) raises tgTypeError. Shapes broadcast as in
// NumPy (trailing axes aligned, sizes equal or 1); otherwise tgValueError
// "operands could not be broadcast together with shapes [2,3] and [4]".
#pragma once
#include <compare>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <type_traits>
#include <vector>

#include "util/operators.h"
#include "object/objects.h"

namespace tg {

// At least one operand is an array; the other an array or an int/double/bool scalar.
// Never modifies its operands; the result is a fresh array.
Value arrayBinary(BinOp op, const Value& a, const Value& b);
Value arrayUnary(UnOp op, const Value& a);

// As arrayBinary, but the operands are consumed: when an operand array is referenced only
// by the Value passed in (refs == 1, i.e. a temporary popped off the operand stack) and has
// the result's shape and dtype, its buffer is reused for the result (NumPy's temporary
// elision), saving one allocation and one pass over memory in chained expressions such as
// `(s ** 2.0) + (x * 2.0) + 1.0`. Only call it with Values nobody else will read again.
Value arrayBinaryConsume(BinOp op, Value&& a, Value&& b);

// ------------------------------------------------------------------ shared helpers

// As makeArray (zero-filled), but big buffers (>= 4 MiB) are first reserved and marked for
// transparent huge pages before they are touched: on Linux, first-touch page faults of a
// fresh 40 MB buffer otherwise cost more than the arithmetic on it (~170 ms vs ~3 ms on
// the reference VM). Every array the array library creates goes through this.
Ref<ArrayObject> newArray(DType t, const std::vector<int64_t>& shape);
// Reserves capacity for n elements in a's buffer (with the huge-page hint), size unchanged.
void reserveArrayBuffer(ArrayObject& a, size_t n);

// Random-access iterator yielding g(k): lets std::vector::assign write computed elements
// straight into reserved storage (one pass, no zero-fill first).
template <class T, class G>
struct GenIter {
  using iterator_category = std::random_access_iterator_tag;
  using value_type = T;
  using difference_type = std::ptrdiff_t;
  using pointer = const T*;
  using reference = T;
  const G* g = nullptr;
  difference_type k = 0;
  T operator*() const { return (*g)(static_cast<int64_t>(k)); }
  T operator[](difference_type n) const { return (*g)(static_cast<int64_t>(k + n)); }
  GenIter& operator++() { ++k; return *this; }
  GenIter operator++(int) { GenIter t = *this; ++k; return t; }
  GenIter& operator--() { --k; return *this; }
  GenIter operator--(int) { GenIter t = *this; --k; return t; }
  GenIter& operator+=(difference_type n) { k += n; return *this; }
  GenIter& operator-=(difference_type n) { k -= n; return *this; }
  friend GenIter operator+(GenIter a, difference_type n) { a.k += n; return a; }
  friend GenIter operator+(difference_type n, GenIter a) { a.k += n; return a; }
  friend GenIter operator-(GenIter a, difference_type n) { a.k -= n; return a; }
  friend difference_type operator-(const GenIter& a, const GenIter& b) { return a.k - b.k; }
  friend bool operator==(const GenIter& a, const GenIter& b) { return a.k == b.k; }
  friend auto operator<=>(const GenIter& a, const GenIter& b) { return a.k <=> b.k; }
};

// Fresh array of `shape` whose flat element k is g(k) (T = double, int64_t or uint8_t,
// matching t), each element written once.
template <class T, class G>
Ref<ArrayObject> generateArray(DType t, const std::vector<int64_t>& shape, const G& g) {
  for (int64_t x : shape) {
    if (x < 0) return makeArray(t, shape);  // raises the standard negative-dimension error
  }
  auto a = makeArray(t, {0});
  a->shape = shape;
  const int64_t n = shapeElementCount(shape);
  reserveArrayBuffer(*a, static_cast<size_t>(n));
  bufferOf<T>(*a).assign(GenIter<T, G>{&g, 0}, GenIter<T, G>{&g, static_cast<std::ptrdiff_t>(n)});
  return a;
}

bool isArray(const Value& v);
// "array<double> of shape [2,3]"
std::string describeArray(const ArrayObject& a);
// NumPy broadcast of two shapes; tgValueError naming both shapes if incompatible.
std::vector<int64_t> broadcastShapes(const std::vector<int64_t>& a, const std::vector<int64_t>& b);
int64_t shapeProduct(const std::vector<int64_t>& shape);

// "double" | "int" | "bool" -> DType; else tgValueError.
DType parseDType(const std::string& name);
// The array argument `v` (tgTypeError naming `what` otherwise).
ArrayObject& arrayArg(const Value& v, const char* what);
// A dims argument: an int array of rank 1 (or double array of integral values, or a
// collection of ints); negative sizes raise tgValueError.
std::vector<int64_t> dimsArg(const Value& v, const char* what);
// Copy of `a` converted to dtype `t` (double->int truncates toward zero; numbers -> bool
// are != 0; bool -> numbers are 0/1).
Ref<ArrayObject> convertArray(const ArrayObject& a, DType t);
// Fresh array of the same dtype and shape holding the same elements.
Ref<ArrayObject> copyArray(const ArrayObject& a);

}  // namespace tg
