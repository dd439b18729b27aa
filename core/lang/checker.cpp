// The checker's main line: names and namespaces, declarations, statements, expressions and
// calls. parfor lowering and literal typing live in check_parfor.cpp and check_literals.cpp.
#include <algorithm>
#include <cctype>
#include <map>
#include <set>

#include "lang/checker_internal.h"

namespace tg {
namespace check {
namespace {

ElemType elemOfScalar(const Type& t) {
  switch (t.kind) {
    case TypeKind::Int: return ElemType::Int;
    case TypeKind::Double: return ElemType::Double;
    case TypeKind::Bool: return ElemType::Bool;
    default: return ElemType::Unknown;
  }
}


// The library types appendix B's grammar names (Table 6). Whether a runtime offers one is
// the registry's business; a name from this list that the library lacks is reported as
// "not available" rather than as a typo.
bool isGrammarTypeName(const std::string& n) {
  static const char* const names[] = {"plot", "lineGrid", "squareGrid", "cubeGrid", "fdmGrid",
                                      "surfaceMesh", "volumeMesh", "pointCloud", "curveNetwork"};
  for (const char* x : names)
    if (n == x) return true;
  return false;
}

}  // namespace
}  // namespace check

// Name of the registry receiver for a static type ("" if methods cannot be looked up).
std::string receiverName(const Type& t) {
  switch (t.kind) {
    case TypeKind::Int: return "int";
    case TypeKind::Double: return "double";
    case TypeKind::Bool: return "bool";
    case TypeKind::String: return "string";
    case TypeKind::Array: return "array";
    case TypeKind::Collection: return "collection";
    case TypeKind::Table: return "table";
    case TypeKind::Error: return "error";
    case TypeKind::Native: {
      size_t lt = t.name.find('<');
      return lt == std::string::npos ? t.name : t.name.substr(0, lt);
    }
    default: return "";
  }
}

namespace check {
namespace {

// `array<double,{3, N}>`: an extent written as a number (else it names an int variable)
bool isLiteralExtent(const std::string& d) {
  return !d.empty() && std::isdigit(static_cast<unsigned char>(d[0]));
}

bool isErrorCategory(const std::string& name) {
  return name.size() >= 5 && name.compare(name.size() - 5, 5, "Error") == 0;
}

// Where e's name is written (identifiers are ASCII: one column per character).
SrcRange nameRangeOf(const Expr& e) {
  SrcRange r;
  r.begin = e.namePos.line > 0 ? e.namePos : e.range.begin;
  r.end = r.begin;
  r.end.col += std::max<int>(0, static_cast<int>(e.name.size()) - 1);
  return r;
}

bool sameParams(const std::vector<Type>& a, const std::vector<Type>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!a[i].sameAs(b[i])) return false;
  return true;
}

}  // namespace

CheckedProgram Checker::run() {
  if (in_.previousGlobals) {
    for (const GlobalInfo& g : *in_.previousGlobals) {
      out_.globals.push_back(g);
      globalIndex_[globalKey(g.file, g.name)] = static_cast<int>(out_.globals.size() - 1);
      declaredGlobals_.insert(static_cast<int>(out_.globals.size() - 1));
    }
  }
  for (size_t f = 0; f < in_.files.size(); ++f) collectImports(static_cast<int>(f));
  for (size_t f = 0; f < in_.files.size(); ++f) collectSpecials(static_cast<int>(f));
  for (size_t f = 0; f < in_.files.size(); ++f) collectFunctions(static_cast<int>(f));
  for (int s = 0; s < static_cast<int>(out_.specials.size()); ++s) makeConstructor(s);
  findScriptLocals();
  for (size_t f = 0; f < in_.files.size(); ++f) collectGlobals(static_cast<int>(f));
  checkScript();
  for (size_t i = 0; i < out_.functions.size(); ++i) {
    FunctionInfo& fi = out_.functions[i];
    if (fi.kind == FunctionInfo::Kind::User) checkFunctionBody(static_cast<int>(i));
    else if (fi.kind == FunctionInfo::Kind::Constructor) checkConstructor(static_cast<int>(i));
  }
  for (size_t f = 0; f < in_.files.size(); ++f)
    for (auto& t : in_.files[f]->tests) checkTest(static_cast<int>(f), *t);
  findMain();
  return std::move(out_);
}

// ---------- the symbol index ----------
int Checker::addSymbol(SymbolKind kind, const std::string& name, const Type& type, const SrcRange& at,
                       int function, const std::string& container) {
  if (!in_.symbols) return -1;
  in_.symbols->symbols.push_back(Symbol{kind, name, container, type, at, function});
  return static_cast<int>(in_.symbols->symbols.size() - 1);
}

void Checker::addRef(SymbolRef::Target target, int index, const SrcRange& at, const std::string& name) {
  if (!in_.symbols || index < 0) return;
  in_.symbols->refs.push_back(SymbolRef{target, index, name, at});
}

// A call's callee is recorded when its name is resolved to a set of overloads (so a call
// with wrong arguments still has one); once an overload is picked the ref names it.
void Checker::retargetLastRef(const SrcRange& at, int index) {
  if (!in_.symbols || in_.symbols->refs.empty() || index < 0) return;
  SymbolRef& r = in_.symbols->refs.back();
  if (r.range.begin.line == at.begin.line && r.range.begin.col == at.begin.col) r.index = index;
}

void Checker::bindLoopSymbol(Stmt& s, int i, const Type& t) {
  if (!in_.symbols || i >= static_cast<int>(s.varRanges.size())) return;
  ctx_->scopes.back()[s.vars[i]].symbol = addSymbol(SymbolKind::LoopVariable, s.vars[i], t, s.varRanges[i]);
}

// ---------- namespaces ----------
std::string Checker::fileNs(int file) const {
  return file == 0 || in_.sharedNamespace ? "" : "file:" + std::to_string(file);
}

std::string Checker::globalKey(int file, const std::string& name) const {
  return name.find("::") != std::string::npos ? name : fileNs(file) + "|" + name;
}

// An import alias of the current file, or a user `module` name.
bool Checker::isModuleName(const std::string& name) const {
  if (curFile_ < static_cast<int>(fileAliases_.size()) && fileAliases_[curFile_].count(name)) return true;
  const std::string prefix = name + "::";
  for (const auto& [key, idx] : globalIndex_)
    if (key.compare(0, prefix.size(), prefix) == 0) return true;
  for (const auto& [key, fns] : userFns_)
    if (key.compare(0, prefix.size(), prefix) == 0) return true;
  return false;
}

// An alias in `m::f` -> namespace key: native module name, file namespace or module name.
std::string Checker::resolveNamespace(const std::string& alias) const {
  auto& imports = fileAliases_[curFile_];
  auto it = imports.find(alias);
  if (it != imports.end()) return it->second;
  return alias;  // user `module` blocks are reachable by their own name
}

void Checker::collectImports(int f) {
  if (fileAliases_.size() < in_.files.size()) fileAliases_.resize(in_.files.size());
  FileAst& ast = *in_.files[f];
  for (ImportDecl& imp : ast.imports) {
    int fileTarget = -1;
    if (f < static_cast<int>(in_.fileImports.size()))
      for (auto& [alias, idx] : in_.fileImports[f])
        if (alias == imp.alias && idx >= 0) fileTarget = idx;
    if (fileTarget >= 0) {
      fileAliases_[f][imp.alias] = fileNs(fileTarget);
      continue;
    }
    bool userModule = false;
    for (auto* other : in_.files)
      for (auto& m : other->modules)
        if (m == imp.path) userModule = true;
    const bool native = lib_.hasModule(imp.path);
    if (!native && !userModule) {
      err(kImport, imp.range, "module '" + imp.path + "' is not available");
      badModules_.insert(imp.path);
    } else if (native) {
      out_.imports.push_back({imp.path, imp.alias});
    }
    fileAliases_[f][imp.alias] = imp.path;
    if (in_.sharedNamespace) fileAliases_[0][imp.alias] = imp.path;  // REPL history
  }
}

// ---------- types from syntax ----------
Type Checker::resolveType(const TypeExpr& te, bool reportUnknown) {
  if (!te.present()) return T(TypeKind::None);
  const std::string& n = te.name;
  if (n == "int") return T(TypeKind::Int);
  if (n == "double") return T(TypeKind::Double);
  if (n == "bool") return T(TypeKind::Bool);
  if (n == "string") return T(TypeKind::String);
  if (n == "none") return T(TypeKind::None);
  if (n == "collection") return T(TypeKind::Collection);
  if (n == "table") return T(TypeKind::Table);
  if (n == "error") return T(TypeKind::Error);
  if (n == "array") {
    Type t = Type::array(ElemType::Unknown);
    if (te.dtype == "double") t.elem = ElemType::Double;
    else if (te.dtype == "int") t.elem = ElemType::Int;
    else if (te.dtype == "bool") t.elem = ElemType::Bool;
    if (te.rank >= 0) t.rank = te.rank;
    if (!te.rankName.empty()) {
      // rank given by a name: an int constant in scope is not known statically
      t.rank = -1;
    }
    if (!te.shapeDims.empty()) {
      t.rank = static_cast<int>(te.shapeDims.size());
      for (const std::string& d : te.shapeDims) {
        if (isLiteralExtent(d)) {
          t.shape.push_back(std::stoll(d));
        } else {
          t.shape.push_back(-1);
          if (reportUnknown && !lookupVar(d)) err(kName, te.range, "undefined name '" + d + "' in array shape");
        }
      }
    }
    return t;
  }
  if (const NativeTypeSig* lt = lib_.findType(n)) {
    if (reportUnknown) addRef(SymbolRef::Target::NativeType, 0, te.range, lt->family);
    return libraryType(*lt, te, reportUnknown);
  }
  if (isGrammarTypeName(n)) {
    if (reportUnknown) err(kName, te.range, "type '" + n + "' is not available");
    return T(TypeKind::Invalid);
  }
  if (te.typeParam >= 0) {
    if (reportUnknown) err(kName, te.range, "type '" + n + "' takes no type parameter");
    return T(TypeKind::Invalid);
  }
  int s = findSpecial(n);
  if (s >= 0) {
    if (reportUnknown && in_.symbols && specialSymbol_.count(s)) refSymbol(specialSymbol_[s], te.range);
    return Type::named(TypeKind::Special, out_.specials[s].name);
  }
  if (reportUnknown) err(kName, te.range, "unknown type '" + n + "'");
  return T(TypeKind::Invalid);
}

// A library type as written: its parameter (fdmGrid<2>) must be one the type accepts.
Type Checker::libraryType(const NativeTypeSig& lt, const TypeExpr& te, bool report) {
  if (lt.params.empty()) {
    if (te.typeParam < 0) return Type::named(TypeKind::Native, lt.family);
    if (report) err(kType, te.range, "type '" + lt.family + "' takes no type parameter");
    return T(TypeKind::Invalid);
  }
  std::string accepted;
  for (int p : lt.params) {
    if (p == te.typeParam) return Type::named(TypeKind::Native, lt.family + "<" + std::to_string(p) + ">");
    accepted += (accepted.empty() ? "" : ", ") + std::to_string(p);
  }
  if (report) {
    err(kType, te.range, te.typeParam < 0 ? "type '" + lt.family + "' needs a parameter: " + lt.family + "<" + accepted + ">"
                                          : "type '" + lt.family + "<" + std::to_string(te.typeParam) +
                                                ">' is not a type (" + lt.family + " takes " + accepted + ")");
  }
  return T(TypeKind::Invalid);
}

int Checker::findSpecial(const std::string& name) const {
  auto it = specialIndex_.find(name);
  if (it != specialIndex_.end()) return it->second;
  // geom::P written through an import alias
  size_t cc = name.find("::");
  if (cc != std::string::npos) {
    std::string ns = resolveNamespace(name.substr(0, cc));
    it = specialIndex_.find(ns + "::" + name.substr(cc + 2));
    if (it != specialIndex_.end()) return it->second;
  }
  return -1;
}

// ---------- declarations ----------
void Checker::collectSpecials(int f) {
  curFile_ = f;
  for (auto& sp : in_.files[f]->specials) {
    if (sp->isExtension) continue;
    if (specialIndex_.count(sp->name)) {
      err(kName, sp->range, "special '" + sp->name + "' is already declared");
      continue;
    }
    SpecialInfo info;
    info.name = sp->name;
    info.range = sp->range;
    const int s = static_cast<int>(out_.specials.size());
    specialIndex_[sp->name] = s;
    out_.specials.push_back(std::move(info));
    specialSymbol_[s] = addSymbol(SymbolKind::Special, sp->name, Type::named(TypeKind::Special, sp->name), sp->nameRange);
  }
  // fields after all names exist (fields may have special types)
  for (auto& sp : in_.files[f]->specials) {
    if (sp->isExtension) continue;
    int s = specialIndex_[sp->name];
    if (!out_.specials[s].fields.empty()) continue;
    std::set<std::string> seen;
    for (FieldDecl& fd : sp->fields) {
      if (!seen.insert(fd.name).second) {
        err(kName, fd.range, "field '" + fd.name + "' is already declared in '" + sp->name + "'");
        continue;
      }
      out_.specials[s].fields.push_back(FieldInfo{fd.name, resolveType(fd.type), fd.init.get()});
      fieldSymbol_[{s, static_cast<int>(out_.specials[s].fields.size() - 1)}] =
          addSymbol(SymbolKind::Field, fd.name, out_.specials[s].fields.back().type, fd.nameRange, -1, sp->name);
    }
  }
}

int Checker::addFunction(FunctionInfo fi) {
  out_.functions.push_back(std::move(fi));
  return static_cast<int>(out_.functions.size() - 1);
}

void Checker::collectFunctions(int f) {
  curFile_ = f;
  FileAst& ast = *in_.files[f];
  for (auto& fd : ast.functions) {
    std::string ns = fd->qualifier.empty() ? fileNs(f) : resolveNamespace(fd->qualifier);
    if (!fd->qualifier.empty() && fd->qualifier.find('/') == std::string::npos &&
        !lib_.hasModule(fd->qualifier))
      ns = fd->qualifier;
    declareFunction(*fd, ns, -1);
  }
  for (auto& sp : ast.specials) {
    int s = findSpecial(sp->name);
    if (s < 0) {
      err(kName, sp->range, "cannot extend unknown special '" + sp->name + "'");
      continue;
    }
    for (auto& m : sp->methods) declareFunction(*m, "", s);
  }
}

void Checker::declareFunction(FuncDecl& fd, const std::string& ns, int special) {
  FunctionInfo fi;
  fi.kind = FunctionInfo::Kind::User;
  fi.decl = &fd;
  fi.cached = fd.cached;
  fi.file = curFile_;
  fi.line = fd.range.begin.line;
  fi.special = special;
  if (special >= 0) {
    fi.name = out_.specials[special].name + "." + fd.name;
    fi.params.push_back(Type::named(TypeKind::Special, out_.specials[special].name));
  } else {
    fi.name = ns.empty() || ns.rfind("file:", 0) == 0 ? fd.name : ns + "::" + fd.name;
  }
  for (Param& p : fd.params) fi.params.push_back(resolveType(p.type));
  fi.ret = fd.isInit ? T(TypeKind::None) : resolveType(fd.ret);
  if (fd.isInit && fd.ret.present())
    err(kType, fd.ret.range, "init cannot declare a return type");
  std::vector<int>& overloads =
      special >= 0 ? methodTable_[out_.specials[special].name + "." + fd.name]
                   : userFns_[ns + "::" + fd.name];
  for (int other : overloads) {
    const FunctionInfo& o = out_.functions[other];
    if (sameParams(o.params, fi.params)) {
      err(kName, fd.nameRange, "function '" + fi.name + "' with these parameter types is already declared");
      return;
    }
  }
  int idx = addFunction(std::move(fi));
  fd.index = idx;
  overloads.push_back(idx);
  if (special >= 0)
    functionSymbol_[idx] = addSymbol(SymbolKind::Method, fd.name, out_.functions[idx].ret, fd.nameRange, idx,
                                     out_.specials[special].name);
  else
    functionSymbol_[idx] = addSymbol(SymbolKind::Function, out_.functions[idx].name, out_.functions[idx].ret,
                                     fd.nameRange, idx);
  if (special >= 0) {
    if (fd.isInit) {
      if (out_.specials[special].init >= 0)
        err(kName, fd.nameRange, "special '" + out_.specials[special].name + "' already has an init");
      else
        out_.specials[special].init = idx;
    }
  }
}

void Checker::makeConstructor(int s) {
  SpecialInfo& sp = out_.specials[s];
  FunctionInfo fi;
  fi.kind = FunctionInfo::Kind::Constructor;
  fi.name = sp.name;
  fi.special = s;
  fi.initFunction = sp.init;
  fi.ret = Type::named(TypeKind::Special, sp.name);
  if (sp.init >= 0) {
    const FunctionInfo& init = out_.functions[sp.init];
    fi.params.assign(init.params.begin() + 1, init.params.end());
    fi.file = init.file;
    fi.line = init.line;
  }
  if (sp.init < 0) {
    fi.file = sp.range.begin.file;
    fi.line = sp.range.begin.line;
  }
  fi.selfSlot = static_cast<int>(fi.params.size());
  fi.numLocals = fi.selfSlot + 1;
  sp.constructor = addFunction(std::move(fi));
}

// Top-level variables of the main file that only top-level code uses become locals of
// the script function rather than globals, so a loop over them gets the typed and fused
// local opcodes a function's loop gets (a global costs LOAD_GLOBAL ... STORE_GLOBAL per
// statement: twice the time of the same loop in `func main`). Kept global: any name that
// a function, method, field initialiser or test mentions anywhere (by name, so shadowing
// locals count too: conservative), module variables (qualified, visible to other files),
// names declared twice (the global path reports that), and everything in the REPL, whose
// later inputs must still see the variable.
void Checker::findScriptLocals() {
  if (in_.sharedNamespace || in_.previousGlobals || in_.files.empty()) return;
  std::set<std::string> used;
  auto typeNames = [&used](const TypeExpr& te) {
    for (const std::string& d : te.shapeDims) used.insert(d);
    if (!te.rankName.empty()) used.insert(te.rankName);
  };
  auto funcNames = [&](const FuncDecl& fd) {
    for (const Param& p : fd.params) typeNames(p.type);
    typeNames(fd.ret);
    collectNames(fd.body, used);
  };
  for (FileAst* file : in_.files) {
    for (auto& fd : file->functions) funcNames(*fd);
    for (auto& sp : file->specials) {
      for (FieldDecl& fld : sp->fields) {
        typeNames(fld.type);
        if (fld.init) collectNamesExpr(*fld.init, used);
      }
      for (auto& m : sp->methods) funcNames(*m);
    }
    for (auto& t : file->tests) collectNames(t->body, used);
  }
  std::map<std::string, int> declared;
  for (StmtPtr& st : in_.files[0]->statements)
    if (st->kind == StmtKind::VarDecl) ++declared[st->name];
  for (auto& [name, count] : declared)
    if (count == 1 && name.find("::") == std::string::npos && !used.count(name)) scriptLocals_.insert(name);
}

void Checker::collectGlobals(int f) {
  // Top-level declarations become globals of their file; module variables are global.
  for (StmtPtr& s : in_.files[f]->statements) {
    if (s->kind != StmtKind::VarDecl) continue;
    if (f == 0 && scriptLocals_.count(s->name)) continue;  // declared by checkVarDecl
    curFile_ = f;
    s->isGlobal = true;
    std::string key = globalKey(f, s->name);
    Type t = resolveType(s->declType, false);
    auto it = globalIndex_.find(key);
    if (it != globalIndex_.end() && !declaredGlobals_.count(it->second)) {
      err(kName, s->range, "'" + s->name + "' is already declared");
      s->slot = it->second;
      continue;
    }
    if (it != globalIndex_.end()) {  // REPL redeclaration: replaces the old global
      out_.globals[it->second].type = t;
      s->slot = it->second;
      continue;
    }
    out_.globals.push_back(GlobalInfo{s->name, t, f});
    s->slot = static_cast<int>(out_.globals.size() - 1);
    globalIndex_[key] = s->slot;
    globalSymbol_[s->slot] = addSymbol(SymbolKind::Global, s->name, t, s->nameRange);
  }
}

// ---------- function contexts and scopes ----------
int Checker::newSlot(const std::string& debugName) {
  int s = ctx_->nextSlot++;
  FunctionInfo& fi = out_.functions[ctx_->function];
  if (ctx_->nextSlot > fi.numLocals) fi.numLocals = ctx_->nextSlot;
  // by index, never by pointer: parfor bodies add functions while this one is checked
  std::vector<std::string>& names = out_.functions[ctx_->function].localNames;
  if (static_cast<int>(names.size()) <= s) names.resize(s + 1);
  names[s] = debugName;
  return s;
}

int Checker::newTemps(int n) {
  int base = ctx_->nextSlot;
  for (int i = 0; i < n; ++i) newSlot("");
  return base;
}

int Checker::declareLocal(const std::string& name, const Type& t, const SrcRange& r, SymbolKind kind,
                          const SrcRange* nameAt) {
  auto& scope = ctx_->scopes.back();
  if (scope.count(name)) {
    err(kName, r, "'" + name + "' is already declared in this scope");
    return scope[name].slot;
  }
  int slot = newSlot(name);
  scope[name] = Local{slot, t, false, addSymbol(kind, name, t, nameAt ? *nameAt : r)};
  return slot;
}

Local* Checker::lookupLocalIn(FuncCtx* c, const std::string& name) {
  for (auto it = c->scopes.rbegin(); it != c->scopes.rend(); ++it) {
    auto f = it->find(name);
    if (f != it->end()) return &f->second;
  }
  return nullptr;
}

Local* Checker::lookupLocal(const std::string& name) {
  if (!ctx_) return nullptr;
  return lookupLocalIn(ctx_, name);
}

int Checker::lookupGlobal(const std::string& name) {
  // inside a module's functions its own variables are visible unqualified, and shadow a
  // file-level global of the same name (as its functions do)
  if (ctx_ && !ctx_->module.empty() && name.find("::") == std::string::npos) {
    auto m = globalIndex_.find(ctx_->module + "::" + name);
    if (m != globalIndex_.end()) return m->second;
  }
  auto it = globalIndex_.find(globalKey(curFile_, name));
  if (it == globalIndex_.end()) return -1;
  // Script code sees a global only after its declaration ran; functions see them all.
  if (ctx_ && ctx_->isScript && !declaredGlobals_.count(it->second)) return -1;
  return it->second;
}

// ---------- the script, functions, tests ----------
void Checker::checkScript() {
  FunctionInfo fi;
  fi.kind = FunctionInfo::Kind::Script;
  fi.name = "<script>";
  fi.ret = T(TypeKind::None);
  int idx = addFunction(std::move(fi));
  out_.script = idx;
  FuncCtx c;
  c.function = idx;
  c.isScript = true;
  c.ret = T(TypeKind::None);
  ctx_ = &c;
  pushScope();
  for (int f : in_.fileOrder) {
    curFile_ = f;
    for (StmtPtr& s : in_.files[f]->statements) {
      out_.functions[idx].body.push_back(s.get());
      checkStmt(*s);
    }
  }
  popScope();
  ctx_ = nullptr;
}

void Checker::checkFunctionBody(int idx) {
  FunctionInfo& fi = out_.functions[idx];
  FuncDecl& fd = *fi.decl;
  curFile_ = fi.file;
  FuncCtx c;
  c.function = idx;
  c.ret = fi.ret;
  c.isInit = fd.isInit;
  if (fi.special < 0 && !fd.qualifier.empty()) c.module = resolveNamespace(fd.qualifier);
  ctx_ = &c;
  pushScope();
  size_t p = 0;
  if (fi.special >= 0) declareLocal("self", fi.params[p++], fd.range, SymbolKind::Parameter, &fd.nameRange);
  for (Param& prm : fd.params) {
    // the name is the parameter's last token
    SrcRange at{prm.range.end, prm.range.end};
    at.begin.col = std::max<int>(1, at.end.col - static_cast<int>(prm.name.size()) + 1);
    declareLocal(prm.name, fi.params[p++], prm.range, SymbolKind::Parameter, &at);
  }
  checkBlock(fd.body);
  popScope();
  ctx_ = nullptr;
}

void Checker::checkConstructor(int idx) {
  FunctionInfo& fi = out_.functions[idx];
  SpecialInfo& sp = out_.specials[fi.special];
  FuncCtx c;
  c.function = idx;
  c.ret = fi.ret;
  c.nextSlot = fi.numLocals;  // params + self
  fi.localNames.assign(fi.numLocals, "");
  fi.localNames[fi.selfSlot] = "self";
  ctx_ = &c;
  pushScope();
  for (FieldInfo& f : sp.fields) {
    if (!f.init) continue;
    curFile_ = f.init->range.begin.file;
    checkExpr(*f.init, &f.type);
    coerce(*f.init, f.type, "field '" + f.name + "'");
  }
  popScope();
  ctx_ = nullptr;
}

void Checker::checkTest(int f, TestDecl& t) {
  curFile_ = f;
  FunctionInfo fi;
  fi.kind = FunctionInfo::Kind::Test;
  fi.name = "test \"" + t.name + "\"";
  fi.test = &t;
  fi.ret = T(TypeKind::None);
  fi.file = f;
  fi.line = t.range.begin.line;
  int idx = addFunction(std::move(fi));
  t.index = idx;
  out_.tests.push_back(idx);
  FuncCtx c;
  c.function = idx;
  c.ret = T(TypeKind::None);
  ctx_ = &c;
  pushScope();
  for (StmtPtr& s : t.body) {
    out_.functions[idx].body.push_back(s.get());
    checkStmt(*s);
  }
  popScope();
  ctx_ = nullptr;
}

void Checker::findMain() {
  auto it = userFns_.find("::main");
  if (it == userFns_.end()) return;
  for (int idx : it->second) {
    FunctionInfo& fi = out_.functions[idx];
    bool noArgs = fi.params.empty();
    bool withArgs = fi.params.size() == 1 && fi.params[0].is(TypeKind::Collection);
    if (!noArgs && !withArgs) {
      err(kType, fi.decl->nameRange, "main must take no parameters or (collection args)");
      continue;
    }
    if (!fi.ret.is(TypeKind::Int) && !fi.ret.is(TypeKind::None)) {
      err(kType, fi.decl->nameRange, "main must return int or nothing");
      continue;
    }
    out_.main = idx;
    out_.mainTakesArgs = withArgs;
  }
}

// ---------- assignability ----------
// Can a value of type `src` be stored where `dst` is expected? Sets the conversion.
bool Checker::assignable(const Type& dst, const Type& src, Conv& conv, Type& convType) {
  conv = Conv::None;
  if (isInvalid(dst) || isInvalid(src)) return true;
  if (dst.is(TypeKind::Any)) return true;
  if (src.is(TypeKind::Any)) {
    conv = Conv::Check;
    convType = dst;
    return true;
  }
  switch (dst.kind) {
    case TypeKind::Double:
      if (src.is(TypeKind::Int)) {
        conv = Conv::IntToDouble;
        return true;
      }
      return src.is(TypeKind::Double);
    case TypeKind::Number: return src.isNumeric();
    case TypeKind::Int: case TypeKind::Bool: case TypeKind::None:
      return src.kind == dst.kind;
    case TypeKind::String: case TypeKind::Error:
      return src.kind == dst.kind || src.is(TypeKind::None);
    case TypeKind::Array:
      if (src.is(TypeKind::None)) return true;
      if (src.is(TypeKind::Collection)) {
        conv = Conv::Check;
        convType = dst;
        return true;
      }
      if (!src.is(TypeKind::Array)) return false;
      if (dst.elem != ElemType::Unknown && src.elem != ElemType::Unknown && dst.elem != src.elem)
        return false;
      if (dst.rank >= 0 && src.rank >= 0 && dst.rank != src.rank) return false;
      if (!dst.shape.empty() && !src.shape.empty()) {
        for (size_t i = 0; i < dst.shape.size(); ++i)
          if (dst.shape[i] >= 0 && src.shape[i] >= 0 && dst.shape[i] != src.shape[i]) return false;
      }
      {
        bool needCheck = (dst.elem != ElemType::Unknown && src.elem == ElemType::Unknown) ||
                         (dst.rank >= 0 && src.rank < 0);
        for (size_t i = 0; i < dst.shape.size(); ++i)
          if (dst.shape[i] >= 0 && (src.shape.size() != dst.shape.size() || src.shape[i] < 0))
            needCheck = true;
        if (needCheck) {
          conv = Conv::Check;
          convType = dst;
        }
      }
      return true;
    case TypeKind::Collection:
      if (src.is(TypeKind::Array)) {
        conv = Conv::Check;
        convType = dst;
        return true;
      }
      return src.is(TypeKind::Collection) || src.is(TypeKind::None);
    case TypeKind::Table:
      return src.is(TypeKind::Table) || src.is(TypeKind::None);
    case TypeKind::Special:
      return src.is(TypeKind::None) || (src.kind == dst.kind && src.name == dst.name);
    case TypeKind::Native:
      // A family name without parameter (a library signature's `fdmGrid`) takes any
      // member of the family; fdmGrid<2> and fdmGrid<3> are otherwise different types.
      return src.is(TypeKind::None) ||
             (src.kind == dst.kind && (src.name == dst.name || (dst.name.find('<') == std::string::npos &&
                                                                receiverName(src) == dst.name)));
    default:
      return false;
  }
}

// Marks e for the conversion to dst that assignable() finds; false (e untouched) if none.
bool Checker::convert(Expr& e, const Type& dst) {
  Conv c;
  Type ct;
  if (!assignable(dst, e.type, c, ct)) return false;
  e.conv = c;
  if (c == Conv::Check) e.convType = ct;
  return true;
}

void Checker::coerce(Expr& e, const Type& dst, const std::string& what) {
  if (convert(e, dst)) return;
  std::string hint;
  if (dst.is(TypeKind::Int) && e.type.is(TypeKind::Double)) hint = " (use .toInt())";
  err(kType, e.range, "cannot use " + typeToString(e.type) + " as " + typeToString(dst) +
                          " for " + what + hint);
}

// A condition, index or extent: exactly k (int, bool), or `any` checked at run time.
void Checker::requireKind(Expr& e, TypeKind k, const char* what) {
  if (e.type.is(k) || isInvalid(e.type)) return;
  if (e.type.is(TypeKind::Any)) {
    e.conv = Conv::Check;
    e.convType = T(k);
    return;
  }
  err(kType, e.range, std::string(what) + " must be " + typeToString(T(k)) + ", got " + typeToString(e.type));
}

// ---------- statements ----------
void Checker::checkBlock(Block& b) {
  pushScope();
  for (StmtPtr& s : b) checkStmt(*s);
  popScope();
}

void Checker::checkStmt(Stmt& s) {
  switch (s.kind) {
    case StmtKind::VarDecl: return checkVarDecl(s);
    case StmtKind::Assign: return checkAssign(s);
    case StmtKind::ExprStmt: checkExpr(*s.value, nullptr); return;
    case StmtKind::Print:
      for (ExprPtr& a : s.args) checkExpr(*a, nullptr);
      return;
    case StmtKind::Return: return checkReturn(s);
    case StmtKind::If:
      for (size_t i = 0; i < s.conds.size(); ++i) {
        checkExpr(*s.conds[i], nullptr);
        requireBool(*s.conds[i], "an if condition");
        checkBlock(s.blocks[i]);
      }
      if (s.hasElse) checkBlock(s.elseBlock);
      return;
    case StmtKind::While:
      checkExpr(*s.value, nullptr);
      requireBool(*s.value, "a while condition");
      ++ctx_->loopDepth;
      checkBlock(s.body);
      --ctx_->loopDepth;
      return;
    case StmtKind::ForRange: case StmtKind::ForIter: case StmtKind::ForEnumerate:
    case StmtKind::ForZip: case StmtKind::ForGrid:
      return s.parallel ? checkParFor(s) : checkFor(s);
    case StmtKind::Break: case StmtKind::Continue:
      if (ctx_->isParfor && ctx_->loopDepth == 1 && s.kind == StmtKind::Break)
        err(kSyntax, s.range, "'break' cannot leave a parfor loop (its iterations run independently)");
      else if (ctx_->loopDepth == 0)
        err(kSyntax, s.range, std::string("'") + (s.kind == StmtKind::Break ? "break" : "continue") +
                                  "' outside of a loop");
      return;
    case StmtKind::Throw: return checkThrow(s);
    case StmtKind::Try: return checkTry(s);
    case StmtKind::Block: return checkBlock(s.body);
  }
}

void Checker::checkVarDecl(Stmt& s) {
  Type t = resolveType(s.declType);
  if (s.init) {
    checkExpr(*s.init, &t);
    // `array x = <array<double,1> expr>` infers the element type and rank (thesis 6.2.3)
    if (t.is(TypeKind::Array) && t.elem == ElemType::Unknown && t.rank < 0 &&
        s.init->type.is(TypeKind::Array) && s.init->type.elem != ElemType::Unknown) {
      t.elem = s.init->type.elem;
      t.rank = s.init->type.rank;
    }
    coerce(*s.init, t, "'" + s.name + "'");
    // extents named by variables (`array<double,{N}>`) are only known when the
    // declaration runs: the compiler checks the initial value's shape then
    bool named = false;
    for (int64_t d : t.shape) named = named || d < 0;
    if (t.is(TypeKind::Array) && named && s.declType.shapeDims.size() == t.shape.size()) {
      for (const std::string& d : s.declType.shapeDims) {
        const bool lit = isLiteralExtent(d);
        auto e = std::make_unique<Expr>(lit ? ExprKind::IntLit : ExprKind::Name, s.declType.range);
        if (lit) e->ival = std::stoll(d);
        else e->name = d;
        checkExpr(*e, nullptr);
        coerce(*e, T(TypeKind::Int), "an array extent");
        s.shapeExtents.push_back(std::move(e));
      }
    }
  } else if (s.hasCtorArgs || (!t.isScalar() && !t.is(TypeKind::String) && !t.is(TypeKind::None) &&
                               !t.is(TypeKind::Array) && !t.is(TypeKind::Collection) &&
                               !t.is(TypeKind::Table) && !t.is(TypeKind::Error))) {
    checkConstruction(s, t);
  }
  s.varType = t;
  if (s.isGlobal && ctx_->isScript && ctx_->scopes.size() == 1) {
    out_.globals[s.slot].type = t;
    declaredGlobals_.insert(s.slot);
    auto sym = globalSymbol_.find(s.slot);
    if (in_.symbols && sym != globalSymbol_.end() && sym->second >= 0) in_.symbols->symbols[sym->second].type = t;
  } else {
    s.isGlobal = false;
    const bool topLevel = ctx_->isScript && ctx_->scopes.size() == 1;
    s.slot = declareLocal(s.name, t, s.range, topLevel ? SymbolKind::Global : SymbolKind::Local, &s.nameRange);
    if (ctx_->isScript && ctx_->scopes.size() == 1 && curFile_ == 0 && scriptLocals_.count(s.name))
      ctx_->scopes.back()[s.name].topLevel = true;
  }
}

// `T x(args);` and `T x;` for specials and library types.
void Checker::checkConstruction(Stmt& s, const Type& t) {
  for (ExprPtr& a : s.ctorArgs) checkExpr(*a, nullptr);
  if (isInvalid(t)) return;
  if (t.is(TypeKind::Special)) {
    int sp = findSpecial(t.name);
    const FunctionInfo& ctor = out_.functions[out_.specials[sp].constructor];
    if (!s.hasCtorArgs && !ctor.params.empty()) return;  // stays none until assigned
    std::vector<Expr*> args;
    for (ExprPtr& a : s.ctorArgs) args.push_back(a.get());
    checkArgs(args, ctor.params, false, "constructor of '" + t.name + "'", s.range);
    s.calleeRes = Res::Constructor;
    s.calleeIndex = out_.specials[sp].constructor;
    return;
  }
  if (t.is(TypeKind::Native)) {
    std::vector<Expr*> args;
    for (ExprPtr& a : s.ctorArgs) args.push_back(a.get());
    std::string recv = receiverName(t);
    int n = resolveNative(lib_.methodOverloads(recv, "init"), args, s.range,
                          "constructor of type '" + t.name + "'");
    if (n >= 0) {
      s.calleeRes = Res::NativeCtor;
      s.calleeIndex = n;
    }
    return;
  }
  if (s.hasCtorArgs) err(kType, s.range, "type '" + typeToString(t) + "' has no constructor arguments");
}

void Checker::checkAssign(Stmt& s) {
  Expr& tgt = *s.target;
  if (tgt.kind == ExprKind::Name) {
    Type t = checkNameTarget(tgt);
    checkExpr(*s.value, &t);
    // an untyped `array` variable keeps the element type it was given
    coerce(*s.value, t, "'" + tgt.name + "'");
    return;
  }
  if (tgt.kind == ExprKind::ModuleName) {
    checkExpr(tgt, nullptr);
    if (tgt.res != Res::Global) {
      if (!isInvalid(tgt.type)) err(kType, tgt.range, "cannot assign to '" + tgt.module + "::" + tgt.name + "'");
      checkExpr(*s.value, nullptr);
      return;
    }
    checkExpr(*s.value, &tgt.type);
    coerce(*s.value, tgt.type, "'" + tgt.module + "::" + tgt.name + "'");
    return;
  }
  if (tgt.kind == ExprKind::Index) {
    checkExpr(*tgt.object, nullptr);
    for (ExprPtr& i : tgt.args) checkExpr(*i, nullptr);
    const Type& ot = tgt.object->type;
    Type elem = T(TypeKind::Any);
    if (ot.is(TypeKind::Array)) {
      checkArrayIndices(tgt);
      elem = ot.elem == ElemType::Unknown ? T(TypeKind::Any) : scalarOfElem(ot.elem);
    } else if (ot.is(TypeKind::Collection)) {
      if (tgt.args.size() != 1) err(kType, tgt.range, "a collection takes one index");
      else requireInt(*tgt.args[0], "a collection index");
    } else if (ot.is(TypeKind::Table)) {
      if (tgt.args.size() != 1) err(kType, tgt.range, "a table takes one key");
      else checkTableKey(*tgt.args[0]);
    } else if (!ot.is(TypeKind::Any) && !isInvalid(ot)) {
      err(kType, tgt.object->range, "cannot assign into an element of " + typeToString(ot));
    }
    tgt.type = elem;
    checkExpr(*s.value, &elem);
    coerce(*s.value, elem, "the element");
    return;
  }
  if (tgt.kind == ExprKind::Field) {
    checkExpr(tgt, nullptr);
    checkExpr(*s.value, &tgt.type);
    if (tgt.res == Res::SpecialField || tgt.res == Res::DynField)
      coerce(*s.value, tgt.type, "field '" + tgt.name + "'");
    else if (!isInvalid(tgt.type))
      err(kType, tgt.range, "cannot assign to '" + tgt.name + "'");
    return;
  }
}

Type Checker::checkNameTarget(Expr& tgt) {
  if (Local* l = lookupLocal(tgt.name)) {
    tgt.res = Res::Local;
    tgt.slot = l->slot;
    tgt.type = l->type;
    refSymbol(l->symbol, tgt.range);
    if (ctx_->capturedInner.count(l->slot)) reportParforAssign(tgt, l->topLevel);
    return l->type;
  }
  if (ctx_->parent) {
    if (Local* ol = lookupLocalIn(ctx_->parent, tgt.name)) {
      reportParforAssign(tgt, ol->topLevel);
      return T(TypeKind::Invalid);
    }
  }
  int g = lookupGlobal(tgt.name);
  if (g >= 0) {
    if (ctx_->parent) {
      reportParforAssign(tgt, true);
      return T(TypeKind::Invalid);
    }
    tgt.res = Res::Global;
    tgt.slot = g;
    tgt.type = out_.globals[g].type;
    if (in_.symbols && globalSymbol_.count(g)) refSymbol(globalSymbol_[g], tgt.range);
    return tgt.type;
  }
  err(kName, tgt.range, "undefined name '" + tgt.name + "'");
  return T(TypeKind::Invalid);
}

void Checker::checkReturn(Stmt& s) {
  const Type& rt = ctx_->ret;
  if (ctx_->isInit) {
    if (s.value) err(kType, s.range, "init cannot return a value");
    return;
  }
  if (!s.value) {
    if (!rt.is(TypeKind::None) && !isInvalid(rt))
      err(kType, s.range, "missing return value (the function returns " + typeToString(rt) + ")");
    return;
  }
  checkExpr(*s.value, &rt);
  if (rt.is(TypeKind::None) && !s.value->type.is(TypeKind::None)) {
    err(kType, s.value->range, "this function returns nothing, but a value is returned");
    return;
  }
  coerce(*s.value, rt, "the return value");
}

void Checker::checkThrow(Stmt& s) {
  if (s.rethrow) {
    checkExpr(*s.value, nullptr);
    if (!s.value->type.is(TypeKind::Error) && !s.value->type.is(TypeKind::Any) && !isInvalid(s.value->type))
      err(kType, s.value->range, "throw needs an error value or Category(\"message\"), got " +
                                     typeToString(s.value->type));
    return;
  }
  if (!isErrorCategory(s.name))
    err(kName, s.range, "'" + s.name + "' is not an error category (categories end in 'Error', e.g. tgValueError)");
  if (s.value) checkExpr(*s.value, nullptr);  // any value: it is printed as the message
}

void Checker::checkTry(Stmt& s) {
  checkBlock(s.body);
  for (CatchClause& c : s.catches) {
    if (!c.category.empty() && !isErrorCategory(c.category))
      err(kName, c.range, "'" + c.category + "' is not an error category");
    pushScope();
    if (!c.bindName.empty())
      c.bindSlot = declareLocal(c.bindName, T(TypeKind::Error), c.range, SymbolKind::CatchBinding, &c.bindRange);
    else c.bindSlot = newTemps(1);
    for (StmtPtr& st : c.body) checkStmt(*st);
    popScope();
  }
}

// element type of `for x : e`
Type Checker::iterElemType(Expr& e) {
  const Type& t = e.type;
  switch (t.kind) {
    case TypeKind::Array:
      if (t.rank == 1 || t.rank < 0) return t.elem == ElemType::Unknown ? T(TypeKind::Any) : scalarOfElem(t.elem);
      return Type::array(t.elem, t.rank - 1);
    case TypeKind::String: return T(TypeKind::String);
    case TypeKind::Collection: case TypeKind::Table: case TypeKind::Any: return T(TypeKind::Any);
    case TypeKind::Native: {
      const NativeTypeSig* lt = lib_.findType(receiverName(t));
      if (lt && lt->iterable) return lt->iterItem;
      err(kType, e.range, "cannot iterate over " + typeToString(t));
      return T(TypeKind::Invalid);
    }
    case TypeKind::Invalid: return t;
    default:
      err(kType, e.range, "cannot iterate over " + typeToString(t));
      return T(TypeKind::Invalid);
  }
}

// The header's operands, checked in order; returns the item types of the iteration forms
// (one per iterated value), none for ranges and grids.
std::vector<Type> Checker::checkLoopOperands(Stmt& s) {
  std::vector<Type> items;
  switch (s.kind) {
    case StmtKind::ForRange:
      checkExpr(*s.from, nullptr);
      checkExpr(*s.to, nullptr);
      if (s.by) checkExpr(*s.by, nullptr);
      break;
    case StmtKind::ForIter: case StmtKind::ForEnumerate:
      checkExpr(*s.value, nullptr);
      items.push_back(iterElemType(*s.value));
      break;
    case StmtKind::ForZip:
      for (ExprPtr& a : s.args) {
        checkExpr(*a, nullptr);
        items.push_back(iterElemType(*a));
      }
      break;
    case StmtKind::ForGrid:
      for (ExprPtr& a : s.args) {
        checkExpr(*a, nullptr);
        requireInt(*a, "a grid extent");
      }
      break;
    default: break;
  }
  return items;
}

// The variables of `for x : e`, `for (i, x) : enumerate(e)` and `for (x, y) : zip(..)`.
void Checker::declareItemVars(Stmt& s, const std::vector<Type>& items) {
  switch (s.kind) {
    case StmtKind::ForIter:
      s.varSlots = {declareLocal(s.vars[0], items[0], s.varRanges[0], SymbolKind::LoopVariable)};
      break;
    case StmtKind::ForEnumerate:
      s.varSlots = {declareLocal(s.vars[0], T(TypeKind::Int), s.varRanges[0], SymbolKind::LoopVariable),
                    declareLocal(s.vars.size() > 1 ? s.vars[1] : "_", items[0],
                                 s.varRanges.size() > 1 ? s.varRanges[1] : s.range, SymbolKind::LoopVariable)};
      break;
    case StmtKind::ForZip:
      for (size_t i = 0; i < s.vars.size() && i < items.size(); ++i)
        s.varSlots.push_back(declareLocal(s.vars[i], items[i], s.varRanges[i], SymbolKind::LoopVariable));
      break;
    default: break;
  }
}

void Checker::checkFor(Stmt& s) {
  pushScope();
  const std::vector<Type> items = checkLoopOperands(s);
  switch (s.kind) {
    case StmtKind::ForRange: {
      bool dbl = s.from->type.is(TypeKind::Double) || s.to->type.is(TypeKind::Double) ||
                 (s.by && s.by->type.is(TypeKind::Double));
      Type vt = T(dbl ? TypeKind::Double : TypeKind::Int);
      for (Expr* e : {s.from.get(), s.to.get(), s.by.get()})
        if (e) coerce(*e, vt, "a loop bound");
      s.tempBase = newTemps(dbl ? 5 : 3);  // double loops also keep start and k
      s.varSlots = {s.tempBase};
      s.varType = vt;
      bindLoopVar(s, 0, vt);
      break;
    }
    case StmtKind::ForIter: case StmtKind::ForEnumerate:
      s.tempBase = newTemps(2);
      s.varType = items[0];
      declareItemVars(s, items);
      break;
    case StmtKind::ForZip:
      s.tempBase = newTemps(2 + static_cast<int>(s.args.size()));
      declareItemVars(s, items);
      break;
    case StmtKind::ForGrid: {
      // per dimension: var, limit, step; then each extent, kept for the inner loops'
      // FOR_PREP, which turns the limit slot into the loop's last value
      s.tempBase = newTemps(4 * static_cast<int>(s.args.size()));
      for (size_t i = 0; i < s.vars.size() && i < s.args.size(); ++i) {
        int slot = s.tempBase + 3 * static_cast<int>(i);
        s.varSlots.push_back(slot);
        if (ctx_->scopes.back().count(s.vars[i])) err(kName, s.varRanges[i], "'" + s.vars[i] + "' is already declared in this scope");
        bindLoopVar(s, static_cast<int>(i), T(TypeKind::Int));
      }
      break;
    }
    default: break;
  }
  if (s.when) {
    checkExpr(*s.when, nullptr);
    requireBool(*s.when, "a when filter");
  }
  ++ctx_->loopDepth;
  checkBlock(s.body);
  --ctx_->loopDepth;
  popScope();
}

// A loop variable kept in one of the loop's own slots (s.varSlots[i]).
void Checker::bindLoopVar(Stmt& s, int i, const Type& t) {
  int slot = s.varSlots[i];
  ctx_->scopes.back()[s.vars[i]] = Local{slot, t};
  out_.functions[ctx_->function].localNames[slot] = s.vars[i];
  bindLoopSymbol(s, i, t);
}

// ---------- expressions ----------
Type Checker::exprType(Expr& e, const Type* expected) {
  switch (e.kind) {
    case ExprKind::IntLit: return T(TypeKind::Int);
    case ExprKind::DoubleLit: return T(TypeKind::Double);
    case ExprKind::BoolLit: return T(TypeKind::Bool);
    case ExprKind::StringLit: return T(TypeKind::String);
    case ExprKind::NoneLit: return T(TypeKind::None);
    case ExprKind::Name: return nameType(e);
    case ExprKind::ModuleName: return moduleNameType(e);
    case ExprKind::Unary: return unaryType(e);
    case ExprKind::Binary: return binaryType(e);
    case ExprKind::Call: return callType(e);
    case ExprKind::ModuleCall: return moduleCallType(e);
    case ExprKind::MethodCall: return methodCallType(e);
    case ExprKind::Field: return fieldType(e);
    case ExprKind::Index: return indexType(e);
    case ExprKind::Vector: case ExprKind::Matrix: return literalType(e, LiteralContext::expecting(expected));
    case ExprKind::TableLit: return tableLiteralType(e);
  }
  return T(TypeKind::Invalid);
}

void Checker::checkTableKey(Expr& k) {
  const Type& t = k.type;
  if (t.is(TypeKind::Int) || t.is(TypeKind::String) || t.is(TypeKind::Any) || isInvalid(t)) return;
  err(kType, k.range, "table keys must be int or string, got " + typeToString(t));
}

Type Checker::nameType(Expr& e) {
  if (Local* l = lookupLocal(e.name)) {
    e.res = Res::Local;
    e.slot = l->slot;
    refSymbol(l->symbol, e.range);
    return l->type;
  }
  int g = lookupGlobal(e.name);
  if (g >= 0) {
    e.res = Res::Global;
    e.slot = g;
    if (in_.symbols && globalSymbol_.count(g)) refSymbol(globalSymbol_[g], e.range);
    return out_.globals[g].type;
  }
  if (e.name == "empty") {
    e.res = Res::EmptyCollection;
    return T(TypeKind::Collection);
  }
  if (userFns_.count(fileNs(curFile_) + "::" + e.name))
    err(kType, e.range, "'" + e.name + "' is a function; call it with (...) or pass its name as a string");
  else
    err(kName, e.range, "undefined name '" + e.name + "'");
  return T(TypeKind::Invalid);
}

Type Checker::moduleNameType(Expr& e) {
  std::string ns = resolveNamespace(e.module);
  auto g = globalIndex_.find(ns + "::" + e.name);
  if (g != globalIndex_.end()) {
    e.res = Res::Global;
    e.slot = g->second;
    if (in_.symbols && globalSymbol_.count(g->second)) refSymbol(globalSymbol_[g->second], nameRangeOf(e));
    return out_.globals[g->second].type;
  }
  const int c = lib_.constantIndex(ns, e.name);
  if (c >= 0) {
    addRef(SymbolRef::Target::NativeConstant, c, nameRangeOf(e));
    e.res = Res::Constant;
    e.slot = c;  // LibraryInterface::constant(c)
    return lib_.constant(c).type;
  }
  if (badModules_.count(ns)) {
    err(kName, e.range, "'" + e.module + "::" + e.name + "' is not available (module '" + ns + "' is not available)");
  } else {
    err(kName, e.range, "'" + e.module + "::" + e.name + "' is not available in module '" + ns + "'");
  }
  return T(TypeKind::Invalid);
}

Type Checker::unaryType(Expr& e) {
  Expr& a = *e.args[0];
  checkExpr(a, nullptr);
  const Type& t = a.type;
  if (isInvalid(t)) return t;
  if (e.op == Tok::Minus) {
    if (t.isNumeric() || t.is(TypeKind::Any)) return t;
    if (t.is(TypeKind::Array)) return t;
    err(kType, e.range, "unary '-' needs a number or array, got " + typeToString(t));
    return T(TypeKind::Invalid);
  }
  if (t.is(TypeKind::Bool) || t.is(TypeKind::Any)) return t;
  if (t.is(TypeKind::Array) && (t.elem == ElemType::Bool || t.elem == ElemType::Unknown)) return Type::array(ElemType::Bool, t.rank);
  err(kType, e.range, "'!' needs a bool, got " + typeToString(t));
  return T(TypeKind::Invalid);
}

Type Checker::binaryType(Expr& e) {
  Expr& l = *e.args[0];
  Expr& r = *e.args[1];
  checkExpr(l, nullptr);
  checkExpr(r, nullptr);
  const Type& a = l.type;
  const Type& b = r.type;
  if (isInvalid(a) || isInvalid(b)) return T(TypeKind::Invalid);
  Tok op = e.op;
  auto operandError = [&](const char* what) {
    err(kType, e.range, std::string("operator ") + tokName(op) + what + typeToString(a) + " and " + typeToString(b));
    return T(TypeKind::Invalid);
  };
  bool arith = op == Tok::Plus || op == Tok::Minus || op == Tok::Star || op == Tok::Slash ||
               op == Tok::Percent || op == Tok::StarStar;
  bool cmp = op == Tok::Lt || op == Tok::Le || op == Tok::Gt || op == Tok::Ge;
  bool eq = op == Tok::Eq || op == Tok::Ne;
  bool logic = op == Tok::AndAnd || op == Tok::OrOr;

  if (op == Tok::Plus && (a.is(TypeKind::String) || b.is(TypeKind::String))) {
    const Type& other = a.is(TypeKind::String) ? b : a;
    if (other.is(TypeKind::String) || other.isScalar() || other.is(TypeKind::Any) || other.is(TypeKind::None))
      return T(TypeKind::String);
    err(kType, e.range, "cannot concatenate string and " + typeToString(other));
    return T(TypeKind::Invalid);
  }
  if (a.is(TypeKind::Any) || b.is(TypeKind::Any)) {
    if (logic) {
      requireBool(l, "an operand of && / ||");
      requireBool(r, "an operand of && / ||");
      return T(TypeKind::Bool);
    }
    return T(TypeKind::Any);
  }
  if (a.is(TypeKind::Array) || b.is(TypeKind::Array)) {
    const Type& arr = a.is(TypeKind::Array) ? a : b;
    const Type& other = a.is(TypeKind::Array) ? b : a;
    if (!other.is(TypeKind::Array) && !other.isScalar()) return operandError(" between ");
    ElemType oe = other.is(TypeKind::Array) ? other.elem : elemOfScalar(other);
    int rank = arr.rank;
    if (other.is(TypeKind::Array)) rank = (arr.rank < 0 || other.rank < 0) ? -1 : std::max(arr.rank, other.rank);
    Type res;
    if (cmp || eq || logic) res = Type::array(ElemType::Bool, rank);
    else res = Type::array(promote(arr.elem, oe), rank);
    if (!other.is(TypeKind::Array) && !arr.shape.empty()) res.shape = arr.shape;
    else if (other.is(TypeKind::Array) && arr.shape == other.shape) res.shape = arr.shape;
    return res;
  }
  if (arith) {
    if (a.isNumeric() && b.isNumeric()) {
      if (a.is(TypeKind::Int) && b.is(TypeKind::Int)) return T(TypeKind::Int);
      if (a.is(TypeKind::Int)) l.conv = Conv::IntToDouble;
      if (b.is(TypeKind::Int)) r.conv = Conv::IntToDouble;
      return T(TypeKind::Double);
    }
    return operandError(" needs numbers, got ");
  }
  if ((cmp || eq) && a.isNumeric() && b.isNumeric()) {
    if (a.is(TypeKind::Int) && b.is(TypeKind::Double)) l.conv = Conv::IntToDouble;
    if (b.is(TypeKind::Int) && a.is(TypeKind::Double)) r.conv = Conv::IntToDouble;
    return T(TypeKind::Bool);
  }
  if (cmp) {
    if (a.is(TypeKind::String) && b.is(TypeKind::String)) return T(TypeKind::Bool);
    return operandError(" cannot compare ");
  }
  if (eq) {
    bool comparable = a.kind == b.kind || a.is(TypeKind::None) || b.is(TypeKind::None);
    return comparable ? T(TypeKind::Bool) : operandError(" cannot compare ");
  }
  if (logic) {
    requireBool(l, "an operand of && / ||");
    requireBool(r, "an operand of && / ||");
    return T(TypeKind::Bool);
  }
  return T(TypeKind::Invalid);
}

Type Checker::fieldType(Expr& e) {
  checkExpr(*e.object, nullptr);
  const Type& rt = e.object->type;
  if (isInvalid(rt)) return rt;
  if (rt.is(TypeKind::Any)) {
    e.res = Res::DynField;
    return T(TypeKind::Any);
  }
  if (rt.is(TypeKind::Special)) {
    int sp = findSpecial(rt.name);
    const SpecialInfo& info = out_.specials[sp];
    for (size_t i = 0; i < info.fields.size(); ++i)
      if (info.fields[i].name == e.name) {
        if (in_.symbols) {
          auto sym = fieldSymbol_.find({sp, static_cast<int>(i)});
          if (sym != fieldSymbol_.end()) refSymbol(sym->second, nameRangeOf(e));
        }
        e.res = Res::SpecialField;
        e.slot = static_cast<int>(i);
        return info.fields[i].type;
      }
    if (methodTable_.count(rt.name + "." + e.name))
      err(kType, e.range, "'" + e.name + "' is a method of '" + rt.name + "'; call it with (...)");
    else
      err(kName, e.range, "special '" + rt.name + "' has no field '" + e.name + "'");
    return T(TypeKind::Invalid);
  }
  std::string recv = receiverName(rt);
  if (!recv.empty() && !lib_.methodOverloads(recv, e.name).empty())
    err(kType, e.range, "'" + e.name + "' is a method of " + recv + "; call it with (...)");
  else
    err(kType, e.range, "values of type " + typeToString(rt) + " have no field '" + e.name + "'");
  return T(TypeKind::Invalid);
}

void Checker::checkArrayIndices(Expr& e) {
  const Type& ot = e.object->type;
  for (ExprPtr& i : e.args) requireInt(*i, "an array index");
  if (ot.rank >= 0 && static_cast<int>(e.args.size()) != ot.rank)
    err(kType, e.range, "array of rank " + std::to_string(ot.rank) + " indexed with " +
                            std::to_string(e.args.size()) + " index(es)");
}

Type Checker::indexType(Expr& e) {
  checkExpr(*e.object, nullptr);
  for (ExprPtr& i : e.args) checkExpr(*i, nullptr);
  const Type& ot = e.object->type;
  if (isInvalid(ot)) return ot;
  switch (ot.kind) {
    case TypeKind::Array:
      checkArrayIndices(e);
      return ot.elem == ElemType::Unknown ? T(TypeKind::Any) : scalarOfElem(ot.elem);
    case TypeKind::Collection:
      if (e.args.size() != 1) err(kType, e.range, "a collection takes one index");
      else requireInt(*e.args[0], "a collection index");
      return T(TypeKind::Any);
    case TypeKind::Table:
      if (e.args.size() != 1) err(kType, e.range, "a table takes one key");
      else checkTableKey(*e.args[0]);
      return T(TypeKind::Any);
    case TypeKind::String:
      if (e.args.size() != 1) err(kType, e.range, "a string takes one index");
      else requireInt(*e.args[0], "a string index");
      return T(TypeKind::String);
    case TypeKind::Any: return T(TypeKind::Any);
    default:
      err(kType, e.range, "values of type " + typeToString(ot) + " cannot be indexed");
      return T(TypeKind::Invalid);
  }
}

// ---------- calls ----------
// Cost of passing `arg` as `param`: 0 exact, 1 promotion, 2 generic; -1 not viable.
int Checker::argCost(const Type& param, const Type& arg) {
  if (isInvalid(arg)) return 0;
  if (param.is(TypeKind::Any)) return 3;
  // An `any` argument (an untyped array's element, say) is only known at run time: of
  // overloads for int and for double, the double one takes every number, the int one would
  // fail on a double.
  if (arg.is(TypeKind::Any)) return param.is(TypeKind::Int) ? 5 : 4;
  if (param.is(TypeKind::Number)) return arg.isNumeric() ? 1 : -1;
  if (param.is(TypeKind::Double) && arg.is(TypeKind::Int)) return 1;
  if (param.is(TypeKind::Array) && arg.is(TypeKind::Array)) {
    if (param.elem != ElemType::Unknown && arg.elem != ElemType::Unknown && param.elem != arg.elem) return -1;
    if (param.rank >= 0 && arg.rank >= 0 && param.rank != arg.rank) return -1;
    int c = 0;
    if (param.elem == ElemType::Unknown) c += 1;
    if (param.rank < 0) c += 1;
    if (arg.elem == ElemType::Unknown && param.elem != ElemType::Unknown) c += 2;
    return c;
  }
  if (param.is(TypeKind::Array) && arg.is(TypeKind::Collection)) return 5;
  if (param.is(TypeKind::Collection) && arg.is(TypeKind::Array)) return 5;
  Conv c;
  Type ct;
  if (assignable(param, arg, c, ct)) return arg.is(TypeKind::None) && !param.is(TypeKind::None) ? 2 : 0;
  return -1;
}

// Picks the best candidate for the (already checked) args; reports ambiguity/mismatch.
int Checker::pickOverload(const std::vector<Candidate>& cands, std::vector<Expr*>& args,
                          const SrcRange& at, const std::string& what, bool preferFirst) {
  int best = -1;
  int bestCost = 1 << 30;
  bool tie = false;
  for (size_t ci = 0; ci < cands.size(); ++ci) {
    const Candidate& c = cands[ci];
    const std::vector<Type>& ps = *c.params;
    size_t fixed = c.variadic ? ps.size() - 1 : ps.size();
    if (c.variadic ? args.size() < fixed : args.size() != ps.size()) continue;
    int cost = 0;
    bool ok = true;
    for (size_t i = 0; i < args.size(); ++i) {
      const Type& p = i < fixed ? ps[i] : ps.back();
      int k = argCost(p, args[i]->type);
      if (k < 0) {
        ok = false;
        break;
      }
      cost += k;
    }
    if (!ok) continue;
    if (cost < bestCost) {
      best = static_cast<int>(ci);
      bestCost = cost;
      tie = false;
    } else if (cost == bestCost) {
      tie = true;
    }
  }
  if (best < 0) {
    std::string argsText;
    for (size_t i = 0; i < args.size(); ++i) argsText += (i ? ", " : "") + typeToString(args[i]->type);
    std::string m = "no " + what + " takes (" + argsText + ")";
    if (!cands.empty()) {
      m += "; candidates: ";
      for (size_t ci = 0; ci < cands.size() && ci < 6; ++ci) {
        m += ci ? ", (" : "(";
        for (size_t i = 0; i < cands[ci].params->size(); ++i)
          m += (i ? ", " : "") + typeToString((*cands[ci].params)[i]) + (cands[ci].variadic && i + 1 == cands[ci].params->size() ? "..." : "");
        m += ")";
      }
    }
    err(kType, at, m);
    return -1;
  }
  if (tie && !preferFirst) {
    err(kType, at, "ambiguous call to " + what);
    return -1;
  }
  // apply conversions
  const Candidate& c = cands[best];
  const std::vector<Type>& ps = *c.params;
  size_t fixed = c.variadic ? ps.size() - 1 : ps.size();
  for (size_t i = 0; i < args.size(); ++i) {
    const Type& p = i < fixed ? ps[i] : ps.back();
    if (!p.is(TypeKind::Any) && !p.is(TypeKind::Number)) convert(*args[i], p);
  }
  return c.index;
}

void Checker::checkArgs(std::vector<Expr*>& args, const std::vector<Type>& params, bool variadic,
                       const std::string& what, const SrcRange& at) {
  std::vector<Candidate> c{{0, &params, variadic}};
  pickOverload(c, args, at, what, true);
}

// Resolve a call among native overloads; returns the native index or -1 (reported).
int Checker::resolveNative(const std::vector<int>& overloads, std::vector<Expr*>& args,
                           const SrcRange& at, const std::string& what) {
  if (overloads.empty()) {
    err(kName, at, what + " is not available");
    return -1;
  }
  std::vector<Candidate> cands;
  for (int i : overloads) {
    const Signature& sig = lib_.function(i).sig;
    cands.push_back({i, &sig.params, sig.variadic});
  }
  return pickOverload(cands, args, at, what, true);
}

Type Checker::nativeReturn(int n, const Type* receiver, const std::vector<Expr*>& args) {
  const NativeSig& native = lib_.function(n);
  const Type& r = native.sig.ret;
  if (r.is(TypeKind::Elem)) {
    if (receiver && receiver->is(TypeKind::Array) && receiver->elem != ElemType::Unknown)
      return scalarOfElem(receiver->elem);
    return T(TypeKind::Any);
  }
  if (r.is(TypeKind::Self)) return receiver ? *receiver : T(TypeKind::Any);
  // math::sin(array<double,1>) keeps the argument's rank
  if (r.is(TypeKind::Array) && r.rank < 0 && !args.empty() && args[0]->type.is(TypeKind::Array) &&
      native.receiver.empty()) {
    Type t = r;
    t.rank = args[0]->type.rank;
    if (t.elem == ElemType::Unknown) t.elem = args[0]->type.elem;
    return t;
  }
  return r;
}

std::vector<Expr*> Checker::checkedArgs(Expr& e) {
  std::vector<Expr*> args;
  for (ExprPtr& a : e.args) {
    checkExpr(*a, nullptr);
    args.push_back(a.get());
  }
  return args;
}

bool Checker::anyInvalid(const std::vector<Expr*>& args) {
  for (Expr* a : args)
    if (isInvalid(a->type)) return true;
  return false;
}

Type Checker::callUser(Expr& e, const std::vector<int>& overloads, std::vector<Expr*>& args, const std::string& what) {
  std::vector<Candidate> cands;
  for (int i : overloads) cands.push_back({i, &out_.functions[i].params, false});
  int f = pickOverload(cands, args, e.range, what, false);
  if (f < 0) return T(TypeKind::Invalid);
  retargetLastRef(nameRangeOf(e), functionSymbol(f));
  e.res = Res::UserFunction;
  e.slot = f;
  return out_.functions[f].ret;
}

Type Checker::callType(Expr& e) {
  std::vector<Expr*> args = checkedArgs(e);
  // user functions: current module, then the file, then global natives
  std::vector<std::string> spaces;
  if (ctx_ && !ctx_->module.empty()) spaces.push_back(ctx_->module);
  spaces.push_back(fileNs(curFile_));
  for (const std::string& ns : spaces) {
    auto it = userFns_.find(ns + "::" + e.name);
    if (it != userFns_.end()) {
      refSymbol(functionSymbol(it->second.front()), nameRangeOf(e));
      if (anyInvalid(args)) return T(TypeKind::Invalid);
      return callUser(e, it->second, args, "function '" + e.name + "'");
    }
  }
  int sp = findSpecial(e.name);
  if (sp >= 0) return constructorCall(e, sp, args);
  if (lib_.findType(e.name)) {  // ifile("data.txt"), plot("title"): library constructors
    addRef(SymbolRef::Target::NativeType, 0, nameRangeOf(e), e.name);
    if (anyInvalid(args)) return T(TypeKind::Invalid);
    Type t = Type::named(TypeKind::Native, e.name);
    int n = resolveNative(lib_.methodOverloads(receiverName(t), "init"), args, e.range,
                          "constructor of type '" + e.name + "'");
    if (n < 0) return T(TypeKind::Invalid);
    e.res = Res::NativeCtor;
    e.slot = n;
    return t;
  }
  const std::vector<int> nf = lib_.functionOverloads("", e.name);
  if (!nf.empty()) {
    addRef(SymbolRef::Target::NativeFunction, nf.front(), nameRangeOf(e));
    if (anyInvalid(args)) return T(TypeKind::Invalid);
    int n = resolveNative(nf, args, e.range, "function '" + e.name + "'");
    if (n < 0) return T(TypeKind::Invalid);
    retargetLastRef(nameRangeOf(e), n);
    e.res = Res::Native;
    e.slot = n;
    return nativeReturn(n, nullptr, args);
  }
  if (e.name == "enumerate" || e.name == "zip" || e.name == "grid")
    err(kSyntax, e.range, "'" + e.name + "(...)' is only valid in a for loop header");
  else if (lookupVar(e.name))
    err(kType, e.range, "'" + e.name + "' is a variable, not a function");
  else
    err(kName, e.range, "undefined function '" + e.name + "'");
  return T(TypeKind::Invalid);
}

Type Checker::constructorCall(Expr& e, int sp, std::vector<Expr*>& args) {
  if (in_.symbols && specialSymbol_.count(sp)) refSymbol(specialSymbol_[sp], nameRangeOf(e));
  const FunctionInfo& ctor = out_.functions[out_.specials[sp].constructor];
  if (anyInvalid(args)) return Type::named(TypeKind::Special, out_.specials[sp].name);
  std::vector<Candidate> c{{out_.specials[sp].constructor, &ctor.params, false}};
  if (pickOverload(c, args, e.range, "constructor of '" + out_.specials[sp].name + "'", true) >= 0) {
    e.res = Res::Constructor;
    e.slot = out_.specials[sp].constructor;
  }
  return Type::named(TypeKind::Special, out_.specials[sp].name);
}

Type Checker::moduleCallType(Expr& e) {
  std::vector<Expr*> args = checkedArgs(e);
  std::string ns = resolveNamespace(e.module);
  std::string display = e.module + "::" + e.name;
  auto uf = userFns_.find(ns + "::" + e.name);
  if (uf != userFns_.end()) {
    refSymbol(functionSymbol(uf->second.front()), nameRangeOf(e));
    if (anyInvalid(args)) return T(TypeKind::Invalid);
    return callUser(e, uf->second, args, "function '" + display + "'");
  }
  int sp = findSpecial(ns + "::" + e.name);
  if (sp >= 0) return constructorCall(e, sp, args);
  const std::vector<int> nf = lib_.functionOverloads(ns, e.name);
  if (nf.empty()) {
    if (badModules_.count(ns))
      err(kName, e.range, "function '" + display + "' is not available (module '" + ns + "' is not available)");
    else if (!lib_.hasModule(ns) && !userModuleExists(ns))
      err(kName, e.range, "unknown module '" + e.module + "' in '" + display + "' (missing import?)");
    else
      err(kName, e.range, "function '" + display + "' is not available in module '" + ns + "'");
    return T(TypeKind::Invalid);
  }
  addRef(SymbolRef::Target::NativeFunction, nf.front(), nameRangeOf(e));
  if (anyInvalid(args)) return T(TypeKind::Invalid);
  int n = resolveNative(nf, args, e.range, "function '" + display + "'");
  if (n < 0) return T(TypeKind::Invalid);
  retargetLastRef(nameRangeOf(e), n);
  e.res = Res::Native;
  e.slot = n;
  return nativeReturn(n, nullptr, args);
}

bool Checker::userModuleExists(const std::string& ns) {
  for (auto& [k, v] : userFns_)
    if (k.rfind(ns + "::", 0) == 0) return true;
  for (auto& [k, v] : globalIndex_)
    if (k.rfind(ns + "::", 0) == 0) return true;
  return false;
}

Type Checker::methodCallType(Expr& e) {
  // `t.assertTrue(x)` with `t` an import alias or module, not a variable: module members
  // are reached with `::`, which is what the writer meant
  if (e.object->kind == ExprKind::Name && !lookupVar(e.object->name) && isModuleName(e.object->name)) {
    err(kName, e.object->range, "undefined name '" + e.object->name + "'; '" + e.object->name +
                                    "' is a module: did you mean " + e.object->name + "::" + e.name + "(...)?");
    checkedArgs(e);
    return T(TypeKind::Invalid);
  }
  checkExpr(*e.object, nullptr);
  std::vector<Expr*> args = checkedArgs(e);
  const Type& rt = e.object->type;
  if (isInvalid(rt) || anyInvalid(args)) return T(TypeKind::Invalid);
  if (rt.is(TypeKind::Any)) {
    e.res = Res::DynMethod;
    return T(TypeKind::Any);
  }
  if (rt.is(TypeKind::Special)) {
    auto it = methodTable_.find(rt.name + "." + e.name);
    if (it == methodTable_.end() || (e.name == "init")) {
      err(kName, e.range, "special '" + rt.name + "' has no method '" + e.name + "'");
      return T(TypeKind::Invalid);
    }
    std::vector<Candidate> cands;
    std::vector<std::vector<Type>> params;
    params.reserve(it->second.size());
    for (int f : it->second) {
      const std::vector<Type>& p = out_.functions[f].params;
      params.emplace_back(p.begin() + 1, p.end());
    }
    for (size_t i = 0; i < it->second.size(); ++i) cands.push_back({it->second[i], &params[i], false});
    refSymbol(functionSymbol(it->second.front()), nameRangeOf(e));
    int f = pickOverload(cands, args, e.range, "method '" + rt.name + "." + e.name + "'", false);
    if (f < 0) return T(TypeKind::Invalid);
    retargetLastRef(nameRangeOf(e), functionSymbol(f));
    e.res = Res::UserFunction;
    e.slot = f;
    return out_.functions[f].ret;
  }
  std::string recv = receiverName(rt);
  if (recv.empty()) {
    err(kType, e.range, "values of type " + typeToString(rt) + " have no methods");
    return T(TypeKind::Invalid);
  }
  const std::vector<int> overloads = lib_.methodOverloads(recv, e.name);
  if (overloads.empty()) {
    err(kName, e.range, "method '" + recv + "." + e.name + "' is not available");
    return T(TypeKind::Invalid);
  }
  addRef(SymbolRef::Target::NativeFunction, overloads.front(), nameRangeOf(e));
  int n = resolveNative(overloads, args, e.range, "method '" + recv + "." + e.name + "'");
  if (n < 0) return T(TypeKind::Invalid);
  retargetLastRef(nameRangeOf(e), n);
  e.res = Res::Native;
  e.slot = n;
  return nativeReturn(n, &rt, args);
}

}  // namespace check

CheckedProgram checkProgram(CheckInput& in, DiagnosticSink& diags) {
  return check::Checker(in, diags).run();
}

}  // namespace tg
