// The runtime registry: every native function, method, constant and type constructor,
// with its tgLang signature and doc string. The compiler (through api/), the REPL's
// :modules/:types and the editor's completion all read this one table.
#pragma once
#include <string>
#include <string_view>
#include <vector>

#include "runtime/native.h"

namespace tg {

struct NativeFunction {
  std::string module;     // "math", "data/array"; "" for globals and methods
  std::string receiver;   // "" for functions; else a type name: "array", "string", "int",
                          // "double", "bool", "collection", "table", "error", "plot", ...
  std::string name;       // method or function name; "init" = the receiver type's constructor
  std::string signature;  // "(double, array<double,1>) -> array<double,1>"; types as in
                          // tgLang, plus `any` (runtime-checked), `number` (int|double, passed
                          // as is) and a trailing `any...` for variadics. Receiver not listed.
  std::string doc;
  NativeFn fn = nullptr;
};

struct NativeConstant {
  std::string module;
  std::string name;
  std::string type;  // "double", "int", "string"
  Value value;
  std::string doc;
};

class Registry {
 public:
  // The process-wide registry with the whole standard library registered.
  static const Registry& standard();

  void add(NativeFunction f) { functions_.push_back(std::move(f)); }
  void addConstant(NativeConstant c) { constants_.push_back(std::move(c)); }
  // A module with no functions yet still imports (e.g. `import parallel;`).
  void addModule(std::string name, std::string doc);

  const std::vector<NativeFunction>& functions() const { return functions_; }
  const std::vector<NativeConstant>& constants() const { return constants_; }
  struct ModuleInfo {
    std::string name;
    std::string doc;
  };
  const std::vector<ModuleInfo>& modules() const { return modules_; }
  bool hasModule(std::string_view name) const;

  // Stable key used in .tgb files to name a native: "module::name(sig)" or "recv.name(sig)".
  static std::string keyOf(const NativeFunction& f);
  int indexOfKey(std::string_view key) const;  // -1 if absent

 private:
  std::vector<NativeFunction> functions_;
  std::vector<NativeConstant> constants_;
  std::vector<ModuleInfo> modules_;
};

// Defined in stdlib/stdlib.cpp: registers every module of the standard library.
void registerStandardLibrary(Registry& r);

}  // namespace tg
