// .tgb serialisation (CBOR), verifier and disassembler.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "bytecode/bytecode.h"
#include "bytecode/cbor.h"
#include "bytecode/disasm.h"
#include "bytecode/opcodes.h"
#include "bytecode/tgb.h"
#include "bytecode/verifier.h"

namespace {

using namespace tg;
using cbor::Value;

// ------------------------------------------------------------------ helpers

int emit(FunctionProto& f, Op op, std::initializer_list<int32_t> operands = {}) {
  const int pc = static_cast<int>(f.code.size());
  EXPECT_EQ(static_cast<int>(operands.size()), opOperandCount(op)) << opInfo(op).name;
  f.code.push_back(static_cast<int32_t>(op));
  f.code.insert(f.code.end(), operands.begin(), operands.end());
  return pc;
}

Constant intConst(int64_t v) {
  Constant c;
  c.kind = Constant::Kind::Int;
  c.i = v;
  return c;
}
Constant doubleConst(double v) {
  Constant c;
  c.kind = Constant::Kind::Double;
  c.d = v;
  return c;
}
Constant stringConst(std::string s) {
  Constant c;
  c.kind = Constant::Kind::String;
  c.s = std::move(s);
  return c;
}

uint64_t bitsOf(double d) {
  uint64_t b;
  std::memcpy(&b, &d, sizeof b);
  return b;
}
double fromBits(uint64_t b) {
  double d;
  std::memcpy(&d, &b, sizeof d);
  return d;
}

const char* kMainSource =
    "let total: double = 2.5\n"
    "fn area(w: double, h: double) -> double { return w * h }\n"
    "fn main(n: int) {\n"
    "  for i from 0 to n {\n"
    "    print(i)\n"
    "  }\n"
    "  print(\"done\")\n"
    "}\n";

// A small program touching every table and most operand kinds.
Program sampleProgram() {
  Program p;
  p.constants = {intConst(std::numeric_limits<int64_t>::min()), doubleConst(2.5),
                 doubleConst(-0.0), stringConst("done"), intConst(std::numeric_limits<int64_t>::max()),
                 doubleConst(fromBits(0x7ff8000000001234ULL)), stringConst("")};
  p.strings = {"ValueError", "len", "width"};
  p.types = {"double", "array<double,{3}>"};
  p.natives = {"io::print(int)", "math::sqrt(double)"};
  p.specials = {SpecialProto{"Rectangle", {"w", "h"}, {"double", "double"}}};
  p.globals = {GlobalSlot{"total", "double"}, GlobalSlot{"geom::version", "int"}};
  p.files = {SourceFile{"main.tg", kMainSource}, SourceFile{"geom.tg", "fn unused() {}\n"}};

  // F0: <script>
  {
    FunctionProto f;
    f.name = "<script>";
    f.numLocals = 1;
    f.maxStack = 3;
    f.localNames = {""};
    emit(f, Op::PUSH_CONST, {1});
    emit(f, Op::STORE_GLOBAL, {0});
    const int t = emit(f, Op::TRY, {0});
    emit(f, Op::NEW_SPECIAL, {0});
    emit(f, Op::FIELD_GET_DYN, {2});
    emit(f, Op::CHECK_TYPE, {0});
    emit(f, Op::POP);
    emit(f, Op::PUSH_TRUE);
    emit(f, Op::UNARY, {static_cast<int32_t>(UnOp::Not)});
    emit(f, Op::POP);
    emit(f, Op::PUSH_CONST, {1});
    emit(f, Op::PUSH_CONST, {2});
    emit(f, Op::BUILD_ARRAY, {0, 2});
    emit(f, Op::STORE_LOCAL, {0});
    emit(f, Op::END_TRY);
    const int j = emit(f, Op::JUMP, {0});
    const int handler = emit(f, Op::ERROR_MATCH, {0});
    emit(f, Op::POP);
    emit(f, Op::POP);
    const int end = emit(f, Op::RETURN_NONE);
    f.code[t + 1] = handler;
    f.code[j + 1] = end;
    f.locs = {SourceLoc{0, 0, 1, 1}, SourceLoc{4, 0, 1, 5}};
    f.file = 0;
    f.line = 1;
    p.functions.push_back(f);
  }
  // F1: area(w, h)
  {
    FunctionProto f;
    f.name = "area";
    f.numParams = 2;
    f.numLocals = 2;
    f.maxStack = 2;
    f.returnsValue = true;
    f.cached = true;
    f.paramTypes = {"double", "double"};
    f.localNames = {"w", "h"};
    emit(f, Op::LOAD_LOCAL, {0});
    emit(f, Op::LOAD_LOCAL, {1});
    emit(f, Op::BINARY, {static_cast<int32_t>(BinOp::Mul)});
    emit(f, Op::RETURN);
    f.locs = {SourceLoc{0, 0, 2, 44}};
    f.line = 2;
    p.functions.push_back(f);
  }
  // F2: main(n)
  {
    FunctionProto f;
    f.name = "main";
    f.numParams = 1;
    f.numLocals = 4;
    f.maxStack = 4;
    f.paramTypes = {"int"};
    f.localNames = {"n", "i", "", ""};
    emit(f, Op::PUSH_INT, {0});
    emit(f, Op::STORE_LOCAL, {1});
    emit(f, Op::LOAD_LOCAL, {0});
    emit(f, Op::STORE_LOCAL, {2});
    emit(f, Op::PUSH_INT, {1});
    emit(f, Op::STORE_LOCAL, {3});
    const int prep = emit(f, Op::FOR_PREP, {1, 0});
    const int body = emit(f, Op::LOAD_LOCAL, {1});
    emit(f, Op::CALL_NATIVE, {0, 1});
    emit(f, Op::POP);  // the loop body must leave the stack as it found it
    emit(f, Op::FOR_LOOP, {1, body});
    const int after = emit(f, Op::PUSH_CONST, {3});
    emit(f, Op::PRINT, {1});
    emit(f, Op::PUSH_CONST, {1});
    emit(f, Op::PUSH_CONST, {1});
    emit(f, Op::CALL, {1, 2});
    emit(f, Op::POP);
    emit(f, Op::RETURN_NONE);
    f.code[prep + 2] = after;
    f.locs = {SourceLoc{0, 0, 4, 3}, SourceLoc{body, 0, 5, 5}, SourceLoc{after, 0, 7, 3}};
    f.line = 3;
    p.functions.push_back(f);
  }
  p.tests = {TestProto{"area is w*h", 1}};
  p.scriptFunction = 0;
  p.mainFunction = 2;
  p.mainTakesArgs = true;
  return p;
}

void expectSameLoc(const SourceLoc& a, const SourceLoc& b) {
  EXPECT_EQ(a.pc, b.pc);
  EXPECT_EQ(a.file, b.file);
  EXPECT_EQ(a.line, b.line);
  EXPECT_EQ(a.col, b.col);
}

void expectSameProgram(const Program& a, const Program& b) {
  ASSERT_EQ(a.constants.size(), b.constants.size());
  for (size_t i = 0; i < a.constants.size(); ++i) {
    // Constant::operator== treats NaN as unequal to itself: compare doubles by bits.
    if (a.constants[i].kind == Constant::Kind::Double) {
      EXPECT_EQ(b.constants[i].kind, Constant::Kind::Double) << "constant " << i;
      EXPECT_EQ(bitsOf(a.constants[i].d), bitsOf(b.constants[i].d)) << "constant " << i;
    } else {
      EXPECT_TRUE(a.constants[i] == b.constants[i]) << "constant " << i;
    }
  }
  EXPECT_EQ(a.strings, b.strings);
  EXPECT_EQ(a.types, b.types);
  EXPECT_EQ(a.natives, b.natives);
  ASSERT_EQ(a.functions.size(), b.functions.size());
  for (size_t i = 0; i < a.functions.size(); ++i) {
    const FunctionProto &x = a.functions[i], &y = b.functions[i];
    SCOPED_TRACE("function " + x.name);
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.numParams, y.numParams);
    EXPECT_EQ(x.numLocals, y.numLocals);
    EXPECT_EQ(x.maxStack, y.maxStack);
    EXPECT_EQ(x.cached, y.cached);
    EXPECT_EQ(x.returnsValue, y.returnsValue);
    EXPECT_EQ(x.paramTypes, y.paramTypes);
    EXPECT_EQ(x.code, y.code);
    ASSERT_EQ(x.locs.size(), y.locs.size());
    for (size_t k = 0; k < x.locs.size(); ++k) expectSameLoc(x.locs[k], y.locs[k]);
    EXPECT_EQ(x.localNames, y.localNames);
    EXPECT_EQ(x.file, y.file);
    EXPECT_EQ(x.line, y.line);
  }
  ASSERT_EQ(a.specials.size(), b.specials.size());
  for (size_t i = 0; i < a.specials.size(); ++i) {
    EXPECT_EQ(a.specials[i].name, b.specials[i].name);
    EXPECT_EQ(a.specials[i].fields, b.specials[i].fields);
    EXPECT_EQ(a.specials[i].fieldTypes, b.specials[i].fieldTypes);
  }
  ASSERT_EQ(a.globals.size(), b.globals.size());
  for (size_t i = 0; i < a.globals.size(); ++i) {
    EXPECT_EQ(a.globals[i].name, b.globals[i].name);
    EXPECT_EQ(a.globals[i].type, b.globals[i].type);
  }
  ASSERT_EQ(a.tests.size(), b.tests.size());
  for (size_t i = 0; i < a.tests.size(); ++i) {
    EXPECT_EQ(a.tests[i].name, b.tests[i].name);
    EXPECT_EQ(a.tests[i].function, b.tests[i].function);
  }
  ASSERT_EQ(a.files.size(), b.files.size());
  for (size_t i = 0; i < a.files.size(); ++i) {
    EXPECT_EQ(a.files[i].path, b.files[i].path);
    EXPECT_EQ(a.files[i].text, b.files[i].text);
  }
  EXPECT_EQ(a.scriptFunction, b.scriptFunction);
  EXPECT_EQ(a.mainFunction, b.mainFunction);
  EXPECT_EQ(a.mainTakesArgs, b.mainTakesArgs);
}

std::vector<uint8_t> hex(const char* s) {
  std::vector<uint8_t> out;
  for (; s[0] && s[1]; s += 2) out.push_back(static_cast<uint8_t>(std::stoi(std::string(s, 2), nullptr, 16)));
  return out;
}

// Expects decodeProgram to throw a TgbError whose message contains `needle`.
void expectTgbError(const std::vector<uint8_t>& bytes, const std::string& needle) {
  try {
    (void)decodeProgram(bytes);
    ADD_FAILURE() << "expected TgbError containing \"" << needle << "\"";
  } catch (const TgbError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

void expectVerifyError(const Program& p, const std::string& needle) {
  try {
    verifyProgram(p);
    ADD_FAILURE() << "expected VerifyError containing \"" << needle << "\"";
  } catch (const VerifyError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// ------------------------------------------------------------------ opcodes

TEST(Opcodes, TableMatchesXMacro) {
  std::set<std::string> names;
  for (int i = 0; i < static_cast<int>(Op::COUNT_); ++i) {
    const Op op = static_cast<Op>(i);
    const OpInfo& info = opInfo(op);
    ASSERT_NE(info.name, nullptr);
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_EQ(opOperandCount(op), static_cast<int>(std::strlen(info.operands))) << info.name;
    for (const char* k = info.operands; *k; ++k)
      EXPECT_NE(std::string("LGKSFNTPJICOD").find(*k), std::string::npos) << info.name;
  }
  EXPECT_STREQ(opInfo(Op::NOP).name, "NOP");
  EXPECT_STREQ(opInfo(Op::PRINT).name, "PRINT");
  EXPECT_STREQ(opInfo(Op::JUMP_IF_NOT_LT_LL_I).operands, "LLJ");
  EXPECT_EQ(opOperandCount(Op::CALL), 2);
  EXPECT_EQ(opOperandCount(Op::COUNT_), 0);  // out of range: no crash
  EXPECT_STREQ(binOpName(BinOp::Add), "+");
  EXPECT_STREQ(binOpName(BinOp::Pow), "**");
  EXPECT_STREQ(binOpName(BinOp::Or), "||");
}

// ------------------------------------------------------------------ CBOR

TEST(Cbor, IntegersMatchRfcExamples) {
  struct Case {
    Value v;
    const char* hex;
  } cases[] = {
      {Value::uint(0), "00"},
      {Value::uint(23), "17"},
      {Value::uint(24), "1818"},
      {Value::uint(100), "1864"},
      {Value::uint(1000), "1903e8"},
      {Value::uint(1000000), "1a000f4240"},
      {Value::uint(1000000000000ULL), "1b000000e8d4a51000"},
      {Value::uint(std::numeric_limits<uint64_t>::max()), "1bffffffffffffffff"},
      {Value::integer(-1), "20"},
      {Value::integer(-10), "29"},
      {Value::integer(-100), "3863"},
      {Value::integer(-1000), "3903e7"},
      {Value::negative(std::numeric_limits<uint64_t>::max()), "3bffffffffffffffff"},  // -2^64
      {Value::integer(std::numeric_limits<int64_t>::min()), "3b7fffffffffffffff"},
      {Value::float64(1.1), "fb3ff199999999999a"},
      {Value::float64(-0.0), "fb8000000000000000"},
      {Value::boolean(false), "f4"},
      {Value::boolean(true), "f5"},
      {Value::null(), "f6"},
      {Value::text("IETF"), "6449455446"},
      {Value::bytes(std::string("\x01\x02\x03\x04", 4)), "4401020304"},
      {Value::array({Value::uint(1), Value::array({Value::uint(2), Value::uint(3)})}), "8201820203"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.hex);
    EXPECT_EQ(cbor::encode(c.v), hex(c.hex));
    EXPECT_TRUE(cbor::decode(hex(c.hex)) == c.v);
  }
  int64_t x = 0;
  EXPECT_TRUE(cbor::decode(hex("3b7fffffffffffffff")).getInt64(x));
  EXPECT_EQ(x, std::numeric_limits<int64_t>::min());
  EXPECT_FALSE(cbor::decode(hex("3b8000000000000000")).getInt64(x));  // below INT64_MIN
  EXPECT_FALSE(cbor::decode(hex("1b8000000000000000")).getInt64(x));  // above INT64_MAX
}

TEST(Cbor, FloatsAreBitExact) {
  const uint64_t patterns[] = {0x8000000000000000ULL, 0x7ff8000000000000ULL, 0x7ff0000000000001ULL,
                               0xfff8dead0000beefULL, 0x7ff0000000000000ULL, 0x0000000000000001ULL};
  for (uint64_t bits : patterns) {
    const Value back = cbor::decode(cbor::encode(Value::float64(fromBits(bits))));
    ASSERT_EQ(back.type, Value::Type::Float);
    EXPECT_EQ(bitsOf(back.f), bits);
  }
  // The decoder also accepts half and single precision.
  EXPECT_EQ(cbor::decode(hex("f93c00")).f, 1.0);
  EXPECT_EQ(cbor::decode(hex("f97bff")).f, 65504.0);
  EXPECT_TRUE(std::signbit(cbor::decode(hex("f98000")).f));
  EXPECT_TRUE(std::isinf(cbor::decode(hex("f9fc00")).f));
  EXPECT_TRUE(std::isnan(cbor::decode(hex("f97e00")).f));
  EXPECT_EQ(cbor::decode(hex("f90001")).f, 5.960464477539063e-8);
  EXPECT_EQ(cbor::decode(hex("fa47c35000")).f, 100000.0);
}

TEST(Cbor, NestedAndMaps) {
  Value m = Value::map();
  m.set("a", Value::integer(-5));
  m.set("b", Value::array({Value::text("x"), Value::float64(0.5), Value::null()}));
  const auto bytes = cbor::encode(m);
  EXPECT_EQ(bytes, hex("a26161246162836178fb3fe0000000000000f6"));
  const Value back = cbor::decode(bytes);
  EXPECT_TRUE(back == m);
  ASSERT_NE(back.find("b"), nullptr);
  EXPECT_EQ(back.find("b")->items.size(), 3u);
  EXPECT_EQ(back.find("zz"), nullptr);

  // Depth: 64 nested arrays decode, 65 do not.
  for (int depth : {1, 63, 64, 65}) {
    std::vector<uint8_t> b(static_cast<size_t>(depth), 0x81);
    b.back() = 0x80;
    if (depth <= cbor::kMaxDepth) {  // NOLINT
      Value v = cbor::decode(b);
      int d = 1;
      for (const Value* p = &v; !p->items.empty(); p = &p->items[0]) ++d;
      EXPECT_EQ(d, depth);
    } else {
      EXPECT_THROW(cbor::decode(b), cbor::Error);
    }
  }
  // Deep nesting far beyond the limit fails cleanly (no stack overflow).
  std::vector<uint8_t> deep(100000, 0x81);
  EXPECT_THROW(cbor::decode(deep), cbor::Error);
}

TEST(Cbor, RejectsMalformed) {
  const char* bad[] = {
      "",                      // empty
      "18",                    // truncated head
      "1b00000000",            // truncated 8-byte argument
      "43aabb",                // byte string longer than input
      "5bffffffffffffffff00",  // absurd byte string length
      "9bffffffffffffffff",    // absurd array length
      "9a7fffffff00",          // array count larger than the input
      "bb0fffffffffffffff",    // absurd map length
      "a16161",                // map missing its value
      "5f4100ff",              // indefinite byte string
      "9f01ff",                // indefinite array
      "ff",                    // lone break
      "c074323031332d30332d3231",  // tag
      "f7",                    // undefined
      "f820",                  // simple value 32
      "1c",                    // reserved additional info
      "fb3ff19999",            // truncated float64
      "0000",                  // trailing bytes
  };
  for (const char* h : bad) {
    SCOPED_TRACE(h);
    const auto bytes = hex(h);
    try {
      (void)cbor::decode(bytes);
      ADD_FAILURE() << "decoded malformed CBOR";
    } catch (const cbor::Error& e) {
      EXPECT_NE(std::string(e.what()).find("CBOR: at byte"), std::string::npos) << e.what();
    }
  }
  try {
    (void)cbor::decode(hex("43aabb"));
  } catch (const cbor::Error& e) {
    EXPECT_STREQ(e.what(), "CBOR: at byte 0: byte string length 3 exceeds the remaining 2 byte(s)");
  }
}

// ------------------------------------------------------------------ .tgb round trip

TEST(Tgb, RoundTripPreservesEveryField) {
  const Program p = sampleProgram();
  ASSERT_NO_THROW(verifyProgram(p));
  const std::vector<uint8_t> bytes = encodeProgram(p);
  EXPECT_TRUE(looksLikeTgb(bytes.data(), bytes.size()));
  const Program q = decodeProgram(bytes);
  expectSameProgram(p, q);
  EXPECT_EQ(bitsOf(q.constants[5].d), 0x7ff8000000001234ULL);  // NaN payload kept
  EXPECT_TRUE(std::signbit(q.constants[2].d));
  EXPECT_EQ(encodeProgram(q), bytes);  // deterministic
}

TEST(Tgb, RoundTripOfMinimalProgram) {
  Program p;
  FunctionProto f;
  f.name = "<script>";
  emit(f, Op::RETURN_NONE);
  p.functions.push_back(f);
  p.scriptFunction = 0;
  const Program q = decodeProgram(encodeProgram(p));
  expectSameProgram(p, q);
}

TEST(Tgb, FileStartsWithMagicAndVersion) {
  const auto bytes = encodeProgram(sampleProgram());
  const Value root = cbor::decode(bytes);
  ASSERT_EQ(root.type, Value::Type::Map);
  ASSERT_FALSE(root.entries.empty());
  EXPECT_EQ(root.entries[0].first.str, "magic");
  EXPECT_EQ(root.entries[0].second.str, "TGBC");
  ASSERT_NE(root.find("version"), nullptr);
  EXPECT_EQ(root.find("version")->u, static_cast<uint64_t>(kTgbFormatVersion));
  const Value* code = root.find("functions")->items[1].find("code");
  ASSERT_NE(code, nullptr);
  EXPECT_EQ(code->type, Value::Type::Bytes);
  // area: LOAD_LOCAL 0 as little-endian int32 words.
  ASSERT_GE(code->str.size(), 8u);
  EXPECT_EQ(static_cast<uint8_t>(code->str[0]), static_cast<uint8_t>(Op::LOAD_LOCAL));
  EXPECT_EQ(code->str.substr(1, 7), std::string(7, '\0'));
}

TEST(Tgb, RejectsEveryTruncation) {
  const std::vector<uint8_t> bytes = encodeProgram(sampleProgram());
  for (size_t len = 0; len < bytes.size(); ++len) {
    // An exact-size heap copy, so a sanitizer catches any over-read.
    std::vector<uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<long>(len));
    EXPECT_THROW((void)decodeProgram(prefix.data(), prefix.size()), TgbError) << "length " << len;
  }
  EXPECT_THROW((void)decodeProgram(nullptr, 0), TgbError);
}

TEST(Tgb, GarbledInputNeverCrashes) {
  const std::vector<uint8_t> bytes = encodeProgram(sampleProgram());
  size_t rejected = 0, total = 0;
  for (size_t i = 0; i < bytes.size(); ++i) {
    for (uint8_t mask : {0x01, 0x20, 0x80, 0xff}) {
      std::vector<uint8_t> g = bytes;
      g[i] ^= mask;
      ++total;
      try {
        const Program q = decodeProgram(g);
        (void)disassemble(q, true);  // a decoded program is verified: must render
      } catch (const TgbError&) {
        ++rejected;
      }
    }
    // Garbage appended / inserted.
    std::vector<uint8_t> ins = bytes;
    ins.insert(ins.begin() + static_cast<long>(i), 0x1b);
    ++total;
    try {
      (void)decodeProgram(ins);
    } catch (const TgbError&) {
      ++rejected;
    }
  }
  EXPECT_GT(rejected, total / 2);
}

TEST(Tgb, ClearMessages) {
  expectTgbError(hex("00"), "not a .tgb file");
  expectTgbError(hex("a0"), "missing magic");
  expectTgbError({'T', 'G', 'B', 'C'}, "malformed file");

  Value root = cbor::decode(encodeProgram(sampleProgram()));
  auto withEdit = [&](auto edit) {
    Value r = root;
    edit(r);
    return cbor::encode(r);
  };
  auto entry = [](Value& r, const char* key) -> Value& {
    for (auto& [k, v] : r.entries)
      if (k.str == key) return v;
    throw std::runtime_error(key);
  };
  expectTgbError(withEdit([&](Value& r) { entry(r, "version") = Value::uint(99); }),
                 "unsupported format version 99");
  expectTgbError(withEdit([&](Value& r) { r.entries.pop_back(); }), "missing key \"mainTakesArgs\"");
  expectTgbError(withEdit([&](Value& r) { r.set("strings", Value::array()); }),
                 "duplicate key \"strings\"");
  expectTgbError(withEdit([&](Value& r) {
                   entry(entry(r, "functions").items[1], "code") = Value::bytes(std::string(5, '\0'));
                 }),
                 "tgb: functions[1].code: byte string length 5 is not a multiple of 4");
  expectTgbError(withEdit([&](Value& r) { entry(r, "scriptFunction") = Value::uint(1ULL << 40); }),
                 "scriptFunction: integer 1099511627776 out of the 32-bit range");
  expectTgbError(withEdit([&](Value& r) { entry(r, "constants").items[0].items[0] = Value::uint(7); }),
                 "constants[0].kind: unknown constant kind 7");
  expectTgbError(withEdit([&](Value& r) { entry(r, "constants").items[1].items[1] = Value::uint(3); }),
                 "constants[1].value: expected a float");
  expectTgbError(withEdit([&](Value& r) { entry(r, "globals").items[0].items.pop_back(); }),
                 "globals[0]: expected an array of 2 elements");
  // Decoding runs the verifier.
  expectTgbError(withEdit([&](Value& r) { entry(r, "mainFunction") = Value::uint(9); }),
                 "program: mainFunction 9 out of range");
  // Unknown keys are ignored (forward compatibility within a version).
  EXPECT_NO_THROW((void)decodeProgram(withEdit([&](Value& r) { r.set("future", Value::null()); })));
}

TEST(Tgb, Sniff) {
  const auto bytes = encodeProgram(sampleProgram());
  EXPECT_TRUE(looksLikeTgb(bytes.data(), bytes.size()));
  EXPECT_FALSE(looksLikeTgb(bytes.data(), 5));
  const std::string src = "fn main() {}";
  EXPECT_FALSE(looksLikeTgb(reinterpret_cast<const uint8_t*>(src.data()), src.size()));
  EXPECT_FALSE(looksLikeTgb(nullptr, 0));
}

// ------------------------------------------------------------------ verifier

TEST(Verifier, RejectsBadJumpTarget) {
  Program p = sampleProgram();
  FunctionProto& f = p.functions[2];
  // FOR_PREP is at pc 12; its target operand is code[14]. pc 16 is LOAD_LOCAL's operand.
  ASSERT_EQ(f.code[12], static_cast<int32_t>(Op::FOR_PREP));
  f.code[14] = 16;
  expectVerifyError(p, "function main pc 12: FOR_PREP: jump target 16 is not an instruction start");
  f.code[14] = static_cast<int32_t>(f.code.size());  // a valid target, but control must not run off the end
  expectVerifyError(p, "function main pc 12: control falls off the end of the code");
  f.code[14] = static_cast<int32_t>(f.code.size()) + 1;
  expectVerifyError(p, "function main pc 12: FOR_PREP: jump target");
  f.code[14] = -1;
  expectVerifyError(p, "jump target -1");
}

TEST(Verifier, RejectsOutOfRangeLocal) {
  Program p = sampleProgram();
  p.functions[1].code[1] = 2;  // area: LOAD_LOCAL 2 with 2 locals
  try {
    verifyProgram(p);
    FAIL();
  } catch (const VerifyError& e) {
    EXPECT_STREQ(e.what(), "function area pc 0: LOAD_LOCAL: local L2 out of range (function has 2 local(s))");
    EXPECT_EQ(e.function, 1);
    EXPECT_EQ(e.pc, 0);
  }
  p = sampleProgram();
  p.functions[1].code[1] = -1;
  expectVerifyError(p, "local L-1 out of range");
}

TEST(Verifier, RejectsOperandOverrun) {
  Program p = sampleProgram();
  FunctionProto& f = p.functions[1];
  f.code.pop_back();                                   // drop RETURN
  f.code.push_back(static_cast<int32_t>(Op::CALL));    // CALL needs F and C
  f.code.push_back(0);
  expectVerifyError(p, "function area pc 6: CALL needs 2 operand(s) but only 1 word(s) remain");
}

TEST(Verifier, RejectsOtherProblems) {
  auto mutate = [](auto edit, const std::string& needle) {
    Program p = sampleProgram();
    edit(p);
    expectVerifyError(p, needle);
  };
  mutate([](Program& p) { p.functions[1].code[0] = static_cast<int32_t>(Op::COUNT_); },
         "function area pc 0: invalid opcode");
  mutate([](Program& p) { p.functions[1].code[0] = -3; }, "invalid opcode -3");
  mutate([](Program& p) { p.functions[2].numLocals = 3; p.functions[2].code[11] = 2; },  // FOR_PREP L1 needs L1..L3
         "function main pc 12: FOR_PREP uses locals L1..L3 but the function has 3 local(s)");
  mutate([](Program& p) { p.functions[0].code[1] = 7; }, "function <script> pc 0: PUSH_CONST: constant operand K7 out of range");
  mutate([](Program& p) { p.functions[0].code[3] = 2; }, "STORE_GLOBAL: global operand G2");
  mutate([](Program& p) { p.functions[2].code[18] = 99; }, "CALL_NATIVE: native operand N99");
  mutate([](Program& p) { p.functions[2].code[19] = -1; }, "CALL_NATIVE: count -1 out of range");
  mutate([](Program& p) { p.functions[2].code[19] = 65536; }, "count 65536 out of range 0..65535");
  mutate([](Program& p) { p.functions[1].code[5] = 14; }, "BINARY: invalid binary operator code 14");
  mutate([](Program& p) { p.functions[0].code[15] = 2; }, "UNARY: invalid unary operator code 2");
  mutate([](Program& p) { p.functions[0].code[22] = 3; }, "BUILD_ARRAY: invalid dtype 3");
  mutate([](Program& p) { p.functions[0].code[7] = 1; }, "NEW_SPECIAL: special operand P1");
  mutate([](Program& p) { p.functions[0].code[9] = 3; }, "FIELD_GET_DYN: string operand S3");
  mutate([](Program& p) { p.functions[0].code[11] = 2; }, "CHECK_TYPE: type operand T2");
  mutate([](Program& p) { p.functions[1].numParams = 3; }, "function area: numParams 3 > numLocals 2");
  mutate([](Program& p) { p.functions[1].numLocals = 1 << 30; }, "exceeds the limit");
  mutate([](Program& p) { p.functions[1].maxStack = -1; }, "maxStack -1 out of range");
  mutate([](Program& p) { std::swap(p.functions[2].locs[0], p.functions[2].locs[1]); },
         "function main: locs[1]: pc 0 not sorted");
  mutate([](Program& p) { p.functions[2].locs[2].file = 2; }, "locs[2]: file index 2 out of range");
  mutate([](Program& p) { p.functions[2].locs[2].pc = 1000; }, "locs[2]: pc 1000 outside the code");
  mutate([](Program& p) { p.functions[2].file = 5; }, "function main: file index 5 out of range");
  mutate([](Program& p) { p.scriptFunction = -1; }, "program: scriptFunction -1 out of range");
  mutate([](Program& p) { p.mainFunction = 3; }, "program: mainFunction 3 out of range");
  mutate([](Program& p) { p.tests[0].function = 3; }, "program: test \"area is w*h\" function 3 out of range");
  mutate([](Program& p) { p.specials[0].fieldTypes.pop_back(); }, "special P0 (Rectangle) has 2 field(s) but 1 field type(s)");
  mutate([](Program& p) { p.constants[0].kind = static_cast<Constant::Kind>(9); }, "constant K0 has invalid kind 9");
}

TEST(Verifier, CodeLayoutOfSampleIsAsExpected) {
  // Guards the hard-coded pcs used above.
  const Program p = sampleProgram();
  EXPECT_EQ(p.functions[0].code[6], static_cast<int32_t>(Op::NEW_SPECIAL));
  EXPECT_EQ(p.functions[0].code[8], static_cast<int32_t>(Op::FIELD_GET_DYN));
  EXPECT_EQ(p.functions[0].code[10], static_cast<int32_t>(Op::CHECK_TYPE));
  EXPECT_EQ(p.functions[0].code[14], static_cast<int32_t>(Op::UNARY));
  EXPECT_EQ(p.functions[0].code[21], static_cast<int32_t>(Op::BUILD_ARRAY));
  EXPECT_EQ(p.functions[1].code[4], static_cast<int32_t>(Op::BINARY));
  EXPECT_EQ(p.functions[1].code.size(), 7u);
  EXPECT_EQ(p.functions[2].code[10], static_cast<int32_t>(Op::STORE_LOCAL));
  EXPECT_EQ(p.functions[2].code[12], static_cast<int32_t>(Op::FOR_PREP));
  EXPECT_EQ(p.functions[2].code[17], static_cast<int32_t>(Op::CALL_NATIVE));
}

// ------------------------------------------------------------------ disassembler

// Runs of spaces compare as one: the opcode column's width follows the longest opcode name.
std::string squeezeSpaces(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == ' ' && !out.empty() && out.back() == ' ') continue;
    out += c;
  }
  return out;
}

bool contains(const std::string& haystack, const std::string& needle) {
  return squeezeSpaces(haystack).find(squeezeSpaces(needle)) != std::string::npos;
}

TEST(Disasm, ListsTablesAndInstructions) {
  const Program p = sampleProgram();
  const std::string text = disassemble(p, false);
  SCOPED_TRACE(text);
  EXPECT_TRUE(contains(text, "; constants\n"));
  EXPECT_TRUE(contains(text, "  K0 = -9223372036854775808  ; int\n"));
  EXPECT_TRUE(contains(text, "  K1 = 2.5  ; double\n"));
  EXPECT_TRUE(contains(text, "  K2 = -0.0  ; double\n"));
  EXPECT_TRUE(contains(text, "  K3 = \"done\"  ; string\n"));
  EXPECT_TRUE(contains(text, "; globals\n  G0 = total: double\n  G1 = geom::version: int\n"));
  EXPECT_TRUE(contains(text, "func main params=1 locals=4 stack=4\n"));
  EXPECT_TRUE(contains(text, "func area params=2 locals=2 stack=2\n"));
  EXPECT_TRUE(contains(text, "func <script> params=0 locals=1 stack=3\n"));
  EXPECT_TRUE(contains(text, "  0000  PUSH_CONST          K1 (2.5)\n"));
  EXPECT_TRUE(contains(text, "  0002  STORE_GLOBAL        G0 (total)\n"));
  EXPECT_TRUE(contains(text, "  0012  FOR_PREP            L1 (i), -> 0024\n"));
  EXPECT_TRUE(contains(text, "  0017  CALL_NATIVE         N0 (io::print(int)), #1\n"));
  EXPECT_TRUE(contains(text, "  0021  FOR_LOOP            L1 (i), -> 0015\n"));
  EXPECT_TRUE(contains(text, "  0024  PUSH_CONST          K3 (\"done\")\n"));
  EXPECT_TRUE(contains(text, "  0032  CALL                F1 (area), #2\n"));
  EXPECT_TRUE(contains(text, "  0004  BINARY              * (2)\n"));
  EXPECT_TRUE(contains(text, "  0006  RETURN\n"));
  EXPECT_TRUE(contains(text, "FIELD_GET_DYN       S2 \"width\"\n"));
  EXPECT_TRUE(contains(text, "BUILD_ARRAY         D0 (double), #2\n"));
  EXPECT_TRUE(contains(text, "NEW_SPECIAL         P0 (Rectangle)\n"));
  EXPECT_TRUE(contains(text, "CHECK_TYPE          T0 (double)\n"));
  EXPECT_TRUE(contains(text, "UNARY               ! (1)\n"));
  EXPECT_FALSE(contains(text, " | "));  // no source without withSource
}

TEST(Disasm, InterleavesSource) {
  const std::string text = disassemble(sampleProgram(), true);
  SCOPED_TRACE(text);
  EXPECT_TRUE(contains(text, "func main params=1 locals=4 stack=4\n  ; F2 at main.tg:3, params (int)\n"
                             "   4 |   for i from 0 to n {\n"
                             "  0000  PUSH_INT            0\n"));
  EXPECT_TRUE(contains(text, "   5 |     print(i)\n  0015  LOAD_LOCAL          L1 (i)\n"));
  EXPECT_TRUE(contains(text, "   7 |   print(\"done\")\n  0024  PUSH_CONST"));
  // Same line (locs at pc 0 and 4 of <script> are both line 1): printed once.
  const std::string line1 = "   1 | let total: double = 2.5\n";
  const size_t first = text.find(line1);
  ASSERT_NE(first, std::string::npos);
  EXPECT_EQ(text.find(line1, first + 1), std::string::npos);
}

TEST(Disasm, SurvivesUnverifiedPrograms) {
  Program p = sampleProgram();
  p.functions[1].code = {9999, static_cast<int32_t>(Op::LOAD_LOCAL), 77, static_cast<int32_t>(Op::CALL), 5};
  p.functions[2].locs.push_back(SourceLoc{3, 7, 999, 0});
  p.scriptFunction = 42;
  const std::string text = disassemble(p, true);
  EXPECT_TRUE(contains(text, "<invalid opcode 9999>"));
  EXPECT_TRUE(contains(text, "L77 (?)"));
  EXPECT_TRUE(contains(text, "<truncated"));
  EXPECT_TRUE(contains(text, "; script F42 (?)"));
}

}  // namespace
