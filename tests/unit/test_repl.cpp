// ReplSession: Figure 53's session, auto-printing, persistence across inputs, errors.
#include <gtest/gtest.h>

#include <string>

#include "api/repl_session.h"

namespace {

using namespace tg;

class Repl : public ::testing::Test {
 protected:
  Repl() : session_([this](std::string_view s) { out_ += s; }) {}

  // Evaluates one input; returns what it wrote to out and err (and clears them).
  bool eval(const std::string& input) {
    out_.clear();
    err_.clear();
    return session_.eval(input, [this](std::string_view s) { err_ += s; });
  }

  ReplSession session_;
  std::string out_;
  std::string err_;
};

TEST_F(Repl, Figure53Session) {
  ASSERT_TRUE(eval("array<double,{2,2,2}> T = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0] with(2 | 2 | 2);")) << err_;
  EXPECT_EQ(out_, "");
  EXPECT_EQ(err_, "");

  ASSERT_TRUE(eval("array<double,{2,2,2}> A = T + 1.0;")) << err_;
  EXPECT_EQ(out_, "");

  EXPECT_FALSE(eval("print(T)"));
  EXPECT_EQ(out_, "");
  EXPECT_EQ(err_,
            "Syntax error at line 1, column 8: missing ';' at end of statement\n"
            "print(T)\n"
            "       ^\n");

  ASSERT_TRUE(eval("print(T);")) << err_;
  EXPECT_EQ(out_, "array{dtype=double, shape=[2,2,2], size=8}\n");
  EXPECT_EQ(err_, "");

  ASSERT_TRUE(eval("T")) << err_;
  EXPECT_EQ(out_, "array{dtype=double, shape=[2,2,2], size=8}\n");

  ASSERT_TRUE(eval("A[0, 0, 0]")) << err_;
  EXPECT_EQ(out_, "2\n");

  ASSERT_TRUE(eval("A[1, 1, 1]")) << err_;
  EXPECT_EQ(out_, "9\n");
  ASSERT_TRUE(eval("T[1, 0, 1] + A[0, 1, 0]")) << err_;
  EXPECT_EQ(out_, "10\n");  // 6 + (3 + 1)
}

TEST_F(Repl, BareExpressionsArePrinted) {
  ASSERT_TRUE(eval("1 + 2")) << err_;
  EXPECT_EQ(out_, "3\n");
  ASSERT_TRUE(eval("\"a\" + 1")) << err_;
  EXPECT_EQ(out_, "a1\n");
  ASSERT_TRUE(eval("[1, \"x\"]")) << err_;
  EXPECT_EQ(out_, "[1, \"x\"]\n");
  // a statement with ';' prints nothing by itself
  ASSERT_TRUE(eval("1 + 2;")) << err_;
  EXPECT_EQ(out_, "");
}

TEST_F(Repl, FunctionsDeclaredEarlierAreCallable) {
  ASSERT_TRUE(eval("func sq(int x) -> int { return x * x; }")) << err_;
  EXPECT_EQ(out_, "");
  ASSERT_TRUE(eval("sq(4)")) << err_;
  EXPECT_EQ(out_, "16\n");
  ASSERT_TRUE(eval("func quad(int x) -> int { return sq(sq(x)); }")) << err_;
  ASSERT_TRUE(eval("print(quad(3), sq(5));")) << err_;
  EXPECT_EQ(out_, "81 25\n");
  // a function's top-level side effects do not rerun on later inputs
  ASSERT_TRUE(eval("print(\"once\");")) << err_;
  ASSERT_TRUE(eval("sq(2)")) << err_;
  EXPECT_EQ(out_, "4\n");
}

TEST_F(Repl, GlobalsKeepTheirValuesAcrossInputs) {
  ASSERT_TRUE(eval("int g = 5;")) << err_;
  ASSERT_TRUE(eval("g = g + 1;")) << err_;
  ASSERT_TRUE(eval("g")) << err_;
  EXPECT_EQ(out_, "6\n");
  ASSERT_TRUE(eval("func bump() { g = g * 10; }")) << err_;
  ASSERT_TRUE(eval("bump();")) << err_;
  ASSERT_TRUE(eval("print(g);")) << err_;
  EXPECT_EQ(out_, "60\n");
  // reference-typed globals too
  ASSERT_TRUE(eval("collection c;")) << err_;
  ASSERT_TRUE(eval("c.append(1);")) << err_;
  ASSERT_TRUE(eval("c.append(\"two\");")) << err_;
  ASSERT_TRUE(eval("c")) << err_;
  EXPECT_EQ(out_, "[1, \"two\"]\n");
  ASSERT_TRUE(eval("double d = g / 4;")) << err_;
  ASSERT_TRUE(eval("d")) << err_;
  EXPECT_EQ(out_, "15\n");
}

TEST_F(Repl, SpecialsAndModulesPersist) {
  ASSERT_TRUE(eval("special Rect { double w; double h; func area() -> double { return self.w * self.h; } }")) << err_;
  ASSERT_TRUE(eval("Rect r = Rect();")) << err_;
  ASSERT_TRUE(eval("r.w = 3;")) << err_;
  ASSERT_TRUE(eval("r.h = 4;")) << err_;
  ASSERT_TRUE(eval("r.area()")) << err_;
  EXPECT_EQ(out_, "12\n");
  ASSERT_TRUE(eval("r")) << err_;
  EXPECT_EQ(out_, "Rect{w=3, h=4}\n");
  ASSERT_TRUE(eval("module geom { func sq(double x) -> double { return x * x; } }")) << err_;
  ASSERT_TRUE(eval("geom::sq(1.5)")) << err_;
  EXPECT_EQ(out_, "2.25\n");
  // an import used within the same input works
  ASSERT_TRUE(eval("import \"math\" as mm; print(mm::sqrt(4.0));")) << err_;
  EXPECT_EQ(out_, "2\n");
}

TEST_F(Repl, NativeImportsPersistAcrossInputs) {
  // BUG: an `import "math" as m;` entered on its own is forgotten by the next input:
  //   >> import "math" as m;
  //   >> print(m::sqrt(16.0));
  //   Name error at line 1, column 7: unknown module 'm' in 'm::sqrt' (missing import?)
  // (the input is kept in the REPL history, but the native-module alias is not rebound).
  ASSERT_TRUE(eval("import \"math\" as m;")) << err_;
  ASSERT_TRUE(eval("print(m::sqrt(16.0));")) << err_;
  EXPECT_EQ(out_, "4\n");
  ASSERT_TRUE(eval("m::sqrt(9.0)")) << err_;
  EXPECT_EQ(out_, "3\n");
}

TEST_F(Repl, CompileErrorsInBareExpressionsAreReportedAsThemselves) {
  // BUG: ReplSession::eval compiles `print(<input>);`, and when that fails it recompiles
  // the raw input "to report against what the user typed" -- but a bare expression without
  // ';' always fails to parse, so the user sees "missing ';' at end of statement" instead
  // of the real problem: `nosuch` -> "Syntax error at line 1, column 1: missing ';'";
  // `true + 1` -> "Syntax error at line 1, column 8: missing ';'".
  EXPECT_FALSE(eval("nosuch"));
  EXPECT_NE(err_.find("Name error at line 1, column 1: undefined name 'nosuch'"), std::string::npos) << err_;
  EXPECT_EQ(err_.find("missing ';'"), std::string::npos) << err_;
  EXPECT_FALSE(eval("true + 1"));
  EXPECT_NE(err_.find("Type error"), std::string::npos) << err_;
}

TEST_F(Repl, CompileErrorsLeaveTheSessionIntact) {
  ASSERT_TRUE(eval("int x = 1;")) << err_;
  EXPECT_FALSE(eval("int y = 2.5;"));
  EXPECT_NE(err_.find("Type error at line 1"), std::string::npos) << err_;
  EXPECT_EQ(out_, "");
  EXPECT_FALSE(eval("print(nosuch);"));
  EXPECT_NE(err_.find("Name error at line 1, column 7: undefined name 'nosuch'"), std::string::npos) << err_;
  EXPECT_FALSE(eval("x = ;"));
  EXPECT_NE(err_.find("Syntax error"), std::string::npos) << err_;
  // the failed declaration did not happen, the earlier one survives
  EXPECT_FALSE(eval("print(y);"));
  EXPECT_NE(err_.find("undefined name 'y'"), std::string::npos) << err_;
  ASSERT_TRUE(eval("x + 1")) << err_;
  EXPECT_EQ(out_, "2\n");
}

TEST_F(Repl, RuntimeErrorsAreReportedAndTheSessionContinues) {
  ASSERT_TRUE(eval("array<int,1> a = [1, 2, 3];")) << err_;
  EXPECT_FALSE(eval("a[5]"));
  EXPECT_NE(err_.find("tgBoundsError: index 5 out of bounds for axis 0 with size 3"), std::string::npos) << err_;
  EXPECT_FALSE(eval("int z = 0;\nprint(1 / z);"));
  EXPECT_NE(err_.find("tgValueError: integer division by zero"), std::string::npos) << err_;
  ASSERT_TRUE(eval("a[2]")) << err_;
  EXPECT_EQ(out_, "3\n");
  // output printed before the error is kept
  EXPECT_FALSE(eval("print(\"first\"); print(a[9]);"));
  EXPECT_EQ(out_, "first\n");
}

TEST_F(Repl, MultiLineInputs) {
  std::string def = "func fact(int n) -> int {\n  if n < 2 { return 1; }\n  return n * fact(n - 1);\n}";
  EXPECT_TRUE(ReplSession::isComplete(def));
  ASSERT_TRUE(eval(def)) << err_;
  ASSERT_TRUE(eval("fact(10)")) << err_;
  EXPECT_EQ(out_, "3628800\n");
  ASSERT_TRUE(eval("for i from 0 to 3 {\n  print(i);\n}")) << err_;
  EXPECT_EQ(out_, "0\n1\n2\n");
}

TEST(ReplIsComplete, BalancedInputIsComplete) {
  EXPECT_TRUE(ReplSession::isComplete(""));
  EXPECT_TRUE(ReplSession::isComplete("print(1);"));
  EXPECT_TRUE(ReplSession::isComplete("func f() { return; }"));
  EXPECT_TRUE(ReplSession::isComplete("a[1, [2, 3][0]]"));
  EXPECT_TRUE(ReplSession::isComplete("if x { } else { }"));
}

TEST(ReplIsComplete, UnbalancedBracketsAreIncomplete) {
  EXPECT_FALSE(ReplSession::isComplete("func f() {"));
  EXPECT_FALSE(ReplSession::isComplete("func f() {\n  if x {\n  }\n"));
  EXPECT_FALSE(ReplSession::isComplete("print(1, 2"));
  EXPECT_FALSE(ReplSession::isComplete("x = [1, 2,"));
  EXPECT_FALSE(ReplSession::isComplete("special P {\n  int x;"));
  EXPECT_FALSE(ReplSession::isComplete("t = {\"a\": 1,"));
}

TEST(ReplIsComplete, StringsAndCommentsAreRespected) {
  EXPECT_TRUE(ReplSession::isComplete("print(\"{\");"));
  EXPECT_TRUE(ReplSession::isComplete("print(\"a \\\" { b\");"));
  EXPECT_TRUE(ReplSession::isComplete("x = 1; // {"));
  EXPECT_TRUE(ReplSession::isComplete("x = 1; /* { */"));
  EXPECT_FALSE(ReplSession::isComplete("print(\"abc"));    // open string
  EXPECT_FALSE(ReplSession::isComplete("x = 1; /* still"));  // open comment
  EXPECT_FALSE(ReplSession::isComplete("f(\")\""));         // the ')' is inside the string
  EXPECT_FALSE(ReplSession::isComplete("// }\nfunc f() {"));
}

}  // namespace
