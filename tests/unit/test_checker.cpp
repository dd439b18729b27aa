// Checker: name and type diagnostics (category, line, message) through buildSource, and
// that every construct of docs/language.md compiles clean.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include "api/engine.h"
#include "api/frontend_check.h"
#include "lang/source.h"

namespace {

using namespace tg;

BuildResult build(const std::string& src, BuildOptions opts = BuildOptions{}) {
  return buildSource("test.tg", src, opts);
}

std::string dump(const BuildResult& r) { return r.formatDiagnostics(true); }

void expectClean(const std::string& src, BuildOptions opts = BuildOptions{}) {
  BuildResult r = build(src, std::move(opts));
  EXPECT_TRUE(r.ok()) << "source:\n" << src << "\ndiagnostics:\n" << dump(r);
  if (r.ok()) {
    EXPECT_GE(r.program.scriptFunction, 0);
    EXPECT_FALSE(r.program.functions.empty());
  }
}

// Exactly one diagnostic, of this category, on this line, whose message contains `text`.
void expectOne(const std::string& src, const std::string& category, int line, const std::string& text,
               int col = 0) {
  BuildResult r = build(src);
  ASSERT_EQ(r.diagnostics.size(), 1u) << "source:\n" << src << "\ndiagnostics:\n" << dump(r);
  const Diagnostic& d = r.diagnostics[0];
  EXPECT_EQ(d.category, category) << dump(r);
  EXPECT_EQ(d.line, line) << dump(r);
  EXPECT_NE(d.message.find(text), std::string::npos) << "message: " << d.message;
  EXPECT_EQ(d.file, "test.tg");
  if (col) EXPECT_EQ(d.col, col) << dump(r);
}

// ------------------------------------------------------------------ names

TEST(Checker, UndefinedName) {
  expectOne("int x = 1;\nprint(y);\n", "Name error", 2, "undefined name 'y'", 7);
  expectOne("func f() -> int {\n  return zz + 1;\n}\n", "Name error", 2, "undefined name 'zz'", 10);
  // functions never see their callers' locals
  expectOne("func f() -> int { return local; }\nfunc g() -> int { int local = 1; return f(); }\n",
            "Name error", 1, "undefined name 'local'");
  // a variable declared in a block is gone after it
  expectOne("if true { int inner = 1; }\nprint(inner);\n", "Name error", 2, "inner");
  // a loop variable is local to the loop
  expectOne("for i from 0 to 3 { }\nprint(i);\n", "Name error", 2, "undefined name 'i'");
}

TEST(Checker, UndefinedFunctionAndType) {
  expectOne("int u = nosuch(1);\n", "Name error", 1, "undefined function 'nosuch'");
  expectOne("int a = 1;\nWidget w;\n", "Name error", 2, "unknown type 'Widget'");
}

TEST(Checker, FormattedUndefinedNameMatchesTheDocs) {
  BuildResult r = build("int x = 1;\nprint(y);\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.formatDiagnostics(false),
            "Name error at line 2, column 7: undefined name 'y'\n"
            "print(y);\n"
            "      ^\n");
  EXPECT_EQ(r.formatDiagnostics(true).rfind("test.tg:2:7: Name error at line 2, column 7:", 0), 0u);
}

// Columns count UTF-8 code points, and the caret gets one blank per character before it.
TEST(Checker, CaretColumnAfterMultiByteText) {
  BuildResult r = build("string s = \"\xc3\xa9\xe2\x98\x83\" + y;\n");
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].col, 19);
  EXPECT_EQ(r.formatDiagnostics(false),
            "Name error at line 1, column 19: undefined name 'y'\n"
            "string s = \"\xc3\xa9\xe2\x98\x83\" + y;\n"
            "                  ^\n");
}

// Diagnostics of different passes come out in line order.
TEST(Checker, DiagnosticsSortedByLine) {
  BuildResult r = build("func f() -> int { return a; }\nint x = \"s\";\nprint(b);\n");
  ASSERT_EQ(r.diagnostics.size(), 3u);
  EXPECT_EQ(r.diagnostics[0].line, 1);
  EXPECT_EQ(r.diagnostics[1].line, 2);
  EXPECT_EQ(r.diagnostics[2].line, 3);
}

TEST(Checker, Redeclaration) {
  expectOne("int x = 1;\nint x = 2;\n", "Name error", 2, "already declared");
  expectOne("func f() {\n  int a = 1;\n  int a = 2;\n}\n", "Name error", 3, "already declared");
  expectOne("special P { int x; }\nspecial P { int y; }\n", "Name error", 2, "already declared");
  expectOne("special P {\n  int x;\n  double x;\n}\n", "Name error", 3, "already declared");
  expectOne("func f(int a) -> int { return a; }\nfunc f(int b) -> int { return b; }\n", "Name error",
            2, "already declared");
  // shadowing in an inner scope is allowed
  expectClean("int x = 1;\nif true { int x = 2; print(x); }\nprint(x);\n");
  expectClean("func f(int a) -> int { if a > 0 { int b = 1; return b; } int b = 2; return b; }\n");
  // overloads by parameter type are not redeclarations
  expectClean("func f(int a) -> int { return a; }\nfunc f(double a) -> double { return a; }\n");
}

// ------------------------------------------------------------------ conversions

TEST(Checker, DoubleToIntIsATypeError) {
  expectOne("int z = 2.5;\n", "Type error", 1, "cannot use double as int", 9);
  expectOne("int z = 0;\nz = 1.5;\n", "Type error", 2, "double");
  expectOne("func f(int a) -> int { return a; }\nprint(f(1.5));\n", "Type error", 2, "f");
  expectOne("func f() -> int {\n  return 2.5;\n}\n", "Type error", 2, "return value");
  expectOne("array<int,1> a = [1, 2];\na[0] = 1.5;\n", "Type error", 2, "double");
  expectOne("special P { int x; }\nP p = P();\np.x = 0.5;\n", "Type error", 3, "double");
  // the documented fix works
  expectClean("double d = 2.5;\nint z = d.toInt();\n");
}

TEST(Checker, IntToDoubleIsImplicit) {
  expectClean(
      "double d = 3;\n"
      "d = 4;\n"
      "func f(double x) -> double { return 1; }\n"
      "print(f(2) + d);\n"
      "array<double,1> a = [1.0, 2.0];\n"
      "a[0] = 7;\n"
      "special P { double y = 1; }\n"
      "P p = P();\n"
      "p.y = 2;\n");
}

TEST(Checker, OtherTypeMismatches) {
  expectOne("string s = 1;\n", "Type error", 1, "cannot use int as string");
  expectOne("bool b = 1 < 2 < 3;\n", "Type error", 1, "cannot compare bool and int");
  expectOne("int n = -\"s\";\n", "Type error", 1, "unary '-'");
  expectOne("bool b = !1;\n", "Type error", 1, "'!'");
  expectOne("int n = true + 1;\n", "Type error", 1, "operator");
  expectOne("func f() { }\nint w = f();\n", "Type error", 2, "none");
  expectOne("bool b = 1 && true;\n", "Type error", 1, "bool");
}

// ------------------------------------------------------------------ calls

TEST(Checker, WrongArgumentCount) {
  expectOne("func f(int a) -> int { return a; }\nf(1, 2);\n", "Type error", 2, "no function 'f' takes (int, int)");
  expectOne("func f(int a, int b) -> int { return a; }\nprint(f(1));\n", "Type error", 2, "f");
  expectOne("special P { func m(int a) -> int { return a; } }\nP p = P();\nprint(p.m());\n", "Type error",
            3, "m");
  expectOne("import \"math\" as m;\nprint(m::sqrt(1.0, 2.0));\n", "Type error", 2, "sqrt");
}

TEST(Checker, AmbiguousOverload) {
  expectOne(
      "func g(int a, double b) -> int { return 1; }\n"
      "func g(double a, int b) -> int { return 2; }\n"
      "print(g(1, 2));\n",
      "Type error", 3, "ambiguous call");
}

TEST(Checker, OverloadResolutionPrefersExactAndPromotedMatches) {
  BuildResult r = build(
      "func g(int a, double b) -> int { return 1; }\n"
      "func g(double a, int b) -> int { return 2; }\n"
      "func g(int a, int b) -> int { return 3; }\n"
      "func h(double a, double b) -> int { return 4; }\n"
      "func h(int a, double b) -> int { return 5; }\n"
      "print(g(1, 2), g(1, 2.0), g(1.0, 2), h(1, 1), h(1.0, 1));\n");
  ASSERT_TRUE(r.ok()) << dump(r);
  std::string out;
  RunOptions ro;
  ro.out = [&](std::string_view s) { out += s; };
  EXPECT_EQ(runProgram(r.program, ro), 0);
  EXPECT_EQ(out, "3 1 2 5 4\n");
}

TEST(Checker, UsingAFunctionAsAValueOrAVariableAsAFunction) {
  expectOne("func f() -> int { return 1; }\nint x = f;\n", "Type error", 2, "is a function");
  expectOne("int v = 1;\nprint(v(2));\n", "Type error", 2, "is a variable");
}

// ------------------------------------------------------------------ conditions

TEST(Checker, ConditionsMustBeBool) {
  expectOne("if 1 { }\n", "Type error", 1, "must be bool", 4);
  expectOne("int a = 1;\nif a > 0 { } elif 2.5 { }\n", "Type error", 2, "must be bool");
  expectOne("while 1 { }\n", "Type error", 1, "must be bool");
  expectOne("int n = 0;\nwhile (n) { n = n + 1; }\n", "Type error", 2, "must be bool");
  expectOne("for i from 0 to 3 when (i) { }\n", "Type error", 1, "must be bool");
  expectOne("string s = \"x\";\nif s { }\n", "Type error", 2, "got string");
}

// ------------------------------------------------------------------ library

TEST(Checker, MethodNotAvailableOnALibraryType) {
  expectOne("array<double,1> a = [1.0];\na.nosuch();\n", "Name error", 2, "is not available");
  expectOne("string s = \"x\";\nprint(s.frob());\n", "Name error", 2, "is not available");
  expectOne("int q = 3;\nq.bar();\n", "Name error", 2, "is not available");
  expectOne("collection c;\nc.push(1);\n", "Name error", 2, "is not available");
  BuildResult r = build("table t;\nt.nosuch(1);\n");
  ASSERT_EQ(r.diagnostics.size(), 1u) << dump(r);
  EXPECT_EQ(r.diagnostics[0].message, "method 'table.nosuch' is not available");
}

TEST(Checker, ReservedGeometryTypesAreNotAvailable) {
  BuildResult r = build("plot p;\np.show();\n");
  ASSERT_FALSE(r.ok());
  for (const Diagnostic& d : r.diagnostics)
    EXPECT_NE(d.message.find("is not available"), std::string::npos) << d.message;
}

TEST(Checker, UnknownModuleImport) {
  expectOne("import \"nosuch\" as ns;\nprint(1);\n", "Import error", 1, "module 'nosuch' is not available", 1);
  expectOne("print(1);\nimport nosuchmod;\n", "Import error", 2, "nosuchmod");
  // a file import that cannot be read
  BuildOptions o;
  o.readFile = [](const std::string&, std::string&) { return false; };
  BuildResult r = build("import \"lib/missing.tg\" as u;\n", o);
  ASSERT_EQ(r.diagnostics.size(), 1u) << dump(r);
  EXPECT_EQ(r.diagnostics[0].category, "Import error");
  EXPECT_EQ(r.diagnostics[0].line, 1);
}

TEST(Checker, UnknownModuleMember) {
  expectOne("import \"math\" as m;\nprint(m::nosuch(1.0));\n", "Name error", 2, "'m::nosuch' is not available");
  expectOne("print(geo::f(1));\n", "Name error", 1, "unknown module 'geo'");
  expectOne("module geom { int v = 1; }\nprint(geom::w);\n", "Name error", 2, "geom::w");
}

// ------------------------------------------------------------------ parfor

TEST(Checker, ParforCannotAssignAnOuterScalar) {
  expectOne("int s = 0;\nparfor i from 0 to 10 {\n  s = s + i;\n}\n", "Type error", 3,
            "a parfor body cannot assign the global 's'");
  expectOne("func h() {\n  int t = 0;\n  parfor i from 0 to 10 { t = i; }\n}\n", "Type error", 3,
            "a parfor body cannot assign 't'");
  expectOne("func h() {\n  double t = 0;\n  parfor i from 0 to 10 {\n    if i > 3 { t = 1.0; }\n  }\n}\n",
            "Type error", 4, "cannot assign 't'");
}

TEST(Checker, ParforMayWriteArrayElementsAndItsOwnLocals) {
  expectClean(
      "import \"data/array\" as arrays;\n"
      "array<double,1> a = arrays::zeros(\"double\", [10]);\n"
      "parfor i from 0 to 10 {\n"
      "  double x = i * 2.0;\n"
      "  x = x + 1.0;\n"
      "  a[i] = x;\n"
      "}\n"
      "func f(array<int,1> b) {\n"
      "  int off = 3;\n"
      "  parfor i from 0 through 9 by 3 { b[i] = i + off; }\n"
      "}\n");
}

// docs/language.md section 4: "`parfor` accepts the same forms as `for`."
TEST(Checker, ParforAcceptsEveryForForm) {
  // BUG: Checker::checkParFor rejects everything but the range form with "Syntax error:
  // only the range form 'parfor i from a to b' is supported", contradicting the docs.
  // Reproducer: `parfor (r, c) : grid(2, 3) { print(r); }` or
  // `collection cc = [1, 2]; parfor x : cc { print(x); }` -> tglang check exits 2.
  expectClean(
      "import \"data/array\" as arrays;\n"
      "array<double,2> m = arrays::zeros(\"double\", [2, 3]);\n"
      "array<double,1> v = [1.0, 2.0];\n"
      "collection c = [1, 2];\n"
      "parfor (r, k) : grid(2, 3) { m[r, k] = r + k; }\n"
      "parfor x : c { print(x); }\n"
      "parfor (i, e) : enumerate(v) { v[i] = e * 2.0; }\n"
      "parfor (a, b) : zip(v, v) { print(a + b); }\n");
}

TEST(Checker, ParforRangeFormWithStepAndWhenCompiles) {
  expectClean(
      "import \"data/array\" as arrays;\n"
      "array<int,1> a = arrays::zeros(\"int\", [10]);\n"
      "parfor i from 0 to 10 when (i % 2 == 0) { a[i] = 1; }\n"
      "parfor i from 9 through 0 by -3 { a[i] = 2; }\n");
}

TEST(Checker, BreakCannotLeaveAParfor) {
  expectOne("parfor i from 0 to 3 {\n  break;\n}\n", "Syntax error", 2, "parfor");
}

// ------------------------------------------------------------------ returns and jumps

TEST(Checker, ReturnTypeMismatch) {
  expectOne("func r() -> int {\n  return \"s\";\n}\n", "Type error", 2, "cannot use string as int for the return value");
  expectOne("func r() -> int { return; }\n", "Type error", 1, "missing return value");
  expectOne("func r() {\n  return 5;\n}\n", "Type error", 2, "returns nothing");
  expectOne("func r() -> array<int,1> { return [1.0]; }\n", "Type error", 1, "return value");
  expectOne("special P {\n  int x;\n  func init() { return 1; }\n}\n", "Type error", 3, "init");
}

TEST(Checker, BreakAndContinueOutsideALoop) {
  expectOne("print(1);\nbreak;\n", "Syntax error", 2, "'break' outside of a loop", 1);
  expectOne("continue;\n", "Syntax error", 1, "'continue' outside of a loop");
  expectOne("func f() {\n  if true { break; }\n}\n", "Syntax error", 2, "outside of a loop");
  // the loop of the caller does not count
  expectOne("func f() { break; }\nfor i from 0 to 3 { f(); }\n", "Syntax error", 1, "outside of a loop");
  expectClean("for i from 0 to 3 { if i == 1 { continue; } while true { break; } }\n");
}

TEST(Checker, ThrowAndCatchNeedErrorCategories) {
  expectOne("throw Oops(\"x\");\n", "Name error", 1, "not an error category");
  expectOne("try { } catch Oops { }\n", "Name error", 1, "not an error category");
  expectOne("int e = 1;\nthrow e;\n", "Type error", 2, "throw needs an error value");
}

TEST(Checker, EntryPointSignatures) {
  expectOne("func main(int x) -> int { return x; }\n", "Type error", 1, "main");
  expectOne("func main() -> string { return \"\"; }\n", "Type error", 1, "main");
  expectClean("func main(collection args) -> int { return args.size(); }\n");
  expectClean("func main() { print(1); }\n");
}

TEST(Checker, SeveralErrorsAreAllReported) {
  BuildResult r = build(
      "int x = 1;\n"
      "print(y);\n"
      "int x = 2;\n"
      "int z = 2.5;\n"
      "if 1 { }\n"
      "break;\n");
  ASSERT_EQ(r.diagnostics.size(), 5u) << dump(r);
  std::map<int, std::string> byLine;
  for (const Diagnostic& d : r.diagnostics) byLine[d.line] = d.category;
  EXPECT_EQ(byLine[2], "Name error");
  EXPECT_EQ(byLine[3], "Name error");
  EXPECT_EQ(byLine[4], "Type error");
  EXPECT_EQ(byLine[5], "Type error");
  EXPECT_EQ(byLine[6], "Syntax error");
}

TEST(Checker, SyntaxErrorsStopBeforeChecking) {
  // a file with a syntax error reports it and no type errors
  BuildResult r = build("int z = 2.5;\nprint(1)\n");
  ASSERT_EQ(r.diagnostics.size(), 1u) << dump(r);
  EXPECT_EQ(r.diagnostics[0].category, "Syntax error");
  EXPECT_EQ(r.diagnostics[0].line, 2);
}

TEST(Checker, ArrayShapes) {
  expectOne("array<double,{3}> a = [1.0, 2.0];\n", "Type error", 1, "");
  expectOne("array<double,2> a = [1.0, 2.0];\n", "Type error", 1, "array<double,2>");
  expectOne("array<int,1> a = [1, 2];\nprint(a[0, 1]);\n", "Type error", 2, "rank");
  expectOne("print([1, 2, 3] with (2 | 2));\n", "Type error", 1, "shape");
  expectOne("array<double,{N}> a;\n", "Name error", 1, "undefined name 'N'");
}

// ------------------------------------------------------------------ clean programs

TEST(Checker, DeclarationsLiteralsAndOperatorsCompileClean) {
  expectClean(R"(
int i = 3;
double d = i;
bool b = !(i > 2) || d <= 2.0 && true != false;
string s = "x=" + 2.0 + " " + i + true;
none nn = none;
array<double,1> v = [1.0, 2.5, 3];
array<int,{2,3}> m = [1, 2, 3 @ 4, 5, 6];
array<double,{2,2,2}> T = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] with(2 | 2 | 2);
array<double,{2,2,2}> A = T + 1.0;
array<bool,1> flags = [true, false];
array anyArray = v * 2.0;
int N = 4;
array<double,{N}> z;
collection c = [1, "a", 2.5, none];
collection c2;
collection nested = [[1, 2], [3]];
table tb = {"name": "circle", "r": 2.5, 3: "x"};
table empty_t;
error err;
m[1, 2] = 7;
v[0] = 4;
c[1] = "b";
tb["k"] = 1;
double fromDyn = c[2];
int fromTable = tb["k"];
int k = -7 / 2 + -7 % 3 + 2 ** 3 ** 2 + (-2) ** 2;
double dd = 2.0 ** -1 + 7.5 % 2.0 + 1 / 2.0;
bool cmp = "Zebra" < "apple" && 1 == 1.0 && b == false;
print(k, d, b, s, nn, v, m, c, tb, err, v[1], m[0, 0], T[1, 1, 1], c.size(), tb.size());
print((2.5).floor(), (2.7).toInt(), (3).toDouble(), (-4).abs(), "abc".length(), max(1, 2.5), min(3, 4), abs(-2));
print(v.size(), m.rank(), v.sum(), v.min(), v.max(), m.get(1, 2), tb.contains("r"), tb.keys(), tb.values());
m.set(0, 0, 9);
c2.append(v);
tb.remove(3);
{ int inner = 1; print(inner); }
)");
}

TEST(Checker, ControlFlowCompilesClean) {
  expectClean(R"(
array<double,1> v = [1.0, 2.0];
array<bool,1> flags = [true, false];
collection c = [1, "a"];
table tb = {"a": 1};
string s = "";
double d = 0;
int total = 0;
for j from 0 to 10 by 2 when (j != 4) { total = total + j; }
for j from 10 through 0 by -5 { total = total + j; }
for x from 0.0 to 1.0 by 0.25 { d = d + x; }
for e : v { d = d + e; }
for key : tb { print(key); }
for ch : "ab" { s = s + ch; }
for item : c { print(item); }
for (idx, val) : enumerate(c) { print(idx, val); }
for (a1, b1) : zip(v, flags) { print(a1, b1); }
for (gi, gj, gk) : grid(2, 3, 2) when (gi != gj) { total = total + gi * gj + gk; }
while total < 100 {
  total = total + 7;
  if total == 50 { break; } elif total > 95 { continue; } else { total = total + 0; }
}
while (total > 0) { total = total - 50; }
if total < 0 { print("neg"); }
)");
}

TEST(Checker, FunctionsSpecialsModulesAndErrorsCompileClean) {
  expectClean(R"(
import "math" as math;
import "math/constants" as constants;
import "testing" as t;
import "data/array" as arrays;
import parallel;
import parallel as par;

module geom {
  int version = 2;
  func area(double r) -> double { return constants::PI * r * r; }
  func twice(double r) -> double { return 2.0 * area(r) + geom::area(r); }
  special Point { double x; double y; }
}
extendModule geom { func extra() -> int { return geom::version + 1; } }
extendModule "math" { func cube(double x) -> double { return x * x * x; } }

special Rect {
  double w;
  double h = 1.5;
  func init(double w0) { self.w = w0; }
  func area() -> double { return self.w * self.h; }
  func scaled(double k) -> double { return self.area() * k; }
}
extend special Rect { func twice() -> double { return 2.0 * self.area(); } }
special Pair { int a; string b; }

func cached fib(int n) -> int {
  if n < 2 { return n; }
  return fib(n - 1) + fib(n - 2);
}
func f(int x) -> int { return x + 1; }
func f(double x) -> double { return x + 0.5; }
func noValue(collection c) { c.append(1); return; }
func giveEmpty() -> collection { return empty; }
func fails() { throw ParseError("bad"); }
func even(int n) -> bool { if n == 0 { return true; } return odd(n - 1); }
func odd(int n) -> bool { if n == 0 { return false; } return even(n - 1); }
func usesGlobal() -> int { return counter * 2; }
int counter = 1;

Rect r = Rect(3.0);
Rect r2(2.0);
Pair p = Pair();
geom::Point pt = geom::Point();
p.a = 5;
pt.x = 1;
print(fib(20), f(1), f(1.0), math::sqrt(16.0), math::cube(2.0), geom::area(1.0), geom::extra());
print(r.area(), r.twice(), r.scaled(2), r2.w, geom::version, p, even(10), usesGlobal());
array<double,1> z = arrays::zeros("double", [4]);
array<double,1> ls = arrays::linspace(0.0, 1.0, 5);
parfor q from 0 to 4 { z[q] = q * 2.0; }
parfor q from 0 through 3 by 1 { z[q] = z[q] + f(1.0); }
error err;
try { fails(); } catch ParseError as e1 { print(e1.category(), e1.message()); }
try { print(1 / 0); } catch tgValueError { print("div"); } catch as e2 { print(e2); }
try { throw tgBoundsError("oob"); } catch { print("any"); }
try { try { fails(); } catch as e3 { throw e3; } } catch ParseError as e4 { err = e4; }
collection c2;
noValue(c2);
collection ge = giveEmpty();
t::assertTrue(fib(10) == 55, "fib");
t::assertFalse(fib(1) == 2);
t::assertEqual(z.sum(), 16.0);
t::assertEqual(0.1 + 0.2, 0.3, 1e-9);

func main(collection args) -> int { return 0; }
test "fib" { t::assertEqual(fib(10), 55); }
test "area" { t::assertTrue(geom::area(1.0) > 3.0); }
)");
}

TEST(Checker, FileImportsCompileClean) {
  std::map<std::string, std::string> fs = {
      {"lib/util.tg", "func twice(int x) -> int { return 2 * x; }\nint loaded = 1;\n"},
  };
  BuildOptions o;
  o.readFile = [&](const std::string& path, std::string& text) {
    for (const auto& [name, body] : fs)
      if (path.size() >= name.size() && path.compare(path.size() - name.size(), name.size(), name) == 0) {
        text = body;
        return true;
      }
    return false;
  };
  BuildResult r = build("import \"lib/util.tg\" as u;\nimport \"lib/util.tg\";\nprint(u::twice(3), util::twice(1));\n", o);
  ASSERT_TRUE(r.ok()) << dump(r);
  EXPECT_EQ(r.files.size(), 2u);  // one instance for both imports
  std::string out;
  RunOptions ro;
  ro.out = [&](std::string_view s) { out += s; };
  EXPECT_EQ(runProgram(r.program, ro), 0);
  EXPECT_EQ(out, "6 2\n");

  // and a name the imported file does not define
  r = build("import \"lib/util.tg\" as u;\nprint(u::thrice(3));\n", o);
  ASSERT_EQ(r.diagnostics.size(), 1u) << dump(r);
  EXPECT_EQ(r.diagnostics[0].line, 2);
}

// ------------------------------------------------------------------ robustness

TEST(Checker, FrontEndSurvivesPathologicalInputs) {
  for (const std::string& src : {std::string(""), std::string("\xff\xfe"), std::string("print(\"unterminated"),
                                 std::string("special { func"), std::string("for (a : zip()"),
                                 std::string(50000, '('), std::string("x") + std::string(20000, '.')}) {
    std::vector<Diagnostic> ds = checkSource("fuzz.tg", src);
    (void)ds;  // any diagnostics are fine; reaching here is the test
  }
  EXPECT_TRUE(checkSource("ok.tg", "print(1);\n").empty());
}

// frontend_check.h: "Must not crash on any input". A long flat operator chain has no
// nesting the parser limits, but the checker recurses once per operand.
TEST(Checker, LongOperatorChainDoesNotCrash) {
  // BUG: Checker::checkExpr/binaryType recurse once per operand of a left-associative
  // chain; `print(x+x+...+x);` with ~12000 operands overflows the 8 MB stack (SIGSEGV in
  // `tglang check`). Reproducer:
  //   python3 -c "print('int x = 1; print(' + '+'.join(['x']*20000) + ');')" > c.tg; tglang check c.tg
#ifdef GTEST_FLAG_SET
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // the VM's thread pool may be running
#else
  ::testing::GTEST_FLAG(death_test_style) = "threadsafe";
#endif
  std::string src = "int x = 1;\nprint(x";
  for (int i = 0; i < 100000; ++i) src += " + x";
  src += ");\n";
  EXPECT_EXIT(
      {
        checkSource("chain.tg", src);
        std::exit(0);
      },
      ::testing::ExitedWithCode(0), "");
}

}  // namespace
