// A small, self-contained CBOR (RFC 8949) encoder/decoder for .tgb files.
//
// Supported data model: unsigned and negative integers (the full 64-bit range of each
// major type), byte strings, text strings, arrays, maps, float64 (the encoder always writes
// major 7 / 0xfb; the decoder also accepts float16 and float32), true, false and null.
// Only definite lengths. Tags, undefined, other simple values and indefinite lengths are
// rejected. Text strings are not checked for UTF-8 validity (std::string is a byte string
// to the rest of tgLang).
//
// The decoder never reads past the input, checks every length against the bytes that
// remain (so it never allocates more than a small multiple of the input size), limits
// nesting to kMaxDepth containers, and reports malformed input as cbor::Error with the byte
// offset of the problem.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace tg::cbor {

constexpr int kMaxDepth = 64;

class Error : public std::runtime_error {
 public:
  Error(size_t offset, const std::string& message);
  size_t offset;
};

struct Value {
  enum class Type : uint8_t { Unsigned, Negative, Bytes, Text, Array, Map, Float, Bool, Null };

  Type type = Type::Null;
  uint64_t u = 0;  // Unsigned: the value; Negative: n, the value being -1 - n
  double f = 0;    // Float
  bool b = false;  // Bool
  std::string str;                              // Bytes / Text payload
  std::vector<Value> items;                     // Array
  std::vector<std::pair<Value, Value>> entries;  // Map, in encounter order

  static Value uint(uint64_t v);
  static Value negative(uint64_t n);  // the integer -1 - n
  static Value integer(int64_t v);
  static Value float64(double v);
  static Value boolean(bool v);
  static Value null();
  static Value text(std::string s);
  static Value bytes(std::string s);
  static Value bytes(const std::vector<uint8_t>& data);
  static Value array(std::vector<Value> items = {});
  static Value map();

  bool isInt() const { return type == Type::Unsigned || type == Type::Negative; }
  // The integer as int64_t; false if this is not an integer or it does not fit.
  bool getInt64(int64_t& out) const;

  // Arrays / maps under construction.
  Value& push(Value v);
  Value& set(std::string key, Value v);  // appends a text-keyed entry (no duplicate check)
  // The value of the first entry with text key `key`, or nullptr.
  const Value* find(std::string_view key) const;

  // Structural equality; floats compare by bit pattern (so -0.0 != 0.0 and NaN == NaN
  // when the payloads agree).
  bool operator==(const Value& o) const;
};

const char* typeName(Value::Type t);

void encode(const Value& v, std::vector<uint8_t>& out);
std::vector<uint8_t> encode(const Value& v);

// Decodes exactly one data item that must span the whole input.
Value decode(const uint8_t* data, size_t n);
inline Value decode(const std::vector<uint8_t>& data) { return decode(data.data(), data.size()); }

}  // namespace tg::cbor
