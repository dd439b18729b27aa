// Value: the tagged 16-byte cell every operand-stack slot, local and container element holds.
//
// Scalars (none, bool, int, double) live inline. Everything else is a reference-counted
// heap Object. Value is RAII: copying retains, destruction releases. The interpreter's
// typed opcodes bypass this for slots the compiler proved scalar (see vm/interpreter.cpp).
#pragma once
#include <atomic>
#include <cstdint>
#include <string>
#include <utility>

#include "util/arith.h"

namespace tg {

enum class ValueType : uint8_t { None = 0, Bool, Int, Double, Object };

enum class ObjKind : uint8_t {
  String,
  Array,
  Collection,
  Table,
  Special,  // instance of a user `special` record
  Error,    // error value (category + message + trace)
  Native,   // opaque library object (plot, files, geometry): see NativeObject
};

// Base of every heap object. The count is atomic because parfor workers share objects;
// outside a parallel section a plain increment does (a locked add costs as much as a
// whole VM instruction).
struct Object {
  explicit Object(ObjKind k) : kind(k) {}
  virtual ~Object() = default;
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;

  std::atomic<uint32_t> refs{0};
  const ObjKind kind;
};

namespace detail {
// True while parallel workers run (see SharedObjectsScope). Objects are only ever shared
// between threads inside VM::parallelFor, whose pool hand-off orders the flag's writes
// before the workers' reads.
inline std::atomic<bool> objectsShared{false};
}  // namespace detail

inline void retain(Object* o) {
  if (detail::objectsShared.load(std::memory_order_relaxed)) {
    o->refs.fetch_add(1, std::memory_order_relaxed);
  } else {
    o->refs.store(o->refs.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
  }
}
inline void release(Object* o) {
  if (detail::objectsShared.load(std::memory_order_relaxed)) {
    if (o->refs.fetch_sub(1, std::memory_order_acq_rel) == 1) delete o;
    return;
  }
  const uint32_t left = o->refs.load(std::memory_order_relaxed) - 1;
  o->refs.store(left, std::memory_order_relaxed);
  if (left == 0) delete o;
}

// Makes reference counting atomic for its lifetime: held by the thread that starts worker
// threads, around the whole time they may touch objects. Nests.
class SharedObjectsScope {
 public:
  SharedObjectsScope() : outer_(detail::objectsShared.exchange(true)) {}
  ~SharedObjectsScope() { detail::objectsShared.store(outer_); }
  SharedObjectsScope(const SharedObjectsScope&) = delete;
  SharedObjectsScope& operator=(const SharedObjectsScope&) = delete;

 private:
  bool outer_;
};

class Value {
 public:
  Value() : type_(ValueType::None) { u_.i = 0; }
  static Value none() { return Value(); }
  static Value boolean(bool b) { Value v; v.type_ = ValueType::Bool; v.u_.b = b; return v; }
  static Value integer(int64_t i) { Value v; v.type_ = ValueType::Int; v.u_.i = i; return v; }
  static Value number(double d) { Value v; v.type_ = ValueType::Double; v.u_.d = d; return v; }
  // Takes a new reference to `o` (retains it).
  static Value object(Object* o) { Value v; v.type_ = ValueType::Object; v.u_.o = o; retain(o); return v; }

  Value(const Value& other) : type_(other.type_), u_(other.u_) { if (isObject()) retain(u_.o); }
  Value(Value&& other) noexcept : type_(other.type_), u_(other.u_) { other.type_ = ValueType::None; }
  Value& operator=(const Value& other) {
    if (other.isObject()) retain(other.u_.o);
    if (isObject()) release(u_.o);
    type_ = other.type_;
    u_ = other.u_;
    return *this;
  }
  Value& operator=(Value&& other) noexcept {
    if (this != &other) {
      if (isObject()) release(u_.o);
      type_ = other.type_;
      u_ = other.u_;
      other.type_ = ValueType::None;
    }
    return *this;
  }
  ~Value() { if (isObject()) release(u_.o); }

  ValueType type() const { return type_; }
  bool isNone() const { return type_ == ValueType::None; }
  bool isBool() const { return type_ == ValueType::Bool; }
  bool isInt() const { return type_ == ValueType::Int; }
  bool isDouble() const { return type_ == ValueType::Double; }
  bool isNumber() const { return type_ == ValueType::Int || type_ == ValueType::Double; }
  bool isObject() const { return type_ == ValueType::Object; }
  bool isKind(ObjKind k) const { return isObject() && u_.o->kind == k; }

  bool asBool() const { return u_.b; }
  int64_t asInt() const { return u_.i; }
  double asDouble() const { return u_.d; }
  // int or double as double (caller checked isNumber()).
  double toDouble() const { return type_ == ValueType::Int ? static_cast<double>(u_.i) : u_.d; }
  Object* asObject() const { return u_.o; }
  template <class T> T* as() const { return static_cast<T*>(u_.o); }

  // Raw access for the interpreter's typed fast paths; only valid on scalar slots (or, for
  // copyIntoEmpty and setNoneRaw, on slots that hold no object).
  void copyIntoEmpty(const Value& v) {
    if (v.isObject()) retain(v.u_.o);
    type_ = v.type_;
    u_ = v.u_;
  }
  void setNoneRaw() { type_ = ValueType::None; }
  // = Value(): releases an object, leaves none (what a popped operand slot becomes).
  void clear() {
    if (isObject()) release(u_.o);
    type_ = ValueType::None;
    u_.i = 0;
  }
  void setIntRaw(int64_t i) { type_ = ValueType::Int; u_.i = i; }
  void setDoubleRaw(double d) { type_ = ValueType::Double; u_.d = d; }
  void setBoolRaw(bool b) { type_ = ValueType::Bool; u_.b = b; }
  int64_t& intRef() { return u_.i; }
  double& doubleRef() { return u_.d; }
  // x += y on a typed slot that may hold anything (untrusted bytecode): the payload is
  // updated in place and the tag set, so a slot that held an object can never be left
  // tagged as one with a forged pointer (the object is leaked, never freed twice).
  void addIntRaw(int64_t y) { u_.i = arith::add(u_.i, y); type_ = ValueType::Int; }
  void addDoubleRaw(double y) { u_.d += y; type_ = ValueType::Double; }

 private:
  ValueType type_;
  union {
    bool b;
    int64_t i;
    double d;
    Object* o;
  } u_;
};

static_assert(sizeof(Value) == 16, "Value must stay two words");

// Owning handle for a freshly created object, so natives can write
// `auto arr = make<ArrayObject>(...); return Value::object(arr.get());` safely.
template <class T>
class Ref {
 public:
  Ref() = default;
  explicit Ref(T* p) : p_(p) { if (p_) retain(p_); }
  Ref(const Ref& o) : p_(o.p_) { if (p_) retain(p_); }
  Ref(Ref&& o) noexcept : p_(o.p_) { o.p_ = nullptr; }
  Ref& operator=(Ref o) { std::swap(p_, o.p_); return *this; }
  ~Ref() { if (p_) release(p_); }
  T* get() const { return p_; }
  T* operator->() const { return p_; }
  T& operator*() const { return *p_; }
  explicit operator bool() const { return p_ != nullptr; }
  Value value() const { return Value::object(p_); }

 private:
  T* p_ = nullptr;
};

template <class T, class... Args>
Ref<T> make(Args&&... args) {
  return Ref<T>(new T(std::forward<Args>(args)...));
}

}  // namespace tg
