// Heap object types of the runtime: strings, N-d arrays, collections, tables, special
// instances, errors; native library objects are in object/native_object.h. Containers own their elements through Value.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <unordered_map>
#include <vector>

#include "object/array_buffer.h"
#include "object/huge_pages.h"
#include "object/native_object.h"
#include "object/value.h"

namespace tg {

struct StringObject : Object {
  explicit StringObject(std::string s) : Object(ObjKind::String), str(std::move(s)) {}
  std::string str;
};

inline Value makeString(std::string s) { return make<StringObject>(std::move(s)).value(); }
inline const std::string& stringOf(const Value& v) { return v.as<StringObject>()->str; }

enum class DType : uint8_t { Double = 0, Int = 1, Bool = 2 };
const char* dtypeName(DType t);

// Dense row-major N-d array. Exactly one of the three buffers is used, chosen by dtype;
// a rank-0 shape is never produced (scalars are Values). A buffer may be a copy-on-write
// view of another object's memory (object/array_buffer.h, makeArrayView).
struct ArrayObject : Object {
  ArrayObject(DType t, std::vector<int64_t> dims);  // zero-filled
  DType dtype;
  std::vector<int64_t> shape;
  ArrayBuffer<double> d;
  ArrayBuffer<int64_t> i;
  ArrayBuffer<uint8_t> b;

  int64_t size() const;
  int rank() const { return static_cast<int>(shape.size()); }
  // Flat offset of a full index tuple; throws tgBoundsError naming the axis.
  int64_t offset(const int64_t* idx, int n) const;
  // Element as a Value of the array's dtype, and store with conversion/type check.
  Value get(int64_t flat) const;
  void set(int64_t flat, const Value& v);
  double getDouble(int64_t flat) const;  // any dtype as double
  void resizeFlat(int64_t n);            // keeps rank-1 shape in sync
};

Ref<ArrayObject> makeArray(DType t, std::vector<int64_t> dims);

// The buffer of `a` for element type T (double, int64_t or uint8_t, matching a.dtype).
template <class T>
ArrayBuffer<T>& bufferOf(ArrayObject& a) {
  if constexpr (std::is_same_v<T, double>) return a.d;
  else if constexpr (std::is_same_v<T, int64_t>) return a.i;
  else return a.b;
}
template <class T>
const ArrayBuffer<T>& bufferOf(const ArrayObject& a) {
  return bufferOf<T>(const_cast<ArrayObject&>(a));
}
// An array of shape dims over memory that `owner` (whose ViewedMemory is `memory`) owns:
// no copy is made; see object/array_buffer.h for what writes on either side do. The
// element type picks the dtype (double, int64_t, or uint8_t for bool).
template <class T>
Ref<ArrayObject> makeArrayView(const T* data, std::vector<int64_t> dims, Value owner,
                               ViewedMemory* memory);
std::string shapeString(const std::vector<int64_t>& shape);  // "[2,3]"

// The element count of a shape, checked: every place that turns a shape into a count (to
// size a buffer or compare sizes) goes through it, so a product that overflows int64 is a
// tgValueError instead of a wrapped count that later indexes out of bounds. A count whose
// bytes cannot be addressed (size_t is 32-bit in wasm) is "out of memory (allocation too
// large)". Negative extents are the caller's to reject first (they give 0 here).
int64_t shapeElementCount(const int64_t* dims, size_t rank);
inline int64_t shapeElementCount(const std::vector<int64_t>& dims) {
  return shapeElementCount(dims.data(), dims.size());
}

// Containers free their elements without recursing (releaseElements): dropping a chain
// of a million nested collections must not overflow the C++ stack.
void releaseElements(std::vector<Value>& values);

struct CollectionObject : Object {
  CollectionObject() : Object(ObjKind::Collection) {}
  ~CollectionObject() override { releaseElements(items); }
  std::vector<Value> items;
};

Ref<CollectionObject> makeCollection(std::vector<Value> items = {});

// Open-addressing hash index from int keys to entry positions (linear probing, load <= 1/2).
// A node-based std::unordered_map costs an allocation per insert, which dominated
// `t[i] = v` loops. The interface is the subset of unordered_map the table uses.
class IntIndexMap {
 public:
  struct Slot {
    int64_t first;
    uint32_t second;
    uint8_t state;  // 0 empty, 1 full, 2 deleted
  };
  Slot* end() const { return nullptr; }
  Slot* find(int64_t key) {
    if (slots_.empty()) return nullptr;
    for (size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.state == 0) return nullptr;
      if (s.state == 1 && s.first == key) return &s;
    }
  }
  void emplace(int64_t key, uint32_t value) {  // key must be absent
    if ((used_ + 1) * 2 > slots_.size()) grow();
    for (size_t i = hash(key) & mask_;; i = (i + 1) & mask_) {
      Slot& s = slots_[i];
      if (s.state != 1) {
        if (s.state == 0) ++used_;
        s = Slot{key, value, 1};
        ++size_;
        return;
      }
    }
  }
  void erase(Slot* s) {
    s->state = 2;
    --size_;
  }
  void clear() {
    slots_.clear();
    mask_ = 0;
    used_ = size_ = 0;
  }
  size_t size() const { return size_; }

 private:
  static size_t hash(int64_t k) {
    uint64_t x = static_cast<uint64_t>(k) + 0x9e3779b97f4a7c15ull;  // splitmix64 finaliser
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return static_cast<size_t>(x ^ (x >> 31));
  }
  void grow() {
    std::vector<Slot> old = std::move(slots_);
    size_t cap = 16;
    while (cap < (size_ + 1) * 4) cap *= 2;  // live keys fill at most a quarter after growth
    slots_.assign(cap, Slot{0, 0, 0});
    mask_ = cap - 1;
    used_ = size_ = 0;
    for (const Slot& s : old)
      if (s.state == 1) emplace(s.first, s.second);
  }
  std::vector<Slot> slots_;
  size_t mask_ = 0;
  size_t used_ = 0;  // full + deleted
  size_t size_ = 0;
};

// Insertion-ordered map with int or string keys. Overwriting keeps the original position;
// removal leaves a tombstone that is compacted lazily so iteration order stays stable.
struct TableObject : Object {
  TableObject() : Object(ObjKind::Table) {}
  ~TableObject() override;

  void clear();  // back to an empty, dense table
  // Key must be int or string (else tgTypeError).
  Value* find(const Value& key);
  const Value* find(const Value& key) const { return const_cast<TableObject*>(this)->find(key); }
  const Value& at(const Value& key);  // throws tgBoundsError "key not found: ..."
  void put(const Value& key, Value value);
  bool remove(const Value& key);
  size_t size() const { return dense_ ? values_.size() : liveCount_; }
  // f(key, value) for every entry in insertion order; f must not modify this table. An f
  // returning bool stops the walk by returning false, and forEach then returns false.
  template <class F>
  bool forEach(F&& f) const {
    auto visit = [&f](const Value& key, const Value& value) {
      if constexpr (std::is_same_v<decltype(f(key, value)), bool>) {
        return f(key, value);
      } else {
        f(key, value);
        return true;
      }
    };
    if (dense_) {
      for (size_t k = 0; k < values_.size(); ++k)
        if (!visit(Value::integer(static_cast<int64_t>(k)), values_[k])) return false;
      return true;
    }
    for (const Entry& e : entries_)
      if (!e.key.isNone() && !visit(e.key, e.value)) return false;
    return true;
  }
  size_t storedSlots() const { return dense_ ? values_.size() : entries_.size(); }  // incl. tombstones

  // The interpreter's inlined fast paths (as Lua's luaH_getint): the value of int key k
  // while the table is dense (nullptr otherwise), and appending key k == size() to a dense
  // table (false when that is not the case; v is then untouched).
  Value* denseSlot(int64_t k) {
    return dense_ && static_cast<uint64_t>(k) < values_.size() ? &values_[static_cast<size_t>(k)] : nullptr;
  }
  bool appendDense(int64_t k, Value& v) {
    if (!dense_ || k != static_cast<int64_t>(values_.size())) return false;
    pushBackHuge(values_, std::move(v));
    return true;
  }

 private:
  struct Entry {
    Value key;  // none marks a removed entry (a tombstone)
    Value value;
  };
  // Dense mode (Lua's "array part"): while the keys are exactly 0, 1, 2, ... in insertion
  // order with nothing removed, key k's value is values_[k] and no key or hash index is
  // stored. The first other key moves everything to entries_ and the table stays hashed.
  bool dense_ = true;
  std::vector<Value> values_;
  std::vector<Entry> entries_;
  IntIndexMap intIndex_;
  std::unordered_map<std::string, uint32_t> strIndex_;
  size_t liveCount_ = 0;  // hashed mode

  void compact();
  void leaveDenseMode();
};

Ref<TableObject> makeTable();

// Layout of a user `special`, shared by every instance (owned jointly by the program).
struct SpecialLayout {
  std::string name;
  std::vector<std::string> fieldNames;
};

struct SpecialObject : Object {
  explicit SpecialObject(std::shared_ptr<const SpecialLayout> l)
      : Object(ObjKind::Special), layout(std::move(l)), fields(layout->fieldNames.size()) {}
  ~SpecialObject() override { releaseElements(fields); }
  std::shared_ptr<const SpecialLayout> layout;
  std::vector<Value> fields;
};

struct TraceFrame {
  std::string function;
  std::string file;
  int line = 0;
  int col = 0;
};

struct ErrorObject : Object {
  ErrorObject(std::string cat, std::string msg)
      : Object(ObjKind::Error), category(std::move(cat)), message(std::move(msg)) {}
  std::string category;
  std::string message;
  std::vector<TraceFrame> trace;  // innermost first; filled as the error unwinds
};

// The tgLang type name of a runtime value ("int", "array", "Rectangle", "surfaceMesh" ...).
std::string runtimeTypeName(const Value& v);

}  // namespace tg
