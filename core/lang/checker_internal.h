// Private to the checker: the Checker class and what its pieces share. checker.cpp holds
// names, declarations, statements, expressions and calls; check_parfor.cpp lowers parfor
// loops; check_literals.cpp types [..] and {..} literals.
#pragma once
#include <map>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "lang/checker.h"

namespace tg::check {

// diagnostic categories
inline constexpr const char* kSyntax = "Syntax error";
inline constexpr const char* kType = "Type error";
inline constexpr const char* kName = "Name error";
inline constexpr const char* kImport = "Import error";

inline Type T(TypeKind k) { return Type::of(k); }
inline bool isInvalid(const Type& t) { return t.kind == TypeKind::Invalid; }

inline Type scalarOfElem(ElemType e) {
  switch (e) {
    case ElemType::Int: return T(TypeKind::Int);
    case ElemType::Double: return T(TypeKind::Double);
    case ElemType::Bool: return T(TypeKind::Bool);
    default: return T(TypeKind::Any);
  }
}

// The element type of mixing a and b (array arithmetic, rows of a literal).
inline ElemType promote(ElemType a, ElemType b) {
  if (a == ElemType::Unknown || b == ElemType::Unknown) return ElemType::Unknown;
  if (a == ElemType::Double || b == ElemType::Double) return ElemType::Double;
  if (a == ElemType::Int || b == ElemType::Int) return ElemType::Int;
  return ElemType::Bool;
}

// Every name an AST fragment mentions (shadowed or not): parfor captures, script locals.
void collectNames(const Block& b, std::set<std::string>& out);
void collectNamesExpr(const Expr& e, std::set<std::string>& out);

struct Local {
  int slot;
  Type type;
  bool topLevel = false;  // a main-file top-level variable kept as a script local
  int symbol = -1;        // CheckInput::symbols entry, if kept
};

struct FuncCtx {
  int function = -1;
  std::vector<std::unordered_map<std::string, Local>> scopes;
  int nextSlot = 0;
  Type ret;
  bool isScript = false;
  bool isInit = false;
  int loopDepth = 0;
  bool isParfor = false;
  FuncCtx* parent = nullptr;  // parfor bodies see the enclosing function through captures
  std::set<int> capturedInner;  // inner slots that are captures (not assignable)
  std::string module;  // namespace for unqualified calls inside module functions
};

// What the code around a [..] literal expects of it. Nothing expected: the elements decide.
struct LiteralContext {
  bool wantArray = false;
  bool wantCollection = false;  // a collection or `any`: elements are kept as they are
  ElemType arrayElem = ElemType::Unknown;  // wantArray: the dtype asked for, if any

  static LiteralContext expecting(const Type* expected) {
    LiteralContext c;
    if (!expected) return c;
    c.wantCollection = expected->is(TypeKind::Collection) || expected->is(TypeKind::Any);
    c.wantArray = expected->is(TypeKind::Array);
    if (c.wantArray) c.arrayElem = expected->elem;
    return c;
  }
};

class Checker {
 public:
  Checker(CheckInput& in, DiagnosticSink& d) : in_(in), diags_(d), lib_(*in.library) {}
  CheckedProgram run();

 private:
  struct Candidate {
    int index;
    const std::vector<Type>* params;
    bool variadic;
  };

  void err(const char* cat, SrcPos at, const std::string& msg) { diags_.report(cat, at, msg); }
  void err(const char* cat, const SrcRange& r, const std::string& msg) {
    diags_.report(cat, r.begin, msg, r.end);
  }

  // namespaces and imports
  std::string fileNs(int file) const;
  std::string globalKey(int file, const std::string& name) const;
  bool isModuleName(const std::string& name) const;
  std::string resolveNamespace(const std::string& alias) const;
  void collectImports(int f);

  // types from syntax
  Type resolveType(const TypeExpr& te, bool reportUnknown = true);
  Type libraryType(const NativeTypeSig& lt, const TypeExpr& te, bool report);
  int findSpecial(const std::string& name) const;

  // declarations
  void collectSpecials(int f);
  int addFunction(FunctionInfo fi);
  void collectFunctions(int f);
  void declareFunction(FuncDecl& fd, const std::string& ns, int special);
  void makeConstructor(int s);
  void findScriptLocals();
  void collectGlobals(int f);

  // function contexts and scopes
  void pushScope() { ctx_->scopes.emplace_back(); }
  void popScope() { ctx_->scopes.pop_back(); }
  int newSlot(const std::string& debugName);
  int newTemps(int n);
  // r: what a redeclaration error points at; nameAt: the name itself (default r)
  int declareLocal(const std::string& name, const Type& t, const SrcRange& r,
                   SymbolKind kind = SymbolKind::Local, const SrcRange* nameAt = nullptr);
  Local* lookupLocalIn(FuncCtx* c, const std::string& name);
  Local* lookupLocal(const std::string& name);
  int lookupGlobal(const std::string& name);
  bool lookupVar(const std::string& name) { return lookupLocal(name) || lookupGlobal(name) >= 0; }

  // the script, functions, tests
  void checkScript();
  void checkFunctionBody(int idx);
  void checkConstructor(int idx);
  void checkTest(int f, TestDecl& t);
  void findMain();

  // assignability
  bool assignable(const Type& dst, const Type& src, Conv& conv, Type& convType);
  bool convert(Expr& e, const Type& dst);
  void coerce(Expr& e, const Type& dst, const std::string& what);
  void requireKind(Expr& e, TypeKind k, const char* what);
  void requireBool(Expr& e, const char* what) { requireKind(e, TypeKind::Bool, what); }
  void requireInt(Expr& e, const char* what) { requireKind(e, TypeKind::Int, what); }

  // statements
  void checkBlock(Block& b);
  void checkStmt(Stmt& s);
  void checkVarDecl(Stmt& s);
  void checkConstruction(Stmt& s, const Type& t);
  void checkAssign(Stmt& s);
  Type checkNameTarget(Expr& tgt);
  void checkReturn(Stmt& s);
  void checkThrow(Stmt& s);
  void checkTry(Stmt& s);
  Type iterElemType(Expr& e);
  std::vector<Type> checkLoopOperands(Stmt& s);
  void declareItemVars(Stmt& s, const std::vector<Type>& items);
  void checkFor(Stmt& s);
  void bindLoopVar(Stmt& s, int i, const Type& t);

  // parfor (check_parfor.cpp)
  void checkParFor(Stmt& s);
  int parforViews(Stmt& s);
  int addParforBody(Stmt& s);
  void declareParforParams(Stmt& s, FuncCtx& outer, int hidden);
  void reportParforAssign(const Expr& tgt, bool global);

  // expressions; `expected` is a hint for literals (collection vs array), conversions are
  // the caller's
  void checkExpr(Expr& e, const Type* expected) { e.type = exprType(e, expected); }
  Type exprType(Expr& e, const Type* expected);
  void checkTableKey(Expr& k);
  Type nameType(Expr& e);
  Type moduleNameType(Expr& e);
  Type unaryType(Expr& e);
  Type binaryType(Expr& e);
  Type fieldType(Expr& e);
  void checkArrayIndices(Expr& e);
  Type indexType(Expr& e);

  // literals (check_literals.cpp)
  Type literalType(Expr& e, const LiteralContext& want);
  Type tableLiteralType(Expr& e);

  // calls
  int argCost(const Type& param, const Type& arg);
  int pickOverload(const std::vector<Candidate>& cands, std::vector<Expr*>& args, const SrcRange& at,
                   const std::string& what, bool preferFirst);
  void checkArgs(std::vector<Expr*>& args, const std::vector<Type>& params, bool variadic,
                 const std::string& what, const SrcRange& at);
  int resolveNative(const std::vector<int>& overloads, std::vector<Expr*>& args, const SrcRange& at,
                    const std::string& what);
  Type nativeReturn(int n, const Type* receiver, const std::vector<Expr*>& args);
  std::vector<Expr*> checkedArgs(Expr& e);
  bool anyInvalid(const std::vector<Expr*>& args);
  Type callUser(Expr& e, const std::vector<int>& overloads, std::vector<Expr*>& args, const std::string& what);
  Type callType(Expr& e);
  Type constructorCall(Expr& e, int sp, std::vector<Expr*>& args);
  Type moduleCallType(Expr& e);
  bool userModuleExists(const std::string& ns);
  Type methodCallType(Expr& e);

  // the symbol index (no-ops unless CheckInput::symbols is set)
  int addSymbol(SymbolKind kind, const std::string& name, const Type& type, const SrcRange& at,
                int function = -1, const std::string& container = "");
  void addRef(SymbolRef::Target target, int index, const SrcRange& at, const std::string& name = "");
  void refSymbol(int symbol, const SrcRange& at) {
    if (symbol >= 0) addRef(SymbolRef::Target::Symbol, symbol, at);
  }
  int functionSymbol(int function) const {
    auto it = functionSymbol_.find(function);
    return it == functionSymbol_.end() ? -1 : it->second;
  }
  void bindLoopSymbol(Stmt& s, int i, const Type& t);
  void retargetLastRef(const SrcRange& at, int index);

  CheckInput& in_;
  DiagnosticSink& diags_;
  const LibraryInterface& lib_;
  CheckedProgram out_;
  FuncCtx* ctx_ = nullptr;  // the function being checked
  int curFile_ = 0;
  std::vector<std::unordered_map<std::string, std::string>> fileAliases_;
  std::set<std::string> badModules_;

  std::unordered_map<std::string, std::vector<int>> userFns_;        // "ns::name"
  std::unordered_map<std::string, std::vector<int>> methodTable_;    // "Special.name"
  std::unordered_map<std::string, int> specialIndex_;
  std::unordered_map<std::string, int> globalIndex_;
  std::set<int> declaredGlobals_;
  std::set<std::string> scriptLocals_;  // main-file top-level variables kept as script locals
  // symbol index entries of globals (by slot), functions, specials and fields (special, field)
  std::unordered_map<int, int> globalSymbol_;
  std::unordered_map<int, int> functionSymbol_;
  std::unordered_map<int, int> specialSymbol_;
  std::map<std::pair<int, int>, int> fieldSymbol_;
};

}  // namespace tg::check
