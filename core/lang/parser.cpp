#include "lang/parser.h"

#include <algorithm>
#include <string>

namespace tg {
namespace {

constexpr int kMaxDepth = 200;       // bracket/block nesting: deeper input is an error, not a stack overflow
constexpr int kMaxExprDepth = 1500;  // height of one expression tree (long operator chains)

struct ParseAbort {};  // thrown to unwind to the statement-level recovery point
struct ParseFatal {};  // nesting limit hit: reported once, parsing stops

class Parser {
 public:
  Parser(const std::vector<Token>& toks, int32_t file, DiagnosticSink& diags)
      : t_(toks), file_(file), diags_(diags) {}

  FileAst run() {
    FileAst ast;
    ast.file = file_;
    while (!at(Tok::End)) {
      size_t before = p_;
      try {
        topLevel(ast);
      } catch (ParseAbort&) {
        synchronize();
      } catch (ParseFatal&) {
        break;  // the rest of the file sits inside the over-deep nesting
      }
      if (p_ == before) advance();  // guarantee progress on garbage
    }
    return ast;
  }

 private:
  // ---- token helpers ----
  const Token& cur() const { return t_[p_]; }
  const Token& peekTok(size_t k) const { return t_[std::min(p_ + k, t_.size() - 1)]; }
  bool at(Tok k) const { return cur().kind == k; }
  bool peekIs(size_t k, Tok kind) const { return peekTok(k).kind == kind; }
  // A postfix operator ('.' or '[') at token k: it would bind tighter than a unary minus.
  bool postfixFollows(size_t k) const { return peekIs(k, Tok::Dot) || peekIs(k, Tok::LBracket); }
  const Token& advance() {
    const Token& tk = t_[p_];
    if (p_ + 1 < t_.size()) ++p_;
    return tk;
  }
  const Token& prev() const { return t_[p_ > 0 ? p_ - 1 : 0]; }
  bool accept(Tok k) {
    if (at(k)) {
      advance();
      return true;
    }
    return false;
  }

  [[noreturn]] void fail(SrcPos at, const std::string& msg) {
    error(at, msg);
    throw ParseAbort{};
  }
  void error(SrcPos at, const std::string& msg) { diags_.report("Syntax error", at, msg); }

  std::string describe(const Token& tk) const {
    if (tk.kind == Tok::Ident) return "'" + tk.text + "'";
    if (tk.kind == Tok::Int || tk.kind == Tok::Double) return "'" + tk.text + "'";
    if (tk.kind == Tok::String) return "string literal";
    return tokName(tk.kind);
  }

  void checkLexError() {
    if (at(Tok::Error)) fail(cur().pos, cur().text);
  }

  const Token& expect(Tok k, const char* context) {
    checkLexError();
    if (!at(k))
      fail(cur().pos, std::string("expected ") + tokName(k) + " " + context + ", found " +
                          describe(cur()));
    return advance();
  }

  std::string expectIdent(const char* context) {
    checkLexError();
    if (!at(Tok::Ident))
      fail(cur().pos, std::string("expected a name ") + context + ", found " + describe(cur()));
    return advance().text;
  }

  // The statement's last token is where a missing ';' is reported (Figure 53).
  void expectSemicolon() {
    if (accept(Tok::Semicolon)) return;
    checkLexError();
    error(prev().pos, "missing ';' at end of statement");
    // A ';' forgotten at a line end: keep parsing the next line as a new statement.
    if (cur().pos.line > prev().end.line || at(Tok::RBrace) || at(Tok::End)) return;
    throw ParseAbort{};
  }

  // Skips the rest of a broken module/special member: up to and including its ';', or to
  // the '}' closing the body, or to the next `func`, with nested brackets skipped whole.
  void skipMember() {
    int depth = 0;
    while (!at(Tok::End)) {
      Tok k = cur().kind;
      if (depth == 0 && (k == Tok::RBrace || k == Tok::Func)) return;
      if (k == Tok::LBrace || k == Tok::LParen || k == Tok::LBracket) ++depth;
      if (k == Tok::RBrace || k == Tok::RParen || k == Tok::RBracket) --depth;
      advance();
      if (depth == 0 && (k == Tok::Semicolon || k == Tok::RBrace)) return;
    }
  }

  void synchronize() {
    while (!at(Tok::End)) {
      if (at(Tok::Semicolon)) {
        advance();
        return;
      }
      if (at(Tok::RBrace) || at(Tok::LBrace)) return;
      switch (cur().kind) {
        case Tok::If: case Tok::For: case Tok::ParFor: case Tok::While: case Tok::Return:
        case Tok::Func: case Tok::Special: case Tok::Module: case Tok::ExtendModule:
        case Tok::Import: case Tok::Test: case Tok::Try: case Tok::Throw: case Tok::Print:
        case Tok::Break: case Tok::Continue:
          return;
        default: break;
      }
      advance();
    }
  }

  SrcRange rangeFrom(SrcPos b) const { return SrcRange{b, prev().end}; }

  struct DepthGuard {
    Parser& p;
    explicit DepthGuard(Parser& pp) : p(pp) {
      if (++p.depth_ > kMaxDepth) {
        --p.depth_;
        p.error(p.cur().pos, "nesting too deep (more than " + std::to_string(kMaxDepth) + " levels)");
        throw ParseFatal{};
      }
    }
    ~DepthGuard() { --p.depth_; }
  };

  // ---- top level ----
  void topLevel(FileAst& ast) {
    checkLexError();
    switch (cur().kind) {
      case Tok::Import: return importDecl(ast);
      case Tok::Module: case Tok::ExtendModule: return moduleDecl(ast);
      case Tok::Func: {
        ast.functions.push_back(funcDecl("", false));
        return;
      }
      case Tok::Special: {
        ast.specials.push_back(specialDecl("", false));
        return;
      }
      case Tok::Extend: {
        ast.specials.push_back(specialDecl("", true));
        return;
      }
      case Tok::Test: return testDecl(ast);
      case Tok::RBrace:
        fail(cur().pos, "unexpected '}' at top level (unbalanced braces)");
      default: {
        StmtPtr s = statement();
        if (s) ast.statements.push_back(std::move(s));
      }
    }
  }

  void importDecl(FileAst& ast) {
    SrcPos b = advance().pos;
    ImportDecl d;
    checkLexError();
    if (at(Tok::String)) {
      d.isString = true;
      d.path = advance().text;
    } else if (at(Tok::Ident)) {
      d.path = advance().text;
    } else {
      fail(cur().pos, "expected a module name or path after 'import', found " + describe(cur()));
    }
    if (accept(Tok::As)) {
      d.alias = expectIdent("after 'as'");
      d.explicitAlias = true;
    } else {
      std::string base = d.path;
      size_t slash = base.find_last_of('/');
      if (slash != std::string::npos) base = base.substr(slash + 1);
      if (base.size() > 3 && base.compare(base.size() - 3, 3, ".tg") == 0)
        base.resize(base.size() - 3);
      d.alias = base;
    }
    d.range = rangeFrom(b);
    expectSemicolon();
    ast.imports.push_back(std::move(d));
  }

  void moduleDecl(FileAst& ast) {
    bool extend = at(Tok::ExtendModule);
    advance();
    std::string name;
    checkLexError();
    if (at(Tok::String) || at(Tok::Ident)) name = advance().text;
    else fail(cur().pos, "expected a module name, found " + describe(cur()));
    (void)extend;
    ast.modules.push_back(name);
    expect(Tok::LBrace, "to open the module body");
    while (!at(Tok::RBrace) && !at(Tok::End)) {
      size_t before = p_;
      try {
        checkLexError();
        if (at(Tok::Func)) {
          ast.functions.push_back(funcDecl(name, false));
        } else if (at(Tok::Special)) {
          ast.specials.push_back(specialDecl(name, false));
        } else if (at(Tok::Semicolon)) {
          advance();
        } else if (isDeclStart()) {
          StmtPtr s = varDecl();
          s->name = name + "::" + s->name;
          ast.statements.push_back(std::move(s));
        } else {
          fail(cur().pos, "expected a function, variable or special declaration in module '" +
                              name + "', found " + describe(cur()));
        }
      } catch (ParseAbort&) {
        skipMember();
      }
      if (p_ == before) advance();
    }
    expect(Tok::RBrace, "to close the module body");
  }

  void testDecl(FileAst& ast) {
    SrcPos b = advance().pos;
    auto t = std::make_unique<TestDecl>();
    checkLexError();
    if (!at(Tok::String)) fail(cur().pos, "expected a test name string after 'test'");
    t->name = advance().text;
    t->body = block();
    t->range = rangeFrom(b);
    ast.tests.push_back(std::move(t));
  }

  std::unique_ptr<FuncDecl> funcDecl(const std::string& qualifier, bool inSpecial) {
    SrcPos b = advance().pos;  // 'func'
    auto f = std::make_unique<FuncDecl>();
    f->qualifier = qualifier;
    f->isMethod = inSpecial;
    while (accept(Tok::Cached)) f->cached = true;
    checkLexError();
    SrcPos nb = cur().pos;
    f->name = expectIdent("for the function");
    f->nameRange = rangeFrom(nb);
    f->isInit = inSpecial && f->name == "init";
    expect(Tok::LParen, "after the function name");
    if (!at(Tok::RParen)) {
      do {
        Param p;
        SrcPos pb = cur().pos;
        p.type = typeExpr();
        p.name = expectIdent("for the parameter");
        p.range = rangeFrom(pb);
        f->params.push_back(std::move(p));
      } while (accept(Tok::Comma));
    }
    expect(Tok::RParen, "to close the parameter list");
    if (accept(Tok::Arrow)) f->ret = typeExpr();
    f->body = block();
    f->range = rangeFrom(b);
    return f;
  }

  std::unique_ptr<SpecialDecl> specialDecl(const std::string& qualifier, bool extension) {
    SrcPos b = cur().pos;
    if (extension) {
      advance();  // 'extend'
      if (!at(Tok::Special)) fail(cur().pos, "expected 'special' after 'extend'");
    }
    advance();  // 'special'
    auto s = std::make_unique<SpecialDecl>();
    s->isExtension = extension;
    const SrcPos nb = cur().pos;
    std::string name = expectIdent("for the special");
    while (accept(Tok::ColonColon)) name += "::" + expectIdent("after '::'");
    s->nameRange = rangeFrom(nb);
    s->name = qualifier.empty() || extension ? name : qualifier + "::" + name;
    expect(Tok::LBrace, "to open the special body");
    while (!at(Tok::RBrace) && !at(Tok::End)) {
      size_t before = p_;
      try {
        checkLexError();
        if (at(Tok::Func)) {
          s->methods.push_back(funcDecl(s->name, true));
        } else if (at(Tok::Semicolon)) {
          advance();
        } else if (!extension && isDeclStart()) {
          FieldDecl fd;
          SrcPos fb = cur().pos;
          fd.type = typeExpr();
          const SrcPos nb = cur().pos;
          fd.name = expectIdent("for the field");
          fd.nameRange = rangeFrom(nb);
          if (accept(Tok::Assign)) fd.init = expr();
          fd.range = rangeFrom(fb);
          expectSemicolon();
          s->fields.push_back(std::move(fd));
        } else {
          fail(cur().pos, std::string("expected a ") + (extension ? "method" : "field or method") +
                              " declaration, found " + describe(cur()));
        }
      } catch (ParseAbort&) {
        skipMember();
      }
      if (p_ == before) advance();
    }
    expect(Tok::RBrace, "to close the special body");
    s->range = rangeFrom(b);
    return s;
  }

  // ---- types ----
  bool isDeclStart() const {
    const Token& a = cur();
    if (a.kind == Tok::None) return peekIs(1, Tok::Ident);
    if (a.kind != Tok::Ident) return false;
    if (a.text == "array" && peekIs(1, Tok::Lt)) return true;
    // Name<INT> Ident: a parametrised library type (`fdmGrid<2> g;`); `a < 2 > b` is no
    // expression statement anyone writes (a bool compared with >).
    if (peekIs(1, Tok::Lt) && peekIs(2, Tok::Int) && peekIs(3, Tok::Gt) && peekIs(4, Tok::Ident)) return true;
    if (peekIs(1, Tok::Ident)) return true;
    // qualified special type: geom::Point p
    size_t k = 1;
    while (peekIs(k, Tok::ColonColon) && peekIs(k + 1, Tok::Ident)) k += 2;
    return k > 1 && peekIs(k, Tok::Ident);
  }

  TypeExpr typeExpr() {
    TypeExpr t;
    SrcPos b = cur().pos;
    checkLexError();
    if (at(Tok::None)) {
      advance();
      t.name = "none";
      t.range = rangeFrom(b);
      return t;
    }
    t.name = expectIdent("for a type");
    if (t.name == "array" && accept(Tok::Lt)) {
      checkLexError();
      if (!at(Tok::Ident) || (cur().text != "double" && cur().text != "int" && cur().text != "bool"))
        fail(cur().pos, "expected an array element type (double, int or bool), found " +
                            describe(cur()));
      t.dtype = advance().text;
      if (accept(Tok::Comma)) {
        if (at(Tok::Int)) {
          t.rank = static_cast<int>(advance().ival);
        } else if (at(Tok::Ident)) {
          t.rankName = advance().text;
        } else if (accept(Tok::LBrace)) {
          do {
            if (at(Tok::Int) || at(Tok::Ident)) t.shapeDims.push_back(advance().text);
            else fail(cur().pos, "expected an array extent (integer or name), found " + describe(cur()));
          } while (accept(Tok::Comma));
          expect(Tok::RBrace, "to close the array shape");
        } else {
          fail(cur().pos, "expected an array rank or shape, found " + describe(cur()));
        }
        if (accept(Tok::Comma)) {
          if (!at(Tok::String)) fail(cur().pos, "expected a filler string");
          t.filler = advance().text;
        }
      }
      expect(Tok::Gt, "to close the array type");
    } else if (at(Tok::Lt) && peekIs(1, Tok::Int) && peekIs(2, Tok::Gt)) {
      // A library type's parameter, as in fdmGrid<2> (which library types take one is the
      // registry's business, checked by the checker).
      advance();
      const int64_t p = advance().ival;
      t.typeParam = p > 1000000 ? 1000000 : static_cast<int>(p);
      advance();
    } else {
      while (at(Tok::ColonColon) && peekIs(1, Tok::Ident)) {
        advance();
        t.name += "::" + advance().text;
      }
    }
    t.range = rangeFrom(b);
    return t;
  }

  // ---- statements ----
  Block block() {
    const SrcPos open = cur().pos;
    expect(Tok::LBrace, "to open a block");
    Block b;
    DepthGuard g(*this);
    while (!at(Tok::RBrace) && !at(Tok::End)) {
      size_t before = p_;
      try {
        StmtPtr s = statement();
        if (s) b.push_back(std::move(s));
      } catch (ParseAbort&) {
        synchronize();
        if (at(Tok::LBrace)) {  // skip a stray nested block wholesale
          try {
            block();
          } catch (ParseAbort&) {
          }
        }
      }
      if (p_ == before) advance();
    }
    if (at(Tok::End)) {  // the end of the file is far from the cause: name the opening brace
      error(cur().pos, "missing '}': unclosed '{' opened at " + std::to_string(open.line) + ":" +
                           std::to_string(open.col));
      // The statements read so far are kept (each enclosing block reports its own brace, as
      // when this threw): editor services then still see a function being typed.
      unclosedAtEnd_ = true;
      return b;
    }
    advance();
    return b;
  }

  StmtPtr mk(StmtKind k, SrcPos b) { return std::make_unique<Stmt>(k, SrcRange{b, b}); }

  StmtPtr statement() {
    checkLexError();
    SrcPos b = cur().pos;
    switch (cur().kind) {
      case Tok::Semicolon: advance(); return nullptr;
      case Tok::LBrace: {
        auto s = mk(StmtKind::Block, b);
        s->body = block();
        s->range = rangeFrom(b);
        return s;
      }
      case Tok::Print: {
        advance();
        auto s = mk(StmtKind::Print, b);
        expect(Tok::LParen, "after 'print'");
        if (!at(Tok::RParen)) {
          do s->args.push_back(expr());
          while (accept(Tok::Comma));
        }
        expect(Tok::RParen, "to close print(...)");
        s->range = rangeFrom(b);
        expectSemicolon();
        return s;
      }
      case Tok::Return: {
        advance();
        auto s = mk(StmtKind::Return, b);
        if (!at(Tok::Semicolon) && !at(Tok::RBrace) && cur().pos.line == prev().end.line)
          s->value = expr();
        s->range = rangeFrom(b);
        expectSemicolon();
        return s;
      }
      case Tok::Break: case Tok::Continue: {
        auto s = mk(at(Tok::Break) ? StmtKind::Break : StmtKind::Continue, b);
        advance();
        s->range = rangeFrom(b);
        expectSemicolon();
        return s;
      }
      case Tok::If: return ifStmt();
      case Tok::While: {
        advance();
        auto s = mk(StmtKind::While, b);
        s->value = expr();
        s->body = block();
        s->range = rangeFrom(b);
        return s;
      }
      case Tok::For: case Tok::ParFor: return forStmt();
      case Tok::Throw: return throwStmt();
      case Tok::Try: return tryStmt();
      case Tok::Func:
        // report once, then consume the whole declaration so it causes no further errors
        error(b, "functions can only be declared at top level or in a module");
        funcDecl("", false);
        return nullptr;
      case Tok::Import:
        fail(b, "imports must be at top level");
      default: break;
    }
    if (isDeclStart()) {
      StmtPtr s = varDecl();
      return s;
    }
    ExprPtr e = expr();
    if (at(Tok::Assign)) {
      advance();
      auto s = mk(StmtKind::Assign, b);
      ExprKind k = e->kind;
      if (k != ExprKind::Name && k != ExprKind::Index && k != ExprKind::Field &&
          k != ExprKind::ModuleName)
        error(e->range.begin, "cannot assign to this expression");
      s->target = std::move(e);
      s->value = expr();
      s->range = rangeFrom(b);
      expectSemicolon();
      return s;
    }
    auto s = mk(StmtKind::ExprStmt, b);
    s->value = std::move(e);
    s->range = rangeFrom(b);
    expectSemicolon();
    return s;
  }

  StmtPtr varDecl() {
    SrcPos b = cur().pos;
    auto s = mk(StmtKind::VarDecl, b);
    s->declType = typeExpr();
    const SrcPos nb = cur().pos;
    s->name = expectIdent("for the variable");
    s->nameRange = rangeFrom(nb);
    if (accept(Tok::Assign)) {
      s->init = expr();
    } else if (at(Tok::LParen)) {
      advance();
      s->hasCtorArgs = true;
      if (!at(Tok::RParen)) {
        do s->ctorArgs.push_back(expr());
        while (accept(Tok::Comma));
      }
      expect(Tok::RParen, "to close the constructor arguments");
    }
    s->range = rangeFrom(b);
    expectSemicolon();
    return s;
  }

  StmtPtr ifStmt() {
    SrcPos b = advance().pos;
    auto s = mk(StmtKind::If, b);
    s->conds.push_back(expr());
    s->blocks.push_back(block());
    while (at(Tok::Elif) || (at(Tok::Else) && peekIs(1, Tok::If))) {
      if (at(Tok::Else)) advance();  // accept `else if` as `elif`
      advance();
      s->conds.push_back(expr());
      s->blocks.push_back(block());
    }
    if (accept(Tok::Else)) {
      s->hasElse = true;
      s->elseBlock = block();
    }
    s->range = rangeFrom(b);
    return s;
  }

  StmtPtr forStmt() {
    bool parallel = at(Tok::ParFor);
    SrcPos b = advance().pos;
    auto s = mk(StmtKind::ForRange, b);
    s->parallel = parallel;
    if (accept(Tok::LParen)) {
      do {
        SrcPos vb = cur().pos;
        s->vars.push_back(expectIdent("for the loop variable"));
        s->varRanges.push_back(rangeFrom(vb));
      } while (accept(Tok::Comma));
      expect(Tok::RParen, "after the loop variables");
      expect(Tok::Colon, "after the loop variables");
      checkLexError();
      std::string form = at(Tok::Ident) ? cur().text : "";
      if (form != "enumerate" && form != "zip" && form != "grid")
        fail(cur().pos, "expected enumerate(...), zip(...) or grid(...) after '(vars) :'");
      advance();
      expect(Tok::LParen, "after the iteration form");
      if (form == "enumerate") {
        s->kind = StmtKind::ForEnumerate;
        s->value = expr();
        if (s->vars.size() != 2) error(b, "enumerate needs exactly two loop variables (index, value)");
      } else {
        s->kind = form == "zip" ? StmtKind::ForZip : StmtKind::ForGrid;
        do s->args.push_back(expr());
        while (accept(Tok::Comma));
        if (s->vars.size() != s->args.size())
          error(b, form + " needs one loop variable per operand (" + std::to_string(s->vars.size()) +
                       " variables, " + std::to_string(s->args.size()) + " operands)");
      }
      expect(Tok::RParen, "to close the iteration form");
    } else {
      SrcPos vb = cur().pos;
      s->vars.push_back(expectIdent("for the loop variable"));
      s->varRanges.push_back(rangeFrom(vb));
      if (accept(Tok::From)) {
        s->from = expr();
        if (accept(Tok::Through)) s->inclusive = true;
        else expect(Tok::To, "('to' or 'through') after the loop start");
        s->to = expr();
        if (accept(Tok::By)) s->by = expr();
      } else if (accept(Tok::Colon)) {
        s->kind = StmtKind::ForIter;
        s->value = expr();
      } else {
        fail(cur().pos, "expected 'from' or ':' after the loop variable, found " + describe(cur()));
      }
    }
    if (accept(Tok::When)) s->when = expr();
    s->body = block();
    s->range = rangeFrom(b);
    return s;
  }

  StmtPtr throwStmt() {
    SrcPos b = advance().pos;
    auto s = mk(StmtKind::Throw, b);
    checkLexError();
    if (at(Tok::Ident) && peekIs(1, Tok::LParen)) {
      s->name = advance().text;
      advance();
      if (!at(Tok::RParen)) s->value = expr();
      expect(Tok::RParen, "to close the error message");
    } else {
      s->rethrow = true;
      s->value = expr();
    }
    s->range = rangeFrom(b);
    expectSemicolon();
    return s;
  }

  StmtPtr tryStmt() {
    SrcPos b = advance().pos;
    auto s = mk(StmtKind::Try, b);
    s->body = block();
    if (!at(Tok::Catch)) {
      if (unclosedAtEnd_) return s;  // the unclosed brace is the error, already reported
      fail(cur().pos, "expected 'catch' after the try block");
    }
    while (at(Tok::Catch)) {
      CatchClause c;
      SrcPos cb = advance().pos;
      if (at(Tok::Ident)) c.category = advance().text;
      if (accept(Tok::As)) {
        const SrcPos nb = cur().pos;
        c.bindName = expectIdent("after 'as'");
        c.bindRange = rangeFrom(nb);
      }
      c.body = block();
      c.range = rangeFrom(cb);
      s->catches.push_back(std::move(c));
    }
    s->range = rangeFrom(b);
    return s;
  }

  // ---- expressions ----
  ExprPtr mkE(ExprKind k, SrcPos b) { return std::make_unique<Expr>(k, SrcRange{b, b}); }

  // Sets e's height from its children; refuses trees later passes could not recurse over.
  ExprPtr sized(ExprPtr e) {
    int d = 0;
    if (e->object) d = e->object->depth;
    for (const ExprPtr& a : e->args) d = std::max(d, a->depth);
    e->depth = d + 1;
    if (e->depth > kMaxExprDepth)
      fail(e->range.begin, "expression too deeply nested (more than " + std::to_string(kMaxExprDepth) +
                               " levels; split it into several statements)");
    return e;
  }

  ExprPtr binary(Tok op, ExprPtr l, ExprPtr r) {
    SrcPos b = l->range.begin;
    auto e = mkE(ExprKind::Binary, b);
    e->op = op;
    e->range.end = r->range.end;
    e->args.push_back(std::move(l));
    e->args.push_back(std::move(r));
    return sized(std::move(e));
  }

  ExprPtr expr() {
    DepthGuard g(*this);
    return orExpr();
  }
  ExprPtr orExpr() {
    ExprPtr l = andExpr();
    while (at(Tok::OrOr)) {
      advance();
      l = binary(Tok::OrOr, std::move(l), andExpr());
    }
    return l;
  }
  ExprPtr andExpr() {
    ExprPtr l = cmpExpr();
    while (at(Tok::AndAnd)) {
      advance();
      l = binary(Tok::AndAnd, std::move(l), cmpExpr());
    }
    return l;
  }
  ExprPtr cmpExpr() {
    ExprPtr l = addExpr();
    while (at(Tok::Eq) || at(Tok::Ne) || at(Tok::Lt) || at(Tok::Le) || at(Tok::Gt) || at(Tok::Ge)) {
      Tok op = advance().kind;
      l = binary(op, std::move(l), addExpr());
    }
    return l;
  }
  ExprPtr addExpr() {
    ExprPtr l = mulExpr();
    while (at(Tok::Plus) || at(Tok::Minus)) {
      Tok op = advance().kind;
      l = binary(op, std::move(l), mulExpr());
    }
    return l;
  }
  ExprPtr mulExpr() {
    ExprPtr l = powExpr();
    while (at(Tok::Star) || at(Tok::Slash) || at(Tok::Percent)) {
      Tok op = advance().kind;
      l = binary(op, std::move(l), powExpr());
    }
    return l;
  }
  ExprPtr powExpr() {
    ExprPtr l = unaryExpr();
    if (at(Tok::StarStar)) {
      advance();
      DepthGuard g(*this);
      return binary(Tok::StarStar, std::move(l), powExpr());  // right-associative
    }
    return l;
  }
  ExprPtr unaryExpr() {
    if (at(Tok::Minus) && peekIs(1, Tok::Error) && peekTok(1).int64MinMagnitude && !postfixFollows(2)) {
      SrcPos b = cur().pos;  // -9223372036854775808: INT64_MIN, whose magnitude is no int
      advance();
      advance();
      auto e = mkE(ExprKind::IntLit, b);
      e->ival = INT64_MIN;
      e->range = rangeFrom(b);
      return e;
    }
    if (at(Tok::Minus) || at(Tok::Bang)) {
      SrcPos b = cur().pos;
      Tok op = advance().kind;
      DepthGuard g(*this);
      ExprPtr operand = unaryExpr();
      auto e = mkE(ExprKind::Unary, b);
      e->op = op;
      e->range.end = operand->range.end;
      e->args.push_back(std::move(operand));
      return sized(std::move(e));
    }
    return postfix(sized(primary()));
  }

  void argList(std::vector<ExprPtr>& out, Tok close, const char* what) {
    if (!at(close)) {
      do out.push_back(expr());
      while (accept(Tok::Comma));
    }
    expect(close, what);
  }

  ExprPtr postfix(ExprPtr e) {
    for (;;) {
      SrcPos b = e->range.begin;
      if (at(Tok::Dot)) {
        advance();
        const SrcPos np = cur().pos;
        std::string name = expectIdent("after '.'");
        if (at(Tok::LParen)) {
          advance();
          auto m = mkE(ExprKind::MethodCall, b);
          m->name = name;
          m->namePos = np;
          m->object = std::move(e);
          argList(m->args, Tok::RParen, "to close the method arguments");
          m->range = rangeFrom(b);
          e = sized(std::move(m));
        } else {
          auto f = mkE(ExprKind::Field, b);
          f->name = name;
          f->namePos = np;
          f->object = std::move(e);
          f->range = rangeFrom(b);
          e = sized(std::move(f));
        }
      } else if (at(Tok::LBracket)) {
        advance();
        auto ix = mkE(ExprKind::Index, b);
        ix->object = std::move(e);
        argList(ix->args, Tok::RBracket, "to close the index");
        if (ix->args.empty()) error(prev().pos, "an index needs at least one subscript");
        ix->range = rangeFrom(b);
        e = sized(std::move(ix));
      } else {
        return e;
      }
    }
  }

  ExprPtr primary() {
    checkLexError();
    SrcPos b = cur().pos;
    switch (cur().kind) {
      case Tok::Int: {
        auto e = mkE(ExprKind::IntLit, b);
        e->ival = advance().ival;
        e->range = rangeFrom(b);
        return e;
      }
      case Tok::Double: {
        auto e = mkE(ExprKind::DoubleLit, b);
        e->dval = advance().dval;
        e->range = rangeFrom(b);
        return e;
      }
      case Tok::String: {
        auto e = mkE(ExprKind::StringLit, b);
        e->name = advance().text;
        e->range = rangeFrom(b);
        return e;
      }
      case Tok::True: case Tok::False: {
        auto e = mkE(ExprKind::BoolLit, b);
        e->bval = advance().kind == Tok::True;
        e->range = rangeFrom(b);
        return e;
      }
      case Tok::None: {
        advance();
        auto e = mkE(ExprKind::NoneLit, b);
        e->range = rangeFrom(b);
        return e;
      }
      case Tok::LParen: {
        advance();
        ExprPtr e = expr();
        expect(Tok::RParen, "to close the parenthesis");
        return e;
      }
      case Tok::LBracket: return vectorLiteral();
      case Tok::LBrace: return tableLiteral();
      case Tok::Ident: {
        std::string name = advance().text;
        if (at(Tok::ColonColon)) {
          advance();
          const SrcPos np = cur().pos;
          std::string member = expectIdent("after '::'");
          // nested qualification (mod::Special::x is not supported; mod::Type is)
          if (at(Tok::LParen)) {
            advance();
            auto e = mkE(ExprKind::ModuleCall, b);
            e->module = name;
            e->name = member;
            e->namePos = np;
            argList(e->args, Tok::RParen, "to close the arguments");
            e->range = rangeFrom(b);
            return e;
          }
          auto e = mkE(ExprKind::ModuleName, b);
          e->module = name;
          e->name = member;
          e->namePos = np;
          e->range = rangeFrom(b);
          return e;
        }
        if (at(Tok::LParen)) {
          advance();
          auto e = mkE(ExprKind::Call, b);
          e->name = name;
          argList(e->args, Tok::RParen, "to close the arguments");
          e->range = rangeFrom(b);
          return e;
        }
        auto e = mkE(ExprKind::Name, b);
        e->name = name;
        e->range = rangeFrom(b);
        return e;
      }
      default:
        fail(b, "expected an expression, found " + describe(cur()));
    }
  }

  ExprPtr vectorLiteral() {
    SrcPos b = advance().pos;  // '['
    auto e = mkE(ExprKind::Vector, b);
    if (at(Tok::RBracket)) {
      advance();
      e->range = rangeFrom(b);
      return e;
    }
    int rowLen = 0;
    bool matrix = false;
    for (;;) {
      e->args.push_back(expr());
      ++rowLen;
      if (accept(Tok::Comma)) continue;
      if (accept(Tok::At)) {
        matrix = true;
        e->rowLengths.push_back(rowLen);
        rowLen = 0;
        continue;
      }
      break;
    }
    expect(Tok::RBracket, "to close the literal");
    if (matrix) {
      e->kind = ExprKind::Matrix;
      e->rowLengths.push_back(rowLen);
      for (int n : e->rowLengths)
        if (n != e->rowLengths[0]) {
          error(b, "matrix literal rows have different lengths");
          break;
        }
    }
    if (at(Tok::With)) {
      advance();
      expect(Tok::LParen, "after 'with'");
      do {
        if (!at(Tok::Int)) fail(cur().pos, "expected an integer extent in the shape, found " + describe(cur()));
        e->withShape.push_back(advance().ival);
      } while (accept(Tok::Pipe) || accept(Tok::Comma));
      expect(Tok::RParen, "to close the shape");
    }
    e->range = rangeFrom(b);
    return e;
  }

  ExprPtr tableLiteral() {
    SrcPos b = advance().pos;  // '{'
    auto e = mkE(ExprKind::TableLit, b);
    if (!at(Tok::RBrace)) {
      do {
        e->args.push_back(expr());
        expect(Tok::Colon, "between a table key and its value");
        e->args.push_back(expr());
      } while (accept(Tok::Comma));
    }
    expect(Tok::RBrace, "to close the table literal");
    e->range = rangeFrom(b);
    return e;
  }

  const std::vector<Token>& t_;
  int32_t file_;
  DiagnosticSink& diags_;
  size_t p_ = 0;
  int depth_ = 0;
  bool unclosedAtEnd_ = false;  // a block ran into the end of the file
};

}  // namespace

FileAst parseFile(const std::vector<Token>& tokens, int32_t fileIndex, DiagnosticSink& diags) {
  return Parser(tokens, fileIndex, diags).run();
}

}  // namespace tg
