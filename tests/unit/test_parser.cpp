// Parser: the AST of every construct, operator precedence, error recovery and limits.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/lexer.h"
#include "lang/parser.h"
#include "lang/source.h"

namespace {

using namespace tg;

struct Parsed {
  std::vector<SourceText> files;
  std::unique_ptr<DiagnosticSink> diags;
  FileAst ast;
  const std::vector<Diagnostic>& list() const { return diags->list(); }
  std::string dump() const {
    std::string s;
    for (const Diagnostic& d : diags->list())
      s += formatDiagnostic(d, &files[0], true);
    return s;
  }
};

std::unique_ptr<Parsed> parse(const std::string& src) {
  auto p = std::make_unique<Parsed>();
  p->files.push_back(SourceText{"test.tg", src});
  p->diags = std::make_unique<DiagnosticSink>(&p->files);
  std::vector<Token> toks = lex(p->files[0].text, 0);
  p->ast = parseFile(toks, 0, *p->diags);
  return p;
}

// Parses and requires no diagnostics.
std::unique_ptr<Parsed> parseOk(const std::string& src) {
  auto p = parse(src);
  EXPECT_TRUE(p->list().empty()) << "source:\n" << src << "\ndiagnostics:\n" << p->dump();
  return p;
}

const char* opText(Tok t) {
  switch (t) {
    case Tok::Plus: return "+";
    case Tok::Minus: return "-";
    case Tok::Star: return "*";
    case Tok::Slash: return "/";
    case Tok::Percent: return "%";
    case Tok::StarStar: return "**";
    case Tok::Eq: return "==";
    case Tok::Ne: return "!=";
    case Tok::Lt: return "<";
    case Tok::Le: return "<=";
    case Tok::Gt: return ">";
    case Tok::Ge: return ">=";
    case Tok::AndAnd: return "&&";
    case Tok::OrOr: return "||";
    case Tok::Bang: return "!";
    default: return "?";
  }
}

// A fully parenthesised rendering of an expression tree.
std::string sexpr(const Expr& e) {
  auto list = [](const std::vector<ExprPtr>& xs) {
    std::string s;
    for (const auto& x : xs) s += " " + sexpr(*x);
    return s;
  };
  switch (e.kind) {
    case ExprKind::IntLit: return std::to_string(e.ival);
    case ExprKind::DoubleLit: {
      std::string s = std::to_string(e.dval);
      return "d" + s;
    }
    case ExprKind::BoolLit: return e.bval ? "true" : "false";
    case ExprKind::StringLit: return "\"" + e.name + "\"";
    case ExprKind::NoneLit: return "none";
    case ExprKind::Name: return e.name;
    case ExprKind::ModuleName: return e.module + "::" + e.name;
    case ExprKind::Unary: return std::string("(") + opText(e.op) + " " + sexpr(*e.args[0]) + ")";
    case ExprKind::Binary:
      return std::string("(") + opText(e.op) + " " + sexpr(*e.args[0]) + " " + sexpr(*e.args[1]) + ")";
    case ExprKind::Call: return "(call " + e.name + list(e.args) + ")";
    case ExprKind::ModuleCall: return "(call " + e.module + "::" + e.name + list(e.args) + ")";
    case ExprKind::MethodCall: return "(." + e.name + " " + sexpr(*e.object) + list(e.args) + ")";
    case ExprKind::Field: return "(field " + e.name + " " + sexpr(*e.object) + ")";
    case ExprKind::Index: return "(index " + sexpr(*e.object) + list(e.args) + ")";
    case ExprKind::Vector: {
      std::string s = "[vec" + list(e.args);
      if (!e.withShape.empty()) {
        s += " with";
        for (int64_t d : e.withShape) s += " " + std::to_string(d);
      }
      return s + "]";
    }
    case ExprKind::Matrix: {
      std::string s = "[mat";
      for (int n : e.rowLengths) s += " " + std::to_string(n);
      return s + ":" + list(e.args) + "]";
    }
    case ExprKind::TableLit: return "{table" + list(e.args) + "}";
  }
  return "?";
}

// The expression of `print(<src>);`.
std::string exprOf(const std::string& src) {
  auto p = parse("print(" + src + ");");
  EXPECT_TRUE(p->list().empty()) << src << "\n" << p->dump();
  if (p->ast.statements.size() != 1 || p->ast.statements[0]->args.size() != 1) return "<parse failed>";
  return sexpr(*p->ast.statements[0]->args[0]);
}

// ------------------------------------------------------------------ top level

TEST(Parser, ImportsWithAndWithoutAlias) {
  auto p = parseOk(
      "import math;\n"
      "import \"math\" as m;\n"
      "import \"math/constants\";\n"
      "import \"lib/util.tg\";\n"
      "import \"lib/util.tg\" as u;\n"
      "import parallel as par;\n");
  const auto& im = p->ast.imports;
  ASSERT_EQ(im.size(), 6u);
  EXPECT_EQ(im[0].path, "math");
  EXPECT_EQ(im[0].alias, "math");
  EXPECT_FALSE(im[0].isString);
  EXPECT_FALSE(im[0].explicitAlias);

  EXPECT_EQ(im[1].path, "math");
  EXPECT_EQ(im[1].alias, "m");
  EXPECT_TRUE(im[1].isString);
  EXPECT_TRUE(im[1].explicitAlias);

  EXPECT_EQ(im[2].path, "math/constants");
  EXPECT_EQ(im[2].alias, "constants");  // derived: last path component

  EXPECT_EQ(im[3].path, "lib/util.tg");
  EXPECT_EQ(im[3].alias, "util");  // derived: without ".tg"
  EXPECT_FALSE(im[3].explicitAlias);

  EXPECT_EQ(im[4].alias, "u");
  EXPECT_EQ(im[5].path, "parallel");
  EXPECT_EQ(im[5].alias, "par");
  EXPECT_EQ(im[5].range.begin.line, 6);
  EXPECT_EQ(im[5].range.begin.col, 1);
  EXPECT_TRUE(p->ast.statements.empty());
}

TEST(Parser, ModuleAndExtendModule) {
  auto p = parseOk(
      "module geom {\n"
      "  int version = 2;\n"
      "  func area(double r) -> double { return r * r; }\n"
      "  special Point { double x; }\n"
      "}\n"
      "extendModule \"math\" { func twice(double x) -> double { return 2.0 * x; } }\n"
      "extendModule geom { func extra() -> int { return 1; } }\n");
  EXPECT_EQ(p->ast.modules, (std::vector<std::string>{"geom", "math", "geom"}));
  ASSERT_EQ(p->ast.functions.size(), 3u);
  EXPECT_EQ(p->ast.functions[0]->name, "area");
  EXPECT_EQ(p->ast.functions[0]->qualifier, "geom");
  EXPECT_EQ(p->ast.functions[1]->name, "twice");
  EXPECT_EQ(p->ast.functions[1]->qualifier, "math");
  EXPECT_EQ(p->ast.functions[2]->qualifier, "geom");
  ASSERT_EQ(p->ast.statements.size(), 1u);
  EXPECT_EQ(p->ast.statements[0]->kind, StmtKind::VarDecl);
  EXPECT_EQ(p->ast.statements[0]->name, "geom::version");  // module variables are qualified
  ASSERT_EQ(p->ast.specials.size(), 1u);
  EXPECT_EQ(p->ast.specials[0]->name, "geom::Point");
}

TEST(Parser, FunctionsCachedParametersAndReturnTypes) {
  auto p = parseOk(
      "func cached fib(int n) -> int { return n; }\n"
      "func noret(array<double,{N,3}> a, collection c, array<int,2> m, array b) { }\n"
      "func q(geom::Point p) -> array<bool,1> { return empty; }\n");
  ASSERT_EQ(p->ast.functions.size(), 3u);
  const FuncDecl& fib = *p->ast.functions[0];
  EXPECT_EQ(fib.name, "fib");
  EXPECT_TRUE(fib.cached);
  EXPECT_FALSE(fib.isMethod);
  ASSERT_EQ(fib.params.size(), 1u);
  EXPECT_EQ(fib.params[0].type.name, "int");
  EXPECT_EQ(fib.params[0].name, "n");
  EXPECT_EQ(fib.ret.name, "int");
  ASSERT_EQ(fib.body.size(), 1u);
  EXPECT_EQ(fib.body[0]->kind, StmtKind::Return);
  EXPECT_EQ(fib.nameRange.begin.col, 13);

  const FuncDecl& nr = *p->ast.functions[1];
  EXPECT_FALSE(nr.cached);
  EXPECT_FALSE(nr.ret.present());
  ASSERT_EQ(nr.params.size(), 4u);
  EXPECT_EQ(nr.params[0].type.name, "array");
  EXPECT_EQ(nr.params[0].type.dtype, "double");
  EXPECT_EQ(nr.params[0].type.shapeDims, (std::vector<std::string>{"N", "3"}));
  EXPECT_EQ(nr.params[1].type.name, "collection");
  EXPECT_EQ(nr.params[2].type.dtype, "int");
  EXPECT_EQ(nr.params[2].type.rank, 2);
  EXPECT_EQ(nr.params[3].type.name, "array");
  EXPECT_EQ(nr.params[3].type.dtype, "");

  const FuncDecl& q = *p->ast.functions[2];
  EXPECT_EQ(q.params[0].type.name, "geom::Point");
  EXPECT_EQ(q.ret.dtype, "bool");
  EXPECT_EQ(q.ret.rank, 1);
  ASSERT_TRUE(q.body[0]->value);
  EXPECT_EQ(q.body[0]->value->kind, ExprKind::Name);
  EXPECT_EQ(q.body[0]->value->name, "empty");
}

TEST(Parser, SpecialWithFieldsInitAndMethods) {
  auto p = parseOk(
      "special Rect {\n"
      "  double w;\n"
      "  double h = 1.5;\n"
      "  func init(double w0) { self.w = w0; }\n"
      "  func area() -> double { return self.w * self.h; }\n"
      "}\n"
      "extend special Rect { func twice() -> double { return 2.0 * self.area(); } }\n");
  ASSERT_EQ(p->ast.specials.size(), 2u);
  const SpecialDecl& s = *p->ast.specials[0];
  EXPECT_EQ(s.name, "Rect");
  EXPECT_FALSE(s.isExtension);
  ASSERT_EQ(s.fields.size(), 2u);
  EXPECT_EQ(s.fields[0].name, "w");
  EXPECT_EQ(s.fields[0].type.name, "double");
  EXPECT_FALSE(s.fields[0].init);
  EXPECT_EQ(s.fields[1].name, "h");
  ASSERT_TRUE(s.fields[1].init);
  EXPECT_EQ(s.fields[1].init->kind, ExprKind::DoubleLit);
  ASSERT_EQ(s.methods.size(), 2u);
  EXPECT_TRUE(s.methods[0]->isInit);
  EXPECT_TRUE(s.methods[0]->isMethod);
  EXPECT_EQ(s.methods[0]->qualifier, "Rect");
  EXPECT_FALSE(s.methods[1]->isInit);
  EXPECT_TRUE(s.methods[1]->isMethod);
  EXPECT_EQ(s.methods[1]->name, "area");
  // self.w = w0 is an assignment to a field
  const Stmt& asg = *s.methods[0]->body[0];
  EXPECT_EQ(asg.kind, StmtKind::Assign);
  EXPECT_EQ(sexpr(*asg.target), "(field w self)");

  const SpecialDecl& ext = *p->ast.specials[1];
  EXPECT_TRUE(ext.isExtension);
  EXPECT_EQ(ext.name, "Rect");
  ASSERT_EQ(ext.methods.size(), 1u);
  EXPECT_EQ(ext.methods[0]->name, "twice");
  EXPECT_TRUE(p->ast.functions.empty());  // methods are not top-level functions
}

TEST(Parser, ExtendSpecialRejectsFields) {
  auto p = parse("extend special P { int x; }\n");
  ASSERT_FALSE(p->list().empty());
  EXPECT_EQ(p->list()[0].category, "Syntax error");
  EXPECT_EQ(p->list()[0].line, 1);
}

TEST(Parser, TestBlocks) {
  auto p = parseOk("test \"adds up\" { print(1); print(2); }\ntest \"second\" { }\nprint(0);\n");
  ASSERT_EQ(p->ast.tests.size(), 2u);
  EXPECT_EQ(p->ast.tests[0]->name, "adds up");
  EXPECT_EQ(p->ast.tests[0]->body.size(), 2u);
  EXPECT_EQ(p->ast.tests[1]->name, "second");
  EXPECT_TRUE(p->ast.tests[1]->body.empty());
  EXPECT_EQ(p->ast.tests[1]->range.begin.line, 2);
  EXPECT_EQ(p->ast.statements.size(), 1u);

  auto bad = parse("test noname { }\n");
  ASSERT_FALSE(bad->list().empty());
  EXPECT_EQ(bad->list()[0].category, "Syntax error");
}

// ------------------------------------------------------------------ statements

TEST(Parser, ForRangeForms) {
  auto p = parseOk(
      "for i from 0 to 10 { }\n"
      "for i from 0 through n by 2 { }\n"
      "for x from 1.0 to 0.0 by -0.25 when (x > 0.5) { print(x); }\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 3u);
  EXPECT_EQ(st[0]->kind, StmtKind::ForRange);
  EXPECT_EQ(st[0]->vars, (std::vector<std::string>{"i"}));
  EXPECT_EQ(sexpr(*st[0]->from), "0");
  EXPECT_EQ(sexpr(*st[0]->to), "10");
  EXPECT_FALSE(st[0]->by);
  EXPECT_FALSE(st[0]->when);
  EXPECT_FALSE(st[0]->inclusive);
  EXPECT_FALSE(st[0]->parallel);

  EXPECT_TRUE(st[1]->inclusive);
  EXPECT_EQ(sexpr(*st[1]->to), "n");
  ASSERT_TRUE(st[1]->by);
  EXPECT_EQ(sexpr(*st[1]->by), "2");

  ASSERT_TRUE(st[2]->when);
  EXPECT_EQ(sexpr(*st[2]->when), "(> x d0.500000)");
  EXPECT_EQ(sexpr(*st[2]->by), "(- d0.250000)");
  EXPECT_EQ(st[2]->body.size(), 1u);
}

TEST(Parser, ForIterEnumerateZipGrid) {
  auto p = parseOk(
      "for x : arr { }\n"
      "for (i, v) : enumerate(c) { }\n"
      "for (a, b) : zip(xs, ys) when (a < b) { }\n"
      "for (i, j, k) : grid(2, 3, n) { }\n"
      "for ch : \"abc\" { }\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 5u);
  EXPECT_EQ(st[0]->kind, StmtKind::ForIter);
  EXPECT_EQ(st[0]->vars, (std::vector<std::string>{"x"}));
  EXPECT_EQ(sexpr(*st[0]->value), "arr");

  EXPECT_EQ(st[1]->kind, StmtKind::ForEnumerate);
  EXPECT_EQ(st[1]->vars, (std::vector<std::string>{"i", "v"}));
  EXPECT_EQ(sexpr(*st[1]->value), "c");

  EXPECT_EQ(st[2]->kind, StmtKind::ForZip);
  EXPECT_EQ(st[2]->vars, (std::vector<std::string>{"a", "b"}));
  ASSERT_EQ(st[2]->args.size(), 2u);
  EXPECT_EQ(sexpr(*st[2]->args[1]), "ys");
  ASSERT_TRUE(st[2]->when);

  EXPECT_EQ(st[3]->kind, StmtKind::ForGrid);
  EXPECT_EQ(st[3]->vars.size(), 3u);
  ASSERT_EQ(st[3]->args.size(), 3u);
  EXPECT_EQ(sexpr(*st[3]->args[2]), "n");
  ASSERT_EQ(st[3]->varRanges.size(), 3u);
  EXPECT_EQ(st[3]->varRanges[2].begin.col, 12);

  EXPECT_EQ(st[4]->kind, StmtKind::ForIter);
  EXPECT_EQ(st[4]->value->kind, ExprKind::StringLit);
}

TEST(Parser, ForFormsCheckVariableCounts) {
  auto p = parse("for (i, v, w) : enumerate(c) { }\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_NE(p->list()[0].message.find("enumerate"), std::string::npos);
  p = parse("for (a, b) : zip(x, y, z) { }\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_NE(p->list()[0].message.find("zip"), std::string::npos);
  p = parse("for (a, b) : pairs(x) { }\n");
  ASSERT_FALSE(p->list().empty());
  p = parse("for i from 0 { }\n");
  ASSERT_FALSE(p->list().empty());
  EXPECT_EQ(p->list()[0].col, 14);
}

TEST(Parser, ParforFlagsTheLoopParallel) {
  auto p = parseOk(
      "parfor i from 0 to n { a[i] = i; }\n"
      "parfor i from 0 through 9 by 3 { }\n"
      "parfor (i, j) : grid(2, 2) { }\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 3u);
  for (const auto& s : st) EXPECT_TRUE(s->parallel);
  EXPECT_EQ(st[0]->kind, StmtKind::ForRange);
  EXPECT_TRUE(st[1]->inclusive);
  EXPECT_EQ(st[2]->kind, StmtKind::ForGrid);
}

TEST(Parser, WhileWithAndWithoutParentheses) {
  auto p = parseOk("while (i < 3) { i = i + 1; }\nwhile i < 3 && ok { break; continue; }\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0]->kind, StmtKind::While);
  EXPECT_EQ(sexpr(*st[0]->value), "(< i 3)");
  ASSERT_EQ(st[0]->body.size(), 1u);
  EXPECT_EQ(st[0]->body[0]->kind, StmtKind::Assign);
  EXPECT_EQ(sexpr(*st[1]->value), "(&& (< i 3) ok)");
  ASSERT_EQ(st[1]->body.size(), 2u);
  EXPECT_EQ(st[1]->body[0]->kind, StmtKind::Break);
  EXPECT_EQ(st[1]->body[1]->kind, StmtKind::Continue);
}

TEST(Parser, IfElifElse) {
  auto p = parseOk("if a { } elif (b) { x = 1; } elif c { } else { y = 2; }\nif d { }\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 2u);
  EXPECT_EQ(st[0]->kind, StmtKind::If);
  ASSERT_EQ(st[0]->conds.size(), 3u);
  ASSERT_EQ(st[0]->blocks.size(), 3u);
  EXPECT_EQ(sexpr(*st[0]->conds[1]), "b");
  EXPECT_EQ(st[0]->blocks[1].size(), 1u);
  EXPECT_TRUE(st[0]->hasElse);
  EXPECT_EQ(st[0]->elseBlock.size(), 1u);
  EXPECT_FALSE(st[1]->hasElse);
  EXPECT_EQ(st[1]->conds.size(), 1u);
}

TEST(Parser, TryWithSeveralCatchClauses) {
  auto p = parseOk(
      "try { risky(); }\n"
      "catch tgValueError as e { print(e); }\n"
      "catch ParseError { }\n"
      "catch as other { }\n"
      "catch { print(0); }\n");
  ASSERT_EQ(p->ast.statements.size(), 1u);
  const Stmt& t = *p->ast.statements[0];
  EXPECT_EQ(t.kind, StmtKind::Try);
  EXPECT_EQ(t.body.size(), 1u);
  ASSERT_EQ(t.catches.size(), 4u);
  EXPECT_EQ(t.catches[0].category, "tgValueError");
  EXPECT_EQ(t.catches[0].bindName, "e");
  EXPECT_EQ(t.catches[0].body.size(), 1u);
  EXPECT_EQ(t.catches[0].range.begin.line, 2);
  EXPECT_EQ(t.catches[1].category, "ParseError");
  EXPECT_EQ(t.catches[1].bindName, "");
  EXPECT_EQ(t.catches[2].category, "");
  EXPECT_EQ(t.catches[2].bindName, "other");
  EXPECT_EQ(t.catches[3].category, "");
  EXPECT_EQ(t.catches[3].bindName, "");
  EXPECT_EQ(t.catches[3].body.size(), 1u);

  auto bad = parse("try { }\nprint(1);\n");
  ASSERT_FALSE(bad->list().empty());
  EXPECT_NE(bad->list()[0].message.find("catch"), std::string::npos);
}

TEST(Parser, ThrowForms) {
  auto p = parseOk("throw tgValueError(\"boom\");\nthrow MyError();\nthrow e;\nthrow errs[0];\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 4u);
  EXPECT_EQ(st[0]->kind, StmtKind::Throw);
  EXPECT_EQ(st[0]->name, "tgValueError");
  EXPECT_FALSE(st[0]->rethrow);
  ASSERT_TRUE(st[0]->value);
  EXPECT_EQ(sexpr(*st[0]->value), "\"boom\"");
  EXPECT_EQ(st[1]->name, "MyError");
  EXPECT_FALSE(st[1]->value);
  EXPECT_FALSE(st[1]->rethrow);
  EXPECT_TRUE(st[2]->rethrow);
  EXPECT_EQ(sexpr(*st[2]->value), "e");
  EXPECT_TRUE(st[3]->rethrow);
  EXPECT_EQ(sexpr(*st[3]->value), "(index errs 0)");
}

TEST(Parser, ReturnForms) {
  auto p = parseOk("func f() { return; }\nfunc g() -> int { return 1 + 2; }\nfunc h() -> collection { return empty; }\n");
  ASSERT_EQ(p->ast.functions.size(), 3u);
  EXPECT_FALSE(p->ast.functions[0]->body[0]->value);
  EXPECT_EQ(sexpr(*p->ast.functions[1]->body[0]->value), "(+ 1 2)");
  EXPECT_EQ(sexpr(*p->ast.functions[2]->body[0]->value), "empty");
}

TEST(Parser, DeclarationsWithInitializersAndConstructorArgs) {
  auto p = parseOk(
      "int a;\n"
      "double b = 2.5;\n"
      "Rect r(3.0, 4.0);\n"
      "Rect s();\n"
      "geom::Point pt(1.0, 2.0);\n"
      "array<double,{2,2}> m = [1.0, 2.0 @ 3.0, 4.0];\n"
      "table t;\n"
      "none n = none;\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 8u);
  for (const auto& s : st) EXPECT_EQ(s->kind, StmtKind::VarDecl);
  EXPECT_EQ(st[0]->declType.name, "int");
  EXPECT_EQ(st[0]->name, "a");
  EXPECT_FALSE(st[0]->init);
  EXPECT_FALSE(st[0]->hasCtorArgs);
  ASSERT_TRUE(st[1]->init);
  EXPECT_EQ(st[1]->init->kind, ExprKind::DoubleLit);
  EXPECT_DOUBLE_EQ(st[1]->init->dval, 2.5);
  EXPECT_EQ(st[2]->declType.name, "Rect");
  EXPECT_TRUE(st[2]->hasCtorArgs);
  ASSERT_EQ(st[2]->ctorArgs.size(), 2u);
  EXPECT_FALSE(st[2]->init);
  EXPECT_TRUE(st[3]->hasCtorArgs);
  EXPECT_TRUE(st[3]->ctorArgs.empty());
  EXPECT_EQ(st[4]->declType.name, "geom::Point");
  EXPECT_EQ(st[4]->name, "pt");
  EXPECT_EQ(st[4]->ctorArgs.size(), 2u);
  EXPECT_EQ(st[5]->declType.shapeDims, (std::vector<std::string>{"2", "2"}));
  EXPECT_EQ(st[6]->declType.name, "table");
  EXPECT_EQ(st[7]->declType.name, "none");
  EXPECT_EQ(st[7]->init->kind, ExprKind::NoneLit);
}

TEST(Parser, AssignmentTargetsAndExpressionStatements) {
  auto p = parseOk("x = 1;\na[1, 2] = 3;\np.x = 4.0;\ngeom::version = 3;\nf(1);\nc.append(2);\n");
  const auto& st = p->ast.statements;
  ASSERT_EQ(st.size(), 6u);
  EXPECT_EQ(st[0]->kind, StmtKind::Assign);
  EXPECT_EQ(sexpr(*st[0]->target), "x");
  EXPECT_EQ(sexpr(*st[1]->target), "(index a 1 2)");
  EXPECT_EQ(sexpr(*st[1]->value), "3");
  EXPECT_EQ(sexpr(*st[2]->target), "(field x p)");
  EXPECT_EQ(sexpr(*st[3]->target), "geom::version");
  EXPECT_EQ(st[4]->kind, StmtKind::ExprStmt);
  EXPECT_EQ(sexpr(*st[4]->value), "(call f 1)");
  EXPECT_EQ(st[5]->kind, StmtKind::ExprStmt);
  EXPECT_EQ(sexpr(*st[5]->value), "(.append c 2)");

  auto bad = parse("f() = 3;\n1 + 2 = x;\n");
  ASSERT_EQ(bad->list().size(), 2u) << bad->dump();
  EXPECT_NE(bad->list()[0].message.find("cannot assign"), std::string::npos);
  EXPECT_EQ(bad->list()[1].line, 2);
}

TEST(Parser, NestedBlocksAndEmptyStatements) {
  auto p = parseOk(";;\n{ int a = 1; { print(a); } ; }\n");
  ASSERT_EQ(p->ast.statements.size(), 1u);
  const Stmt& b = *p->ast.statements[0];
  EXPECT_EQ(b.kind, StmtKind::Block);
  ASSERT_EQ(b.body.size(), 2u);
  EXPECT_EQ(b.body[1]->kind, StmtKind::Block);
}

TEST(Parser, StatementRangesCoverTheStatement) {
  auto p = parseOk("  print(1, 2);\n");
  const Stmt& s = *p->ast.statements[0];
  EXPECT_EQ(s.range.begin.line, 1);
  EXPECT_EQ(s.range.begin.col, 3);
  EXPECT_EQ(s.range.end.col, 13);  // the ')'
  ASSERT_EQ(s.args.size(), 2u);
  EXPECT_EQ(s.args[1]->range.begin.col, 12);
}

// ------------------------------------------------------------------ literals

TEST(Parser, VectorMatrixShapedAndTableLiterals) {
  EXPECT_EQ(exprOf("[1, 2, 3]"), "[vec 1 2 3]");
  EXPECT_EQ(exprOf("[]"), "[vec]");
  EXPECT_EQ(exprOf("[1.0, 2.0 @ 3.0, 4.0]"), "[mat 2 2: d1.000000 d2.000000 d3.000000 d4.000000]");
  EXPECT_EQ(exprOf("[1, 2, 3 @ 4, 5, 6]"), "[mat 3 3: 1 2 3 4 5 6]");
  EXPECT_EQ(exprOf("[1, 2, 3, 4, 5, 6, 7, 8] with(2 | 2 | 2)"), "[vec 1 2 3 4 5 6 7 8 with 2 2 2]");
  EXPECT_EQ(exprOf("[1, 2, 3, 4] with (2|2)"), "[vec 1 2 3 4 with 2 2]");
  EXPECT_EQ(exprOf("{\"a\": 1, 2: \"b\"}"), "{table \"a\" 1 2 \"b\"}");
  EXPECT_EQ(exprOf("[[1, 2], [3]]"), "[vec [vec 1 2] [vec 3]]");
  EXPECT_EQ(exprOf("[1, \"a\", none, true]"), "[vec 1 \"a\" none true]");
}

TEST(Parser, RaggedMatrixIsAnError) {
  auto p = parse("print([1, 2 @ 3]);\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_NE(p->list()[0].message.find("different lengths"), std::string::npos);
}

TEST(Parser, WithShapeNeedsIntegerExtents) {
  auto p = parse("print([1, 2] with (n | 2));\n");
  ASSERT_FALSE(p->list().empty());
  EXPECT_EQ(p->list()[0].category, "Syntax error");
}

// ------------------------------------------------------------------ precedence

TEST(Parser, UnaryMinusBindsTighterThanPower) {
  EXPECT_EQ(exprOf("-2 ** 2"), "(** (- 2) 2)");
  EXPECT_EQ(exprOf("2 ** -1"), "(** 2 (- 1))");
  EXPECT_EQ(exprOf("!a && b"), "(&& (! a) b)");
  EXPECT_EQ(exprOf("--x"), "(- (- x))");
  EXPECT_EQ(exprOf("-a.b"), "(- (field b a))");  // postfix first
}

TEST(Parser, PowerIsRightAssociative) {
  EXPECT_EQ(exprOf("2 ** 3 ** 2"), "(** 2 (** 3 2))");
  EXPECT_EQ(exprOf("a * b ** c"), "(* a (** b c))");
  EXPECT_EQ(exprOf("a ** b * c"), "(* (** a b) c)");
}

TEST(Parser, AndBindsTighterThanOr) {
  EXPECT_EQ(exprOf("a || b && c"), "(|| a (&& b c))");
  EXPECT_EQ(exprOf("a && b || c"), "(|| (&& a b) c)");
  EXPECT_EQ(exprOf("a || b || c"), "(|| (|| a b) c)");
  EXPECT_EQ(exprOf("a == b && c < d"), "(&& (== a b) (< c d))");
}

TEST(Parser, ArithmeticPrecedenceAndLeftAssociativity) {
  EXPECT_EQ(exprOf("1 + 2 * 3 - 4"), "(- (+ 1 (* 2 3)) 4)");
  EXPECT_EQ(exprOf("8 / 4 / 2"), "(/ (/ 8 4) 2)");
  EXPECT_EQ(exprOf("7 % 3 * 2"), "(* (% 7 3) 2)");
  EXPECT_EQ(exprOf("(1 + 2) * 3"), "(* (+ 1 2) 3)");
  EXPECT_EQ(exprOf("a - b - c"), "(- (- a b) c)");
  EXPECT_EQ(exprOf("1 + 2 < 3 * 4"), "(< (+ 1 2) (* 3 4))");
  EXPECT_EQ(exprOf("a < b == c"), "(== (< a b) c)");  // comparisons do not chain
}

TEST(Parser, PostfixChains) {
  EXPECT_EQ(exprOf("f(1)[0].x.m(2, 3)"), "(.m (field x (index (call f 1) 0)) 2 3)");
  EXPECT_EQ(exprOf("c[0][1]"), "(index (index c 0) 1)");
  EXPECT_EQ(exprOf("m::f(1, 2)"), "(call m::f 1 2)");
  EXPECT_EQ(exprOf("m::v + 1"), "(+ m::v 1)");
  EXPECT_EQ(exprOf("x.floor().toInt()"), "(.toInt (.floor x))");
  EXPECT_EQ(exprOf("2.toString()"), "(.toString 2)");
  EXPECT_EQ(exprOf("(a + b).abs()"), "(.abs (+ a b))");
  EXPECT_EQ(exprOf("a[i, j + 1]"), "(index a i (+ j 1))");
}

// ------------------------------------------------------------------ errors and recovery

TEST(Parser, MissingSemicolonIsReportedAtTheLastToken) {
  auto p = parse("print(T)");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  const Diagnostic& d = p->list()[0];
  EXPECT_EQ(d.category, "Syntax error");
  EXPECT_EQ(d.line, 1);
  EXPECT_EQ(d.col, 8);
  EXPECT_EQ(d.message, "missing ';' at end of statement");
  EXPECT_EQ(formatDiagnostic(d, &p->files[0], false),
            "Syntax error at line 1, column 8: missing ';' at end of statement\n"
            "print(T)\n"
            "       ^\n");
  EXPECT_EQ(formatDiagnostic(d, &p->files[0], true).rfind("test.tg:1:8: Syntax error at line 1, column 8", 0), 0u);
}

TEST(Parser, MissingSemicolonAtLineEndKeepsParsingTheNextLine) {
  auto p = parse("int x = 1\nprint(x);\nx = x + 2\nprint(x);\n");
  ASSERT_EQ(p->list().size(), 2u) << p->dump();
  EXPECT_EQ(p->list()[0].line, 1);
  EXPECT_EQ(p->list()[0].col, 9);
  EXPECT_EQ(p->list()[1].line, 3);
  EXPECT_EQ(p->list()[1].col, 9);
  // all four statements survive
  ASSERT_EQ(p->ast.statements.size(), 4u);
  EXPECT_EQ(p->ast.statements[1]->kind, StmtKind::Print);
  EXPECT_EQ(p->ast.statements[3]->kind, StmtKind::Print);
}

TEST(Parser, ThreeIndependentErrorsGiveThreeDiagnostics) {
  auto p = parse(
      "int a = ;\n"
      "print(1);\n"
      "int b = (1 + ;\n"
      "print(2);\n"
      "int c = 3 4;\n"
      "print(3);\n");
  ASSERT_EQ(p->list().size(), 3u) << p->dump();
  EXPECT_EQ(p->list()[0].line, 1);
  EXPECT_EQ(p->list()[0].col, 9);
  EXPECT_EQ(p->list()[1].line, 3);
  EXPECT_EQ(p->list()[1].col, 14);
  EXPECT_EQ(p->list()[2].line, 5);
  EXPECT_EQ(p->list()[2].col, 9);
  for (const Diagnostic& d : p->list()) EXPECT_EQ(d.category, "Syntax error");
  // the statements between the errors were parsed
  int prints = 0;
  for (const auto& s : p->ast.statements) prints += s->kind == StmtKind::Print;
  EXPECT_EQ(prints, 3);
}

TEST(Parser, ErrorsInsideFunctionsSpecialsAndModulesRecover) {
  auto p = parse(
      "func f() {\n"
      "  int a = 1 +;\n"
      "  print(a);\n"
      "}\n"
      "special P {\n"
      "  int x = ;\n"
      "  func m() -> int { return 1; }\n"
      "}\n"
      "module m {\n"
      "  x = 1;\n"
      "}\n"
      "func g() -> int { return 2; }\n");
  ASSERT_EQ(p->list().size(), 3u) << p->dump();
  EXPECT_EQ(p->list()[0].line, 2);
  EXPECT_EQ(p->list()[1].line, 6);
  EXPECT_EQ(p->list()[2].line, 10);
  // declarations after the errors are still there
  ASSERT_EQ(p->ast.functions.size(), 2u);
  EXPECT_EQ(p->ast.functions[1]->name, "g");
  ASSERT_EQ(p->ast.specials.size(), 1u);
  EXPECT_EQ(p->ast.specials[0]->methods.size(), 1u);
  // f's body kept the statement after the broken one
  ASSERT_GE(p->ast.functions[0]->body.size(), 1u);
  EXPECT_EQ(p->ast.functions[0]->body.back()->kind, StmtKind::Print);
}

TEST(Parser, LexicalErrorsBecomeSyntaxErrors) {
  auto p = parse("int x = 1;\nstring s = \"abc;\nprint(x);\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_EQ(p->list()[0].category, "Syntax error");
  EXPECT_EQ(p->list()[0].line, 2);
  EXPECT_EQ(p->list()[0].col, 12);
  EXPECT_NE(p->list()[0].message.find("unterminated string"), std::string::npos);

  p = parse("int big = 99999999999999999999;\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_EQ(p->list()[0].col, 11);
  EXPECT_NE(p->list()[0].message.find("64-bit"), std::string::npos);
}

TEST(Parser, UnclosedAndStrayBraces) {
  auto p = parse("func f() {\n  print(1);\n");
  ASSERT_FALSE(p->list().empty());
  EXPECT_NE(p->list()[0].message.find("'}'"), std::string::npos) << p->dump();

  p = parse("print(1);\n}\nprint(2);\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_EQ(p->list()[0].line, 2);
  EXPECT_EQ(p->ast.statements.size(), 2u);
}

TEST(Parser, MisplacedDeclarations) {
  auto p = parse("func f() {\n  func g() { }\n}\n");
  ASSERT_FALSE(p->list().empty());
  EXPECT_EQ(p->list()[0].line, 2);
  EXPECT_NE(p->list()[0].message.find("top level"), std::string::npos);

  p = parse("if true {\n  import math;\n}\n");
  ASSERT_FALSE(p->list().empty());
  EXPECT_EQ(p->list()[0].line, 2);
}

bool anyMessage(const Parsed& p, const std::string& text) {
  for (const Diagnostic& d : p.list())
    if (d.message.find(text) != std::string::npos) return true;
  return false;
}

std::string nestedIfs(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += "if true { ";
  for (int i = 0; i < n; ++i) s += "} ";
  return s;
}

// Deep nesting must give a diagnostic, not overflow the parser's stack.
TEST(Parser, NestingDepthLimitIsAnErrorNotACrash) {
  const int n = 10000;
  std::vector<std::string> cases = {
      "print(" + std::string(n, '(') + "1" + std::string(n, ')') + ");\n",
      "print(" + std::string(n, '[') + "1" + std::string(n, ']') + ");\n",
      std::string(n, '{') + std::string(n, '}'),
      nestedIfs(n),
      "print(" + std::string(n, '-') + "1);\n",
      "func f() { return " + std::string(n, '!') + "true; }\n",
  };
  {
    std::string s = "print(2";
    for (int i = 0; i < n; ++i) s += " ** 2";
    cases.push_back(s + ");\n");
  }
  {
    std::string s = "print(";
    for (int i = 0; i < n; ++i) s += "f(";
    cases.push_back(s + "1" + std::string(n, ')') + ");\n");
  }
  for (size_t i = 0; i < cases.size(); ++i) {
    auto p = parse(cases[i]);
    ASSERT_FALSE(p->list().empty()) << "case " << i;
    EXPECT_EQ(p->list()[0].category, "Syntax error") << "case " << i;
    EXPECT_EQ(p->list()[0].message.rfind("nesting too deep", 0), 0u) << "case " << i;
    EXPECT_EQ(p->list()[0].line, 1) << "case " << i;
  }
  // the first report is where the limit is crossed, not at the start or the end
  auto p = parse("print(" + std::string(n, '(') + "1" + std::string(n, ')') + ");\n");
  EXPECT_GT(p->list()[0].col, 7);
  EXPECT_LT(p->list()[0].col, n);
}

// One too-deep construct is one problem; it should not flood the user with diagnostics.
TEST(Parser, NestingErrorIsNotReportedThousandsOfTimes) {
  // BUG: 10000 nested blocks give one "nesting too deep" per brace (19600 diagnostics;
  // nested `if` blocks give 29400): after the ParseAbort, block() recovery re-enters
  // block() at every '{', which fails the depth check again. Parenthesised expressions
  // report once. Reproducer: `tglang check` on a file of 10000 '{' then 10000 '}'.
  const int n = 10000;
  for (const std::string& src : {std::string(n, '{') + std::string(n, '}'), nestedIfs(n)}) {
    auto p = parse(src);
    ASSERT_FALSE(p->list().empty());
    EXPECT_TRUE(anyMessage(*p, "nesting too deep"));
    EXPECT_LE(p->list().size(), 10u);
  }
}

// A statement where a module or special member is expected is one error.
TEST(Parser, StatementInModuleOrSpecialBodyIsOneError) {
  // BUG: the member loop's synchronize() stops at a statement keyword (print/return/...)
  // without consuming it, the loop then skips just that keyword and reports the next
  // token again: `special P {\n  print(1);\n}` gives errors at 2:3 and 2:8;
  // `module q {\n  return 1;\n}` at 2:3 and 2:10. The same happens for a `func` inside a
  // block: `func f() {\n  func g() { }\n}` reports "functions can only be declared at top
  // level" at 2:3 and then "missing ';'" at 2:10.
  for (const char* src : {"special P {\n  print(1);\n}\n", "module q {\n  return 1;\n}\n",
                          "module m {\n  for i from 0 to 3 { }\n}\n",
                          "func f() {\n  func g() { }\n}\n"}) {
    auto p = parse(src);
    EXPECT_EQ(p->list().size(), 1u) << src << "\n" << p->dump();
  }
}

// A block still open at the end of the file keeps what it read (editor services see the
// function being typed); each unclosed brace is reported once, as before, and an open
// `try` body adds no "expected 'catch'".
TEST(Parser, BlocksOpenAtTheEndOfTheFileKeepTheirStatements) {
  auto p = parse("func f(int n) {\n  int k = n;\n  if k > 0 {\n    print(k);\n");
  ASSERT_EQ(p->ast.functions.size(), 1u) << p->dump();
  const FuncDecl& f = *p->ast.functions[0];
  ASSERT_EQ(f.body.size(), 2u);
  EXPECT_EQ(f.body[1]->kind, StmtKind::If);
  EXPECT_EQ(f.body[1]->blocks[0].size(), 1u);
  ASSERT_EQ(p->list().size(), 2u) << p->dump();
  EXPECT_EQ(p->list()[0].message, "missing '}': unclosed '{' opened at 3:12");
  EXPECT_EQ(p->list()[1].message, "missing '}': unclosed '{' opened at 1:15");
  p = parse("try {\n  print(1);\n");
  ASSERT_EQ(p->list().size(), 1u) << p->dump();
  EXPECT_EQ(p->list()[0].message, "missing '}': unclosed '{' opened at 1:5");
  p = parse("try { }\n");  // a closed try body without catch is still that error
  ASSERT_EQ(p->list().size(), 1u);
  EXPECT_EQ(p->list()[0].message, "expected 'catch' after the try block");
}

TEST(Parser, ModerateNestingIsAccepted) {
  const int n = 100;
  auto p = parseOk("print(" + std::string(n, '(') + "1" + std::string(n, ')') + ");\n");
  ASSERT_EQ(p->ast.statements.size(), 1u);
  EXPECT_EQ(p->ast.statements[0]->args[0]->kind, ExprKind::IntLit);
  std::string s;
  for (int i = 0; i < 50; ++i) s += "if true { ";
  s += "print(1);";
  for (int i = 0; i < 50; ++i) s += "} ";
  parseOk(s);
}

TEST(Parser, GarbageInputTerminates) {
  // every byte value and some unbalanced punctuation: the parser must make progress
  std::string junk;
  for (int c = 1; c < 256; ++c) junk += static_cast<char>(c);
  auto p = parse(junk + ")))]]]}}} func ( special { module \"");
  EXPECT_FALSE(p->list().empty());
  p = parse("func");
  EXPECT_FALSE(p->list().empty());
  p = parse("special P {");
  EXPECT_FALSE(p->list().empty());
  p = parse("for (");
  EXPECT_FALSE(p->list().empty());
}

}  // namespace
