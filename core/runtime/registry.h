// The runtime registry: every native function, method, constant and type constructor,
// with its tgLang signature and doc string. The compiler (through api/), the REPL's
// :modules/:types and the editor's completion all read this one table.
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "object/native_object.h"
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

// A library type (native-object protocol, object/native_object.h). Its methods are
// NativeFunctions whose receiver is the family name; Registry::type() declares both at once.
struct NativeTypeDecl {
  std::string family;       // "surfaceMesh", "fdmGrid"
  std::vector<int> params;  // accepted type parameters (fdmGrid: {2, 3}); empty: none taken
  std::string iterItem;     // static type of x in `for x : obj` ("array<double,{3}>"); "" = not iterable
  std::string doc;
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
  Registry() = default;
  // Copies (and moves) see the whole contents: a registry filled on first use (lazy())
  // is filled before it is copied.
  Registry(const Registry& o);
  Registry(Registry&& o) noexcept;
  Registry& operator=(const Registry& o);
  Registry& operator=(Registry&& o) noexcept;
  ~Registry() = default;

  // A registry that `fill` fills the first time anything reads or changes it (once, even
  // when threads race for it), allocated for the life of the process: the standard one, so
  // that a script using no library function never builds its thousand-odd strings.
  using Fill = void (*)(Registry&);
  static const Registry& lazy(Fill fill);

  void add(NativeFunction f) { changing(); functions_.push_back(std::move(f)); }
  void addConstant(NativeConstant c) { changing(); constants_.push_back(std::move(c)); }
  // A module with no functions yet still imports (e.g. `import parallel;`).
  void addModule(std::string name, std::string doc);
  void addType(NativeTypeDecl t) { changing(); types_.push_back(std::move(t)); }
  // Hides a module from programs (its functions and constants go; methods stay): an
  // embedder's sandbox, e.g. a teaching lab without "utils/os".
  void removeModule(std::string_view name);
  // Room for n functions in all (registration then moves no entry).
  void reserveFunctions(size_t n) { changing(); functions_.reserve(n); }

  // Declares a library type and, through the returned builder, its constructors and
  // methods: one registration per type (see docs/architecture.md, "How to add a type").
  class TypeBuilder;
  TypeBuilder type(NativeTypeDecl t);

  const std::vector<NativeFunction>& functions() const { ready(); return functions_; }
  const std::vector<NativeConstant>& constants() const { ready(); return constants_; }
  struct ModuleInfo {
    std::string name;
    std::string doc;
  };
  const std::vector<ModuleInfo>& modules() const { ready(); return modules_; }
  const std::vector<NativeTypeDecl>& types() const { ready(); return types_; }
  const NativeTypeDecl* findType(std::string_view family) const;
  bool hasModule(std::string_view name) const;

  // Stable key used in .tgb files to name a native: "module::name(sig)" or "recv.name(sig)".
  static std::string keyOf(const NativeFunction& f);
  int indexOfKey(std::string_view key) const;  // -1 if absent

  // Differs between any two registries alive at once, and changes whenever the contents
  // change: a cache of something derived from a registry (api/'s library interface) keys
  // on it, so it never answers for a registry that was changed, or destroyed and another
  // made at the same address.
  // (Filling a lazy registry is no change: its stamp stays, and asking for it fills nothing.)
  uint64_t stamp() const { return stamp_; }

 private:
  explicit Registry(Fill fill);
  // Before every read: runs a pending fill (filled registries pay one load and a branch).
  void ready() const {
    if (state_.load(std::memory_order_acquire) != kReady) fill();
  }
  void fill() const;
  void changing();  // before every change: fills first, so the order stays the fill's, then re-stamps

  enum : int { kReady = 0, kPending = 1, kFilling = 2 };
  std::vector<NativeFunction> functions_;
  std::vector<NativeConstant> constants_;
  std::vector<ModuleInfo> modules_;
  std::vector<NativeTypeDecl> types_;
  uint64_t stamp_ = nextStamp();
  Fill fill_ = nullptr;
  mutable std::atomic<int> state_{kReady};
  static uint64_t nextStamp();
};

namespace detail {
// A method of a native type: after it returns, the receiver's heap charge is brought up to
// date (the method may have grown or shrunk it), so the heap limit sees every edit.
template <NativeFn F>
Value rechargingMethod(NativeContext& ctx, Value* args, int nargs) {
  Value r = F(ctx, args, nargs);
  if (nargs > 0 && args[0].isKind(ObjKind::Native)) args[0].as<NativeObject>()->recharge();
  return r;
}
}  // namespace detail

class Registry::TypeBuilder {
 public:
  TypeBuilder(Registry& r, std::string family) : r_(r), family_(std::move(family)) {}
  // `T x(args);` / `T x;`: signature without receiver, returning the type.
  TypeBuilder& constructor(std::string signature, std::string doc, NativeFn fn) {
    r_.add(NativeFunction{"", family_, "init", std::move(signature), std::move(doc), fn});
    return *this;
  }
  template <NativeFn F>
  TypeBuilder& method(std::string name, std::string signature, std::string doc) {
    r_.add(NativeFunction{"", family_, std::move(name), std::move(signature), std::move(doc),
                          &detail::rechargingMethod<F>});
    return *this;
  }
  // A method that never changes what the receiver owns (a count, one element's value):
  // called without the recharge, which costs more than such a method itself.
  template <NativeFn F>
  TypeBuilder& query(std::string name, std::string signature, std::string doc) {
    r_.add(NativeFunction{"", family_, std::move(name), std::move(signature), std::move(doc), F});
    return *this;
  }

 private:
  Registry& r_;
  std::string family_;
};

inline Registry::TypeBuilder Registry::type(NativeTypeDecl t) {
  std::string family = t.family;
  addType(std::move(t));
  return TypeBuilder(*this, std::move(family));
}

}  // namespace tg
