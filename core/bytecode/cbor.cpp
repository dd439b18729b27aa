#include "bytecode/cbor.h"

#include <cmath>
#include <cstring>

namespace tg::cbor {

Error::Error(size_t off, const std::string& message)
    : std::runtime_error("CBOR: at byte " + std::to_string(off) + ": " + message), offset(off) {}

// ------------------------------------------------------------------------- Value

Value Value::uint(uint64_t v) {
  Value r;
  r.type = Type::Unsigned;
  r.u = v;
  return r;
}
Value Value::negative(uint64_t n) {
  Value r;
  r.type = Type::Negative;
  r.u = n;
  return r;
}
Value Value::integer(int64_t v) {
  if (v >= 0) return uint(static_cast<uint64_t>(v));
  // -1 - v without overflow: ~v for two's complement.
  return negative(~static_cast<uint64_t>(v));
}
Value Value::float64(double v) {
  Value r;
  r.type = Type::Float;
  r.f = v;
  return r;
}
Value Value::boolean(bool v) {
  Value r;
  r.type = Type::Bool;
  r.b = v;
  return r;
}
Value Value::null() { return Value(); }
Value Value::text(std::string s) {
  Value r;
  r.type = Type::Text;
  r.str = std::move(s);
  return r;
}
Value Value::bytes(std::string s) {
  Value r;
  r.type = Type::Bytes;
  r.str = std::move(s);
  return r;
}
Value Value::bytes(const std::vector<uint8_t>& data) {
  return bytes(std::string(reinterpret_cast<const char*>(data.data()), data.size()));
}
Value Value::array(std::vector<Value> items) {
  Value r;
  r.type = Type::Array;
  r.items = std::move(items);
  return r;
}
Value Value::map() {
  Value r;
  r.type = Type::Map;
  return r;
}

bool Value::getInt64(int64_t& out) const {
  if (type == Type::Unsigned) {
    if (u > static_cast<uint64_t>(INT64_MAX)) return false;
    out = static_cast<int64_t>(u);
    return true;
  }
  if (type == Type::Negative) {
    if (u > static_cast<uint64_t>(INT64_MAX)) return false;
    out = -1 - static_cast<int64_t>(u);
    return true;
  }
  return false;
}

Value& Value::push(Value v) {
  items.push_back(std::move(v));
  return items.back();
}

Value& Value::set(std::string key, Value v) {
  entries.emplace_back(text(std::move(key)), std::move(v));
  return entries.back().second;
}

const Value* Value::find(std::string_view key) const {
  if (type != Type::Map) return nullptr;
  for (const auto& [k, v] : entries)
    if (k.type == Type::Text && k.str == key) return &v;
  return nullptr;
}

static uint64_t doubleBits(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, sizeof bits);
  return bits;
}

bool Value::operator==(const Value& o) const {
  if (type != o.type) return false;
  switch (type) {
    case Type::Unsigned:
    case Type::Negative: return u == o.u;
    case Type::Bytes:
    case Type::Text: return str == o.str;
    case Type::Array: return items == o.items;
    case Type::Map: return entries == o.entries;
    case Type::Float: return doubleBits(f) == doubleBits(o.f);
    case Type::Bool: return b == o.b;
    case Type::Null: return true;
  }
  return false;
}

const char* typeName(Value::Type t) {
  switch (t) {
    case Value::Type::Unsigned: return "unsigned integer";
    case Value::Type::Negative: return "negative integer";
    case Value::Type::Bytes: return "byte string";
    case Value::Type::Text: return "text string";
    case Value::Type::Array: return "array";
    case Value::Type::Map: return "map";
    case Value::Type::Float: return "float";
    case Value::Type::Bool: return "bool";
    case Value::Type::Null: return "null";
  }
  return "?";
}

// ------------------------------------------------------------------------- encoder

static void putHead(std::vector<uint8_t>& out, unsigned major, uint64_t v) {
  const uint8_t m = static_cast<uint8_t>(major << 5);
  if (v < 24) {
    out.push_back(static_cast<uint8_t>(m | v));
  } else if (v <= 0xff) {
    out.push_back(m | 24);
    out.push_back(static_cast<uint8_t>(v));
  } else if (v <= 0xffff) {
    out.push_back(m | 25);
    for (int s = 8; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
  } else if (v <= 0xffffffffULL) {
    out.push_back(m | 26);
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
  } else {
    out.push_back(m | 27);
    for (int s = 56; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(v >> s));
  }
}

static void encodeRec(const Value& v, std::vector<uint8_t>& out) {
  switch (v.type) {
    case Value::Type::Unsigned: putHead(out, 0, v.u); break;
    case Value::Type::Negative: putHead(out, 1, v.u); break;
    case Value::Type::Bytes:
    case Value::Type::Text:
      putHead(out, v.type == Value::Type::Bytes ? 2 : 3, v.str.size());
      out.insert(out.end(), v.str.begin(), v.str.end());
      break;
    case Value::Type::Array:
      putHead(out, 4, v.items.size());
      for (const Value& item : v.items) encodeRec(item, out);
      break;
    case Value::Type::Map:
      putHead(out, 5, v.entries.size());
      for (const auto& [k, val] : v.entries) {
        encodeRec(k, out);
        encodeRec(val, out);
      }
      break;
    case Value::Type::Float: {
      const uint64_t bits = doubleBits(v.f);
      out.push_back(0xfb);
      for (int s = 56; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(bits >> s));
      break;
    }
    case Value::Type::Bool: out.push_back(v.b ? 0xf5 : 0xf4); break;
    case Value::Type::Null: out.push_back(0xf6); break;
  }
}

void encode(const Value& v, std::vector<uint8_t>& out) { encodeRec(v, out); }

std::vector<uint8_t> encode(const Value& v) {
  std::vector<uint8_t> out;
  encodeRec(v, out);
  return out;
}

// ------------------------------------------------------------------------- decoder

namespace {

double halfToDouble(uint16_t h) {
  const int exp = (h >> 10) & 0x1f;
  const int mant = h & 0x3ff;
  double val;
  if (exp == 0)
    val = std::ldexp(mant, -24);
  else if (exp != 31)
    val = std::ldexp(mant + 1024, exp - 25);
  else
    val = mant == 0 ? INFINITY : NAN;
  return (h & 0x8000) ? -val : val;
}

class Decoder {
 public:
  Decoder(const uint8_t* data, size_t n) : p_(data), n_(n) {}

  Value top() {
    Value v = item(0);
    if (pos_ != n_)
      throw Error(pos_, std::to_string(n_ - pos_) + " trailing byte(s) after the top-level item");
    return v;
  }

 private:
  const uint8_t* p_;
  size_t n_;
  size_t pos_ = 0;

  size_t remaining() const { return n_ - pos_; }

  uint64_t readBE(size_t start, int bytes) {
    if (remaining() < static_cast<size_t>(bytes))
      throw Error(start, "truncated: item head needs " + std::to_string(bytes) +
                             " more byte(s), " + std::to_string(remaining()) + " left");
    uint64_t v = 0;
    for (int i = 0; i < bytes; ++i) v = (v << 8) | p_[pos_++];
    return v;
  }

  Value item(int depth) {
    const size_t start = pos_;
    if (pos_ >= n_) throw Error(start, "unexpected end of input (expected a data item)");
    const uint8_t ib = p_[pos_++];
    const unsigned major = ib >> 5;
    const unsigned ai = ib & 31;

    if (major == 7) return simple(start, ai);

    uint64_t arg;
    if (ai < 24) {
      arg = ai;
    } else if (ai <= 27) {
      arg = readBE(start, 1 << (ai - 24));
    } else if (ai == 31) {
      throw Error(start, "indefinite-length items are not supported");
    } else {
      throw Error(start, "reserved additional-information value " + std::to_string(ai));
    }

    switch (major) {
      case 0: return Value::uint(arg);
      case 1: return Value::negative(arg);
      case 2:
      case 3: {
        if (arg > remaining())
          throw Error(start, std::string(major == 2 ? "byte" : "text") + " string length " +
                                 std::to_string(arg) + " exceeds the remaining " +
                                 std::to_string(remaining()) + " byte(s)");
        Value v;
        v.type = major == 2 ? Value::Type::Bytes : Value::Type::Text;
        v.str.assign(reinterpret_cast<const char*>(p_ + pos_), static_cast<size_t>(arg));
        pos_ += static_cast<size_t>(arg);
        return v;
      }
      case 4: {
        if (depth + 1 > kMaxDepth)
          throw Error(start, "nesting deeper than " + std::to_string(kMaxDepth));
        // Every element takes at least one byte.
        if (arg > remaining())
          throw Error(start, "array of " + std::to_string(arg) + " element(s) cannot fit in the remaining " +
                                 std::to_string(remaining()) + " byte(s)");
        Value v = Value::array();
        v.items.reserve(static_cast<size_t>(arg));
        for (uint64_t i = 0; i < arg; ++i) v.items.push_back(item(depth + 1));
        return v;
      }
      case 5: {
        if (depth + 1 > kMaxDepth)
          throw Error(start, "nesting deeper than " + std::to_string(kMaxDepth));
        // Every entry takes at least two bytes.
        if (arg > remaining() / 2)
          throw Error(start, "map of " + std::to_string(arg) + " entr(ies) cannot fit in the remaining " +
                                 std::to_string(remaining()) + " byte(s)");
        Value v = Value::map();
        v.entries.reserve(static_cast<size_t>(arg));
        for (uint64_t i = 0; i < arg; ++i) {
          Value k = item(depth + 1);
          Value val = item(depth + 1);
          v.entries.emplace_back(std::move(k), std::move(val));
        }
        return v;
      }
      default:  // 6
        throw Error(start, "tags (major type 6) are not supported");
    }
  }

  Value simple(size_t start, unsigned ai) {
    switch (ai) {
      case 20: return Value::boolean(false);
      case 21: return Value::boolean(true);
      case 22: return Value::null();
      case 23: throw Error(start, "'undefined' is not supported");
      case 24: {
        const uint64_t sv = readBE(start, 1);
        throw Error(start, "unsupported simple value " + std::to_string(sv));
      }
      case 25: return Value::float64(halfToDouble(static_cast<uint16_t>(readBE(start, 2))));
      case 26: {
        const uint32_t bits = static_cast<uint32_t>(readBE(start, 4));
        float f;
        std::memcpy(&f, &bits, sizeof f);
        return Value::float64(static_cast<double>(f));
      }
      case 27: {
        const uint64_t bits = readBE(start, 8);
        double d;
        std::memcpy(&d, &bits, sizeof d);
        return Value::float64(d);
      }
      case 31: throw Error(start, "unexpected 'break' (indefinite lengths are not supported)");
      default:
        if (ai < 20) throw Error(start, "unsupported simple value " + std::to_string(ai));
        throw Error(start, "reserved additional-information value " + std::to_string(ai) +
                               " in major type 7");
    }
  }
};

}  // namespace

Value decode(const uint8_t* data, size_t n) {
  if (data == nullptr && n != 0) throw Error(0, "null input");
  return Decoder(data, n).top();
}

}  // namespace tg::cbor
