// Unit tests: heap objects (arrays, tables), printed forms, errors, deep equality, registry keys.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <string>

#include "object/compare.h"
#include "object/errors.h"
#include "object/format.h"
#include "runtime/registry.h"
#include "object/objects.h"

using namespace tg;

namespace {

template <class F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ThrownError& e) {
    return e.error->category + ": " + e.error->message;
  }
  return "no error";
}

Value str(const char* s) { return makeString(s); }

}  // namespace

TEST(FormatDouble, ShortestRoundTrip) {
  EXPECT_EQ(formatDouble(2.0), "2");
  EXPECT_EQ(formatDouble(0.0), "0");
  EXPECT_EQ(formatDouble(-0.0), "-0");
  EXPECT_EQ(formatDouble(2.5), "2.5");
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(formatDouble(1.0 / 3.0), "0.3333333333333333");
  EXPECT_EQ(formatDouble(-17.0), "-17");
  EXPECT_EQ(formatDouble(1e21), "1e+21");
  EXPECT_EQ(formatDouble(123456.789), "123456.789");
  EXPECT_EQ(formatDouble(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatDouble(-std::numeric_limits<double>::infinity()), "-inf");
  EXPECT_EQ(formatDouble(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(formatDouble(-std::numeric_limits<double>::quiet_NaN()), "nan");
  for (double d : {0.1, 1e-300, 6.02214076e23, 3.141592653589793, 5e-324}) {
    EXPECT_EQ(std::strtod(formatDouble(d).c_str(), nullptr), d) << formatDouble(d);
  }
}

TEST(FormatValue, Scalars) {
  EXPECT_EQ(formatValue(Value::integer(-42)), "-42");
  EXPECT_EQ(formatValue(Value::number(2.0)), "2");
  EXPECT_EQ(formatValue(Value::boolean(true)), "true");
  EXPECT_EQ(formatValue(Value::boolean(false)), "false");
  EXPECT_EQ(formatValue(Value::none()), "none");
}

TEST(FormatValue, StringsRawAtTopQuotedInside) {
  EXPECT_EQ(formatValue(str("hi")), "hi");
  EXPECT_EQ(formatNested(str("hi")), "\"hi\"");
  EXPECT_EQ(formatNested(str("a\"b\\c\n")), "\"a\\\"b\\\\c\\n\"");
  auto c = makeCollection({Value::integer(1), Value::number(2.5), str("hi"), Value::boolean(true)});
  EXPECT_EQ(formatValue(c.value()), "[1, 2.5, \"hi\", true]");
  EXPECT_EQ(formatValue(makeCollection().value()), "[]");
}

TEST(FormatValue, ArraysAlwaysSummarised) {
  auto a = makeArray(DType::Double, {2, 2, 2});
  EXPECT_EQ(formatValue(a.value()), "array{dtype=double, shape=[2,2,2], size=8}");
  auto b = makeArray(DType::Int, {3});
  auto c = makeCollection({b.value()});
  EXPECT_EQ(formatValue(c.value()), "[array{dtype=int, shape=[3], size=3}]");
}

TEST(FormatValue, TablesSpecialsErrors) {
  auto t = makeTable();
  t->put(str("name"), str("circle"));
  t->put(Value::integer(3), str("x"));
  EXPECT_EQ(formatValue(t.value()), "{\"name\": \"circle\", 3: \"x\"}");
  EXPECT_EQ(formatValue(makeTable().value()), "{}");

  auto layout = std::make_shared<SpecialLayout>(SpecialLayout{"Rectangle", {"width", "height"}});
  auto s = make<SpecialObject>(layout);
  s->fields[0] = Value::integer(3);
  s->fields[1] = Value::integer(4);
  EXPECT_EQ(formatValue(s.value()), "Rectangle{width=3, height=4}");

  auto e = make<ErrorObject>("tgValueError", "bad thing");
  EXPECT_EQ(formatValue(e.value()), "tgValueError: bad thing");
}

TEST(FormatValue, SelfContainingContainers) {
  auto c = makeCollection({Value::integer(1)});
  c->items.push_back(c.value());
  EXPECT_EQ(formatValue(c.value()), "[1, [...]]");
  c->items.clear();  // break the cycle so the test does not leak

  auto t = makeTable();
  t->put(str("me"), t.value());
  EXPECT_EQ(formatValue(t.value()), "{\"me\": {...}}");
  t->remove(str("me"));
}

namespace {
const NativeType kDummyType{"plot"};
struct DummyNative : NativeObject {
  DummyNative() : NativeObject(kDummyType) {}
  std::string describe() const override { return "plot(\"demo\")"; }
};
}  // namespace

TEST(FormatValue, NativeDescribe) {
  auto p = make<DummyNative>();
  EXPECT_EQ(formatValue(p.value()), "plot(\"demo\")");
  EXPECT_EQ(runtimeTypeName(p.value()), "plot");
}

TEST(Array, ZeroFilledPerDtype) {
  auto d = makeArray(DType::Double, {2, 3});
  EXPECT_EQ(d->size(), 6);
  EXPECT_EQ(d->d.size(), 6u);
  EXPECT_TRUE(d->i.empty());
  for (double x : d->d) EXPECT_EQ(x, 0.0);
  auto i = makeArray(DType::Int, {4});
  EXPECT_EQ(i->i.size(), 4u);
  auto b = makeArray(DType::Bool, {2, 2});
  EXPECT_EQ(b->b.size(), 4u);
  EXPECT_EQ(b->get(3).isBool(), true);
  EXPECT_EQ(b->rank(), 2);
}

TEST(Array, OffsetAndErrors) {
  auto a = makeArray(DType::Double, {3});
  int64_t idx[3] = {5, 0, 0};
  EXPECT_EQ(errorOf([&] { a->offset(idx, 1); }),
            "tgBoundsError: index 5 out of bounds for axis 0 with size 3");
  idx[0] = -1;
  EXPECT_EQ(errorOf([&] { a->offset(idx, 1); }),
            "tgBoundsError: index -1 out of bounds for axis 0 with size 3");

  auto m = makeArray(DType::Int, {2, 3});
  int64_t one[1] = {0};
  EXPECT_EQ(errorOf([&] { m->offset(one, 1); }),
            "tgBoundsError: array of rank 2 indexed with 1 index(es)");
  int64_t ij[2] = {1, 2};
  EXPECT_EQ(m->offset(ij, 2), 5);
  ij[1] = 3;
  EXPECT_EQ(errorOf([&] { m->offset(ij, 2); }),
            "tgBoundsError: index 3 out of bounds for axis 1 with size 3");
}

TEST(Array, GetSetConversions) {
  auto d = makeArray(DType::Double, {2});
  d->set(0, Value::integer(3));
  d->set(1, Value::number(2.5));
  EXPECT_TRUE(d->get(0).isDouble());
  EXPECT_EQ(d->get(0).asDouble(), 3.0);
  EXPECT_EQ(d->getDouble(1), 2.5);
  EXPECT_EQ(errorOf([&] { d->set(0, Value::boolean(true)); }),
            "tgTypeError: cannot store bool in array<double>");

  auto i = makeArray(DType::Int, {2});
  i->set(1, Value::integer(-7));
  EXPECT_EQ(i->get(1).asInt(), -7);
  EXPECT_EQ(i->getDouble(1), -7.0);
  EXPECT_EQ(errorOf([&] { i->set(0, Value::number(1.0)); }),
            "tgTypeError: cannot store double in array<int>");

  auto b = makeArray(DType::Bool, {1});
  b->set(0, Value::boolean(true));
  EXPECT_TRUE(b->get(0).asBool());
  EXPECT_EQ(b->getDouble(0), 1.0);
  EXPECT_EQ(errorOf([&] { b->set(0, Value::integer(1)); }),
            "tgTypeError: cannot store int in array<bool>");
  EXPECT_EQ(errorOf([&] { b->set(0, str("x")); }),
            "tgTypeError: cannot store string in array<bool>");
  EXPECT_NE(errorOf([&] { b->get(1); }), "no error");
}

TEST(Array, ResizeFlat) {
  auto a = makeArray(DType::Int, {2});
  a->set(1, Value::integer(9));
  a->resizeFlat(5);
  EXPECT_EQ(a->shape, (std::vector<int64_t>{5}));
  EXPECT_EQ(a->get(1).asInt(), 9);
  EXPECT_EQ(a->get(4).asInt(), 0);
  auto m = makeArray(DType::Double, {2, 3});
  m->resizeFlat(9);
  EXPECT_EQ(m->shape, (std::vector<int64_t>{3, 3}));
}

TEST(Table, InsertionOrderOverwriteRemove) {
  auto t = makeTable();
  t->put(str("a"), Value::integer(1));
  t->put(Value::integer(7), Value::integer(2));
  t->put(str("b"), Value::integer(3));
  EXPECT_EQ(t->size(), 3u);
  t->put(str("a"), Value::integer(10));  // overwrite keeps position
  EXPECT_EQ(t->size(), 3u);
  EXPECT_EQ(formatValue(t.value()), "{\"a\": 10, 7: 2, \"b\": 3}");
  EXPECT_TRUE(t->remove(Value::integer(7)));
  EXPECT_FALSE(t->remove(Value::integer(7)));
  EXPECT_EQ(t->size(), 2u);
  EXPECT_EQ(t->find(Value::integer(7)), nullptr);
  t->put(Value::integer(7), Value::integer(5));  // re-insert goes to the end
  EXPECT_EQ(formatValue(t.value()), "{\"a\": 10, \"b\": 3, 7: 5}");
  EXPECT_EQ(t->at(str("b")).asInt(), 3);
}

TEST(Table, ManyRemovalsCompact) {
  auto t = makeTable();
  for (int k = 0; k < 1000; ++k) t->put(Value::integer(k), Value::integer(k * k));
  for (int k = 0; k < 1000; ++k) {
    if (k % 3 != 0) {
      ASSERT_TRUE(t->remove(Value::integer(k)));
    }
  }
  EXPECT_EQ(t->size(), 334u);
  EXPECT_LT(t->storedSlots(), 1000u);  // tombstones were compacted
  int64_t prev = -1;
  t->forEach([&](const Value& key, const Value& value) {
    EXPECT_GT(key.asInt(), prev);
    prev = key.asInt();
    EXPECT_EQ(value.asInt(), prev * prev);
  });
  for (int k = 0; k < 1000; ++k) {
    const Value* v = t->find(Value::integer(k));
    if (k % 3 == 0) {
      ASSERT_NE(v, nullptr);
      EXPECT_EQ(v->asInt(), k * k);
    } else {
      EXPECT_EQ(v, nullptr);
    }
  }
}

TEST(Table, KeyErrors) {
  auto t = makeTable();
  EXPECT_EQ(errorOf([&] { t->put(Value::number(1.5), Value()); }),
            "tgTypeError: table keys must be int or string, got double");
  EXPECT_EQ(errorOf([&] { t->find(Value::boolean(true)); }),
            "tgTypeError: table keys must be int or string, got bool");
  EXPECT_EQ(errorOf([&] { t->at(str("zz")); }), "tgBoundsError: key not found: \"zz\"");
  EXPECT_EQ(errorOf([&] { t->at(Value::integer(4)); }), "tgBoundsError: key not found: 4");
  EXPECT_EQ(errorOf([&] { t->remove(Value::number(2.0)); }),
            "tgTypeError: table keys must be int or string, got double");
}

TEST(Names, DtypeAndRuntimeTypes) {
  EXPECT_STREQ(dtypeName(DType::Double), "double");
  EXPECT_STREQ(dtypeName(DType::Int), "int");
  EXPECT_STREQ(dtypeName(DType::Bool), "bool");
  EXPECT_EQ(runtimeTypeName(Value::integer(1)), "int");
  EXPECT_EQ(runtimeTypeName(Value::number(1)), "double");
  EXPECT_EQ(runtimeTypeName(Value::boolean(true)), "bool");
  EXPECT_EQ(runtimeTypeName(Value()), "none");
  EXPECT_EQ(runtimeTypeName(str("s")), "string");
  EXPECT_EQ(runtimeTypeName(makeArray(DType::Int, {1}).value()), "array");
  EXPECT_EQ(runtimeTypeName(makeCollection().value()), "collection");
  EXPECT_EQ(runtimeTypeName(makeTable().value()), "table");
  EXPECT_EQ(runtimeTypeName(make<ErrorObject>("tgIOError", "x").value()), "error");
  auto layout = std::make_shared<SpecialLayout>(SpecialLayout{"Rectangle", {}});
  EXPECT_EQ(runtimeTypeName(make<SpecialObject>(layout).value()), "Rectangle");
}

TEST(Errors, ThrowError) {
  try {
    throwError(errc::IO, "cannot open \"x\"");
    FAIL();
  } catch (const ThrownError& e) {
    EXPECT_EQ(e.error->category, "tgIOError");
    EXPECT_STREQ(e.what(), "cannot open \"x\"");
    EXPECT_TRUE(e.error->trace.empty());
  }
}

TEST(Compare, DeepEquality) {
  EXPECT_TRUE(valuesEqual(Value::integer(1), Value::number(1.0)));
  EXPECT_FALSE(valuesEqual(Value::integer(1), Value::boolean(true)));
  EXPECT_TRUE(valuesEqual(Value(), Value()));
  EXPECT_FALSE(valuesEqual(Value::number(NAN), Value::number(NAN)));
  EXPECT_TRUE(valuesEqual(str("ab"), str("ab")));
  EXPECT_FALSE(valuesEqual(str("ab"), str("abc")));
  auto a = makeCollection({Value::integer(1), str("x")});
  auto b = makeCollection({Value::number(1.0), str("x")});
  EXPECT_TRUE(valuesEqual(a.value(), b.value()));
  b->items.push_back(Value());
  EXPECT_FALSE(valuesEqual(a.value(), b.value()));

  auto x = makeArray(DType::Int, {2});
  auto y = makeArray(DType::Double, {2});
  x->set(1, Value::integer(2));
  y->set(1, Value::number(2.0));
  EXPECT_TRUE(valuesEqual(x.value(), y.value()));
  auto z = makeArray(DType::Double, {2, 1});
  EXPECT_FALSE(valuesEqual(y.value(), z.value()));

  auto t1 = makeTable(), t2 = makeTable();
  t1->put(str("a"), Value::integer(1));
  t1->put(Value::integer(2), str("b"));
  t2->put(Value::integer(2), str("b"));
  t2->put(str("a"), Value::number(1.0));
  EXPECT_TRUE(valuesEqual(t1.value(), t2.value()));  // order ignored
  t2->put(str("a"), Value::integer(3));
  EXPECT_FALSE(valuesEqual(t1.value(), t2.value()));

  EXPECT_TRUE(valuesEqual(make<ErrorObject>("tgIOError", "m").value(), make<ErrorObject>("tgIOError", "m").value()));
}

TEST(Registry, KeysAndModules) {
  NativeFunction f{"math", "", "sin", "(double) -> double", "doc", nullptr};
  NativeFunction m{"", "array", "get", "(int...) -> any", "doc", nullptr};
  NativeFunction g{"", "", "max", "(int, int) -> int", "doc", nullptr};
  EXPECT_EQ(Registry::keyOf(f), "math::sin(double) -> double");
  EXPECT_EQ(Registry::keyOf(m), "array.get(int...) -> any");
  EXPECT_EQ(Registry::keyOf(g), "max(int, int) -> int");

  Registry r;
  r.add(f);
  r.add(m);
  r.add(g);
  EXPECT_EQ(r.indexOfKey("math::sin(double) -> double"), 0);
  EXPECT_EQ(r.indexOfKey("array.get(int...) -> any"), 1);
  EXPECT_EQ(r.indexOfKey("max(int, int) -> int"), 2);
  EXPECT_EQ(r.indexOfKey("math::sin(int) -> double"), -1);
  EXPECT_EQ(r.indexOfKey("math::si"), -1);

  EXPECT_TRUE(r.hasModule("math"));
  EXPECT_FALSE(r.hasModule("parallel"));
  EXPECT_FALSE(r.hasModule("array"));  // receivers are not modules
  r.addModule("parallel", "combinators");
  r.addModule("parallel", "again");
  EXPECT_TRUE(r.hasModule("parallel"));
  EXPECT_EQ(r.modules().size(), 1u);
  r.addConstant(NativeConstant{"math/constants", "PI", "double", Value::number(3.14), "pi"});
  EXPECT_TRUE(r.hasModule("math/constants"));
}
