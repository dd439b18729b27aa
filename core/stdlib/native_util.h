// Small helpers shared by the standard-library natives: typed argument access with clear
// tgTypeError messages, and compact registration tables.
#pragma once
#include <cstdint>
#include <initializer_list>
#include <string>

#include "object/errors.h"
#include "runtime/registry.h"
#include "object/objects.h"

namespace tg::native {

// One registry entry: name, signature ("(double, double) -> double"), fn, doc.
struct Def {
  const char* name;
  const char* signature;
  NativeFn fn;
  const char* doc;
};

inline void addFunctions(Registry& r, const std::string& module, std::initializer_list<Def> defs) {
  for (const Def& d : defs) r.add(NativeFunction{module, "", d.name, d.signature, d.doc, d.fn});
}

inline void addMethods(Registry& r, const std::string& receiver, std::initializer_list<Def> defs) {
  for (const Def& d : defs) r.add(NativeFunction{"", receiver, d.name, d.signature, d.doc, d.fn});
}

// Typed view of a native's arguments. `what` names the callee in messages ("math::sqrt").
class Args {
 public:
  // For methods (method = true) args[0] is the receiver and parameters count from 1.
  Args(Value* args, int nargs, const char* what, bool method = false)
      : a_(args), n_(nargs), what_(what), method_(method) {}

  int count() const { return n_; }
  Value& operator[](int k) const { need(k); return a_[k]; }

  int64_t integer(int k) const {
    need(k);
    if (!a_[k].isInt()) wrong(k, "int");
    return a_[k].asInt();
  }
  // int is promoted: natives are also reached through runtime-typed calls.
  double number(int k) const {
    need(k);
    if (!a_[k].isNumber()) wrong(k, "double");
    return a_[k].toDouble();
  }
  bool boolean(int k) const {
    need(k);
    if (!a_[k].isBool()) wrong(k, "bool");
    return a_[k].asBool();
  }
  const std::string& str(int k) const {
    need(k);
    if (!a_[k].isKind(ObjKind::String)) wrong(k, "string");
    return stringOf(a_[k]);
  }
  ArrayObject* array(int k) const { return obj<ArrayObject>(k, ObjKind::Array, "array"); }
  CollectionObject* collection(int k) const {
    return obj<CollectionObject>(k, ObjKind::Collection, "collection");
  }
  TableObject* table(int k) const { return obj<TableObject>(k, ObjKind::Table, "table"); }
  ErrorObject* error(int k) const { return obj<ErrorObject>(k, ObjKind::Error, "error"); }
  // A library object of type T (object/native_object.h); tgTypeError naming the expected
  // type otherwise.
  template <class T>
  T* native(int k) const {
    need(k);
    T* p = nativeCast<T>(a_[k]);
    if (!p) wrong(k, T::kType.name().c_str());
    return p;
  }

  [[noreturn]] void fail(const char* category, const std::string& message) const {
    throwError(category, std::string(what_) + ": " + message);
  }

 private:
  template <class T>
  T* obj(int k, ObjKind kind, const char* type) const {
    need(k);
    if (!a_[k].isKind(kind)) wrong(k, type);
    return a_[k].as<T>();
  }
  void need(int k) const {
    if (k >= n_) tooFew(k);
  }
  [[noreturn]] void tooFew(int k) const {
    throwError(errc::Runtime, std::string(what_) + ": expected at least " + std::to_string(k + 1) +
                                  " argument(s), got " + std::to_string(n_));
  }
  [[noreturn]] void wrong(int k, const char* type) const {
    const std::string which =
        method_ ? (k == 0 ? std::string("receiver") : "argument " + std::to_string(k))
                : "argument " + std::to_string(k + 1);
    throwError(errc::Type, std::string(what_) + ": " + which + " must be " + type + ", got " +
                               runtimeTypeName(a_[k]));
  }

  Value* a_;
  int n_;
  const char* what_;
  bool method_;
};

}  // namespace tg::native
