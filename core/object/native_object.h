// The native-object protocol: how a library type (surfaceMesh, pointCloud, an octree, a
// file) lives in the tgLang heap.
//
// - Identity is a static NativeType, compared by address: no name strings, no RTTI.
//   A type parameter is part of the identity (fdmGrid<2> and fdmGrid<3> are two
//   NativeTypes of the family "fdmGrid"; methods are registered once for the family).
// - byteSize() is the heap memory the object owns. It counts toward the heap limit
//   (object/heap_account.h): objects charge it when created (makeNative) and after every
//   method call (the registry's method wrapper calls recharge()), so a mesh refined in a
//   runaway loop raises a catchable out-of-memory error.
// - trace() visits the Values the object holds, for the planned tracing GC (section 6.3.4
//   of the thesis); objects that hold none keep the default.
// - iterLength()/iterItem() make `for x : obj` work; the static type of x is declared with
//   the type's registration (Registry::addType), so the checker needs no special case.
#pragma once
#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>

#include "object/value.h"

namespace tg {

struct NativeType {
  const char* family;  // the tgLang name without parameters: "surfaceMesh", "fdmGrid"
  int param = -1;      // the type parameter (fdmGrid<2>: 2); -1 for types without one
  // "fdmGrid<2>", "surfaceMesh": the name in messages, type descriptors and runtimeTypeName.
  std::string name() const {
    return param < 0 ? std::string(family) : std::string(family) + "<" + std::to_string(param) + ">";
  }
};

struct NativeObject : Object {
  explicit NativeObject(const NativeType& t) : Object(ObjKind::Native), type(&t) {}
  ~NativeObject() override;

  const NativeType* const type;

  // The printed form (print, toString, string +); the type's name unless overridden.
  virtual std::string describe() const { return type->name(); }
  // Heap bytes owned by the object (buffers, not sizeof(*this)); must be cheap to compute.
  virtual size_t byteSize() const { return 0; }
  // Calls visit on every Value the object keeps alive.
  virtual void trace(const std::function<void(const Value&)>& visit) const { (void)visit; }
  // `for x : obj`; types that are not iterable keep the defaults (length -1).
  virtual int64_t iterLength() const { return -1; }
  virtual Value iterItem(int64_t) const { return Value(); }

  // Brings the heap account up to date with byteSize(); raises tgRuntimeError "out of
  // memory" (after recording the new size, so the destructor releases exactly it) when the
  // heap limit is exceeded.
  void recharge();

 private:
  size_t charged_ = 0;
};

// A new native object of type T, charged to the heap account.
template <class T, class... Args>
Ref<T> makeNative(Args&&... args) {
  Ref<T> r = make<T>(std::forward<Args>(args)...);
  r->recharge();
  return r;
}

// The object in v if it is a T (T::kType is its NativeType), else nullptr.
template <class T>
T* nativeCast(const Value& v) {
  if (!v.isKind(ObjKind::Native)) return nullptr;
  NativeObject* o = v.as<NativeObject>();
  return o->type == &T::kType ? static_cast<T*>(o) : nullptr;
}

}  // namespace tg
