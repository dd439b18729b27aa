// VM: execution through buildSource + runProgram, error reporting, sliced execution,
// interrupts, parfor determinism, cached functions and memory use.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "stdlib/stdlib.h"
#include "api/engine.h"
#include "runtime/registry.h"
#include "vm/vm.h"

namespace {

using namespace tg;

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
};

Program compile(const std::string& src, bool optimize = true) {
  BuildOptions o;
  o.optimize = optimize;
  BuildResult r = buildSource("test.tg", src, o);
  EXPECT_TRUE(r.ok()) << src << "\n" << r.formatDiagnostics(true);
  return r.program;
}

RunResult run(const std::string& src, int threads = 1, bool optimize = true) {
  Program p = compile(src, optimize);
  RunResult r;
  RunOptions ro;
  ro.threads = threads;
  ro.out = [&](std::string_view s) { r.out += s; };
  ro.err = [&](std::string_view s) { r.err += s; };
  r.code = runProgram(p, ro);
  return r;
}

std::vector<std::string> linesOf(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  std::string line;
  while (std::getline(in, line)) out.push_back(line);
  return out;
}

// ------------------------------------------------------------------ basics

TEST(VM, RecursiveFibonacci) {
  RunResult r = run(
      "func fib(int n) -> int {\n"
      "  if n < 2 { return n; }\n"
      "  return fib(n - 1) + fib(n - 2);\n"
      "}\n"
      "print(fib(20));\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "6765\n");
  EXPECT_EQ(r.err, "");
}

TEST(VM, MutualRecursionAndMainExitCode) {
  RunResult r = run(
      "func even(int n) -> bool { if n == 0 { return true; } return odd(n - 1); }\n"
      "func odd(int n) -> bool { if n == 0 { return false; } return even(n - 1); }\n"
      "print(even(100), odd(7), even(3));\n"
      "func main() -> int { print(\"main\"); return 7; }\n");
  EXPECT_EQ(r.out, "true true false\nmain\n");
  EXPECT_EQ(r.code, 7);
}

TEST(VM, ArithmeticSemantics) {
  RunResult r = run(
      "print(-7 / 2, -7 % 3, 7 % -3, 2 ** 64, 0 ** 0, -2 ** 2, 2 ** 3 ** 2);\n"
      "int big = 9223372036854775807;\n"
      "print(big + 1, 1 == 1.0, 2.0 ** -1, 1.0 / 0.0, -1.0 / 0.0, 0.1 + 0.2);\n"
      "print(\"x=\" + 2.0, 1 + 2 + \"a\", \"a\" + 1 + 2, \"Zebra\" < \"apple\");\n",
      1, /*optimize=*/false);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "-3 -1 1 0 1 4 512\n"
            "-9223372036854775808 true 0.5 inf -inf 0.30000000000000004\n"
            "x=2 3a a12 true\n");
}

TEST(VM, ReferenceTypesAliasScalarsCopy) {
  RunResult r = run(
      "special P { int x; }\n"
      "func bump(P p, array<int,1> a, int n) { p.x = p.x + 1; a[0] = 9; n = n + 1; }\n"
      "P p = P();\n"
      "array<int,1> a = [1, 2];\n"
      "int n = 5;\n"
      "P q = p;\n"
      "bump(p, a, n);\n"
      "print(p.x, q.x, a[0], n);\n");
  EXPECT_EQ(r.out, "1 1 9 5\n") << r.err;
}

// ------------------------------------------------------------------ errors

TEST(VM, DeepRecursionIsAStackOverflowError) {
  RunResult r = run("func f(int n) -> int { return f(n + 1); }\nprint(f(0));\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("stack overflow"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tgRuntimeError"), std::string::npos) << r.err;
  EXPECT_EQ(r.out, "");
}

TEST(VM, StackOverflowIsCatchableAndTheVMKeepsWorking) {
  RunResult r = run(
      "func f(int n) -> int { return f(n + 1); }\n"
      "func cached g(int n) -> int { return g(n + 1) + 1; }\n"
      "try { f(0); } catch tgRuntimeError as e { print(\"caught\", e.message()); }\n"
      "try { g(0); } catch as e { print(e.category()); }\n"
      "func fib(int n) -> int { if n < 2 { return n; } return fib(n - 1) + fib(n - 2); }\n"
      "print(fib(15));\n"
      "try { f(0); } catch { print(\"again\"); }\n");
  EXPECT_EQ(r.code, 0) << r.err;
  std::vector<std::string> lines = linesOf(r.out);
  ASSERT_EQ(lines.size(), 4u) << r.out;
  EXPECT_EQ(lines[0].rfind("caught stack overflow", 0), 0u) << lines[0];
  EXPECT_EQ(lines[1], "tgRuntimeError");
  EXPECT_EQ(lines[2], "610");
  EXPECT_EQ(lines[3], "again");
}

TEST(VM, DeepButBoundedRecursionWorks) {
  RunResult r = run("func depth(int n) -> int { if n == 0 { return 0; } return 1 + depth(n - 1); }\nprint(depth(5000));\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "5000\n");
}

// The stack is zeroed in chunks as frames reach it (VM::growStack): recursion crosses
// several chunk boundaries with strings in every frame (a slot that was not zeroed would be
// released as a garbage object), and the reservation, not the frame limit, ends it.
TEST(VM, StackGrowsInChunksUpToItsReservation) {
  Program p = compile(
      "func d(int n, string s) -> int {\n"
      "  if n == 0 { return s.length(); }\n"
      "  string t = s + \"x\";\n"
      "  return d(n - 1, t);\n"
      "}\n");
  int fn = -1;
  for (size_t i = 0; i < p.functions.size(); ++i)
    if (p.functions[i].name == "d") fn = static_cast<int>(i);
  ASSERT_GE(fn, 0);
  auto lp = linkProgram(p, standardRegistry());
  VMOptions vo;
  vo.stackSlots = 1 << 14;
  VM vm(lp, vo);
  for (int64_t n : {1000, 1500, 10}) {
    Value r = vm.call(fn, {Value::integer(n), makeString("")});
    ASSERT_TRUE(r.isInt());
    EXPECT_EQ(r.asInt(), n);
  }
  std::string msg;
  try {
    vm.call(fn, {Value::integer(9000), makeString("")});
  } catch (ThrownError& e) {
    msg = e.error->message;
  }
  EXPECT_NE(msg.find("stack overflow"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("(9000"), std::string::npos) << "ended by the frame count, not the slots: " << msg;
  Value r = vm.call(fn, {Value::integer(1200), makeString("ab")});
  ASSERT_TRUE(r.isInt());
  EXPECT_EQ(r.asInt(), 1202);
}

// Globals shared by top-level code and functions: stores and elements of arrays held in
// them run in the fast path (STORE_GLOBAL, ALOAD_*/ASTORE_* with one index) and its
// uncommon cases (an object replaced, a bad index, a 2-D array) still go the full way.
TEST(VM, SharedGlobalsAndTheirArrayElements) {
  RunResult r = run(
      "import \"data/array\" as arrays;\n"
      "array<int,1> a = arrays::zeros(\"int\", [5]);\n"
      "array<double,1> d = arrays::zeros(\"double\", [5]);\n"
      "array<bool,1> b = arrays::zeros(\"bool\", [5]);\n"
      "array<int,2> m = arrays::zeros(\"int\", [2, 3]);\n"
      "string s = \"\";\n"
      "int n = 0;\n"
      "func show() { print(a[4], d[4], b[4], b[3], m[1, 1], s, n); }\n"
      "for i from 0 to 5 {\n"
      "  a[i] = i * 2; d[i] = a[i] * 0.5; b[i] = i % 2 == 0; m[i % 2, i % 3] = a[i];\n"
      "  s = s + i; n = n + a[i];\n"
      "}\n"
      "show();\n"
      "try { a[n] = 1; } catch tgBoundsError as e { print(e.message()); }\n"
      "try { print(d[0 - 1]); } catch tgBoundsError { print(\"caught\"); }\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "8 4 true false 2 01234 20\nindex 20 out of bounds for axis 0 with size 5\ncaught\n") << r.err;

  // g = g + x (ADD_TO_GLOBAL_*) from a parallel iteration is refused like any assignment
  RunResult w = run(
      "int g = 0;\n"
      "double h = 0.5;\n"
      "func bump(int i) { g = g + i; }\n"
      "func bumpd(int i) { h = h + i; }\n"
      "for i from 0 to 4 { bump(i); bumpd(i); }\n"
      "print(g, h);\n"
      "try { parfor i from 0 to 4 { bump(i); } } catch tgRuntimeError as e { print(e.message()); }\n"
      "try { parfor i from 0 to 4 { bumpd(i); } } catch tgRuntimeError as e { print(e.message()); }\n"
      "print(g, h);\n",
      2);
  EXPECT_EQ(w.code, 0) << w.err;
  EXPECT_EQ(w.out,
            "6 6.5\ncannot assign the global 'g' inside a parallel iteration\n"
            "cannot assign the global 'h' inside a parallel iteration\n6 6.5\n") << w.err;
}

TEST(VM, UncaughtErrorReportsPositionAndOneFramePerLine) {
  RunResult r = run(
      "array<int,1> a = [1, 2, 3];\n"
      "func b1(int i) -> int {\n"
      "  return a[i];\n"
      "}\n"
      "func b2(int i) -> int { return b1(i) + 1; }\n"
      "print(\"before\");\n"
      "print(b2(5));\n"
      "print(\"after\");\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "before\n");  // stdout so far is kept
  std::vector<std::string> lines = linesOf(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_TRUE(std::regex_match(lines[0], std::regex(R"(test\.tg:3:\d+: tgBoundsError: .*)"))) << r.err;
  EXPECT_NE(lines[0].find("index 5 out of bounds for axis 0 with size 3"), std::string::npos) << r.err;
  std::vector<std::string> at;
  for (const std::string& l : lines)
    if (l.rfind("  at ", 0) == 0) at.push_back(l);
  ASSERT_EQ(at.size(), 3u) << r.err;  // b1, b2, <script>
  EXPECT_TRUE(std::regex_match(at[0], std::regex(R"(  at b1 \(test\.tg:3:\d+\))"))) << at[0];
  EXPECT_TRUE(std::regex_match(at[1], std::regex(R"(  at b2 \(test\.tg:5:\d+\))"))) << at[1];
  EXPECT_TRUE(std::regex_match(at[2], std::regex(R"(  at <script> \(test\.tg:7:\d+\))"))) << at[2];
}

TEST(VM, UserErrorsFromMainAndThrowSites) {
  RunResult r = run(
      "func fail(string why) {\n"
      "  throw ParseError(\"bad \" + why);\n"
      "}\n"
      "func main() -> int {\n"
      "  fail(\"input\");\n"
      "  return 0;\n"
      "}\n");
  EXPECT_EQ(r.code, 1);
  std::vector<std::string> lines = linesOf(r.err);
  ASSERT_FALSE(lines.empty());
  EXPECT_TRUE(std::regex_match(lines[0], std::regex(R"(test\.tg:2:\d+: ParseError: bad input)"))) << r.err;
  int frames = 0;
  for (const std::string& l : lines) frames += l.rfind("  at ", 0) == 0;
  EXPECT_EQ(frames, 2) << r.err;  // fail, main
}

TEST(VM, IntegerDivisionByZeroIsACatchableValueError) {
  RunResult r = run(
      "func div(int a, int b) -> int { return a / b; }\n"
      "func mod(int a, int b) -> int { return a % b; }\n"
      "try { print(div(1, 0)); } catch tgValueError as e { print(e.category(), e.message()); }\n"
      "try { print(mod(1, 0)); } catch tgValueError as e { print(e); }\n"
      "try { print(div(1, 0)); } catch tgBoundsError { print(\"wrong\"); } catch tgValueError { print(\"right\"); }\n"
      "print(1.0 / 0.0, div(7, 2));\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out,
            "tgValueError integer division by zero\n"
            "tgValueError: integer division by zero\n"
            "right\n"
            "inf 3\n");
}

TEST(VM, UncaughtDivisionByZeroEndsTheProgram) {
  RunResult r = run("int z = 0;\nprint(10 / z);\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("test.tg:2:"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("tgValueError: integer division by zero"), std::string::npos) << r.err;
}

TEST(VM, CatchMatchesCategoriesAndRethrows) {
  RunResult r = run(
      "func f() { throw MyError(\"m\"); }\n"
      "try {\n"
      "  try { f(); } catch tgValueError { print(\"no\"); }\n"
      "} catch MyError as e { print(\"outer\", e.message()); }\n"
      "try {\n"
      "  try { f(); } catch as e { print(\"inner\"); throw e; }\n"
      "} catch as e2 { print(\"rethrown\", e2.category()); }\n"
      "error saved;\n"
      "try { throw tgTypeError(\"t\"); } catch as e3 { saved = e3; }\n"
      "print(saved);\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "outer m\ninner\nrethrown MyError\ntgTypeError: t\n");
}

TEST(VM, MissingReturnIsARuntimeError) {
  RunResult r = run("func f(int n) -> int { if n > 0 { return 1; } }\nprint(f(1));\nprint(f(0));\n");
  EXPECT_EQ(r.code, 1);
  EXPECT_EQ(r.out, "1\n");
  EXPECT_NE(r.err.find("tgRuntimeError: function 'f' ended without returning a value"), std::string::npos) << r.err;
}

TEST(VM, DynamicValuesAreCheckedAtRunTime) {
  RunResult r = run(
      "collection c = [1, \"a\"];\n"
      "double d = c[0];\n"
      "print(d);\n"
      "try { int x = c[1]; print(x); } catch tgTypeError as e { print(e.message()); }\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "1\ncannot convert string to int\n");
}

// ------------------------------------------------------------------ sliced execution

const char* kLongLoop =
    "int total = 0;\n"
    "for i from 0 to 300000 { total = total + i % 7; }\n"
    "print(total);\n"
    "double d = 0;\n"
    "int k = 0;\n"
    "while k < 100000 { d = d + 0.5; k = k + 1; }\n"
    "print(d);\n";

TEST(VM, SlicedExecutionSuspendsAndMatchesAStraightRun) {
  Program p = compile(kLongLoop);
  std::string straight;
  {
    RunOptions ro;
    ro.out = [&](std::string_view s) { straight += s; };
    ASSERT_EQ(runProgram(p, ro), 0);
  }
  ASSERT_EQ(straight, "899997\n50000\n");

  auto lp = linkProgram(p, standardRegistry());
  std::string sliced;
  VMOptions vo;
  vo.out = [&](std::string_view s) { sliced += s; };
  VM vm(lp, vo);
  vm.start(p.scriptFunction, {});
  int suspended = 0;
  RunState st;
  while ((st = vm.resume(10000)) == RunState::Suspended) {
    ++suspended;
    ASSERT_LT(suspended, 1000000) << "never finishes";
  }
  EXPECT_EQ(st, RunState::Finished);
  EXPECT_GE(suspended, 1);
  EXPECT_GT(suspended, 10);  // 400000 iterations in slices of ~10000 instructions
  vm.flushOutput();
  EXPECT_EQ(sliced, straight);
}

TEST(VM, SlicedExecutionWithCallsTryAndOutputBetweenSlices) {
  const char* src =
      "func work(int n) -> int { int s = 0; for i from 0 to n { s = s + i; } return s; }\n"
      "for r from 0 to 5 {\n"
      "  print(r, work(20000));\n"
      "  try { int z = 0; print(1 / z); } catch tgValueError { print(\"caught\", r); }\n"
      "}\n";
  Program p = compile(src);
  std::string straight;
  RunOptions ro;
  ro.out = [&](std::string_view s) { straight += s; };
  ASSERT_EQ(runProgram(p, ro), 0);

  auto lp = linkProgram(p, standardRegistry());
  std::string sliced;
  VMOptions vo;
  vo.out = [&](std::string_view s) { sliced += s; };
  VM vm(lp, vo);
  vm.start(p.scriptFunction, {});
  int suspended = 0;
  RunState st;
  size_t sizeAtFirstSuspend = std::string::npos;
  while ((st = vm.resume(5000)) == RunState::Suspended) {
    if (++suspended == 1) sizeAtFirstSuspend = sliced.size();
    ASSERT_LT(suspended, 1000000);
  }
  EXPECT_EQ(st, RunState::Finished);
  EXPECT_GE(suspended, 1);
  EXPECT_LT(sizeAtFirstSuspend, straight.size());  // output arrives incrementally
  EXPECT_EQ(sliced, straight);
}

TEST(VM, SlicedExecutionReportsFailures) {
  Program p = compile("int z = 0;\nfor i from 0 to 100000 { z = z + 1; }\nthrow MyError(\"late\");\n");
  auto lp = linkProgram(p, standardRegistry());
  VMOptions vo;
  vo.out = [](std::string_view) {};
  VM vm(lp, vo);
  vm.start(p.scriptFunction, {});
  RunState st;
  int n = 0;
  while ((st = vm.resume(1000)) == RunState::Suspended) ASSERT_LT(++n, 1000000);
  ASSERT_EQ(st, RunState::Failed);
  ASSERT_TRUE(vm.error());
  EXPECT_EQ(vm.error()->category, "MyError");
  EXPECT_EQ(vm.error()->message, "late");
  EXPECT_NE(VM::formatError(*vm.error(), lp->program).find("test.tg:3:"), std::string::npos);
}

// ------------------------------------------------------------------ interrupts

TEST(VM, InterruptFlagSetBeforeResumeStopsAnInfiniteLoop) {
  Program p = compile("print(\"start\");\ntry { while true { } } catch { print(\"caught\"); }\nprint(\"after\");\n");
  auto lp = linkProgram(p, standardRegistry());
  std::atomic<bool> stop{false};
  std::string out;
  VMOptions vo;
  vo.out = [&](std::string_view s) { out += s; };
  vo.interrupt = &stop;
  VM vm(lp, vo);
  vm.start(p.scriptFunction, {});
  // run a few slices first: the loop is really spinning
  RunState st = RunState::Suspended;
  for (int i = 0; i < 5; ++i) {
    st = vm.resume(10000);
    ASSERT_EQ(st, RunState::Suspended);
  }
  stop.store(true);
  st = vm.resume(10000);
  ASSERT_EQ(st, RunState::Failed);
  ASSERT_TRUE(vm.error());
  EXPECT_EQ(vm.error()->category, "tgInterrupt");
  vm.flushOutput();
  EXPECT_EQ(out, "start\n");  // neither the catch nor the code after it ran
}

TEST(VM, InterruptFromAnotherThreadStopsRunProgram) {
  Program p = compile(
      "func spin() { while true { } }\n"
      "try { spin(); } catch as e { print(\"caught\", e); }\n"
      "print(\"after\");\n");
  std::atomic<bool> stop{false};
  std::string out, err;
  RunOptions ro;
  ro.out = [&](std::string_view s) { out += s; };
  ro.err = [&](std::string_view s) { err += s; };
  ro.interrupt = &stop;
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop.store(true);
  });
  auto t0 = std::chrono::steady_clock::now();
  int code = runProgram(p, ro);
  auto elapsed = std::chrono::steady_clock::now() - t0;
  setter.join();
  EXPECT_EQ(code, 1);
  EXPECT_EQ(out, "");
  EXPECT_NE(err.find("tgInterrupt"), std::string::npos) << err;
  EXPECT_LT(elapsed, std::chrono::seconds(20));
}

TEST(VM, InterruptStopsAParforBody) {
  Program p = compile(
      "import \"data/array\" as arrays;\n"
      "array<int,1> a = arrays::zeros(\"int\", [4]);\n"
      "parfor i from 0 to 4 { int k = 0; while k >= 0 { k = k + 1; if k > 1000000000 { k = 0; } } a[i] = k; }\n"
      "print(\"done\");\n");
  std::atomic<bool> stop{false};
  std::string out, err;
  RunOptions ro;
  ro.threads = 4;
  ro.out = [&](std::string_view s) { out += s; };
  ro.err = [&](std::string_view s) { err += s; };
  ro.interrupt = &stop;
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop.store(true);
  });
  int code = runProgram(p, ro);
  setter.join();
  EXPECT_EQ(code, 1);
  EXPECT_EQ(out, "");
  EXPECT_NE(err.find("tgInterrupt"), std::string::npos) << err;
}

// ------------------------------------------------------------------ parfor

const char* kParforProgram = R"(
import "data/array" as arrays;
import "math" as math;
func weight(int i) -> double { return math::sqrt(i * 1.0) + i % 5; }
int n = 5000;
array<double,1> a = arrays::zeros("double", [n]);
array<int,1> b = arrays::zeros("int", [n]);
array<double,2> m = arrays::zeros("double", [40, 30]);
parfor i from 0 to n { a[i] = weight(i) * 0.5; }
parfor i from 0 through n - 1 by 3 { b[i] = i * i % 1000; }
parfor i from n - 1 to -1 by -2 { b[i] = b[i] + 1; }
parfor k from 0 to 40 * 30 when (k >= 0) { m[k / 30, k % 30] = (k / 30) * 100 + k % 30; }
func inner(array<double,1> out) {
  double scale = 2.0;
  parfor i from 0 to 100 { out[i] = out[i] * scale; }
}
inner(a);
double s = 0;
for i from 0 to n { s = s + a[i]; }
print(a.sum(), s, b.sum(), m.sum(), a[4999], b[3], b[4998], m[39, 29]);
)";

TEST(VM, ParforIsDeterministicAcrossThreadCounts) {
  RunResult one = run(kParforProgram, 1);
  RunResult four = run(kParforProgram, 4);
  RunResult three = run(kParforProgram, 3);
  EXPECT_EQ(one.code, 0) << one.err;
  EXPECT_EQ(four.code, 0) << four.err;
  ASSERT_FALSE(one.out.empty());
  EXPECT_EQ(one.out, four.out);
  EXPECT_EQ(one.out, three.out);
  // sanity-check some values against a serial computation
  RunResult serial = run(R"(
int n = 5000;
int bs = 0;
for i from 0 through n - 1 by 3 { bs = bs + i * i % 1000; }
for i from n - 1 to -1 by -2 { bs = bs + 1; }
print(bs, 39 * 100 + 29);
)");
  std::vector<std::string> fields;
  std::istringstream in(one.out);
  std::string f;
  while (in >> f) fields.push_back(f);
  ASSERT_EQ(fields.size(), 8u) << one.out;
  std::istringstream sin(serial.out);
  std::string bs, mlast;
  sin >> bs >> mlast;
  EXPECT_EQ(fields[2], bs);
  EXPECT_EQ(fields[7], mlast);
}

TEST(VM, ParforErrorsPropagate) {
  const char* src =
      "import \"data/array\" as arrays;\n"
      "array<int,1> a = arrays::zeros(\"int\", [10]);\n"
      "try { parfor i from 0 to 20 { a[i] = i; } } catch tgBoundsError as e { print(\"caught\", e.category()); }\n"
      "try { parfor i from 0 to 10 by 0 { a[i] = i; } } catch tgValueError as e { print(e.message()); }\n";
  for (int t : {1, 4}) {
    RunResult r = run(src, t);
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.out, "caught tgBoundsError\nfor step must not be zero\n") << "threads=" << t;
  }
}

// ------------------------------------------------------------------ cached functions

TEST(VM, CachedFunctionsMemoiseByArguments) {
  RunResult r = run(
      "int calls = 0;\n"
      "func cached sq(int n) -> int { calls = calls + 1; return n * n; }\n"
      "print(sq(3), sq(3), sq(4), sq(3), sq(4));\n"
      "print(calls);\n"
      "int plain = 0;\n"
      "func nocache(int n) -> int { plain = plain + 1; return n; }\n"
      "print(nocache(1) + nocache(1), plain);\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "9 9 16 9 16\n2\n2 2\n");
}

TEST(VM, CachedRecursionRunsOncePerArgument) {
  RunResult r = run(
      "int calls = 0;\n"
      "func cached fib(int n) -> int {\n"
      "  calls = calls + 1;\n"
      "  if n < 2 { return n; }\n"
      "  return fib(n - 1) + fib(n - 2);\n"
      "}\n"
      "print(fib(90), calls);\n"
      "print(fib(90), fib(50), calls);\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "2880067194370816120 91\n2880067194370816120 12586269025 91\n");
}

TEST(VM, CachedKeysUseConvertedArgumentsAndAllParameters) {
  RunResult r = run(
      "int calls = 0;\n"
      "func cached h(double x) -> double { calls = calls + 1; return x * 2; }\n"
      "print(h(2), h(2.0), calls);\n"
      "func cached two(int a, string b) -> string { calls = calls + 1; return b + a; }\n"
      "print(two(1, \"x\"), two(1, \"y\"), two(1, \"x\"), two(2, \"x\"), calls);\n"
      "func cached f(int a) -> int { calls = calls + 1; return a; }\n"
      "func cached g(int a) -> int { calls = calls + 1; return a + 1; }\n"
      "print(f(1), g(1), calls);\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "4 4 1\nx1 y1 x1 x2 4\n1 2 6\n");
}

TEST(VM, CachedFunctionThatThrowsIsNotCached) {
  RunResult r = run(
      "int calls = 0;\n"
      "func cached f(int a) -> int { calls = calls + 1; if a < 0 { throw tgValueError(\"neg\"); } return a; }\n"
      "try { f(-1); } catch { print(\"e1\"); }\n"
      "try { f(-1); } catch { print(\"e2\"); }\n"
      "print(f(5), f(5), calls);\n");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "e1\ne2\n5 5 3\n");
}

// ------------------------------------------------------------------ memory

long vmRssKb() {
  std::ifstream in("/proc/self/status");
  if (!in) return -1;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  return -1;
}

const char* kTempArrays =
    "import \"data/array\" as arrays;\n"
    "double total = 0;\n"
    "for i from 0 to 1000000 {\n"
    "  array<double,1> a = arrays::zeros(\"double\", [100]);\n"
    "  a[i % 100] = 1.0;\n"
    "  total = total + a.sum();\n"
    "}\n"
    "print(total);\n";

TEST(VM, MillionTemporaryArraysComplete) {
  RunResult r = run(kTempArrays);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "1000000\n");
}

TEST(VM, MillionTemporaryArraysStayUnder200MB) {
  if (vmRssKb() < 0) GTEST_SKIP() << "/proc/self/status not available";
  Program p = compile(kTempArrays);
  long before = vmRssKb();
  std::string out;
  RunOptions ro;
  ro.out = [&](std::string_view s) { out += s; };
  ASSERT_EQ(runProgram(p, ro), 0);
  long after = vmRssKb();
  EXPECT_EQ(out, "1000000\n");
  EXPECT_LT(after - before, 200L * 1024) << "RSS grew by " << (after - before) / 1024 << " MB";
}

// Temporaries made by literals ([100], [1, "a"], {"k": 1}) must be freed like any other.
TEST(VM, LiteralTemporariesAreFreed) {
  // BUG: with the computed-goto dispatch (TG_COMPUTED_GOTO), `NEXT` is `goto *label`, and
  // GCC does not run destructors of block-scope objects on a computed goto. The `Ref`
  // locals of BUILD_ARRAY / BUILD_VECTOR / BUILD_TABLE in vm/interpreter.cpp
  // (`auto a = makeArray(...); *sp++ = a.value(); NEXT;`) are never released, so every
  // array/collection/table literal leaks (valgrind: "definitely lost ... makeArray").
  // Reproducer: `int n = 0; for i from 0 to 1000000 { n = n + [100].size(); } print(n);`
  // peaks at ~208 MB RSS (~190 bytes per iteration) instead of ~20 MB. The 200 MB test
  // above only just passes because the leaked `[100]` is small next to its limit.
  if (vmRssKb() < 0) GTEST_SKIP() << "/proc/self/status not available";
  for (const char* lit : {"[100]", "[1, \"a\"]", "{\"k\": 1}"}) {
    std::string src = std::string("int n = 0;\nfor i from 0 to 1000000 {\n  n = n + ") + lit +
                      ".size();\n}\nprint(n);\n";
    Program p = compile(src);
    long before = vmRssKb();
    std::string out;
    RunOptions ro;
    ro.out = [&](std::string_view s) { out += s; };
    ASSERT_EQ(runProgram(p, ro), 0);
    long after = vmRssKb();
    EXPECT_LT(after - before, 32L * 1024) << lit << ": RSS grew by " << (after - before) / 1024 << " MB";
  }
}

}  // namespace

// The default memory cap leaves a quarter of the available memory as headroom (a cap at
// the full RAM let the kernel's OOM killer end a program before its allocation failed).
TEST(Engine, DefaultMemoryCapLeavesHeadroom) {
  const uint64_t GiB = uint64_t{1} << 30;
  EXPECT_EQ(tg::defaultMemoryCap(24 * GiB, 20 * GiB), 15 * GiB);  // 3/4 of MemAvailable
  EXPECT_EQ(tg::defaultMemoryCap(16 * GiB, 0), 12 * GiB);         // unknown: 3/4 of RAM
  EXPECT_EQ(tg::defaultMemoryCap(16 * GiB, 32 * GiB), 12 * GiB);  // never above RAM
  EXPECT_EQ(tg::defaultMemoryCap(2 * GiB, GiB / 2), GiB);         // at least 1 GiB
}
