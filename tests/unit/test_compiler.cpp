// Compiler: typed and fused opcode selection, counted loops, constant folding, dead code,
// the source map, and .tgb round trips of compiled programs.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>
#include <string>
#include <vector>

#include "api/engine.h"
#include "bytecode/bytecode.h"
#include "bytecode/disasm.h"
#include "bytecode/opcodes.h"
#include "bytecode/tgb.h"
#include "bytecode/verifier.h"

namespace {

using namespace tg;

struct Insn {
  int pc;
  Op op;
  std::vector<int32_t> operands;
  std::string name() const { return opInfo(op).name; }
};

// Decodes a function's code; fails the test if the stream is malformed.
std::vector<Insn> decode(const FunctionProto& f) {
  std::vector<Insn> out;
  size_t pc = 0;
  while (pc < f.code.size()) {
    int32_t w = f.code[pc];
    if (w < 0 || w >= static_cast<int32_t>(Op::COUNT_)) {
      ADD_FAILURE() << f.name << ": bad opcode " << w << " at " << pc;
      return out;
    }
    Insn in{static_cast<int>(pc), static_cast<Op>(w), {}};
    int n = opOperandCount(in.op);
    if (pc + 1 + n > f.code.size()) {
      ADD_FAILURE() << f.name << ": truncated " << in.name() << " at " << pc;
      return out;
    }
    in.operands.assign(f.code.begin() + pc + 1, f.code.begin() + pc + 1 + n);
    out.push_back(in);
    pc += 1 + n;
  }
  return out;
}

Program compile(const std::string& src, bool optimize = true) {
  BuildOptions o;
  o.optimize = optimize;
  BuildResult r = buildSource("test.tg", src, o);
  EXPECT_TRUE(r.ok()) << src << "\n" << r.formatDiagnostics(true);
  return r.program;
}

const FunctionProto* findFunction(const Program& p, const std::string& name) {
  for (const FunctionProto& f : p.functions)
    if (f.name == name) return &f;
  ADD_FAILURE() << "no function " << name;
  return nullptr;
}

const FunctionProto& script(const Program& p) { return p.functions.at(p.scriptFunction); }

std::multiset<std::string> opNames(const FunctionProto& f) {
  std::multiset<std::string> s;
  for (const Insn& in : decode(f)) s.insert(in.name());
  return s;
}

bool hasOp(const FunctionProto& f, const std::string& name) { return opNames(f).count(name) > 0; }

bool hasAny(const FunctionProto& f, const std::set<std::string>& names) {
  for (const std::string& n : opNames(f))
    if (names.count(n)) return true;
  return false;
}

std::string listing(const FunctionProto& f) {
  std::string s = f.name + ":";
  for (const Insn& in : decode(f)) {
    s += " " + in.name();
    for (int32_t o : in.operands) s += " " + std::to_string(o);
    s += ";";
  }
  return s;
}

bool pushesInt(const FunctionProto& f, int64_t v) {
  for (const Insn& in : decode(f))
    if (in.op == Op::PUSH_INT && in.operands[0] == v) return true;
  return false;
}

std::string run(const Program& p, int* code = nullptr, std::string* err = nullptr) {
  std::string out, e;
  RunOptions ro;
  ro.out = [&](std::string_view s) { out += s; };
  ro.err = [&](std::string_view s) { e += s; };
  int c = runProgram(p, ro);
  if (code) *code = c;
  if (err) *err = e;
  return out;
}

// Every form of "int +" the code generator may pick, plain or fused.
const std::set<std::string> kIntAdd = {"ADD_I", "ADD_LL_I", "ADD_LK_I", "INC_LOCAL_I", "ADD_TO_LOCAL_I",
                                       "ADD_LOCAL_TO_LOCAL_I"};
const std::set<std::string> kDoubleOps = {"ADD_D", "ADD_LL_D", "ADD_TO_LOCAL_D", "ADD_LOCAL_TO_LOCAL_D",
                                          "SUB_D", "SUB_LL_D", "MUL_D", "MUL_LL_D", "LT_D"};
const std::set<std::string> kGeneric = {"BINARY", "UNARY", "CHECK_TYPE", "INDEX_GET", "INDEX_SET",
                                        "INDEX_GET_L", "INDEX_SET_L"};

// ------------------------------------------------------------------ typed opcodes

TEST(Compiler, IntAdditionUsesATypedIntOpcode) {
  Program p = compile(
      "func add(int a, int b) -> int { return a + b; }\n"
      "func inc(int a) -> int { return a + 1; }\n"
      "func acc(int n) -> int { int t = 0; int i = 0; while i < n { t = t + i; i = i + 1; } return t; }\n"
      "int g = 1;\n"
      "func glob(int a) -> int { return g + a; }\n");
  for (const char* fn : {"add", "inc", "acc", "glob"}) {
    const FunctionProto* f = findFunction(p, fn);
    ASSERT_TRUE(f);
    EXPECT_TRUE(hasAny(*f, kIntAdd)) << listing(*f);
    EXPECT_FALSE(hasAny(*f, kGeneric)) << listing(*f);
    EXPECT_FALSE(hasAny(*f, kDoubleOps)) << listing(*f);
    EXPECT_FALSE(hasOp(*f, "I2D")) << listing(*f);
  }
  EXPECT_EQ(run(compile("func add(int a, int b) -> int { return a + b; }\nprint(add(40, 2));\n")), "42\n");
}

// Top-level variables that only top-level code uses are script locals: the same typed and
// fused opcodes as in a function, no global slot. Names a function or test mentions stay
// globals (shared), as do module variables.
TEST(Compiler, TopLevelVariablesOnlyTheScriptUsesAreLocals) {
  Program p = compile(
      "int s = 0;\n"
      "double d = 0.5;\n"
      "for i from 0 to 10 { s = s + i; d = d * 2.0; }\n"
      "print(s, d);\n");
  EXPECT_TRUE(p.globals.empty());
  EXPECT_FALSE(hasAny(script(p), {"LOAD_GLOBAL", "STORE_GLOBAL"})) << listing(script(p));
  EXPECT_TRUE(hasAny(script(p), kIntAdd)) << listing(script(p));
  EXPECT_EQ(run(p), "45 512\n");

  Program q = compile(
      "int g = 1;\n"
      "int h = 2;\n"
      "func f() -> int { return g; }\n"
      "test \"t\" { print(h); }\n"
      "g = g + 4;\n"
      "int local = f() * 10;\n"
      "print(local);\n");
  ASSERT_EQ(q.globals.size(), 2u);
  EXPECT_EQ(q.globals[0].name, "g");
  EXPECT_EQ(q.globals[1].name, "h");
  EXPECT_TRUE(hasOp(script(q), "STORE_GLOBAL")) << listing(script(q));
  EXPECT_TRUE(hasOp(script(q), "ADD_TO_GLOBAL_I")) << listing(script(q));  // g = g + 4
  EXPECT_EQ(run(q), "50\n");

  Program r = compile(
      "double t = 0.5;\n"
      "func f(int i) { t = t + i; }\n"
      "for i from 0 to 4 { f(i); t = t + 0.25; }\n"
      "print(t);\n");
  const FunctionProto* f = findFunction(r, "f");
  ASSERT_TRUE(f);
  EXPECT_TRUE(hasOp(*f, "ADD_TO_GLOBAL_D")) << listing(*f);
  EXPECT_TRUE(hasOp(script(r), "ADD_TO_GLOBAL_D")) << listing(script(r));
  EXPECT_EQ(run(r), "7.5\n");
}

TEST(Compiler, DoubleComparisonUsesLT_D) {
  Program p = compile(
      "func lt(double a, double b) -> bool { return a < b; }\n"
      "func mixed(int a, double b) -> bool { return a < b; }\n");
  const FunctionProto* lt = findFunction(p, "lt");
  ASSERT_TRUE(lt);
  EXPECT_TRUE(hasOp(*lt, "LT_D")) << listing(*lt);
  EXPECT_FALSE(hasOp(*lt, "LT_I")) << listing(*lt);
  EXPECT_FALSE(hasAny(*lt, kGeneric)) << listing(*lt);
  // int < double promotes the int operand, then compares as doubles
  const FunctionProto* mixed = findFunction(p, "mixed");
  ASSERT_TRUE(mixed);
  EXPECT_TRUE(hasOp(*mixed, "I2D")) << listing(*mixed);
  EXPECT_TRUE(hasOp(*mixed, "LT_D")) << listing(*mixed);
}

TEST(Compiler, OtherTypedScalarOps) {
  Program p = compile(
      "func lti(int a, int b) -> bool { return a < b; }\n"
      "func muld(double a, double b) -> double { return a * b - a / b; }\n"
      "func negi(int a) -> int { return -a; }\n"
      "func eqb(bool a, bool b) -> bool { return a == b && !a; }\n"
      "func powd(double a) -> double { return a ** 2.0; }\n");
  EXPECT_TRUE(hasAny(*findFunction(p, "lti"), {"LT_I", "JUMP_IF_NOT_LT_LL_I"}));
  EXPECT_FALSE(hasOp(*findFunction(p, "lti"), "LT_D"));
  const FunctionProto* muld = findFunction(p, "muld");
  EXPECT_TRUE(hasAny(*muld, {"MUL_D", "MUL_LL_D"})) << listing(*muld);
  EXPECT_TRUE(hasOp(*muld, "DIV_D")) << listing(*muld);
  EXPECT_TRUE(hasAny(*muld, {"SUB_D", "SUB_LL_D"})) << listing(*muld);
  EXPECT_FALSE(hasAny(*muld, kGeneric)) << listing(*muld);
  EXPECT_TRUE(hasOp(*findFunction(p, "negi"), "NEG_I"));
  EXPECT_TRUE(hasOp(*findFunction(p, "eqb"), "EQ_B"));
  EXPECT_TRUE(hasOp(*findFunction(p, "eqb"), "NOT"));
  EXPECT_TRUE(hasOp(*findFunction(p, "powd"), "POW_D"));
}

TEST(Compiler, TypedArrayElementAccess) {
  Program p = compile(
      "func getd(array<double,1> a, int i) -> double { return a[i + 0]; }\n"
      "func getd2(array<double,2> a, int i) -> double { return a[i, 0]; }\n"
      "func seti(array<int,1> a, int i) { a[i] = 3; }\n"
      "func getb(array<bool,1> a) -> bool { return a[0]; }\n"
      "func setd(array<double,1> a) { a[0] = 1; }\n");
  const FunctionProto* getd = findFunction(p, "getd");
  EXPECT_TRUE(hasOp(*getd, "ALOAD_D")) << listing(*getd);
  EXPECT_FALSE(hasAny(*getd, kGeneric)) << listing(*getd);
  // two subscripts on a local array: the local-container form, no load of the array, no
  // CHECK_TYPE on the element (its type is known)
  const FunctionProto* getd2 = findFunction(p, "getd2");
  EXPECT_TRUE(hasOp(*getd2, "INDEX_GET_LN")) << listing(*getd2);
  EXPECT_FALSE(hasAny(*getd2, kGeneric)) << listing(*getd2);
  for (const Insn& in : decode(*getd2))
    if (in.op == Op::INDEX_GET_LN) EXPECT_EQ(in.operands[1], 2);
  {  // typed store: ASTORE_I, or the fused local-array / local-index form
    const FunctionProto* seti = findFunction(p, "seti");
    EXPECT_TRUE(hasOp(*seti, "ASTORE_I") || hasOp(*seti, "ASTORE_LL_I")) << listing(*seti);
  }
  EXPECT_TRUE(hasOp(*findFunction(p, "getb"), "ALOAD_B"));
  const FunctionProto* setd = findFunction(p, "setd");
  EXPECT_TRUE(hasOp(*setd, "ASTORE_D")) << listing(*setd);
  // the int literal stored into a double array is converted at compile time or by I2D
  EXPECT_FALSE(hasAny(*setd, kGeneric)) << listing(*setd);

  // a local-array / local-index read may use a fused load, but stays a double load
  Program q = compile("func get(array<double,1> a, int i) -> double { return a[i]; }\n");
  const FunctionProto* get = findFunction(q, "get");
  bool typed = false;
  for (const Insn& in : decode(*get)) {
    std::string n = in.name();
    if (n.rfind("ALOAD", 0) == 0 && n.back() == 'D') typed = true;
  }
  EXPECT_TRUE(typed) << listing(*get);
  EXPECT_FALSE(hasAny(*get, kGeneric)) << listing(*get);
}

TEST(Compiler, StringAppendToALocalIsOneOpcode) {
  Program p = compile("func f(int n) -> string { string s = \"\"; for i from 0 to n { s = s + \"x\"; } return s; }\n");
  const FunctionProto* f = findFunction(p, "f");
  ASSERT_TRUE(f);
  EXPECT_TRUE(hasOp(*f, "CONCAT_TO_LOCAL")) << listing(*f);
  EXPECT_FALSE(hasOp(*f, "CONCAT")) << listing(*f);
}

TEST(Compiler, DynamicValuesUseGenericOpsAndChecks) {
  Program p = compile(
      "func f(collection c) -> int { int x = c[0]; return x; }\n"
      "func g(string a, string b) -> bool { return a < b; }\n");
  const FunctionProto* f = findFunction(p, "f");
  EXPECT_TRUE(hasOp(*f, "INDEX_GET_L")) << listing(*f);
  EXPECT_TRUE(hasOp(*f, "CHECK_TYPE")) << listing(*f);
  EXPECT_FALSE(hasOp(*findFunction(p, "g"), "LT_I"));
  EXPECT_FALSE(hasOp(*findFunction(p, "g"), "LT_D"));
}

// ------------------------------------------------------------------ loops

void expectCountedLoop(const FunctionProto& f, const std::string& prep, const std::string& loop) {
  std::vector<Insn> code = decode(f);
  auto isAt = [&](int pc) {
    if (pc == static_cast<int>(f.code.size())) return true;
    for (const Insn& in : code)
      if (in.pc == pc) return true;
    return false;
  };
  int prepPc = -1, loopPc = -1;
  const Insn* prepI = nullptr;
  const Insn* loopI = nullptr;
  for (const Insn& in : code) {
    if (in.name() == prep) { prepPc = in.pc; prepI = &in; }
    if (in.name() == loop) { loopPc = in.pc; loopI = &in; }
  }
  ASSERT_GE(prepPc, 0) << "no " << prep << " in " << listing(f);
  ASSERT_GE(loopPc, 0) << "no " << loop << " in " << listing(f);
  EXPECT_LT(prepPc, loopPc);
  // same loop variable; var, limit and step are three consecutive locals
  EXPECT_EQ(prepI->operands[0], loopI->operands[0]);
  EXPECT_LT(prepI->operands[0] + 2, f.numLocals);
  // FOR_PREP skips past FOR_LOOP; FOR_LOOP jumps back to the body right after FOR_PREP
  int loopEnd = loopPc + 1 + opOperandCount(loopI->op);
  EXPECT_EQ(prepI->operands[1], loopEnd) << listing(f);
  EXPECT_EQ(loopI->operands[1], prepPc + 1 + opOperandCount(prepI->op)) << listing(f);
  EXPECT_TRUE(isAt(prepI->operands[1]));
  EXPECT_TRUE(isAt(loopI->operands[1]));
}

TEST(Compiler, CountedLoopsUseForPrepAndForLoop) {
  Program p = compile(
      "func excl(int n) -> int { int t = 0; for i from 0 to n { t = t + i; } return t; }\n"
      "func incl(int n) -> int { int t = 0; for i from 0 through n by 2 { t = t + i; } return t; }\n"
      "func dbl() -> double { double t = 0; for x from 0.0 to 1.0 by 0.25 { t = t + x; } return t; }\n"
      "func dbli() -> double { double t = 0; for x from 0 through 2.0 { t = t + x; } return t; }\n");
  expectCountedLoop(*findFunction(p, "excl"), "FOR_PREP", "FOR_LOOP");
  expectCountedLoop(*findFunction(p, "incl"), "FOR_PREP_INCL", "FOR_LOOP_INCL");
  expectCountedLoop(*findFunction(p, "dbl"), "FOR_PREP_D", "FOR_LOOP_D");
  expectCountedLoop(*findFunction(p, "dbli"), "FOR_PREP_INCL_D", "FOR_LOOP_INCL_D");
  EXPECT_FALSE(hasOp(*findFunction(p, "excl"), "JUMP")) << listing(*findFunction(p, "excl"));
}

TEST(Compiler, CountedLoopsRunCorrectly) {
  Program p = compile(
      "int t = 0;\n"
      "for i from 0 to 10 { t = t + i; }\n"
      "for i from 10 to 0 by -3 { t = t + i * 100; }\n"
      "for i from 0 through 4 by 2 { t = t + i * 10000; }\n"
      "for i from 5 to 5 { t = t + 1000000; }\n"
      "double d = 0;\n"
      "for x from 0.0 through 1.0 by 0.25 { d = d + x; }\n"
      "print(t, d);\n");
  // 45 + (10+7+4+1)*100 + (0+2+4)*10000, empty loop adds nothing
  EXPECT_EQ(run(p), "62245 2.5\n");
}

// ------------------------------------------------------------------ optimisation

TEST(Compiler, ConstantFoldingDependsOnOptimize) {
  const char* src = "print(2 * 3 + 1);\n";
  Program opt = compile(src, true);
  EXPECT_TRUE(pushesInt(script(opt), 7)) << listing(script(opt));
  EXPECT_FALSE(hasOp(script(opt), "MUL_I")) << listing(script(opt));
  EXPECT_FALSE(hasAny(script(opt), kIntAdd)) << listing(script(opt));

  Program raw = compile(src, false);
  EXPECT_TRUE(hasOp(script(raw), "MUL_I")) << listing(script(raw));
  EXPECT_FALSE(pushesInt(script(raw), 7)) << listing(script(raw));

  EXPECT_EQ(run(opt), "7\n");
  EXPECT_EQ(run(raw), "7\n");
}

TEST(Compiler, ConstantFoldingOfOtherOperators) {
  Program p = compile(
      "print(-7 / 2, -7 % 3, 2 ** 10, 1.5 * 2.0, 1 < 2, !true, 9223372036854775807 + 1);\n");
  const FunctionProto& s = script(p);
  // (`**` is deliberately left to the VM: optimizer.cpp keeps one integer-power implementation)
  EXPECT_FALSE(hasAny(s, {"DIV_I", "MOD_I", "MUL_D", "LT_I", "NOT", "NEG_I", "ADD_I"})) << listing(s);
  EXPECT_TRUE(pushesInt(s, -3)) << listing(s);
  EXPECT_TRUE(pushesInt(s, -1)) << listing(s);
  // folding follows the run-time semantics
  EXPECT_EQ(run(p), "-3 -1 1024 3 true false -9223372036854775808\n");
  EXPECT_EQ(run(compile("print(-7 / 2, -7 % 3, 2 ** 10, 1.5 * 2.0, 1 < 2, !true, 9223372036854775807 + 1);\n", false)),
            "-3 -1 1024 3 true false -9223372036854775808\n");
}

TEST(Compiler, DivisionByLiteralZeroIsNotFolded) {
  Program p = compile("try { print(1 / 0); } catch tgValueError as e { print(e.message()); }\n");
  EXPECT_TRUE(hasOp(script(p), "DIV_I")) << listing(script(p));
  EXPECT_EQ(run(p), "integer division by zero\n");
  p = compile("try { print(5 % 0); } catch tgValueError as e { print(e.message()); }\n");
  EXPECT_TRUE(hasOp(script(p), "MOD_I")) << listing(script(p));
  EXPECT_EQ(run(p), "integer division by zero\n");
}

TEST(Compiler, DeadCodeAfterReturnIsNotEmittedWhenOptimizing) {
  Program p = compile(
      "func dead() -> int { return 1; print(\"after return\"); }\n"
      "func loop() { for i from 0 to 3 { break; print(\"after break\"); } }\n"
      "func thrower() { throw tgValueError(\"x\"); print(\"after throw\"); }\n"
      "func branch() { if false { print(\"never\"); } while false { print(\"nope\"); } }\n",
      true);
  for (const char* fn : {"dead", "loop", "thrower", "branch"}) {
    const FunctionProto* f = findFunction(p, fn);
    ASSERT_TRUE(f);
    EXPECT_FALSE(hasOp(*f, "PRINT")) << listing(*f);
  }
  // the unreachable strings are not even in the constant pool
  for (const Constant& c : p.constants) {
    EXPECT_NE(c.s, "never");
    EXPECT_NE(c.s, "after return");
  }
  // without optimisation the constant-false branch is compiled
  Program raw = compile("func branch() { if false { print(\"never\"); } }\n", false);
  EXPECT_TRUE(hasOp(*findFunction(raw, "branch"), "PRINT")) << listing(*findFunction(raw, "branch"));
}

TEST(Compiler, OptimizedAndUnoptimizedProgramsAgree) {
  const char* src = R"(
func f(int n) -> int {
  int t = 0;
  for i from 0 to n when (i % 3 != 0) { t = t + i * 2 - 1; }
  if 2 > 1 { t = t + 1000; } else { t = 0; }
  return t;
}
double d = 1.5 * 4 - 2 ** 2 / 4.0;
print(f(10), d, 10 / 3, 10 % 3, 1 + 2 * 3 ** 2, "s" + (1 + 2));
)";
  std::string a = run(compile(src, true));
  std::string b = run(compile(src, false));
  EXPECT_EQ(a, b);
  EXPECT_EQ(a, "1048 5 3 1 19 s3\n");  // 2*(1+2+4+5+7+8) - 6 + 1000
}

// ------------------------------------------------------------------ source map

const char* kSourceMapProgram =
    "func sq(int x) -> int {\n"
    "  return x * x;\n"
    "}\n"
    "special P { int v = 1; func get() -> int { return self.v; } }\n"
    "special Q { int w; func init(int w0) { self.w = w0; } }\n"
    "int total = 0;\n"
    "for i from 0 to 4 {\n"
    "  total = total + sq(i);\n"
    "}\n"
    "P p = P();\n"
    "Q q = Q(2);\n"
    "print(total, p.get(), q);\n"
    "parfor i from 0 to 2 { int k = i; }\n"
    "test \"t\" { print(1); }\n";
const int kSourceMapLines = 14;

bool isConstructor(const Program& p, const FunctionProto& f) {
  for (const SpecialProto& s : p.specials)
    if (s.name == f.name) return true;
  return false;
}

// Every instruction start is covered by a loc entry with a real line.
void expectFullyMapped(const Program& p, const FunctionProto& f) {
  if (f.code.empty()) return;
  ASSERT_FALSE(f.locs.empty()) << f.name << " has no source locations";
  EXPECT_EQ(f.locs.front().pc, 0) << f.name << ": the first instruction has no location";
  for (size_t k = 0; k < f.locs.size(); ++k) {
    const SourceLoc& l = f.locs[k];
    EXPECT_GE(l.line, 1) << f.name << " loc " << k;
    EXPECT_LE(l.line, kSourceMapLines) << f.name << " loc " << k;
    EXPECT_GE(l.col, 1) << f.name << " loc " << k;
    EXPECT_GE(l.file, 0);
    EXPECT_LT(l.file, static_cast<int>(p.files.size()));
    EXPECT_LT(l.pc, static_cast<int>(f.code.size())) << f.name;
    if (k) EXPECT_LE(f.locs[k - 1].pc, l.pc) << f.name << ": locs not sorted";
  }
  for (const Insn& in : decode(f)) {
    const SourceLoc* best = nullptr;
    for (const SourceLoc& l : f.locs)
      if (l.pc <= in.pc) best = &l;
    ASSERT_TRUE(best) << f.name << " pc " << in.pc << " (" << in.name() << ") has no location";
    EXPECT_GE(best->line, 1) << f.name << " pc " << in.pc;
  }
}

TEST(Compiler, EveryInstructionMapsToASourceLine) {
  for (bool opt : {true, false}) {
    Program p = compile(kSourceMapProgram, opt);
    int checked = 0;
    for (const FunctionProto& f : p.functions) {
      if (isConstructor(p, f)) continue;  // see SynthesizedConstructorsMapToASourceLine
      expectFullyMapped(p, f);
      ++checked;
    }
    EXPECT_GE(checked, 5);  // sq, P.get, Q.init, <script>, the test, the parfor body
  }
}

TEST(Compiler, SynthesizedConstructorsMapToASourceLine) {
  // BUG: the constructor the compiler synthesises for a special has no location for its
  // first instructions (NEW_SPECIAL, STORE_LOCAL self): for `special P { int v = 1; }`
  // locs start at pc 4, and for `special Q { int w; }` (no initialisers) there are no
  // locs at all; FunctionProto::line is 0 too. See `tglang disasm` on
  // `special Q { int w; }  Q q = Q();` -- "func Q ... ; F1 at x.tg:0" with no source line.
  Program p = compile(kSourceMapProgram);
  for (const FunctionProto& f : p.functions)
    if (isConstructor(p, f)) {
      expectFullyMapped(p, f);
      EXPECT_GE(f.line, 1) << f.name;
    }
}

int lineOf(const FunctionProto& f, int pc) {
  int line = -1;
  for (const SourceLoc& l : f.locs)
    if (l.pc <= pc) line = l.line;
  return line;
}

TEST(Compiler, SourceMapPointsAtTheRightLines) {
  Program p = compile(
      "int a = 1;\n"
      "print(a);\n"
      "func f(array<double,1> v) -> double {\n"
      "  double s = 0;\n"
      "  s = v[0];\n"
      "  return s;\n"
      "}\n"
      "print(a, a);\n");
  const FunctionProto& s = script(p);
  std::vector<int> printLines;
  for (const Insn& in : decode(s))
    if (in.op == Op::PRINT) printLines.push_back(lineOf(s, in.pc));
  EXPECT_EQ(printLines, (std::vector<int>{2, 8}));
  const FunctionProto* f = findFunction(p, "f");
  ASSERT_TRUE(f);
  for (const Insn& in : decode(*f)) {
    if (in.name().rfind("ALOAD", 0) == 0) EXPECT_EQ(lineOf(*f, in.pc), 5);
    if (in.op == Op::RETURN) EXPECT_EQ(lineOf(*f, in.pc), 6);
  }
  EXPECT_EQ(f->line, 3);
}

TEST(Compiler, CompiledProgramsVerify) {
  Program p = compile(R"(
special R { double w; func init(double w0) { self.w = w0; } func area() -> double { return self.w * 2.0; } }
func cached fib(int n) -> int { if n < 2 { return n; } return fib(n - 1) + fib(n - 2); }
collection c = [1, "a"];
table t = {"k": 1};
R r = R(2.0);
try { throw tgValueError("x"); } catch tgValueError as e { print(e); }
for (i, v) : enumerate(c) { print(i, v); }
for k : t { print(k); }
print(fib(10), r.area(), [1.0, 2.0 @ 3.0, 4.0], [1, 2, 3, 4] with (2|2));
func main() -> int { return 3; }
)");
  EXPECT_NO_THROW(verifyProgram(p));
  EXPECT_GE(p.mainFunction, 0);
  EXPECT_FALSE(disassemble(p, true).empty());
}

// ------------------------------------------------------------------ .tgb

const char* kRoundTripSource = R"(
import "math" as math;
import "data/array" as arrays;
special Rect {
  double w;
  double h = 1.5;
  func init(double w0) { self.w = w0; }
  func area() -> double { return self.w * self.h; }
}
module geom { int version = 2; func circle(double r) -> double { return 3.0 * r * r; } }
func cached fib(int n) -> int { if n < 2 { return n; } return fib(n - 1) + fib(n - 2); }
func describe(int n) -> string { return "n=" + n; }
func describe(double d) -> string { return "d=" + d; }
int big = 9223372036854775807;
double neg0 = -0.0;
string text = "tab\tquote\"backslash\\";
array<double,1> a = arrays::zeros("double", [8]);
parfor i from 0 to 8 { a[i] = math::sqrt(i * 1.0); }
collection c = [1, "two", 3.5, none, [4, 5]];
table t = {"x": 1, 2: "y"};
Rect r = Rect(4.0);
print(fib(25), describe(3), describe(2.5), big, neg0, text);
print(a.sum(), c, t, r, r.area(), geom::circle(2.0), geom::version);
try { print(c[10]); } catch tgBoundsError as e { print(e.category(), e.message()); }
func main() -> int { print("main"); return 4; }
)";

TEST(Compiler, TgbRoundTripRunsIdentically) {
  Program p = compile(kRoundTripSource);
  int code1 = -1;
  std::string out1 = run(p, &code1);
  ASSERT_FALSE(out1.empty());
  EXPECT_EQ(code1, 4);
  EXPECT_NE(out1.find("75025 n=3 d=2.5 9223372036854775807 -0 tab\tquote\"backslash\\\n"), std::string::npos)
      << out1;
  EXPECT_NE(out1.find("tgBoundsError"), std::string::npos) << out1;

  std::vector<uint8_t> bytes = encodeProgram(p);
  ASSERT_TRUE(looksLikeTgb(bytes.data(), bytes.size()));
  Program q = decodeProgram(bytes);
  int code2 = -1;
  std::string out2 = run(q, &code2);
  EXPECT_EQ(out2, out1);
  EXPECT_EQ(code2, code1);

  // the decoded program is the same program
  EXPECT_EQ(q.functions.size(), p.functions.size());
  for (size_t i = 0; i < p.functions.size() && i < q.functions.size(); ++i) {
    EXPECT_EQ(q.functions[i].name, p.functions[i].name);
    EXPECT_EQ(q.functions[i].code, p.functions[i].code) << p.functions[i].name;
    EXPECT_EQ(q.functions[i].cached, p.functions[i].cached);
    EXPECT_EQ(q.functions[i].locs.size(), p.functions[i].locs.size());
  }
  EXPECT_EQ(q.constants, p.constants);
  EXPECT_EQ(q.strings, p.strings);
  EXPECT_EQ(q.natives, p.natives);
  EXPECT_EQ(q.scriptFunction, p.scriptFunction);
  EXPECT_EQ(q.mainFunction, p.mainFunction);
  // and encoding is deterministic
  EXPECT_EQ(encodeProgram(q), bytes);
}

TEST(Compiler, TgbRoundTripKeepsRuntimeErrorTraces) {
  Program p = compile(
      "func inner(int i) -> int {\n"
      "  array<int,1> a = [1, 2, 3];\n"
      "  return a[i];\n"
      "}\n"
      "print(inner(7));\n");
  int c1 = 0, c2 = 0;
  std::string e1, e2;
  std::string o1 = run(p, &c1, &e1);
  Program q = decodeProgram(encodeProgram(p));
  std::string o2 = run(q, &c2, &e2);
  EXPECT_EQ(c1, 1);
  EXPECT_EQ(c2, 1);
  EXPECT_EQ(o1, o2);
  EXPECT_EQ(e1, e2);
  EXPECT_NE(e1.find("test.tg:3:"), std::string::npos) << e1;
  EXPECT_NE(e1.find("tgBoundsError"), std::string::npos) << e1;
}

TEST(Compiler, TgbRoundTripOfTestsAndUnoptimizedCode) {
  const char* src =
      "import \"testing\" as t;\n"
      "int g = 2 * 3;\n"
      "test \"passes\" { t::assertEqual(g, 6); }\n"
      "test \"fails\" { t::assertEqual(g, 7); }\n";
  Program p = compile(src, false);
  Program q = decodeProgram(encodeProgram(p));
  auto runT = [](const Program& prog, int& code) {
    std::string out;
    RunOptions ro;
    ro.out = [&](std::string_view s) { out += s; };
    ro.err = [](std::string_view) {};
    code = runTests(prog, ro);
    return out;
  };
  int c1 = 0, c2 = 0;
  std::string o1 = runT(p, c1), o2 = runT(q, c2);
  EXPECT_EQ(o1, o2);
  EXPECT_EQ(c1, 1);
  EXPECT_EQ(c2, 1);
  EXPECT_NE(o1.find("PASS passes\n"), std::string::npos) << o1;
  EXPECT_NE(o1.find("FAIL fails\n  tgAssertionError: "), std::string::npos) << o1;
  EXPECT_NE(o1.find("1 passed, 1 failed\n"), std::string::npos) << o1;
}

TEST(Compiler, CorruptedTgbIsRejected) {
  std::vector<uint8_t> bytes = encodeProgram(compile("print(1);\n"));
  std::vector<uint8_t> cut(bytes.begin(), bytes.begin() + bytes.size() / 2);
  EXPECT_THROW(decodeProgram(cut), TgbError);
  EXPECT_FALSE(looksLikeTgb(reinterpret_cast<const uint8_t*>("print(1);"), 9));
}

}  // namespace
