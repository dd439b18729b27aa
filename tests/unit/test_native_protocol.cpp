// The native-object protocol and host-supplied registries, shown with two test-only library
// types that exist nowhere else: `counterBag` (iterable, grows, so it is charged to the heap
// account), `box<2>` / `box<3>` (a parametrised family) and `samples` (hands out arrays
// that view its own memory, as a mesh's positions will). Each is one registration below,
// into a copy of the standard registry that the host passes to build and run.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "api/engine.h"
#include "api/repl_session.h"
#include "object/heap_account.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace {

using namespace tg;
using native::Args;

// ---------------------------------------------------------------- counterBag

struct CounterBag : NativeObject {
  static const NativeType kType;
  CounterBag() : NativeObject(kType) {}
  std::vector<int64_t> items;
  size_t byteSize() const override { return items.capacity() * sizeof(int64_t); }
  int64_t iterLength() const override { return static_cast<int64_t>(items.size()); }
  Value iterItem(int64_t i) const override { return Value::integer(items[static_cast<size_t>(i)]); }
  std::string describe() const override { return "counterBag(" + std::to_string(items.size()) + " items)"; }
};
const NativeType CounterBag::kType{"counterBag"};

Value bagNew(NativeContext&, Value*, int) { return makeNative<CounterBag>().value(); }
Value bagAdd(NativeContext&, Value* a, int n) {
  Args g(a, n, "counterBag.add", true);
  g.native<CounterBag>(0)->items.push_back(g.integer(1));
  return Value();
}
Value bagAddMany(NativeContext&, Value* a, int n) {
  Args g(a, n, "counterBag.addMany", true);
  CounterBag* b = g.native<CounterBag>(0);
  b->items.resize(b->items.size() + static_cast<size_t>(g.integer(1)), 7);
  return Value();
}
Value bagClear(NativeContext&, Value* a, int n) {
  Args g(a, n, "counterBag.clear", true);
  std::vector<int64_t>().swap(g.native<CounterBag>(0)->items);
  return Value();
}
Value bagSizeOf(NativeContext&, Value* a, int n) {  // a module function taking `any`
  Args g(a, n, "bags::sizeOf");
  return Value::integer(static_cast<int64_t>(g.native<CounterBag>(0)->items.size()));
}

// ---------------------------------------------------------------- box<2>, box<3>

template <int D>
struct Box : NativeObject {
  static const NativeType kType;
  Box() : NativeObject(kType) {}
};
template <int D>
const NativeType Box<D>::kType{"box", D};

Value box2(NativeContext&, Value*, int) { return makeNative<Box<2>>().value(); }
Value box3(NativeContext&, Value*, int) { return makeNative<Box<3>>().value(); }
Value boxDim(NativeContext&, Value* a, int) { return Value::integer(a[0].as<NativeObject>()->type->param); }

// ---------------------------------------------------------------- samples (array views)

struct Samples : NativeObject, ViewedMemory {
  static const NativeType kType;
  Samples() : NativeObject(kType) {}
  std::vector<double> values;
  size_t byteSize() const override { return values.capacity() * sizeof(double); }
};
const NativeType Samples::kType{"samples"};

Value samplesNew(NativeContext&, Value*, int) { return makeNative<Samples>().value(); }
Value samplesFill(NativeContext&, Value* a, int n) {  // may reallocate the viewed memory
  Args g(a, n, "samples.fill", true);
  Samples* s = g.native<Samples>(0);
  s->detachViews();
  s->values.resize(static_cast<size_t>(g.integer(1)));
  for (size_t k = 0; k < s->values.size(); ++k) s->values[k] = 0.5 * static_cast<double>(k);
  return Value();
}
Value samplesSet(NativeContext&, Value* a, int n) {
  Args g(a, n, "samples.set", true);
  Samples* s = g.native<Samples>(0);
  s->detachViews();
  s->values.at(static_cast<size_t>(g.integer(1))) = g.number(2);
  return Value();
}
Value samplesAt(NativeContext&, Value* a, int n) {
  Args g(a, n, "samples.at", true);
  return Value::number(g.native<Samples>(0)->values.at(static_cast<size_t>(g.integer(1))));
}
Value samplesView(NativeContext&, Value* a, int n) {
  Args g(a, n, "samples.values", true);
  Samples* s = g.native<Samples>(0);
  return makeArrayView(s->values.data(), {static_cast<int64_t>(s->values.size())}, a[0], s).value();
}
Value isView(NativeContext&, Value* a, int) {
  return Value::boolean(a[0].isKind(ObjKind::Array) && a[0].as<ArrayObject>()->d.isView());
}

Registry testRegistry() {
  Registry r = standardRegistry();
  r.type({"counterBag", {}, "int", "A bag of ints (test-only type)."})
      .constructor("() -> counterBag", "An empty bag.", bagNew)
      .method<bagAdd>("add", "(int) -> none", "Adds one item.")
      .method<bagAddMany>("addMany", "(int) -> none", "Adds n sevens.")
      .method<bagClear>("clear", "() -> none", "Drops every item and its memory.");
  r.add({"bags", "", "sizeOf", "(any) -> int", "Items in a bag (typed access check).", bagSizeOf});
  r.type({"box", {2, 3}, "", "A box of dimension 2 or 3 (test-only type)."}).method<boxDim>("dim", "() -> int", "Its dimension.");
  r.add({"bags", "", "box2", "() -> box<2>", "A 2-D box.", box2});
  r.add({"bags", "", "box3", "() -> box<3>", "A 3-D box.", box3});
  r.type({"samples", {}, "", "Doubles that arrays can view (test-only type)."})
      .constructor("() -> samples", "No samples.", samplesNew)
      .method<samplesFill>("fill", "(int) -> none", "n samples 0, 0.5, 1, ... (new memory).")
      .method<samplesSet>("set", "(int, double) -> none", "Changes one sample.")
      .method<samplesAt>("at", "(int) -> double", "One sample.")
      .method<samplesView>("values", "() -> array<double,1>", "The samples as a view.");
  r.add({"bags", "", "isView", "(any) -> bool", "Whether an array still views its owner.", isView});
  return r;
}

const Registry& registry() {
  static const Registry r = testRegistry();
  return r;
}

struct Outcome {
  bool built = false;
  std::string diagnostics;
  int code = -1;
  std::string out, err;
};

Outcome run(const std::string& src, const Registry* reg = &registry()) {
  Outcome o;
  BuildOptions bo;
  bo.registry = reg;
  BuildResult b = buildSource("t.tg", src, bo);
  o.built = b.ok();
  o.diagnostics = b.formatDiagnostics(false);
  if (!o.built) return o;
  RunOptions ro;
  ro.registry = reg;
  ro.out = [&](std::string_view s) { o.out += s; };
  ro.err = [&](std::string_view s) { o.err += s; };
  o.code = runProgram(b.program, ro);
  return o;
}

TEST(NativeProtocol, ConstructMethodsAndIterateWithStaticItemType) {
  Outcome o = run(
      "import \"bags\" as bags;\n"
      "counterBag b;\n"
      "b.add(3); b.add(4);\n"
      "int s = 0;\n"
      "for x : b { s = s + x; }\n"  // x is int statically: no runtime-checked conversion
      "print(b, s, bags::sizeOf(b));\n");
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "counterBag(2 items) 7 2\n");
}

TEST(NativeProtocol, IterationItemTypeComesFromTheRegistration) {
  Outcome o = run("counterBag b;\nfor x : b { string t = x; }\n");
  EXPECT_FALSE(o.built);
  EXPECT_NE(o.diagnostics.find("int"), std::string::npos) << o.diagnostics;
  o = run("import \"bags\" as bags;\nbox<2> q = bags::box2();\nfor x : q { print(x); }\n");
  EXPECT_FALSE(o.built);
  EXPECT_NE(o.diagnostics.find("cannot iterate over box<2>"), std::string::npos) << o.diagnostics;
}

TEST(NativeProtocol, TypedAccessFromNativesIsATypeError) {
  Outcome o = run(
      "import \"bags\" as bags;\n"
      "collection c = [bags::box2()];\n"
      "print(bags::sizeOf(c[0]));\n");
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("tgTypeError"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("bags::sizeOf: argument 1 must be counterBag, got box<2>"), std::string::npos) << o.err;
}

TEST(NativeProtocol, TypeParametersMakeDistinctTypes) {
  Outcome ok = run("import \"bags\" as bags;\nbox<2> a = bags::box2();\nbox<3> b = bags::box3();\nprint(a, b, a.dim(), b.dim());\n");
  ASSERT_TRUE(ok.built) << ok.diagnostics;
  EXPECT_EQ(ok.out, "box<2> box<3> 2 3\n");

  Outcome bad = run("import \"bags\" as bags;\nbox<3> b = bags::box2();\n");
  EXPECT_FALSE(bad.built);
  EXPECT_NE(bad.diagnostics.find("box<2>"), std::string::npos) << bad.diagnostics;

  Outcome noParam = run("box q;\n");
  EXPECT_FALSE(noParam.built);
  EXPECT_NE(noParam.diagnostics.find("needs a parameter: box<2, 3>"), std::string::npos) << noParam.diagnostics;
  Outcome wrongParam = run("box<4> q;\n");
  EXPECT_FALSE(wrongParam.built);
  EXPECT_NE(wrongParam.diagnostics.find("box takes 2, 3"), std::string::npos) << wrongParam.diagnostics;

  // The runtime check keeps the parameter too: a box<3> out of a collection is no box<2>.
  Outcome rt = run("import \"bags\" as bags;\ncollection c = [bags::box3()];\nbox<2> a = c[0];\n");
  ASSERT_TRUE(rt.built) << rt.diagnostics;
  EXPECT_EQ(rt.code, 1);
  EXPECT_NE(rt.err.find("box<3>"), std::string::npos) << rt.err;
}

TEST(NativeProtocol, ByteSizeCountsTowardTheHeapLimit) {
  const size_t before = heap::bytesInUse();
  heap::setLimit(before + (16u << 20));
  Outcome o = run(
      "counterBag b;\n"
      "b.addMany(1000);\n"
      "try {\n"
      "  for i from 0 to 100 { b.addMany(250000); }\n"  // 200 MB if nothing stopped it
      "} catch tgRuntimeError as e {\n"
      "  print(\"caught\", e.message());\n"
      "}\n"
      "b.clear();\n"
      "b.add(1);\n"
      "print(b);\n");
  heap::setLimit(0);
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("caught out of memory"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("heap limit of"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("counterBag(1 items)"), std::string::npos) << o.out;
  EXPECT_EQ(heap::bytesInUse(), before);  // every charge was released with its object
}

TEST(NativeProtocol, HostCanHideModules) {
  Registry r = registry();
  r.removeModule("bags");
  Outcome o = run("import \"bags\" as bags;\nprint(bags::box2());\n", &r);
  EXPECT_FALSE(o.built);
  EXPECT_NE(o.diagnostics.find("module 'bags' is not available"), std::string::npos) << o.diagnostics;
  // And the standard registry never saw the test types.
  Outcome s = run("counterBag b;\n", nullptr);
  EXPECT_FALSE(s.built);
  EXPECT_NE(s.diagnostics.find("unknown type 'counterBag'"), std::string::npos) << s.diagnostics;
}

TEST(ArrayViews, ReadsShareTheOwnersMemory) {
  Outcome o = run(
      "import \"bags\" as bags;\n"
      "samples s;\n"
      "s.fill(5);\n"
      "array<double,1> v = s.values();\n"
      "array<double,1> w = v + 1.0;\n"
      "print(v.toCollection(), v.sum(), v.max(), v[4], v.size(), w.sum(), v.equals(s.values()), v.dot(v));\n"
      "print(bags::isView(v), bags::isView(v.copy()));\n");
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "[0, 0.5, 1, 1.5, 2] 5 2 2 5 10 true 7.5\ntrue false\n");
}

TEST(ArrayViews, WritingIntoAViewCopiesIt) {
  Outcome o = run(
      "import \"bags\" as bags;\n"
      "samples s;\n"
      "s.fill(3);\n"
      "array<double,1> v = s.values();\n"
      "v[1] = 9.0;\n"
      "print(v.toCollection(), s.at(1), bags::isView(v));\n"
      "array<double,1> u = s.values();\n"
      "u.addInPlace(1.0);\n"
      "array<double,1> t = s.values();\n"
      "t.fill(2.0);\n"
      "print(u.toCollection(), t.toCollection(), s.at(0), bags::isView(u), bags::isView(t));\n");
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "[0, 9, 1] 0.5 false\n[1, 1.5, 2] [2, 2, 2] 0 false false\n");
}

TEST(ArrayViews, OwnerEditsDetachTheViewsFirst) {
  Outcome o = run(
      "import \"bags\" as bags;\n"
      "samples s;\n"
      "s.fill(3);\n"
      "array<double,1> v = s.values();\n"
      "array<double,1> w = s.values();\n"
      "s.set(0, 5.0);\n"
      "print(v.toCollection(), w.toCollection(), s.at(0), bags::isView(v), bags::isView(w));\n"
      "array<double,1> x = s.values();\n"
      "s.fill(100000);\n"  // reallocates: x must not point into the freed buffer
      "print(x.toCollection(), s.values().size(), s.values()[99999]);\n");
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "[0, 0.5, 1] [0, 0.5, 1] 5 false false\n[5, 0.5, 1] 100000 49999.5\n");
}

TEST(ArrayViews, AViewKeepsItsOwnerAlive) {
  Outcome o = run(
      "import \"bags\" as bags;\n"
      "func make(int n) -> array<double,1> { samples s; s.fill(n); return s.values(); }\n"
      "array<double,1> v = make(4);\n"
      "collection c = [];\n"
      "for k from 0 to 100 { c.append(make(3)); }\n"
      "print(v.toCollection(), bags::isView(v), c[99].toCollection());\n");
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.out, "[0, 0.5, 1, 1.5] true [0, 0.5, 1]\n");
}

TEST(ArrayViews, ParallelWritesIntoOneViewCopyItOnce) {
  for (int threads : {1, 4}) {
    BuildOptions bo;
    bo.registry = &registry();
    BuildResult b = buildSource("t.tg",
                                "samples s;\n"
                                "s.fill(1000);\n"
                                "array<double,1> v = s.values();\n"
                                "parfor i from 0 to 1000 { v[i] = v[i] * 4.0; }\n"
                                "print(v.sum(), s.values().sum());\n",
                                bo);
    ASSERT_TRUE(b.ok()) << b.formatDiagnostics(false);
    RunOptions ro;
    ro.registry = &registry();
    ro.threads = threads;
    std::string out, err;
    ro.out = [&](std::string_view s) { out += s; };
    ro.err = [&](std::string_view s) { err += s; };
    EXPECT_EQ(runProgram(b.program, ro), 0) << err;
    EXPECT_EQ(out, "999000 249750\n") << threads << " threads";
  }
}

TEST(NativeProtocol, ReplTypesListsRegisteredTypes) {
  const std::string t = describeTypes(registry());
  EXPECT_NE(t.find("counterBag  (for x : it gives int)  -- A bag of ints"), std::string::npos) << t;
  EXPECT_NE(t.find("box<2|3>"), std::string::npos) << t;
  EXPECT_NE(t.find(".addMany(int) -> none"), std::string::npos) << t;
  ReplSession repl([](std::string_view) {}, 1, &registry());
  std::string err;
  EXPECT_TRUE(repl.eval("counterBag b;", [&](std::string_view s) { err += s; })) << err;
}

}  // namespace

namespace {

// A host's single-buffer limit (heap::setAllocationLimit, as the fuzzer sets it): arrays and
// strings past it are a catchable out-of-memory error, never an allocation attempt.
TEST(HeapLimits, SingleBufferLimitIsACatchableError) {
  heap::setAllocationLimit(size_t(1) << 20);
  Outcome o = run(
      "import \"data/array\" as arr;\n"
      "try { array a = arr::zeros(\"double\", [1000000]); print(a.size()); }\n"
      "catch tgRuntimeError as e { print(\"array:\", e.message()); }\n"
      "string s = \"ab\";\n"
      "try { for i from 0 to 64 { s = s + s; } } catch tgRuntimeError as e { print(\"string:\", s.length()); }\n"
      "array small = arr::zeros(\"double\", [1000]);\n"
      "print(small.size());\n");
  heap::setAllocationLimit(0);
  ASSERT_TRUE(o.built) << o.diagnostics;
  EXPECT_EQ(o.code, 0) << o.err;
  EXPECT_NE(o.out.find("array: out of memory: a buffer of 8 MB is larger than the limit of 1 MB"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("string: 1048576"), std::string::npos) << o.out;
  EXPECT_NE(o.out.find("\n1000\n"), std::string::npos) << o.out;
}

}  // namespace
