#include "bytecode/tgb.h"

#include <cstring>
#include <map>
#include <string_view>

#include "bytecode/cbor.h"
#include "bytecode/verifier.h"

namespace tg {

using cbor::Value;

namespace {

constexpr char kMagic[] = "TGBC";

// ------------------------------------------------------------------------- encoding

Value textArray(const std::vector<std::string>& v) {
  Value a = Value::array();
  a.items.reserve(v.size());
  for (const std::string& s : v) a.items.push_back(Value::text(s));
  return a;
}

void putLE32(std::string& out, int32_t w) {
  const uint32_t u = static_cast<uint32_t>(w);
  out.push_back(static_cast<char>(u & 0xff));
  out.push_back(static_cast<char>((u >> 8) & 0xff));
  out.push_back(static_cast<char>((u >> 16) & 0xff));
  out.push_back(static_cast<char>((u >> 24) & 0xff));
}

Value codeBytes(const std::vector<int32_t>& code) {
  std::string s;
  s.reserve(code.size() * 4);
  for (int32_t w : code) putLE32(s, w);
  return Value::bytes(std::move(s));
}

Value locBytes(const std::vector<SourceLoc>& locs) {
  std::string s;
  s.reserve(locs.size() * 16);
  for (const SourceLoc& l : locs) {
    putLE32(s, l.pc);
    putLE32(s, l.file);
    putLE32(s, l.line);
    putLE32(s, l.col);
  }
  return Value::bytes(std::move(s));
}

Value encodeConstant(const Constant& c) {
  Value a = Value::array();
  a.push(Value::uint(static_cast<uint64_t>(c.kind)));
  switch (c.kind) {
    case Constant::Kind::Int: a.push(Value::integer(c.i)); break;
    case Constant::Kind::Double: a.push(Value::float64(c.d)); break;
    case Constant::Kind::String: a.push(Value::text(c.s)); break;
    default: throw TgbError("tgb: cannot encode a constant of unknown kind " +
                            std::to_string(static_cast<int>(c.kind)));
  }
  return a;
}

Value encodeFunction(const FunctionProto& f) {
  Value m = Value::map();
  m.set("name", Value::text(f.name));
  m.set("numParams", Value::integer(f.numParams));
  m.set("numLocals", Value::integer(f.numLocals));
  m.set("maxStack", Value::integer(f.maxStack));
  m.set("cached", Value::boolean(f.cached));
  m.set("returnsValue", Value::boolean(f.returnsValue));
  m.set("paramTypes", textArray(f.paramTypes));
  m.set("code", codeBytes(f.code));
  m.set("locs", locBytes(f.locs));
  m.set("localNames", textArray(f.localNames));
  m.set("file", Value::integer(f.file));
  m.set("line", Value::integer(f.line));
  return m;
}

// ------------------------------------------------------------------------- decoding

[[noreturn]] void fail(const std::string& where, const std::string& msg) {
  throw TgbError("tgb: " + where + ": " + msg);
}

std::string got(const Value& v) { return std::string("got ") + cbor::typeName(v.type); }

// A CBOR map with text keys: rejects non-text and duplicate keys, finds required keys.
class Fields {
 public:
  Fields(const Value& v, std::string where) : where_(std::move(where)) {
    if (v.type != Value::Type::Map) fail(where_, "expected a map, " + got(v));
    for (const auto& [k, val] : v.entries) {
      if (k.type != Value::Type::Text) fail(where_, "map key must be a text string, " + got(k));
      if (!byKey_.emplace(std::string_view(k.str), &val).second)
        fail(where_, "duplicate key \"" + k.str + "\"");
    }
  }
  const Value& get(const char* key) const {
    auto it = byKey_.find(key);
    if (it == byKey_.end()) fail(where_, std::string("missing key \"") + key + "\"");
    return *it->second;
  }
  std::string at(const char* key) const { return where_ + "." + key; }

 private:
  std::string where_;
  std::map<std::string_view, const Value*> byKey_;
};

int64_t asInt64(const Value& v, const std::string& where) {
  int64_t out;
  if (!v.isInt()) fail(where, "expected an integer, " + got(v));
  if (!v.getInt64(out)) fail(where, "integer out of the 64-bit signed range");
  return out;
}

int32_t asInt32(const Value& v, const std::string& where) {
  const int64_t x = asInt64(v, where);
  if (x < INT32_MIN || x > INT32_MAX)
    fail(where, "integer " + std::to_string(x) + " out of the 32-bit range");
  return static_cast<int32_t>(x);
}

bool asBool(const Value& v, const std::string& where) {
  if (v.type != Value::Type::Bool) fail(where, "expected a bool, " + got(v));
  return v.b;
}

const std::string& asText(const Value& v, const std::string& where) {
  if (v.type != Value::Type::Text) fail(where, "expected a text string, " + got(v));
  return v.str;
}

const std::vector<Value>& asArray(const Value& v, const std::string& where) {
  if (v.type != Value::Type::Array) fail(where, "expected an array, " + got(v));
  return v.items;
}

const std::vector<Value>& asTuple(const Value& v, const std::string& where, size_t n) {
  const auto& items = asArray(v, where);
  if (items.size() != n)
    fail(where, "expected an array of " + std::to_string(n) + " elements, got " +
                    std::to_string(items.size()));
  return items;
}

std::vector<std::string> asTextArray(const Value& v, const std::string& where) {
  const auto& items = asArray(v, where);
  std::vector<std::string> out;
  out.reserve(items.size());
  for (size_t i = 0; i < items.size(); ++i)
    out.push_back(asText(items[i], where + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<int32_t> asWords(const Value& v, const std::string& where, size_t group) {
  if (v.type != Value::Type::Bytes) fail(where, "expected a byte string, " + got(v));
  const size_t unit = 4 * group;
  if (v.str.size() % unit != 0)
    fail(where, "byte string length " + std::to_string(v.str.size()) +
                    " is not a multiple of " + std::to_string(unit));
  std::vector<int32_t> out(v.str.size() / 4);
  const auto* b = reinterpret_cast<const uint8_t*>(v.str.data());
  for (size_t i = 0; i < out.size(); ++i) {
    const uint32_t u = uint32_t(b[4 * i]) | (uint32_t(b[4 * i + 1]) << 8) |
                       (uint32_t(b[4 * i + 2]) << 16) | (uint32_t(b[4 * i + 3]) << 24);
    out[i] = static_cast<int32_t>(u);
  }
  return out;
}

std::string idx(const char* base, size_t i) { return std::string(base) + "[" + std::to_string(i) + "]"; }

Constant decodeConstant(const Value& v, const std::string& where) {
  const auto& t = asTuple(v, where, 2);
  const int64_t kind = asInt64(t[0], where + ".kind");
  Constant c;
  switch (kind) {
    case 0:
      c.kind = Constant::Kind::Int;
      c.i = asInt64(t[1], where + ".value");
      break;
    case 1:
      c.kind = Constant::Kind::Double;
      if (t[1].type != Value::Type::Float) fail(where + ".value", "expected a float, " + got(t[1]));
      c.d = t[1].f;
      break;
    case 2:
      c.kind = Constant::Kind::String;
      c.s = asText(t[1], where + ".value");
      break;
    default: fail(where + ".kind", "unknown constant kind " + std::to_string(kind));
  }
  return c;
}

FunctionProto decodeFunction(const Value& v, const std::string& where) {
  Fields m(v, where);
  FunctionProto f;
  f.name = asText(m.get("name"), m.at("name"));
  f.numParams = asInt32(m.get("numParams"), m.at("numParams"));
  f.numLocals = asInt32(m.get("numLocals"), m.at("numLocals"));
  f.maxStack = asInt32(m.get("maxStack"), m.at("maxStack"));
  f.cached = asBool(m.get("cached"), m.at("cached"));
  f.returnsValue = asBool(m.get("returnsValue"), m.at("returnsValue"));
  f.paramTypes = asTextArray(m.get("paramTypes"), m.at("paramTypes"));
  f.code = asWords(m.get("code"), m.at("code"), 1);
  const std::vector<int32_t> locs = asWords(m.get("locs"), m.at("locs"), 4);
  f.locs.resize(locs.size() / 4);
  for (size_t i = 0; i < f.locs.size(); ++i)
    f.locs[i] = SourceLoc{locs[4 * i], locs[4 * i + 1], locs[4 * i + 2], locs[4 * i + 3]};
  f.localNames = asTextArray(m.get("localNames"), m.at("localNames"));
  f.file = asInt32(m.get("file"), m.at("file"));
  f.line = asInt32(m.get("line"), m.at("line"));
  return f;
}

SpecialProto decodeSpecial(const Value& v, const std::string& where) {
  Fields m(v, where);
  SpecialProto s;
  s.name = asText(m.get("name"), m.at("name"));
  s.fields = asTextArray(m.get("fields"), m.at("fields"));
  s.fieldTypes = asTextArray(m.get("fieldTypes"), m.at("fieldTypes"));
  return s;
}

Program decodeTop(const Value& root) {
  if (root.type != Value::Type::Map) fail("file", "not a .tgb file (top level is a CBOR " +
                                                      std::string(cbor::typeName(root.type)) +
                                                      ", expected a map)");
  const Value* magic = root.find("magic");
  if (!magic || magic->type != Value::Type::Text || magic->str != kMagic)
    fail("file", "not a .tgb file (missing magic \"TGBC\")");
  Fields m(root, "file");
  const int64_t version = asInt64(m.get("version"), "version");
  if (version != kTgbFormatVersion)
    fail("version", "unsupported format version " + std::to_string(version) +
                        " (this build reads version " + std::to_string(kTgbFormatVersion) + ")");

  Program p;
  {
    const auto& a = asArray(m.get("constants"), "constants");
    p.constants.reserve(a.size());
    for (size_t i = 0; i < a.size(); ++i) p.constants.push_back(decodeConstant(a[i], idx("constants", i)));
  }
  p.strings = asTextArray(m.get("strings"), "strings");
  p.types = asTextArray(m.get("types"), "types");
  p.natives = asTextArray(m.get("natives"), "natives");
  {
    const auto& a = asArray(m.get("functions"), "functions");
    p.functions.reserve(a.size());
    for (size_t i = 0; i < a.size(); ++i) p.functions.push_back(decodeFunction(a[i], idx("functions", i)));
  }
  {
    const auto& a = asArray(m.get("specials"), "specials");
    p.specials.reserve(a.size());
    for (size_t i = 0; i < a.size(); ++i) p.specials.push_back(decodeSpecial(a[i], idx("specials", i)));
  }
  {
    const auto& a = asArray(m.get("globals"), "globals");
    p.globals.reserve(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string w = idx("globals", i);
      const auto& t = asTuple(a[i], w, 2);
      p.globals.push_back(GlobalSlot{asText(t[0], w + ".name"), asText(t[1], w + ".type")});
    }
  }
  {
    const auto& a = asArray(m.get("tests"), "tests");
    p.tests.reserve(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string w = idx("tests", i);
      const auto& t = asTuple(a[i], w, 2);
      p.tests.push_back(TestProto{asText(t[0], w + ".name"), asInt32(t[1], w + ".function")});
    }
  }
  {
    const auto& a = asArray(m.get("files"), "files");
    p.files.reserve(a.size());
    for (size_t i = 0; i < a.size(); ++i) {
      const std::string w = idx("files", i);
      const auto& t = asTuple(a[i], w, 2);
      p.files.push_back(SourceFile{asText(t[0], w + ".path"), asText(t[1], w + ".text")});
    }
  }
  p.scriptFunction = asInt32(m.get("scriptFunction"), "scriptFunction");
  p.mainFunction = asInt32(m.get("mainFunction"), "mainFunction");
  p.mainTakesArgs = asBool(m.get("mainTakesArgs"), "mainTakesArgs");
  return p;
}

}  // namespace

std::vector<uint8_t> encodeProgram(const Program& p) {
  Value root = Value::map();
  root.set("magic", Value::text(kMagic));
  root.set("version", Value::integer(kTgbFormatVersion));
  {
    Value& a = root.set("constants", Value::array());
    a.items.reserve(p.constants.size());
    for (const Constant& c : p.constants) a.push(encodeConstant(c));
  }
  root.set("strings", textArray(p.strings));
  root.set("types", textArray(p.types));
  root.set("natives", textArray(p.natives));
  {
    Value& a = root.set("functions", Value::array());
    a.items.reserve(p.functions.size());
    for (const FunctionProto& f : p.functions) a.push(encodeFunction(f));
  }
  {
    Value& a = root.set("specials", Value::array());
    for (const SpecialProto& s : p.specials) {
      Value m = Value::map();
      m.set("name", Value::text(s.name));
      m.set("fields", textArray(s.fields));
      m.set("fieldTypes", textArray(s.fieldTypes));
      a.push(std::move(m));
    }
  }
  {
    Value& a = root.set("globals", Value::array());
    for (const GlobalSlot& g : p.globals)
      a.push(Value::array({Value::text(g.name), Value::text(g.type)}));
  }
  {
    Value& a = root.set("tests", Value::array());
    for (const TestProto& t : p.tests)
      a.push(Value::array({Value::text(t.name), Value::integer(t.function)}));
  }
  {
    Value& a = root.set("files", Value::array());
    for (const SourceFile& f : p.files)
      a.push(Value::array({Value::text(f.path), Value::text(f.text)}));
  }
  root.set("scriptFunction", Value::integer(p.scriptFunction));
  root.set("mainFunction", Value::integer(p.mainFunction));
  root.set("mainTakesArgs", Value::boolean(p.mainTakesArgs));
  return cbor::encode(root);
}

Program decodeProgram(const uint8_t* data, size_t n) {
  Value root;
  try {
    root = cbor::decode(data, n);
  } catch (const cbor::Error& e) {
    throw TgbError(std::string("tgb: malformed file: ") + e.what());
  }
  Program p = decodeTop(root);
  verifyProgram(p);
  return p;
}

bool looksLikeTgb(const uint8_t* data, size_t n) {
  if (data == nullptr || n < 1 || (data[0] >> 5) != 5) return false;
  const unsigned ai = data[0] & 31;
  size_t head = 1;
  if (ai >= 24 && ai <= 27)
    head += size_t(1) << (ai - 24);
  else if (ai > 27)
    return false;
  static const uint8_t kPrefix[] = {0x65, 'm', 'a', 'g', 'i', 'c', 0x64, 'T', 'G', 'B', 'C'};
  return n >= head + sizeof kPrefix && std::memcmp(data + head, kPrefix, sizeof kPrefix) == 0;
}

}  // namespace tg
