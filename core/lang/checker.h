// Static checking: resolves every name to a slot, function, native or field, computes the
// type of every expression, inserts implicit conversions and reports type and name errors.
// Its output (annotations on the AST plus the tables below) is all the compiler needs.
#pragma once
#include <memory>
#include <string>
#include <vector>

#include "lang/ast.h"
#include "lang/symbols.h"
#include "types/types.h"

namespace tg {

// What the library offers, as the front end sees it (api/ answers from the runtime
// registry, so the front end never depends on the VM).
struct NativeSig {
  std::string module;    // "" for globals and methods
  std::string receiver;  // "" for functions
  std::string name;
  Signature sig;
  std::string key;       // registry key, written to bytecode
  std::string doc;
};
struct NativeConstSig {
  std::string module;
  std::string name;
  Type type;
  int index;  // registry constant index
  std::string doc;
  // the value, copied into the program's constant pool
  int64_t ival = 0;
  double dval = 0;
  std::string sval;
};
// A library type (registry type declaration); its methods are NativeSigs with this receiver.
struct NativeTypeSig {
  std::string family;       // "surfaceMesh", "fdmGrid"
  std::vector<int> params;  // accepted type parameters; empty: the type takes none
  bool iterable = false;
  Type iterItem;            // `for x : obj`: the type of x
  std::string doc;
};

// The library's questions and answers. api/'s implementation answers each from the registry
// when it is first asked (a script that uses no library function asks nothing, and building
// every entry up front was most of a short script's start-up). The references it returns
// stay valid for the interface's life; it may be asked from several threads at once.
class LibraryInterface {
 public:
  virtual ~LibraryInterface() = default;
  // A module `import` accepts: one declared as such, or one with functions or constants.
  virtual bool hasModule(const std::string& name) const = 0;
  virtual const NativeTypeSig* findType(const std::string& family) const = 0;
  // The overloads of the function `module::name` ("" module: a global function) and of the
  // method `receiver.name` ("init": the receiver type's constructors), as function indices
  // in registration order; empty if there are none.
  virtual std::vector<int> functionOverloads(const std::string& module, const std::string& name) const = 0;
  virtual std::vector<int> methodOverloads(const std::string& receiver, const std::string& name) const = 0;
  virtual int constantIndex(const std::string& module, const std::string& name) const = 0;  // -1 if none
  // By index from the lists above (a function whose signature does not parse is in none).
  virtual const NativeSig& function(int index) const = 0;
  virtual const NativeConstSig& constant(int index) const = 0;

  // Listings for editor completion (checking never enumerates). Indices as above, sorted
  // by name, overloads in registration order.
  virtual std::vector<std::string> moduleNames() const = 0;  // sorted
  virtual std::string moduleDoc(const std::string& module) const = 0;
  virtual std::vector<int> moduleFunctions(const std::string& module) const = 0;  // "": global functions
  virtual std::vector<int> moduleConstants(const std::string& module) const = 0;
  virtual std::vector<int> receiverMethods(const std::string& receiver) const = 0;  // constructors ("init") too
  virtual std::vector<std::string> typeFamilies() const = 0;  // registration order
};

struct FunctionInfo {
  enum class Kind { User, Script, Test, Constructor, ParforBody } kind = Kind::User;
  std::string name;                 // qualified display name
  FuncDecl* decl = nullptr;         // User (methods included)
  std::vector<Stmt*> body;          // Script, Test, ParforBody: statements to compile
  TestDecl* test = nullptr;
  int special = -1;                 // Constructor: which special; methods: owner
  std::vector<Type> params;         // including self for methods
  Type ret;
  bool cached = false;
  int numLocals = 0;
  std::vector<std::string> localNames;
  int file = 0;
  int line = 0;
  // Constructor: slot of `self` (after the init parameters) and the init to call.
  int selfSlot = -1;
  int initFunction = -1;
  // ParforBody: slots 0..2 are index, limit, step; then the captured outer locals (the
  // statement's captureSlots, hidden views/extents last).
  int captureCount = 0;
  Stmt* parfor = nullptr;
};

struct FieldInfo {
  std::string name;
  Type type;
  Expr* init = nullptr;
};

struct SpecialInfo {
  std::string name;
  SrcRange range;            // the declaration (the synthesized constructor maps here)
  std::vector<FieldInfo> fields;
  int constructor = -1;      // function index of the synthesized constructor
  int init = -1;
};

struct GlobalInfo {
  std::string name;
  Type type;
  int file = 0;
};

struct CheckedProgram {
  std::vector<FunctionInfo> functions;
  std::vector<SpecialInfo> specials;
  std::vector<GlobalInfo> globals;
  std::vector<std::pair<std::string, std::string>> imports;  // native module, alias
  int script = -1;
  int main = -1;
  bool mainTakesArgs = false;
  std::vector<int> tests;  // function indices, in source order
};

// files[0] is the main file; imported files follow (the caller parses them, see api/).
// `fileOrder` lists file indices in the order their top-level code runs.
struct CheckInput {
  std::vector<FileAst*> files;
  std::vector<int> fileOrder;
  // For each file: alias -> file index of file imports (resolved by the caller).
  std::vector<std::vector<std::pair<std::string, int>>> fileImports;
  const LibraryInterface* library = nullptr;
  // REPL: globals declared by earlier inputs stay visible and keep their slots.
  const std::vector<GlobalInfo>* previousGlobals = nullptr;
  // REPL: every file shares the main file's namespace.
  bool sharedNamespace = false;
  // Editor services: filled with every declaration and resolved name (nullptr: not kept).
  SymbolIndex* symbols = nullptr;
};

CheckedProgram checkProgram(CheckInput& in, DiagnosticSink& diags);

// The registry receiver whose methods a value of type t has ("int", "array", "surfaceMesh");
// "" if it has none there (specials, none, any).
std::string receiverName(const Type& t);

}  // namespace tg
