// Language services over the checker's symbol index (lang/symbols.h) and the typed AST.
//
// Broken code: the parser recovers at statement boundaries and keeps blocks left open at the
// end of the file, and the checker runs on whatever parsed (a build stops at the first syntax
// error; here the diagnostics are ignored). A member completion needs the receiver's type,
// but `m.` alone does not parse: its statement is dropped. So completion re-analyses the file
// with the line patched at the cursor: a placeholder member name, and the brackets the line
// left open closed when nothing follows the cursor (`foo(m.` -> `foo(m.__tg_member__)`).
// Signature help patches the same way when the call it is in did not parse.
#include "api/language_services.h"

#include <algorithm>
#include <climits>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>

#include "api/engine.h"
#include "lang/checker.h"

namespace tg {

namespace {

using nlohmann::json;

constexpr const char* kPlaceholder = "__tg_member__";

// ---------------------------------------------------------------- text and positions

// Byte offset of (line, col) in text, col counted in code points; npos if outside the
// text (col may be one past the line's last character).
size_t byteOffset(const std::string& text, int line, int col) {
  if (line < 1 || col < 1) return std::string::npos;
  size_t at = 0;
  for (int l = 1; l < line; ++l) {
    at = text.find('\n', at);
    if (at == std::string::npos) return std::string::npos;
    ++at;
  }
  for (int c = 1; c < col; ++c) {
    if (at >= text.size() || text[at] == '\n') return std::string::npos;
    ++at;
    while (at < text.size() && (static_cast<unsigned char>(text[at]) & 0xC0) == 0x80) ++at;
  }
  return at;
}

bool isIdentChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}

json rangeJson(const SrcRange& r) {
  // Monaco ranges end after the last character
  return json{{"startLineNumber", r.begin.line}, {"startColumn", r.begin.col},
              {"endLineNumber", r.end.line}, {"endColumn", r.end.col + 1}};
}

bool samePos(const SrcPos& a, const SrcPos& b) { return a.line == b.line && a.col == b.col; }

// ---------------------------------------------------------------- analysis

struct Analysis {
  std::vector<SourceText> files;
  DiagnosticSink diags{&files};
  std::unique_ptr<SourceLoader> loader;
  SymbolIndex symbols;
  CheckedProgram checked;
  const LibraryInterface* lib = nullptr;

  const FileAst& ast(int f) const { return *loader->asts[static_cast<size_t>(f)]; }
  const std::vector<Token>& tokens(int f) const { return loader->tokens[static_cast<size_t>(f)]; }
};

// Parses the main text (and its imports) and checks it, diagnostics or not.
std::unique_ptr<Analysis> analyse(const ServiceRequest& rq, const std::string& mainText) {
  auto a = std::make_unique<Analysis>();
  a->lib = &libraryInterfaceOf(registryOrStandard(rq.registry));
  a->loader = std::make_unique<SourceLoader>(rq.readFile, a->files, a->diags);
  a->loader->keepTokens = true;
  a->loader->loadMain(rq.path, mainText);
  CheckInput in;
  for (auto& f : a->loader->asts) in.files.push_back(f.get());
  in.fileOrder = a->loader->order;
  in.fileImports = a->loader->fileImports;
  in.library = a->lib;
  in.symbols = &a->symbols;
  a->checked = checkProgram(in, a->diags);
  return a;
}

// The request's file text and cursor, validated.
struct Cursor {
  std::string text;
  size_t offset = 0;  // byte offset of the cursor
  SrcPos pos;         // file 0
  std::string lineText;
  size_t lineStart = 0;
};

bool readCursor(const ServiceRequest& rq, Cursor& c) {
  const ReadFileFn& read = rq.readFile ? rq.readFile : ReadFileFn(readFileFromDisk);
  if (!read(rq.path, c.text)) return false;
  c.offset = byteOffset(c.text, rq.line, rq.column);
  if (c.offset == std::string::npos) return false;
  c.pos = SrcPos{0, rq.line, rq.column};
  c.lineStart = byteOffset(c.text, rq.line, 1);
  size_t end = c.text.find('\n', c.lineStart);
  c.lineText = c.text.substr(c.lineStart, end == std::string::npos ? std::string::npos : end - c.lineStart);
  return true;
}

// Inside a string literal or after // on the cursor's line (before the cursor)? Returns
// 's' (string; openQuote set), 'c' (comment) or 0.
char lexicalContext(const Cursor& c, size_t& openQuote) {
  const std::string before = c.text.substr(c.lineStart, c.offset - c.lineStart);
  bool inString = false;
  for (size_t i = 0; i < before.size(); ++i) {
    const char ch = before[i];
    if (inString) {
      if (ch == '\\') ++i;
      else if (ch == '"') inString = false;
    } else if (ch == '"') {
      inString = true;
      openQuote = i;
    } else if (ch == '/' && i + 1 < before.size() && before[i + 1] == '/') {
      return 'c';
    }
  }
  return inString ? 's' : 0;
}

// The identifier characters just before the cursor (the word being typed).
std::string wordBefore(const Cursor& c) {
  size_t b = c.offset;
  while (b > c.lineStart && isIdentChar(c.text[b - 1])) --b;
  return c.text.substr(b, c.offset - b);
}

// Index of the last token that ends before p (p excluded); -1 if none.
int lastTokenBefore(const std::vector<Token>& toks, const SrcPos& p) {
  int found = -1;
  for (size_t i = 0; i < toks.size() && toks[i].kind != Tok::End; ++i) {
    if (posLessEq(p, toks[i].end)) break;
    found = static_cast<int>(i);
  }
  return found;
}

// `text` with `insert` at the cursor, then the brackets the cursor's line left open closed
// when nothing but blanks follows the cursor.
std::string patched(const Cursor& c, const std::vector<Token>& toks, const std::string& insert) {
  std::string closers;
  size_t rest = c.offset;
  while (rest < c.text.size() && (c.text[rest] == ' ' || c.text[rest] == '\t' || c.text[rest] == '\r')) ++rest;
  if (rest >= c.text.size() || c.text[rest] == '\n') {
    std::vector<Tok> open;
    for (const Token& t : toks) {
      if (t.kind == Tok::End || !posLessEq(t.end, SrcPos{0, c.pos.line, c.pos.col - 1})) break;
      if (t.pos.line != c.pos.line) continue;
      if (t.kind == Tok::Semicolon || t.kind == Tok::LBrace || t.kind == Tok::RBrace) open.clear();
      if (t.kind == Tok::LParen || t.kind == Tok::LBracket) open.push_back(t.kind);
      if ((t.kind == Tok::RParen || t.kind == Tok::RBracket) && !open.empty()) open.pop_back();
    }
    for (auto it = open.rbegin(); it != open.rend(); ++it) closers += *it == Tok::LParen ? ")" : "]";
  }
  return c.text.substr(0, c.offset) + insert + closers + c.text.substr(c.offset);
}

// `text` with the brackets the cursor's line leaves open closed before the line's last ';'
// (or at its end): a statement broken by a missing ')' parses again.
std::string lineClosed(const Cursor& c, const std::vector<Token>& toks) {
  std::vector<const Token*> line;
  for (const Token& t : toks)
    if (t.kind != Tok::End && t.pos.line == c.pos.line) line.push_back(&t);
  size_t stop = line.size();
  if (stop > 0 && line[stop - 1]->kind == Tok::Semicolon) --stop;
  std::vector<Tok> open;
  for (size_t i = 0; i < stop; ++i) {
    const Tok k = line[i]->kind;
    if (k == Tok::LParen || k == Tok::LBracket) open.push_back(k);
    if ((k == Tok::RParen || k == Tok::RBracket) && !open.empty()) open.pop_back();
  }
  if (open.empty()) return c.text;
  std::string closers;
  for (auto it = open.rbegin(); it != open.rend(); ++it) closers += *it == Tok::LParen ? ")" : "]";
  size_t at = c.lineStart + c.lineText.size();
  if (stop < line.size()) at = byteOffset(c.text, c.pos.line, line[stop]->pos.col);
  if (at == std::string::npos) return c.text;
  return c.text.substr(0, at) + closers + c.text.substr(at);
}

// ---------------------------------------------------------------- AST walk

void walkExpr(Expr& e, const std::function<void(Expr&)>& f) {
  f(e);
  if (e.object) walkExpr(*e.object, f);
  for (ExprPtr& a : e.args) walkExpr(*a, f);
}

void walkBlock(Block& b, const std::function<void(Expr&)>& f);

void walkStmt(Stmt& s, const std::function<void(Expr&)>& f) {
  for (ExprPtr* e : {&s.init, &s.target, &s.value, &s.from, &s.to, &s.by, &s.when})
    if (*e) walkExpr(**e, f);
  for (ExprPtr& e : s.ctorArgs) walkExpr(*e, f);
  for (ExprPtr& e : s.args) walkExpr(*e, f);
  for (ExprPtr& e : s.conds) walkExpr(*e, f);
  for (Block& b : s.blocks) walkBlock(b, f);
  walkBlock(s.elseBlock, f);
  walkBlock(s.body, f);
  for (CatchClause& c : s.catches) walkBlock(c.body, f);
}

void walkBlock(Block& b, const std::function<void(Expr&)>& f) {
  for (StmtPtr& s : b) walkStmt(*s, f);
}

void walkFile(FileAst& ast, const std::function<void(Expr&)>& f) {
  walkBlock(ast.statements, f);
  for (auto& fn : ast.functions) walkBlock(fn->body, f);
  for (auto& sp : ast.specials) {
    for (FieldDecl& fd : sp->fields)
      if (fd.init) walkExpr(*fd.init, f);
    for (auto& m : sp->methods) walkBlock(m->body, f);
  }
  for (auto& t : ast.tests) walkBlock(t->body, f);
}

// The member access (o.name, o.name(...)) whose name starts at p, or nullptr.
Expr* memberAt(Analysis& a, const SrcPos& p) {
  Expr* found = nullptr;
  walkFile(*a.loader->asts[0], [&](Expr& e) {
    if ((e.kind == ExprKind::Field || e.kind == ExprKind::MethodCall) && samePos(e.namePos, p)) found = &e;
  });
  return found;
}

// ---------------------------------------------------------------- signatures

struct SigText {
  std::string label;
  std::vector<std::pair<int, int>> params;  // [from, to) in label
  std::string ret;
};

SigText makeSig(const std::string& name, const std::vector<std::string>& params, const std::string& ret) {
  SigText s;
  s.label = name + "(";
  for (size_t i = 0; i < params.size(); ++i) {
    if (i) s.label += ", ";
    const int from = static_cast<int>(s.label.size());
    s.label += params[i];
    s.params.push_back({from, static_cast<int>(s.label.size())});
  }
  s.label += ")";
  if (!ret.empty()) s.label += " -> " + ret;
  s.ret = ret;
  return s;
}

// "math::sqrt", "surfaceMesh.vertexCount", "sum"; a constructor is named by its type
std::string nativeName(const NativeSig& n) {
  if (!n.receiver.empty()) return n.name == "init" ? n.receiver : n.receiver + "." + n.name;
  return n.module.empty() ? n.name : n.module + "::" + n.name;
}

SigText nativeSig(const NativeSig& n, bool qualified = true) {
  std::vector<std::string> ps;
  for (size_t i = 0; i < n.sig.params.size(); ++i) {
    std::string p = typeToString(n.sig.params[i]);
    if (n.sig.variadic && i + 1 == n.sig.params.size()) p += "...";
    ps.push_back(p);
  }
  const bool ctor = n.name == "init" && !n.receiver.empty();
  std::string ret = ctor || n.sig.ret.is(TypeKind::None) ? "" : typeToString(n.sig.ret);
  return makeSig(qualified ? nativeName(n) : n.name, ps, ret);
}

SigText userSig(const Analysis& a, int function, bool qualified = true) {
  const FunctionInfo& fi = a.checked.functions[static_cast<size_t>(function)];
  std::vector<std::string> ps;
  const size_t skip = fi.special >= 0 ? 1 : 0;  // self
  for (size_t i = skip; i < fi.params.size(); ++i) {
    std::string p = typeToString(fi.params[i]);
    if (fi.decl && i - skip < fi.decl->params.size()) p += " " + fi.decl->params[i - skip].name;
    ps.push_back(p);
  }
  std::string name = fi.name;
  if (!qualified && fi.decl) name = fi.decl->name;
  const bool init = fi.decl && fi.decl->isInit;
  return makeSig(name, ps, init || fi.ret.is(TypeKind::None) ? "" : typeToString(fi.ret));
}

// The constructor of special s as a signature: its init's parameters
SigText specialCtorSig(const Analysis& a, const std::string& special) {
  for (const SpecialInfo& sp : a.checked.specials) {
    if (sp.name != special) continue;
    if (sp.init >= 0) {
      SigText s = userSig(a, sp.init);
      return makeSig(special, [&] {
        std::vector<std::string> ps;
        for (auto& [from, to] : s.params) ps.push_back(s.label.substr(from, to - from));
        return ps;
      }(), "");
    }
    return makeSig(special, {}, "");
  }
  return makeSig(special, {}, "");
}

std::string codeBlock(const std::string& s) { return "```tglang\n" + s + "\n```"; }

// ---------------------------------------------------------------- completion items

struct Items {
  json list = json::array();
  std::set<std::string> seen;  // label + kind: one item per name (overloads share one)

  void add(const std::string& label, const char* kind, const std::string& detail, const std::string& doc,
           const std::string& insert, bool snippet = false) {
    if (label.empty() || label == kPlaceholder || !seen.insert(std::string(kind) + ":" + label).second) return;
    list.push_back(json{{"label", label}, {"kind", kind}, {"detail", detail}, {"documentation", doc},
                        {"insertText", insert}, {"insertTextFormat", snippet ? "snippet" : "plain"}});
  }
  // a function: called as name(...); the detail lists every overload
  void addCallable(const std::string& label, const char* kind, const std::vector<SigText>& sigs,
                   const std::string& doc) {
    std::string detail;
    bool anyParams = false;
    for (const SigText& s : sigs) {
      detail += (detail.empty() ? "" : "\n") + s.label;
      anyParams = anyParams || !s.params.empty();
    }
    add(label, kind, detail, doc, anyParams ? label + "($0)" : label + "()", anyParams);
  }
};

const char* symbolKindName(SymbolKind k) {
  switch (k) {
    case SymbolKind::Local: return "variable";
    case SymbolKind::Parameter: return "parameter";
    case SymbolKind::LoopVariable: return "variable";
    case SymbolKind::CatchBinding: return "variable";
    case SymbolKind::Global: return "variable";
    case SymbolKind::Function: return "function";
    case SymbolKind::Method: return "method";
    case SymbolKind::Special: return "class";
    case SymbolKind::Field: return "field";
  }
  return "variable";
}

// Library functions by name (overloads together), in the order given.
void addNativeFunctions(Items& items, const LibraryInterface& lib, const std::vector<int>& fns, const char* kind) {
  std::map<std::string, std::vector<int>> byName;
  for (int i : fns) byName[lib.function(i).name].push_back(i);
  for (auto& [name, idx] : byName) {
    if (name == "init") continue;
    std::vector<SigText> sigs;
    for (int i : idx) sigs.push_back(nativeSig(lib.function(i)));
    items.addCallable(name, kind, sigs, lib.function(idx.front()).doc);
  }
}

// User functions (symbols) whose qualified name is prefix + NAME, grouped by NAME.
void addUserFunctions(Items& items, const Analysis& a, const std::string& prefix, int file) {
  std::map<std::string, std::vector<int>> byName;
  for (const Symbol& s : a.symbols.symbols) {
    if (s.kind != SymbolKind::Function || s.name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = s.name.substr(prefix.size());
    if (rest.find("::") != std::string::npos || (file >= 0 && s.nameRange.begin.file != file)) continue;
    byName[rest].push_back(s.function);
  }
  for (auto& [name, fns] : byName) {
    std::vector<SigText> sigs;
    for (int f : fns) sigs.push_back(userSig(a, f));
    items.addCallable(name, "function", sigs, "");
  }
}

// What `alias::` names in file 0: the imported file, a library module or a user module.
struct Namespace {
  int file = -1;       // a file import
  std::string module;  // a library or user module
};

bool resolveAlias(const Analysis& a, const std::string& alias, Namespace& ns) {
  for (auto& [al, target] : a.loader->fileImports[0])
    if (al == alias) {
      ns.file = target;
      return true;
    }
  for (const ImportDecl& imp : a.ast(0).imports)
    if (imp.alias == alias) {
      ns.module = imp.path;
      return true;
    }
  for (const auto& f : a.loader->asts)
    for (const std::string& m : f->modules)
      if (m == alias) {
        ns.module = alias;
        return true;
      }
  return false;
}

void moduleMembers(Items& items, const Analysis& a, const std::string& alias) {
  Namespace ns;
  if (!resolveAlias(a, alias, ns)) return;
  if (ns.file >= 0) {  // an imported file: its top-level functions (its variables stay its own)
    addUserFunctions(items, a, "", ns.file);
    return;
  }
  const LibraryInterface& lib = *a.lib;
  addNativeFunctions(items, lib, lib.moduleFunctions(ns.module), "function");
  for (int c : lib.moduleConstants(ns.module)) {
    const NativeConstSig& k = lib.constant(c);
    items.add(k.name, "constant", typeToString(k.type), k.doc, k.name);
  }
  // user modules, and functions added to a library module with extendModule
  const std::string prefix = ns.module + "::";
  addUserFunctions(items, a, prefix, -1);
  for (const Symbol& s : a.symbols.symbols) {
    if (s.name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = s.name.substr(prefix.size());
    if (s.kind == SymbolKind::Global) items.add(rest, "variable", typeToString(s.type), "", rest);
    if (s.kind == SymbolKind::Special) items.add(rest, "class", "special " + s.name, "", rest);
  }
}

void typeMembers(Items& items, const Analysis& a, const Type& t) {
  if (t.is(TypeKind::Special)) {
    for (const SpecialInfo& sp : a.checked.specials) {
      if (sp.name != t.name) continue;
      for (const FieldInfo& f : sp.fields) items.add(f.name, "field", typeToString(f.type), "", f.name);
    }
    std::map<std::string, std::vector<int>> byName;
    for (size_t i = 0; i < a.checked.functions.size(); ++i) {
      const FunctionInfo& fi = a.checked.functions[i];
      if (fi.kind != FunctionInfo::Kind::User || fi.special < 0 || !fi.decl || fi.decl->isInit) continue;
      if (a.checked.specials[static_cast<size_t>(fi.special)].name != t.name) continue;
      byName[fi.decl->name].push_back(static_cast<int>(i));
    }
    for (auto& [name, fns] : byName) {
      std::vector<SigText> sigs;
      for (int f : fns) sigs.push_back(userSig(a, f));
      items.addCallable(name, "method", sigs, "");
    }
    return;
  }
  const std::string recv = receiverName(t);
  if (!recv.empty()) addNativeFunctions(items, *a.lib, a.lib->receiverMethods(recv), "method");
}

void moduleNames(Items& items, const LibraryInterface& lib, bool quoted) {
  for (const std::string& m : lib.moduleNames())
    items.add(m, "module", "module " + m, lib.moduleDoc(m), quoted ? "\"" + m + "\"" : m);
}

const char* const kKeywords[] = {
#define TG_KW_TEXT(name, text) text,
    TG_KEYWORDS(TG_KW_TEXT)
#undef TG_KW_TEXT
    "zip", "enumerate", "grid", "self", "empty"};
const char* const kBuiltinTypes[] = {"int", "double", "bool", "string", "array", "collection", "table", "error"};

// Names visible at the cursor: locals in scope, the file's top level, imports, library.
void scopeItems(Items& items, const Analysis& a, const SrcPos& at) {
  // innermost declaration of each name wins (shadowing): the latest one in scope
  std::map<std::string, const Symbol*> locals;
  for (const Symbol& s : a.symbols.symbols) {
    if (s.nameRange.begin.file != 0) continue;
    switch (s.kind) {
      case SymbolKind::Local: case SymbolKind::Parameter: case SymbolKind::LoopVariable:
      case SymbolKind::CatchBinding: {
        const ScopeSpan sp = scopeOf(s, a.tokens(0));
        if (!posLessEq(sp.begin, at) || !posLessEq(at, sp.end) || samePos(s.nameRange.begin, at)) break;
        const Symbol*& best = locals[s.name];
        if (!best || posLessEq(best->nameRange.begin, s.nameRange.begin)) best = &s;
        break;
      }
      default: break;
    }
  }
  for (auto& [name, s] : locals) items.add(name, symbolKindName(s->kind), typeToString(s->type), "", name);
  for (const Symbol& s : a.symbols.symbols) {
    if (s.nameRange.begin.file != 0 || s.name.find("::") != std::string::npos) continue;
    if (s.kind == SymbolKind::Global) items.add(s.name, "variable", typeToString(s.type), "", s.name);
    if (s.kind == SymbolKind::Special) items.add(s.name, "class", "special " + s.name, "", s.name);
  }
  addUserFunctions(items, a, "", 0);
  for (const ImportDecl& imp : a.ast(0).imports)
    items.add(imp.alias, "module", "import \"" + imp.path + "\" as " + imp.alias,
              isFileImport(imp) ? "" : a.lib->moduleDoc(imp.path), imp.alias);
  for (const auto& f : a.loader->asts)
    for (const std::string& m : f->modules) items.add(m, "module", "module " + m, "", m);
  addNativeFunctions(items, *a.lib, a.lib->moduleFunctions(""), "function");
  for (const char* t : kBuiltinTypes) items.add(t, "type", "type " + std::string(t), "", t);
  for (const std::string& t : a.lib->typeFamilies()) {
    const NativeTypeSig* ts = a.lib->findType(t);
    items.add(t, "type", "type " + t, ts ? ts->doc : "", t);
  }
  for (const char* k : kKeywords) items.add(k, "keyword", "", "", k);
}

json emptyCompletion() { return json{{"items", json::array()}}; }

}  // namespace

// ---------------------------------------------------------------- completion

std::string completionJson(const ServiceRequest& rq) {
  try {
    Cursor c;
    if (!readCursor(rq, c)) return emptyCompletion().dump();
    size_t openQuote = 0;
    const char lexical = lexicalContext(c, openQuote);
    if (lexical == 'c') return emptyCompletion().dump();
    Items items;
    if (lexical == 's') {  // import "da|
      std::string before = c.lineText.substr(0, openQuote);
      while (!before.empty() && (before.back() == ' ' || before.back() == '\t')) before.pop_back();
      if (before.size() >= 6 && before.compare(before.size() - 6, 6, "import") == 0 &&
          (before.size() == 6 || !isIdentChar(before[before.size() - 7])))
        moduleNames(items, libraryInterfaceOf(registryOrStandard(rq.registry)), false);
      return json{{"items", items.list}}.dump();
    }
    const std::string word = wordBefore(c);
    const SrcPos wordPos{0, c.pos.line, c.pos.col - static_cast<int>(word.size())};
    std::unique_ptr<Analysis> a = analyse(rq, c.text);
    const std::vector<Token>& toks = a->tokens(0);
    const int prev = lastTokenBefore(toks, wordPos);
    const Tok prevKind = prev >= 0 ? toks[static_cast<size_t>(prev)].kind : Tok::End;
    if (prevKind == Tok::Import) {
      moduleNames(items, *a->lib, true);
    } else if (prevKind == Tok::ColonColon && prev > 0 && toks[static_cast<size_t>(prev - 1)].kind == Tok::Ident) {
      moduleMembers(items, *a, toks[static_cast<size_t>(prev - 1)].text);
    } else if (prevKind == Tok::Dot) {
      // the receiver's type, from the file with the member access made to parse
      std::unique_ptr<Analysis> p = analyse(rq, patched(c, toks, word.empty() ? kPlaceholder : ""));
      if (Expr* m = memberAt(*p, wordPos))
        if (m->object) typeMembers(items, *p, m->object->type);
    } else {
      scopeItems(items, *a, wordPos);
    }
    return json{{"items", items.list}}.dump();
  } catch (const std::exception&) {
    return emptyCompletion().dump();
  }
}

// ---------------------------------------------------------------- hover and definition

namespace {

// The innermost ref (or declaration) of file 0 at p: a symbol index or a library entry.
const SymbolRef* refAt(const Analysis& a, const SrcPos& p, SymbolRef& declHolder) {
  const SymbolRef* best = nullptr;
  auto width = [](const SrcRange& r) { return (r.end.line - r.begin.line) * 100000 + (r.end.col - r.begin.col); };
  for (const SymbolRef& r : a.symbols.refs)
    if (r.range.begin.file == 0 && rangeContains(r.range, p) && (!best || width(r.range) < width(best->range)))
      best = &r;
  if (best) return best;
  for (size_t i = 0; i < a.symbols.symbols.size(); ++i) {
    const Symbol& s = a.symbols.symbols[i];
    if (s.nameRange.begin.file == 0 && rangeContains(s.nameRange, p)) {
      declHolder = SymbolRef{SymbolRef::Target::Symbol, static_cast<int>(i), "", s.nameRange};
      return &declHolder;
    }
  }
  return nullptr;
}

std::string symbolHover(const Analysis& a, const Symbol& s) {
  switch (s.kind) {
    case SymbolKind::Function: case SymbolKind::Method: {
      std::string prefix = s.kind == SymbolKind::Method ? "(method) " + s.container + "." : "(function) ";
      SigText sig = userSig(a, s.function, s.kind != SymbolKind::Method);
      return codeBlock(prefix + sig.label);
    }
    case SymbolKind::Special: {
      std::string body = "special " + s.name;
      for (const SpecialInfo& sp : a.checked.specials)
        if (sp.name == s.name)
          for (const FieldInfo& f : sp.fields) body += "\n  " + typeToString(f.type) + " " + f.name + ";";
      return codeBlock(body);
    }
    case SymbolKind::Field: return codeBlock("(field) " + typeToString(s.type) + " " + s.container + "." + s.name);
    case SymbolKind::Parameter: return codeBlock("(parameter) " + typeToString(s.type) + " " + s.name);
    case SymbolKind::Global: return codeBlock("(global) " + typeToString(s.type) + " " + s.name);
    case SymbolKind::CatchBinding: return codeBlock("(catch) error " + s.name);
    case SymbolKind::LoopVariable: return codeBlock("(loop variable) " + typeToString(s.type) + " " + s.name);
    case SymbolKind::Local: return codeBlock("(local) " + typeToString(s.type) + " " + s.name);
  }
  return "";
}

json emptyHover() { return json{{"contents", json::array()}}; }

}  // namespace

std::string hoverJson(const ServiceRequest& rq) {
  try {
    Cursor c;
    if (!readCursor(rq, c)) return emptyHover().dump();
    std::unique_ptr<Analysis> a = analyse(rq, c.text);
    SymbolRef decl;
    const SymbolRef* r = refAt(*a, c.pos, decl);
    if (!r) {  // perhaps in a statement that did not parse: close its brackets and look again
      std::unique_ptr<Analysis> p = analyse(rq, lineClosed(c, a->tokens(0)));
      if ((r = refAt(*p, c.pos, decl))) a = std::move(p);
    }
    json contents = json::array();
    SrcRange range;
    if (r) {
      range = r->range;
      const LibraryInterface& lib = *a->lib;
      switch (r->target) {
        case SymbolRef::Target::Symbol:
          contents.push_back(json{{"value", symbolHover(*a, a->symbols.symbols[static_cast<size_t>(r->index)])}});
          break;
        case SymbolRef::Target::NativeFunction: {
          const NativeSig& n = lib.function(r->index);
          contents.push_back(json{{"value", codeBlock(nativeSig(n).label)}});
          if (!n.doc.empty()) contents.push_back(json{{"value", n.doc}});
          break;
        }
        case SymbolRef::Target::NativeConstant: {
          const NativeConstSig& k = lib.constant(r->index);
          contents.push_back(json{{"value", codeBlock("(constant) " + typeToString(k.type) + " " + k.module + "::" + k.name)}});
          if (!k.doc.empty()) contents.push_back(json{{"value", k.doc}});
          break;
        }
        case SymbolRef::Target::NativeType: {
          contents.push_back(json{{"value", codeBlock("(type) " + r->name)}});
          if (const NativeTypeSig* t = lib.findType(r->name))
            if (!t->doc.empty()) contents.push_back(json{{"value", t->doc}});
          break;
        }
      }
    } else {
      // no name here: the type of the innermost typed expression
      Expr* inner = nullptr;
      walkFile(*a->loader->asts[0], [&](Expr& e) {
        if (e.range.begin.file == 0 && rangeContains(e.range, c.pos) && !e.type.is(TypeKind::Invalid)) inner = &e;
      });
      if (!inner) return emptyHover().dump();
      range = inner->range;
      contents.push_back(json{{"value", codeBlock(typeToString(inner->type))}});
    }
    return json{{"contents", contents}, {"range", rangeJson(range)}}.dump();
  } catch (const std::exception&) {
    return emptyHover().dump();
  }
}

std::string definitionJson(const ServiceRequest& rq) {
  json locations = json::array();
  try {
    Cursor c;
    if (!readCursor(rq, c)) return json{{"locations", locations}}.dump();
    std::unique_ptr<Analysis> a = analyse(rq, c.text);
    SymbolRef decl;
    const SymbolRef* r = refAt(*a, c.pos, decl);
    if (!r) {  // as in hover: a statement broken by a missing bracket
      std::unique_ptr<Analysis> p = analyse(rq, lineClosed(c, a->tokens(0)));
      if ((r = refAt(*p, c.pos, decl))) a = std::move(p);
    }
    if (r && r->target == SymbolRef::Target::Symbol) {
      const Symbol& s = a->symbols.symbols[static_cast<size_t>(r->index)];
      const int file = s.nameRange.begin.file;
      if (file >= 0 && file < static_cast<int>(a->files.size()))
        locations.push_back(json{{"file", a->files[static_cast<size_t>(file)].path}, {"range", rangeJson(s.nameRange)}});
    } else if (!r) {
      // on the path of a file import: the imported file
      for (const ImportDecl& imp : a->ast(0).imports) {
        if (!isFileImport(imp) || !rangeContains(imp.range, c.pos)) continue;
        for (auto& [alias, target] : a->loader->fileImports[0])
          if (alias == imp.alias) {
            const SrcRange start{SrcPos{target, 1, 1}, SrcPos{target, 1, 1}};
            locations.push_back(json{{"file", a->files[static_cast<size_t>(target)].path}, {"range", rangeJson(start)}});
          }
      }
    }
  } catch (const std::exception&) {
    locations = json::array();
  }
  return json{{"locations", locations}}.dump();
}

// ---------------------------------------------------------------- signature help

namespace {

json emptySignatures() {
  return json{{"signatures", json::array()}, {"activeSignature", 0}, {"activeParameter", 0}};
}

// The call whose parentheses hold the cursor: the index of its '(' and the commas before
// the cursor at its level; -1 if the cursor is in none.
int openCall(const std::vector<Token>& toks, const SrcPos& p, int& commas) {
  int depth = 0;
  commas = 0;
  for (int i = lastTokenBefore(toks, p); i >= 0; --i) {
    const Tok k = toks[static_cast<size_t>(i)].kind;
    if (k == Tok::RParen || k == Tok::RBracket || k == Tok::RBrace) {
      ++depth;
    } else if (k == Tok::LParen || k == Tok::LBracket || k == Tok::LBrace) {
      if (depth > 0) {
        --depth;
        continue;
      }
      if (k == Tok::LParen) return i;
      if (k == Tok::LBrace) return -1;  // a block (or table literal) opens before any call
      commas = 0;                       // inside [..] in an argument: the call's argument is the literal
    } else if (k == Tok::Comma && depth == 0) {
      ++commas;
    } else if (k == Tok::Semicolon && depth == 0) {
      return -1;
    }
  }
  return -1;
}

struct Callable {
  SigText sig;
  std::string doc;
  bool variadic = false;
};

void nativeCallables(const LibraryInterface& lib, const std::vector<int>& fns, std::vector<Callable>& out) {
  for (int i : fns) {
    const NativeSig& n = lib.function(i);
    out.push_back(Callable{nativeSig(n), n.doc, n.sig.variadic});
  }
}

void userCallables(const Analysis& a, SymbolKind kind, const std::string& name, const std::string& container,
                   int file, std::vector<Callable>& out) {
  for (const Symbol& s : a.symbols.symbols)
    if (s.kind == kind && s.name == name && s.container == container && (file < 0 || s.nameRange.begin.file == file))
      out.push_back(Callable{userSig(a, s.function, kind != SymbolKind::Method), "", false});
}

bool isSpecialName(const Analysis& a, const std::string& name) {
  for (const SpecialInfo& sp : a.checked.specials)
    if (sp.name == name) return true;
  return false;
}

// A receiver type's methods named `name`.
void methodCallables(const Analysis& a, const Type& t, const std::string& name, std::vector<Callable>& out) {
  if (t.is(TypeKind::Special)) userCallables(a, SymbolKind::Method, name, t.name, -1, out);
  else if (!receiverName(t).empty()) nativeCallables(*a.lib, a.lib->methodOverloads(receiverName(t), name), out);
}

}  // namespace

std::string signatureHelpJson(const ServiceRequest& rq) {
  try {
    Cursor c;
    if (!readCursor(rq, c)) return emptySignatures().dump();
    size_t openQuote = 0;
    if (lexicalContext(c, openQuote) == 'c') return emptySignatures().dump();
    std::unique_ptr<Analysis> a = analyse(rq, c.text);
    const std::vector<Token>& toks = a->tokens(0);
    int commas = 0;
    const int open = openCall(toks, c.pos, commas);
    if (open < 1 || toks[static_cast<size_t>(open - 1)].kind != Tok::Ident) return emptySignatures().dump();
    const Token& callee = toks[static_cast<size_t>(open - 1)];
    const Tok before = open >= 2 ? toks[static_cast<size_t>(open - 2)].kind : Tok::End;
    std::vector<Callable> cands;
    const LibraryInterface& lib = *a->lib;
    if (before == Tok::Dot) {
      Expr* m = memberAt(*a, callee.pos);
      std::unique_ptr<Analysis> p;
      if (!m) {  // the call did not parse: close it at the cursor
        p = analyse(rq, patched(c, toks, ""));
        m = memberAt(*p, callee.pos);
      }
      if (m && m->object) methodCallables(p ? *p : *a, m->object->type, callee.text, cands);
    } else if (before == Tok::ColonColon && open >= 3 && toks[static_cast<size_t>(open - 3)].kind == Tok::Ident) {
      Namespace ns;
      if (resolveAlias(*a, toks[static_cast<size_t>(open - 3)].text, ns)) {
        if (ns.file >= 0) {
          userCallables(*a, SymbolKind::Function, callee.text, "", ns.file, cands);
        } else {
          userCallables(*a, SymbolKind::Function, ns.module + "::" + callee.text, "", -1, cands);
          nativeCallables(lib, lib.functionOverloads(ns.module, callee.text), cands);
        }
      }
    } else if (before == Tok::Ident && open >= 2) {
      // `T x(args);`: the constructor of T
      const std::string& type = toks[static_cast<size_t>(open - 2)].text;
      if (isSpecialName(*a, type)) cands.push_back(Callable{specialCtorSig(*a, type), "", false});
      else nativeCallables(lib, lib.methodOverloads(type, "init"), cands);
    } else {
      userCallables(*a, SymbolKind::Function, callee.text, "", 0, cands);
      if (isSpecialName(*a, callee.text)) cands.push_back(Callable{specialCtorSig(*a, callee.text), "", false});
      if (lib.findType(callee.text)) nativeCallables(lib, lib.methodOverloads(callee.text, "init"), cands);
      nativeCallables(lib, lib.functionOverloads("", callee.text), cands);
    }
    if (cands.empty()) return emptySignatures().dump();
    json sigs = json::array();
    int active = -1;
    for (size_t i = 0; i < cands.size(); ++i) {
      json params = json::array();
      for (auto& [from, to] : cands[i].sig.params) params.push_back(json{{"label", {from, to}}});
      sigs.push_back(json{{"label", cands[i].sig.label}, {"documentation", cands[i].doc}, {"parameters", params}});
      const int n = static_cast<int>(cands[i].sig.params.size());
      if (active < 0 && (commas < n || cands[i].variadic)) active = static_cast<int>(i);
    }
    int param = commas;
    const Callable& chosen = cands[static_cast<size_t>(std::max(active, 0))];
    const int n = static_cast<int>(chosen.sig.params.size());
    if (chosen.variadic && n > 0 && param >= n) param = n - 1;  // the variadic tail
    return json{{"signatures", sigs}, {"activeSignature", std::max(active, 0)}, {"activeParameter", param}}.dump();
  } catch (const std::exception&) {
    return emptySignatures().dump();
  }
}

}  // namespace tg
