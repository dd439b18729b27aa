// The lazily filled registry (Registry::lazy) and the on-demand library interface that
// the checker asks (api/library.cpp): same answers as building everything up front, and
// nothing built for a script that asks nothing.
#include <gtest/gtest.h>

#include <atomic>
#include <set>
#include <thread>
#include <vector>

#include "api/engine.h"
#include "stdlib/stdlib.h"

using namespace tg;

namespace {

std::atomic<int> gFills{0};

Value nothing(NativeContext&, Value*, int) { return Value(); }

void fillSmall(Registry& r) {
  ++gFills;
  r.addModule("lib", "a test module");
  r.add(NativeFunction{"lib", "", "twice", "(int) -> int", "Doubles.", nothing});
  r.add(NativeFunction{"lib", "", "twice", "(double) -> double", "Doubles.", nothing});
  r.add(NativeFunction{"", "", "globalFn", "() -> int", "A global.", nothing});
  r.add(NativeFunction{"", "string", "shout", "() -> string", "A method.", nothing});
  r.add(NativeFunction{"lib", "", "broken", "(int, -> int", "Does not parse.", nothing});
  r.addConstant(NativeConstant{"lib/consts", "K", "int", Value::integer(7), "Seven."});
  // reads while filling see what is there so far, and fill nothing twice
  EXPECT_TRUE(r.hasModule("lib"));
  EXPECT_EQ(r.functions().size(), 5u);
}

}  // namespace

TEST(LazyRegistry, FilledOnceOnFirstUseOnly) {
  const int before = gFills.load();
  const Registry& r = Registry::lazy(fillSmall);
  const uint64_t stamp = r.stamp();
  EXPECT_EQ(gFills.load(), before);  // asking for the stamp fills nothing
  // a program that asks the library nothing builds nothing
  BuildOptions bo;
  bo.registry = &r;
  BuildResult b = buildSource("t.tg", "print(1);\nint x = 2 + 3;\nprint(x);\n", bo);
  ASSERT_TRUE(b.ok()) << b.formatDiagnostics(false);
  RunOptions ro;
  ro.registry = &r;
  std::string out;
  ro.out = [&](std::string_view s) { out += s; };
  EXPECT_EQ(runProgram(b.program, ro), 0);
  EXPECT_EQ(out, "1\n5\n");
  EXPECT_EQ(gFills.load(), before);
  // the first real question fills it, once, even when threads race for it
  std::vector<std::thread> ts;
  std::atomic<int> sizes{0};
  for (int k = 0; k < 4; ++k) ts.emplace_back([&] { sizes += static_cast<int>(r.functions().size()); });
  for (auto& t : ts) t.join();
  EXPECT_EQ(gFills.load(), before + 1);
  EXPECT_EQ(sizes.load(), 4 * 5);
  EXPECT_EQ(r.stamp(), stamp);  // filling is not a change
  // a copy is filled and independent
  Registry copy = r;
  EXPECT_EQ(copy.functions().size(), 5u);
  EXPECT_NE(copy.stamp(), r.stamp());
  copy.removeModule("lib");
  EXPECT_EQ(r.functions().size(), 5u);
  EXPECT_EQ(gFills.load(), before + 1);
}

TEST(LazyRegistry, LibraryInterfaceAnswersAsTheRegistrySays) {
  const Registry& r = Registry::lazy(fillSmall);
  std::unique_ptr<LibraryInterface> li = makeLibraryInterface(r);
  EXPECT_TRUE(li->hasModule("lib"));
  EXPECT_TRUE(li->hasModule("lib/consts"));
  EXPECT_FALSE(li->hasModule("string"));  // receivers are not modules
  EXPECT_FALSE(li->hasModule("nope"));
  EXPECT_EQ(li->functionOverloads("lib", "twice"), (std::vector<int>{0, 1}));
  EXPECT_EQ(li->functionOverloads("", "globalFn"), (std::vector<int>{2}));
  EXPECT_TRUE(li->functionOverloads("lib", "globalFn").empty());
  EXPECT_EQ(li->methodOverloads("string", "shout"), (std::vector<int>{3}));
  EXPECT_TRUE(li->functionOverloads("", "shout").empty());
  EXPECT_TRUE(li->functionOverloads("lib", "broken").empty());  // a bad signature is in no list
  EXPECT_EQ(li->function(1).key, "lib::twice(double) -> double");
  EXPECT_EQ(li->function(1).sig.params.size(), 1u);
  const int k = li->constantIndex("lib/consts", "K");
  ASSERT_GE(k, 0);
  EXPECT_EQ(li->constant(k).ival, 7);
  EXPECT_EQ(li->constantIndex("lib/consts", "J"), -1);
}

TEST(LazyRegistry, LibraryInterfaceFollowsRegistryChanges) {
  Registry r;
  r.add(NativeFunction{"m", "", "f", "() -> int", "F.", nothing});
  const LibraryInterface* first = &libraryInterfaceOf(r);
  EXPECT_EQ(&libraryInterfaceOf(r), first);
  EXPECT_EQ(first->functionOverloads("m", "f").size(), 1u);
  r.add(NativeFunction{"m", "", "g", "() -> int", "G.", nothing});
  const LibraryInterface& second = libraryInterfaceOf(r);
  EXPECT_EQ(second.functionOverloads("m", "g").size(), 1u);
}

// The standard library's signatures are parsed only when a program uses them: every one
// must parse, and each function must be found under its own name.
TEST(StandardLibrary, EveryEntryIsReachableThroughTheLibraryInterface) {
  const Registry& r = standardRegistry();
  std::unique_ptr<LibraryInterface> li = makeLibraryInterface(r);
  const std::vector<NativeFunction>& fns = r.functions();
  for (size_t i = 0; i < fns.size(); ++i) {
    const NativeFunction& f = fns[i];
    const std::vector<int> ov = f.receiver.empty() ? li->functionOverloads(f.module, f.name)
                                                   : li->methodOverloads(f.receiver, f.name);
    EXPECT_NE(std::find(ov.begin(), ov.end(), static_cast<int>(i)), ov.end()) << Registry::keyOf(f);
    EXPECT_EQ(li->function(static_cast<int>(i)).key, Registry::keyOf(f));
    if (!f.module.empty()) EXPECT_TRUE(li->hasModule(f.module)) << f.module;
  }
  for (const Registry::ModuleInfo& m : r.modules()) EXPECT_TRUE(li->hasModule(m.name)) << m.name;
  for (const NativeConstant& c : r.constants()) EXPECT_GE(li->constantIndex(c.module, c.name), 0) << c.name;
  for (const NativeTypeDecl& t : r.types()) {
    const NativeTypeSig* s = li->findType(t.family);
    ASSERT_NE(s, nullptr) << t.family;
    EXPECT_EQ(s->iterable, !t.iterItem.empty()) << t.family;
  }
}
