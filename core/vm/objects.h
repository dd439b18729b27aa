// Heap object types of the runtime: strings, N-d arrays, collections, tables, special
// instances, errors and opaque native objects. Containers own their elements through Value.
#pragma once
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "vm/value.h"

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
// a rank-0 shape is never produced (scalars are Values).
struct ArrayObject : Object {
  ArrayObject(DType t, std::vector<int64_t> dims);  // zero-filled
  DType dtype;
  std::vector<int64_t> shape;
  std::vector<double> d;
  std::vector<int64_t> i;
  std::vector<uint8_t> b;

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

struct CollectionObject : Object {
  CollectionObject() : Object(ObjKind::Collection) {}
  std::vector<Value> items;
};

Ref<CollectionObject> makeCollection(std::vector<Value> items = {});

// Insertion-ordered map with int or string keys. Overwriting keeps the original position;
// removal leaves a tombstone that is compacted lazily so iteration order stays stable.
struct TableObject : Object {
  TableObject() : Object(ObjKind::Table) {}
  struct Entry {
    Value key;
    Value value;
    bool live = true;
  };
  std::vector<Entry> entries;
  std::unordered_map<int64_t, uint32_t> intIndex;
  std::unordered_map<std::string, uint32_t> strIndex;
  size_t liveCount = 0;

  // Key must be int or string (else tgTypeError).
  Value* find(const Value& key);
  const Value& at(const Value& key);  // throws tgBoundsError "key not found: ..."
  void put(const Value& key, Value value);
  bool remove(const Value& key);
  size_t size() const { return liveCount; }

 private:
  void compact();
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

// Library objects (plot, ifile/ofile, meshes, ...). typeName() is the tgLang type name the
// registry's methods are keyed by.
struct NativeObject : Object {
  NativeObject() : Object(ObjKind::Native) {}
  virtual const char* typeName() const = 0;
  virtual std::string describe() const { return typeName(); }
  // `for x : obj` support; types that are not iterable keep the defaults (length -1).
  virtual int64_t iterLength() const { return -1; }
  virtual Value iterItem(int64_t) const { return Value(); }
};

// The tgLang type name of a runtime value ("int", "array", "Rectangle", "surfaceMesh" ...).
std::string runtimeTypeName(const Value& v);

}  // namespace tg
