// The abstract syntax tree. The parser fills the syntax fields; the checker fills the
// annotation fields (types, resolved slots and callees) that the compiler reads, so the
// compiler never resolves a name itself.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "lang/source.h"
#include "lang/token.h"
#include "types/types.h"

namespace tg {

// A type as written: `int`, `array<double,{N,3}>`, `fdmGrid<2>`, `geom::Point`.
struct TypeExpr {
  std::string name;  // "int", "array", "fdmGrid", "geom::Point"; empty = absent
  std::string dtype;                   // arrays: "double" | "int" | "bool" | ""
  int rank = -1;                       // arrays: <double,2>
  std::string rankName;                // arrays: <int,DIM>
  std::vector<std::string> shapeDims;  // arrays: {2, N}: literal digits or identifiers
  std::string filler;                  // arrays: optional third argument
  int typeParam = -1;                  // library types: fdmGrid<2>; -1 if none written
  SrcRange range;
  bool present() const { return !name.empty(); }
};

struct Expr;
struct Stmt;
using ExprPtr = std::unique_ptr<Expr>;
using StmtPtr = std::unique_ptr<Stmt>;
using Block = std::vector<StmtPtr>;

enum class ExprKind : uint8_t {
  IntLit, DoubleLit, BoolLit, StringLit, NoneLit,
  Name,        // x (also `empty`)
  ModuleName,  // m::x
  Unary,       // op args[0]
  Binary,      // args[0] op args[1]
  Call,        // name(args)
  ModuleCall,  // module::name(args)
  MethodCall,  // object.name(args)
  Field,       // object.name
  Index,       // object[args]
  Vector,      // [args] (with shape)
  Matrix,      // [a, b @ c, d]: args row-major, rowLengths
  TableLit,    // {args[0]: args[1], ...}
};

// How the checker resolved a name or call.
enum class Res : uint8_t {
  Unresolved,
  Local,        // slot
  Global,       // slot
  Constant,     // native constant: index into the checker's constant list
  EmptyCollection,
  UserFunction,  // index into the checker's function list
  Native,        // index into the native signature list
  Constructor,   // special: index into the checker's special list (calls its $new)
  NativeCtor,    // native type constructor: native index
  DynMethod,     // method by name on an `any` receiver
  DynField,      // field by name on an `any` receiver
  SpecialField,  // slot = field index
  CallByName,    // call a user function of runtime-chosen overload (unused by parser)
};

// Implicit conversion applied to an expression's value where it is used.
enum class Conv : uint8_t { None, IntToDouble, Check /* runtime-checked, to convType */ };

struct Expr {
  ExprKind kind;
  SrcRange range;
  int depth = 1;  // height of this subtree (the parser bounds it so later passes can recurse)
  // syntax
  int64_t ival = 0;
  double dval = 0;
  bool bval = false;
  std::string name;    // identifier, method, field, string literal value
  std::string module;  // alias in m::x / m::f()
  SrcPos namePos;      // where `name` is written when it is not at range.begin (m::f, o.m); line 0 otherwise
  Tok op = Tok::End;
  ExprPtr object;      // receiver / indexed object
  std::vector<ExprPtr> args;
  std::vector<int> rowLengths;       // Matrix
  std::vector<int64_t> withShape;    // Vector `with (a|b|c)`
  // annotations
  Type type;
  Res res = Res::Unresolved;
  int slot = -1;      // local/global slot, field index, callee index
  Conv conv = Conv::None;
  Type convType;      // for Conv::Check
  bool literalAsCollection = false;  // Vector literal built as a collection

  Expr(ExprKind k, SrcRange r) : kind(k), range(r) {}
};

enum class StmtKind : uint8_t {
  VarDecl,       // declType name (= init | (args))
  Assign,        // target = value (target: Name, Index, Field, ModuleName)
  ExprStmt,
  Print,         // args
  Return,        // value (may be null)
  If,            // conds[i] / blocks[i], elseBlock
  ForRange,      // vars[0] from a to/through b by c when w
  ForIter,       // vars[0] : iterable
  ForEnumerate,  // (vars[0], vars[1]) : enumerate(iterable)
  ForZip,        // (vars...) : zip(exprs...)
  ForGrid,       // (vars...) : grid(exprs...)
  While,
  Break,
  Continue,
  Throw,         // name(category) (value) | rethrow value
  Try,           // body, catches
  Block,
};

struct CatchClause {
  std::string category;  // "" = all
  std::string bindName;  // "" = none
  SrcRange bindRange;    // where bindName is written
  int bindSlot = -1;
  Block body;
  SrcRange range;
};

struct Stmt {
  StmtKind kind;
  SrcRange range;
  // declarations
  TypeExpr declType;
  std::string name;
  SrcRange nameRange;  // the declared name as written
  ExprPtr init;
  std::vector<ExprPtr> ctorArgs;
  bool hasCtorArgs = false;
  // assignment / expression / return / throw / while condition
  ExprPtr target;
  ExprPtr value;
  std::vector<ExprPtr> args;  // print args; zip/grid operands
  // if
  std::vector<ExprPtr> conds;
  std::vector<Block> blocks;
  Block elseBlock;
  bool hasElse = false;
  // loops
  bool parallel = false;
  std::vector<std::string> vars;
  std::vector<SrcRange> varRanges;
  ExprPtr from, to, by, when;
  bool inclusive = false;
  Block body;
  // try
  std::vector<CatchClause> catches;
  bool rethrow = false;  // `throw e;`
  // annotations
  int slot = -1;               // declared local/global slot; loop var slot
  bool isGlobal = false;       // VarDecl at top level / module var
  std::vector<int> varSlots;   // loop vars
  Type varType;                // declared (resolved) type; loop var type
  int tempBase = -1;           // first hidden slot the checker reserved for the loop
  int calleeIndex = -1;        // VarDecl with constructor: special or native ctor index
  Res calleeRes = Res::Unresolved;
  int parforFunction = -1;     // parfor: index of the lifted body function
  std::vector<int> captureSlots;  // parfor: outer locals passed to the body
  int parforHidden = 0;          // parfor: trailing captureSlots that are views/extents
  int parforTmp = -1;            // parfor grid: scratch slot in the body
  std::vector<ExprPtr> shapeExtents;  // VarDecl `array<T,{N,..}> x = e`: extents checked at run time

  Stmt(StmtKind k, SrcRange r) : kind(k), range(r) {}
};

struct Param {
  TypeExpr type;
  std::string name;
  SrcRange range;
};

struct FuncDecl {
  std::string name;       // unqualified
  std::string qualifier;  // module name or special name ("" at top level)
  bool isMethod = false;  // inside a special: has `self`
  bool isInit = false;
  bool cached = false;
  std::vector<Param> params;
  TypeExpr ret;
  Block body;
  SrcRange range;
  SrcRange nameRange;
  // annotations
  int index = -1;      // function index (shared with the compiler's function table)
  int numLocals = 0;   // slots the checker allocated (params first)
};

struct FieldDecl {
  TypeExpr type;
  std::string name;
  SrcRange nameRange;
  ExprPtr init;
  SrcRange range;
};

struct SpecialDecl {
  std::string name;  // qualified
  SrcRange nameRange;
  std::vector<FieldDecl> fields;
  std::vector<std::unique_ptr<FuncDecl>> methods;  // includes init
  bool isExtension = false;
  SrcRange range;
};

struct ImportDecl {
  std::string path;   // "math", "lib/util.tg", "parallel"
  std::string alias;  // explicit or derived
  bool isString = false;
  bool explicitAlias = false;
  SrcRange range;
};

struct TestDecl {
  std::string name;
  Block body;
  SrcRange range;
  int index = -1;  // function index
  int numLocals = 0;
};

struct ModuleDecl;

// One parsed source file.
struct FileAst {
  int32_t file = 0;
  std::vector<ImportDecl> imports;
  std::vector<std::unique_ptr<FuncDecl>> functions;  // top level and module functions
  std::vector<std::unique_ptr<SpecialDecl>> specials;
  std::vector<std::unique_ptr<TestDecl>> tests;
  // Top-level statements in order, module variable declarations included (their
  // Stmt::name is qualified "mod::x").
  Block statements;
  std::vector<std::string> modules;  // names declared with `module`/`extendModule`
  int scriptLocals = 0;              // checker: slots for the file's top-level code
};

}  // namespace tg
