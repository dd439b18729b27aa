// Unit tests: core standard-library natives (globals, math, testing, utils/*, methods on
// scalars, strings, collections, tables and errors), called directly through a registry.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "object/errors.h"
#include "object/format.h"
#include "runtime/registry.h"
#include "stdlib/stdlib.h"
#include "test_context.h"
#include "object/objects.h"

using namespace tg;

namespace {

using testsupport::TestContext;

const Registry& coreRegistry() {
  static const Registry r = [] {
    Registry reg;
    registerMathModule(reg);
    registerMathConstants(reg);
    registerTestingModule(reg);
    registerTimeModule(reg);
    registerOsModule(reg);
    registerScalarMethods(reg);
    registerStringMethods(reg);
    registerCollectionMethods(reg);
    registerTableMethods(reg);
    registerErrorMethods(reg);
    return reg;
  }();
  return r;
}

class StdlibCore : public ::testing::Test {
 protected:
  TestContext ctx;

  Value call(const std::string& key, std::vector<Value> args) {
    return testsupport::callKey(coreRegistry(), ctx, key, std::move(args));
  }
  std::string errorOf(const std::string& key, std::vector<Value> args) {
    return testsupport::errorOfKey(coreRegistry(), ctx, key, std::move(args));
  }
};

Value I(int64_t i) { return Value::integer(i); }
Value D(double d) { return Value::number(d); }
Value B(bool b) { return Value::boolean(b); }
Value S(const char* s) { return makeString(s); }
Value C(std::vector<Value> items) { return makeCollection(std::move(items)).value(); }
Value vec3(double x, double y, double z) {
  auto a = makeArray(DType::Double, {3});
  a->d = {x, y, z};
  return a.value();
}

}  // namespace

TEST(StdlibRegistry, EveryEntryIsWellFormedAndUnique) {
  const Registry& r = coreRegistry();
  std::map<std::string, int> seen;
  for (const auto& f : r.functions()) {
    EXPECT_NE(f.fn, nullptr) << Registry::keyOf(f);
    EXPECT_FALSE(f.doc.empty()) << Registry::keyOf(f);
    EXPECT_EQ(f.signature.front(), '(') << Registry::keyOf(f);
    EXPECT_NE(f.signature.find(") -> "), std::string::npos) << Registry::keyOf(f);
    EXPECT_EQ(++seen[Registry::keyOf(f)], 1) << "duplicate " << Registry::keyOf(f);
  }
  for (const char* m : {"math", "math/constants", "testing", "utils/time", "utils/os"}) {
    EXPECT_TRUE(r.hasModule(m)) << m;
  }
  for (const auto& c : r.constants()) EXPECT_FALSE(c.doc.empty()) << c.name;
}

TEST_F(StdlibCore, Globals) {
  EXPECT_EQ(call("max(int, int) -> int", {I(0), I(-3)}).asInt(), 0);
  EXPECT_EQ(call("min(int, int) -> int", {I(0), I(-3)}).asInt(), -3);
  EXPECT_EQ(call("max(double, double) -> double", {D(1.5), D(2.5)}).asDouble(), 2.5);
  EXPECT_EQ(call("abs(int) -> int", {I(-4)}).asInt(), 4);
  EXPECT_EQ(call("abs(double) -> double", {D(-4.5)}).asDouble(), 4.5);
}

TEST_F(StdlibCore, MathScalars) {
  EXPECT_DOUBLE_EQ(call("math::sqrt(double) -> double", {D(2.0)}).asDouble(), std::sqrt(2.0));
  EXPECT_DOUBLE_EQ(call("math::sqrt(double) -> double", {I(9)}).asDouble(), 3.0);  // promoted
  EXPECT_TRUE(std::isnan(call("math::sqrt(double) -> double", {D(-1.0)}).asDouble()));
  EXPECT_DOUBLE_EQ(call("math::atan2(double, double) -> double", {D(1.0), D(0.0)}).asDouble(), M_PI / 2);
  EXPECT_EQ(call("math::round(double) -> double", {D(-2.5)}).asDouble(), -3.0);
  EXPECT_EQ(call("math::floor(double) -> double", {D(-2.5)}).asDouble(), -3.0);
  EXPECT_EQ(call("math::pow(double, double) -> double", {D(2.0), D(10.0)}).asDouble(), 1024.0);
  EXPECT_EQ(call("math::hypot(double, double) -> double", {D(3.0), D(4.0)}).asDouble(), 5.0);
  EXPECT_TRUE(call("math::isnan(double) -> bool", {D(NAN)}).asBool());
  EXPECT_TRUE(call("math::isinf(double) -> bool", {D(-INFINITY)}).asBool());
  EXPECT_EQ(call("math::abs(int) -> int", {I(-7)}).asInt(), 7);
  EXPECT_EQ(call("math::max(double, double) -> double", {D(1.0), D(3.0)}).asDouble(), 3.0);
  EXPECT_EQ(call("math::clamp(int, int, int) -> int", {I(12), I(0), I(10)}).asInt(), 10);
  EXPECT_EQ(call("math::clamp(double, double, double) -> double", {D(-1), D(0), D(1)}).asDouble(), 0.0);
  EXPECT_EQ(errorOf("math::clamp(int, int, int) -> int", {I(1), I(3), I(2)}),
            "tgValueError: math::clamp: lo 3 > hi 2");
  EXPECT_EQ(errorOf("math::sin(double) -> double", {S("x")}),
            "tgTypeError: math::sin: argument 1 must be double, got string");
}

TEST_F(StdlibCore, CrossProducts) {
  Value a = vec3(1, 0, 0), b = vec3(0, 1, 0);
  Value c = call("math::cross(array, array) -> array<double,{3}>", {a, b});
  EXPECT_EQ(c.as<ArrayObject>()->d, (std::vector<double>{0, 0, 1}));
  // out aliases a
  call("math::crossInPlace(array, array, array) -> none", {a, a, b});
  EXPECT_EQ(a.as<ArrayObject>()->d, (std::vector<double>{0, 0, 1}));
  auto ints = makeArray(DType::Int, {3});
  ints->i = {0, 0, 2};
  Value out = vec3(9, 9, 9);
  call("math::crossInPlace(array, array, array) -> none", {out, ints.value(), vec3(1, 0, 0)});
  EXPECT_EQ(out.as<ArrayObject>()->d, (std::vector<double>{0, 2, 0}));
  auto two = makeArray(DType::Double, {2});
  EXPECT_EQ(errorOf("math::crossInPlace(array, array, array) -> none", {out, two.value(), b}),
            "tgValueError: math::crossInPlace: a must have 3 elements, got 2");
}

TEST_F(StdlibCore, Constants) {
  std::map<std::string, double> v;
  for (const auto& c : coreRegistry().constants()) {
    EXPECT_EQ(c.module, "math/constants");
    EXPECT_EQ(c.type, "double");
    v[c.name] = c.value.asDouble();
  }
  EXPECT_DOUBLE_EQ(v["PI"], M_PI);
  EXPECT_DOUBLE_EQ(v["TWO_PI"], 2 * M_PI);
  EXPECT_DOUBLE_EQ(v["HALF_PI"], M_PI / 2);
  EXPECT_DOUBLE_EQ(v["E"], M_E);
  EXPECT_DOUBLE_EQ(v["SQRT2"], M_SQRT2);
  EXPECT_TRUE(std::isinf(v["INF"]));
  EXPECT_TRUE(std::isnan(v["NAN"]));
  EXPECT_GT(v["EPS"], 0.0);
  EXPECT_EQ(1.0 + v["EPS"] / 2, 1.0);
}

TEST_F(StdlibCore, TestingAssertions) {
  EXPECT_EQ(errorOf("testing::assertTrue(bool) -> none", {B(true)}), "no error");
  EXPECT_EQ(errorOf("testing::assertTrue(bool) -> none", {B(false)}), "tgAssertionError: assertTrue failed");
  EXPECT_EQ(errorOf("testing::assertTrue(bool, string) -> none", {B(false), S("why")}),
            "tgAssertionError: assertTrue failed: why");
  EXPECT_EQ(errorOf("testing::assertFalse(bool) -> none", {B(true)}), "tgAssertionError: assertFalse failed");

  const std::string eq = "testing::assertEqual(any, any) -> none";
  const std::string eqTol = "testing::assertEqual(any, any, double) -> none";
  EXPECT_EQ(errorOf(eq, {I(4), I(3)}), "tgAssertionError: assertEqual failed: 4 != 3");
  EXPECT_EQ(errorOf(eq, {I(3), D(3.0)}), "no error");
  EXPECT_EQ(errorOf(eq, {S("a"), S("b")}), "tgAssertionError: assertEqual failed: \"a\" != \"b\"");
  EXPECT_EQ(errorOf(eq, {B(false), B(false)}), "no error");
  EXPECT_EQ(errorOf(eq, {B(true), I(1)}), "tgAssertionError: assertEqual failed: true != 1");
  EXPECT_EQ(errorOf(eqTol, {D(4.05), D(4.0), D(0.1)}), "no error");
  EXPECT_EQ(errorOf(eqTol, {D(4.5), D(4.0), D(0.1)}),
            "tgAssertionError: assertEqual failed: 4.5 != 4 (|a - b| = 0.5 > tol 0.1)");
  EXPECT_EQ(errorOf(eqTol, {I(4), I(5), D(2.0)}), "tgAssertionError: assertEqual failed: 4 != 5");
  EXPECT_NE(errorOf(eqTol, {D(NAN), D(NAN), D(1.0)}), "no error");

  Value x = vec3(1, 2, 3), y = vec3(1, 2, 3.01);
  EXPECT_EQ(errorOf(eqTol, {x, y, D(0.1)}), "no error");
  EXPECT_EQ(errorOf(eq, {x, y}), "tgAssertionError: assertEqual failed: element [2]: 3 != 3.01");
  auto m = makeArray(DType::Double, {3, 1});
  EXPECT_EQ(errorOf(eq, {x, m.value()}), "tgAssertionError: assertEqual failed: array shape [3] != [3,1]");
  EXPECT_EQ(errorOf(eq, {C({I(1), S("a")}), C({I(1), S("a")})}), "no error");
  EXPECT_EQ(errorOf(eq, {C({I(1), S("a")}), C({I(1)})}),
            "tgAssertionError: assertEqual failed: collection size 2 != 1");

  EXPECT_EQ(errorOf("testing::assertNear(double, double, double) -> none", {D(1.0), D(1.05), D(0.1)}), "no error");
  EXPECT_EQ(errorOf("testing::assertNear(double, double, double) -> none", {D(1.0), D(1.5), D(0.1)}),
            "tgAssertionError: assertNear failed: 1 != 1.5 (|a - b| = 0.5 > tol 0.1)");
}

TEST_F(StdlibCore, AssertThrows) {
  ctx.functions["boom"] = [](const Value*, int) -> Value { throwError(errc::Bounds, "bad index"); };
  ctx.functions["fine"] = [](const Value*, int) { return Value(); };
  ctx.functions["stop"] = [](const Value*, int) -> Value { throwError(errc::Interrupt, "stopped"); };
  const std::string key = "testing::assertThrows(string, string) -> none";
  EXPECT_EQ(errorOf(key, {S("tgBoundsError"), S("boom")}), "no error");
  EXPECT_EQ(errorOf(key, {S("tgTypeError"), S("boom")}),
            "tgAssertionError: assertThrows failed: boom() threw tgBoundsError (bad index), expected tgTypeError");
  EXPECT_EQ(errorOf(key, {S("tgBoundsError"), S("fine")}),
            "tgAssertionError: assertThrows failed: fine() did not throw tgBoundsError");
  EXPECT_EQ(errorOf(key, {S("tgBoundsError"), S("stop")}), "tgInterrupt: stopped");
}

TEST_F(StdlibCore, Time) {
  const int64_t a = call("utils/time::nowUs() -> int", {}).asInt();
  const int64_t ms = call("utils/time::nowMs() -> int", {}).asInt();
  const int64_t b = call("utils/time::nowUs() -> int", {}).asInt();
  EXPECT_LE(a, b);
  EXPECT_NEAR(static_cast<double>(ms), static_cast<double>(b) / 1000.0, 1000.0);
}

TEST_F(StdlibCore, Os) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("tg_os_test_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  std::ofstream(dir / "b.txt") << "x";
  std::ofstream(dir / "a.stl") << "y";

  EXPECT_EQ(stringOf(call("utils/os::join(string, string) -> string", {S("a"), S("b.stl")})), "a/b.stl");
  EXPECT_EQ(stringOf(call("utils/os::join(string, string) -> string", {S(""), S("b.stl")})), "b.stl");
  const std::string d = dir.string();
  Value list = call("utils/os::listDir(string) -> collection", {makeString(d)});
  EXPECT_EQ(formatValue(list), "[\"a.stl\", \"b.txt\", \"sub\"]");
  EXPECT_TRUE(call("utils/os::isDir(string) -> bool", {makeString(d + "/sub")}).asBool());
  EXPECT_TRUE(call("utils/os::isFile(string) -> bool", {makeString(d + "/a.stl")}).asBool());
  EXPECT_FALSE(call("utils/os::isFile(string) -> bool", {makeString(d + "/sub")}).asBool());
  EXPECT_TRUE(call("utils/os::exists(string) -> bool", {makeString(d + "/b.txt")}).asBool());
  EXPECT_FALSE(call("utils/os::exists(string) -> bool", {makeString(d + "/nope")}).asBool());
  EXPECT_EQ(errorOf("utils/os::listDir(string) -> collection", {makeString(d + "/nope")}).rfind("tgIOError: ", 0), 0u);
  EXPECT_EQ(stringOf(call("utils/os::basename(string) -> string", {S("x/y/m.stl")})), "m.stl");
  EXPECT_EQ(stringOf(call("utils/os::dirname(string) -> string", {S("x/y/m.stl")})), "x/y");

  EXPECT_EQ(stringOf(call("utils/os::scriptDir() -> string", {})), "");
  ctx.script = d + "/prog.tg";
  EXPECT_EQ(stringOf(call("utils/os::scriptDir() -> string", {})), d);
  EXPECT_EQ(stringOf(call("utils/os::cwd() -> string", {})), fs::current_path().string());
  fs::remove_all(dir);
}

TEST_F(StdlibCore, ScalarMethods) {
  EXPECT_EQ(stringOf(call("int.toString() -> string", {I(-12)})), "-12");
  EXPECT_EQ(call("int.toDouble() -> double", {I(3)}).asDouble(), 3.0);
  EXPECT_EQ(call("int.abs() -> int", {I(-3)}).asInt(), 3);
  EXPECT_EQ(call("double.floor() -> double", {D(2.7)}).asDouble(), 2.0);
  EXPECT_EQ(call("double.ceil() -> double", {D(2.1)}).asDouble(), 3.0);
  EXPECT_EQ(call("double.round() -> double", {D(2.5)}).asDouble(), 3.0);
  EXPECT_EQ(call("double.toInt() -> int", {D(-2.9)}).asInt(), -2);
  EXPECT_EQ(call("double.toInt() -> int", {D(7.99)}).asInt(), 7);
  EXPECT_EQ(errorOf("double.toInt() -> int", {D(NAN)}), "tgValueError: cannot convert nan to int");
  EXPECT_EQ(errorOf("double.toInt() -> int", {D(INFINITY)}), "tgValueError: cannot convert inf to int");
  EXPECT_EQ(errorOf("double.toInt() -> int", {D(1e300)}), "tgValueError: cannot convert 1e+300 to int");
  EXPECT_EQ(stringOf(call("double.toString() -> string", {D(2.0)})), "2");
  EXPECT_EQ(stringOf(call("double.toString() -> string", {D(0.25)})), "0.25");
  EXPECT_EQ(call("double.abs() -> double", {D(-0.5)}).asDouble(), 0.5);
  EXPECT_TRUE(call("double.isNan() -> bool", {D(NAN)}).asBool());
  EXPECT_EQ(stringOf(call("double.format(int) -> string", {D(3.14159), I(3)})), "3.142");
  EXPECT_EQ(stringOf(call("double.format(int) -> string", {D(2.0), I(0)})), "2");
  EXPECT_EQ(stringOf(call("double.format(int) -> string", {D(-0.5), I(2)})), "-0.50");
  EXPECT_EQ(stringOf(call("bool.toString() -> string", {B(true)})), "true");
}

TEST_F(StdlibCore, StringMethods) {
  EXPECT_EQ(call("string.length() -> int", {S("hello")}).asInt(), 5);
  EXPECT_EQ(stringOf(call("string.substr(int, int) -> string", {S("hello"), I(1), I(3)})), "ell");
  EXPECT_EQ(stringOf(call("string.substr(int, int) -> string", {S("hello"), I(3), I(99)})), "lo");
  EXPECT_EQ(errorOf("string.substr(int, int) -> string", {S("hi"), I(3), I(1)}),
            "tgBoundsError: substr start 3 out of bounds for string of length 2");
  EXPECT_EQ(call("string.find(string) -> int", {S("banana"), S("na")}).asInt(), 2);
  EXPECT_EQ(call("string.find(string) -> int", {S("banana"), S("x")}).asInt(), -1);
  EXPECT_TRUE(call("string.contains(string) -> bool", {S("banana"), S("nan")}).asBool());
  EXPECT_TRUE(call("string.startsWith(string) -> bool", {S("mesh.stl"), S("mesh")}).asBool());
  EXPECT_TRUE(call("string.endsWith(string) -> bool", {S("mesh.stl"), S(".stl")}).asBool());
  EXPECT_FALSE(call("string.endsWith(string) -> bool", {S("mesh.stl"), S(".obj")}).asBool());
  EXPECT_EQ(formatValue(call("string.split(string) -> collection", {S("a,b,,c"), S(",")})),
            "[\"a\", \"b\", \"\", \"c\"]");
  EXPECT_EQ(formatValue(call("string.split(string) -> collection", {S(""), S(",")})), "[\"\"]");
  EXPECT_EQ(errorOf("string.split(string) -> collection", {S("a"), S("")}),
            "tgValueError: split separator must not be empty");
  EXPECT_EQ(stringOf(call("string.replace(string, string) -> string", {S("a-b-c"), S("-"), S("::")})), "a::b::c");
  EXPECT_EQ(stringOf(call("string.toUpper() -> string", {S("abC1")})), "ABC1");
  EXPECT_EQ(stringOf(call("string.toLower() -> string", {S("AbC1")})), "abc1");
  EXPECT_EQ(stringOf(call("string.trim() -> string", {S("  x y \n")})), "x y");
  EXPECT_EQ(call("string.toInt() -> int", {S(" -42 ")}).asInt(), -42);
  EXPECT_EQ(call("string.toInt() -> int", {S("+7")}).asInt(), 7);
  EXPECT_EQ(errorOf("string.toInt() -> int", {S("abc")}), "tgValueError: cannot convert \"abc\" to int");
  EXPECT_EQ(errorOf("string.toInt() -> int", {S("12x")}), "tgValueError: cannot convert \"12x\" to int");
  EXPECT_EQ(errorOf("string.toInt() -> int", {S("")}), "tgValueError: cannot convert \"\" to int");
  EXPECT_EQ(errorOf("string.toInt() -> int", {S("+-1")}), "tgValueError: cannot convert \"+-1\" to int");
  EXPECT_EQ(errorOf("string.toInt() -> int", {S("99999999999999999999")}),
            "tgValueError: cannot convert \"99999999999999999999\" to int (out of range)");
  EXPECT_EQ(call("string.toDouble() -> double", {S("2.5e-1")}).asDouble(), 0.25);
  EXPECT_EQ(errorOf("string.toDouble() -> double", {S("1.2.3")}),
            "tgValueError: cannot convert \"1.2.3\" to double");
  EXPECT_EQ(stringOf(call("string.repeat(int) -> string", {S("ab"), I(3)})), "ababab");
  EXPECT_EQ(stringOf(call("string.at(int) -> string", {S("xyz"), I(1)})), "y");
  EXPECT_EQ(errorOf("string.at(int) -> string", {S("xyz"), I(3)}),
            "tgBoundsError: index 3 out of bounds for string of length 3");
  EXPECT_EQ(errorOf("string.length() -> int", {I(3)}),
            "tgTypeError: string.length: receiver must be string, got int");
}

TEST_F(StdlibCore, CollectionMethods) {
  Value c = C({});
  call("collection.append(any) -> none", {c, I(1)});
  call("collection.append(any) -> none", {c, S("a")});
  call("collection.append(any) -> none", {c, D(2.5)});
  EXPECT_EQ(formatValue(c), "[1, \"a\", 2.5]");
  EXPECT_EQ(call("collection.size() -> int", {c}).asInt(), 3);
  EXPECT_EQ(stringOf(call("collection.get(int) -> any", {c, I(1)})), "a");
  EXPECT_EQ(errorOf("collection.get(int) -> any", {c, I(3)}),
            "tgBoundsError: index 3 out of bounds for collection of size 3");
  call("collection.set(int, any) -> none", {c, I(0), B(true)});
  call("collection.insert(int, any) -> none", {c, I(3), I(9)});
  call("collection.insert(int, any) -> none", {c, I(0), Value::none()});
  EXPECT_EQ(formatValue(c), "[none, true, \"a\", 2.5, 9]");
  EXPECT_EQ(call("collection.removeAt(int) -> any", {c, I(0)}).isNone(), true);
  EXPECT_EQ(call("collection.pop() -> any", {c}).asInt(), 9);
  EXPECT_TRUE(call("collection.contains(any) -> bool", {c, S("a")}).asBool());
  EXPECT_FALSE(call("collection.contains(any) -> bool", {c, S("b")}).asBool());
  EXPECT_EQ(call("collection.indexOf(any) -> int", {c, D(2.5)}).asInt(), 2);
  EXPECT_EQ(call("collection.indexOf(any) -> int", {c, I(7)}).asInt(), -1);
  call("collection.reverse() -> none", {c});
  EXPECT_EQ(formatValue(c), "[2.5, \"a\", true]");
  Value copy = call("collection.copy() -> collection", {c});
  call("collection.clear() -> none", {c});
  EXPECT_EQ(formatValue(c), "[]");
  EXPECT_EQ(formatValue(copy), "[2.5, \"a\", true]");
  EXPECT_EQ(stringOf(call("collection.join(string) -> string", {copy, S(", ")})), "2.5, a, true");
  EXPECT_EQ(errorOf("collection.pop() -> any", {c}), "tgBoundsError: pop from an empty collection");
}

TEST_F(StdlibCore, TableMethods) {
  auto t = makeTable();
  t->put(S("name"), S("circle"));
  t->put(S("radius"), D(2.5));
  t->put(I(3), S("x"));
  Value tv = t.value();
  EXPECT_TRUE(call("table.contains(any) -> bool", {tv, S("radius")}).asBool());
  EXPECT_FALSE(call("table.contains(any) -> bool", {tv, I(4)}).asBool());
  EXPECT_EQ(call("table.size() -> int", {tv}).asInt(), 3);
  EXPECT_EQ(formatValue(call("table.keys() -> collection", {tv})), "[\"name\", \"radius\", 3]");
  EXPECT_EQ(formatValue(call("table.values() -> collection", {tv})), "[\"circle\", 2.5, \"x\"]");
  EXPECT_EQ(formatValue(call("table.entries() -> collection", {tv})),
            "[[\"name\", \"circle\"], [\"radius\", 2.5], [3, \"x\"]]");
  EXPECT_EQ(call("table.get(any, any) -> any", {tv, S("zz"), I(0)}).asInt(), 0);
  EXPECT_EQ(call("table.get(any) -> any", {tv, S("radius")}).asDouble(), 2.5);
  EXPECT_EQ(errorOf("table.get(any) -> any", {tv, S("zz")}), "tgBoundsError: key not found: \"zz\"");
  EXPECT_EQ(errorOf("table.contains(any) -> bool", {tv, D(1.0)}),
            "tgTypeError: table keys must be int or string, got double");
  Value copy = call("table.copy() -> table", {tv});
  EXPECT_TRUE(call("table.remove(any) -> bool", {tv, S("name")}).asBool());
  EXPECT_FALSE(call("table.remove(any) -> bool", {tv, S("name")}).asBool());
  call("table.set(any, any) -> none", {tv, S("name"), S("square")});
  EXPECT_EQ(formatValue(tv), "{\"radius\": 2.5, 3: \"x\", \"name\": \"square\"}");
  call("table.clear() -> none", {tv});
  EXPECT_EQ(formatValue(tv), "{}");
  EXPECT_EQ(call("table.size() -> int", {tv}).asInt(), 0);
  call("table.set(any, any) -> none", {tv, I(1), I(2)});
  EXPECT_EQ(formatValue(tv), "{1: 2}");
  EXPECT_EQ(formatValue(copy), "{\"name\": \"circle\", \"radius\": 2.5, 3: \"x\"}");
}

TEST_F(StdlibCore, ErrorMethods) {
  auto e = make<ErrorObject>("tgBoundsError", "bad index");
  e->trace.push_back(TraceFrame{"main", "prog.tg", 3, 5});
  EXPECT_EQ(stringOf(call("error.category() -> string", {e.value()})), "tgBoundsError");
  EXPECT_EQ(stringOf(call("error.message() -> string", {e.value()})), "bad index");
  EXPECT_EQ(stringOf(call("error.toString() -> string", {e.value()})), "tgBoundsError: bad index");
  EXPECT_EQ(formatValue(call("error.trace() -> collection", {e.value()})), "[\"main (prog.tg:3:5)\"]");
}
