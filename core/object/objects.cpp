// Heap object implementations: arrays (offsets, typed element access), tables (insertion-
// ordered int/string maps with lazy tombstone compaction) and runtime type names.
#include "object/objects.h"

#include <cmath>
#include <string>

#include "object/errors.h"
#include "object/format.h"
#include "object/heap_account.h"
#include "object/huge_pages.h"

namespace tg {

const char* dtypeName(DType t) {
  switch (t) {
    case DType::Double: return "double";
    case DType::Int: return "int";
    case DType::Bool: return "bool";
  }
  return "double";
}

// ---------------------------------------------------------------------------- arrays

std::string shapeString(const std::vector<int64_t>& shape) {
  std::string s = "[";
  for (size_t k = 0; k < shape.size(); ++k) {
    if (k) s += ",";
    s += std::to_string(shape[k]);
  }
  return s + "]";
}

int64_t shapeElementCount(const int64_t* dims, size_t rank) {
  int64_t n = 1;
  bool overflow = false;
  for (size_t k = 0; k < rank; ++k) {
    if (dims[k] <= 0) return 0;  // an empty extent makes the array empty, whatever the rest
    overflow = overflow || __builtin_mul_overflow(n, dims[k], &n);
  }
  if (overflow) {
    throwError(errc::Value, "array shape " + shapeString(std::vector<int64_t>(dims, dims + rank)) +
                                " has too many elements (more than 9223372036854775807)");
  }
  // 8 bytes per element is the widest dtype; beyond the address space no allocator can help.
  if (static_cast<uint64_t>(n) > SIZE_MAX / 8) {
    throwError(errc::Runtime, "out of memory (allocation too large)");
  }
  return n;
}

ArrayObject::ArrayObject(DType t, std::vector<int64_t> dims)
    : Object(ObjKind::Array), dtype(t), shape(std::move(dims)) {
  for (int64_t x : shape) {
    if (x < 0) {
      throwError(errc::Value, "negative array dimension " + std::to_string(x) + " in shape " +
                                  shapeString(shape));
    }
  }
  const auto n = static_cast<size_t>(shapeElementCount(shape));
  heap::checkAllocation(n * (dtype == DType::Bool ? 1 : 8));  // n * 8 fits: the count was checked
  switch (dtype) {
    case DType::Double: d.assign(n, 0.0); break;
    case DType::Int: i.assign(n, 0); break;
    case DType::Bool: b.assign(n, 0); break;
  }
}

int64_t ArrayObject::size() const {
  switch (dtype) {
    case DType::Double: return static_cast<int64_t>(d.size());
    case DType::Int: return static_cast<int64_t>(i.size());
    case DType::Bool: return static_cast<int64_t>(b.size());
  }
  return 0;
}

int64_t ArrayObject::offset(const int64_t* idx, int n) const {
  const int r = rank();
  if (n != r) {
    throwError(errc::Bounds, "array of rank " + std::to_string(r) + " indexed with " +
                                 std::to_string(n) + " index(es)");
  }
  int64_t off = 0;
  for (int k = 0; k < r; ++k) {
    const int64_t x = idx[k];
    const int64_t dim = shape[static_cast<size_t>(k)];
    if (x < 0 || x >= dim) {
      throwError(errc::Bounds, "index " + std::to_string(x) + " out of bounds for axis " +
                                   std::to_string(k) + " with size " + std::to_string(dim));
    }
    off = off * dim + x;
  }
  return off;
}

namespace {

[[noreturn]] void flatOutOfRange(int64_t flat, int64_t size) {
  throwError(errc::Bounds, "index " + std::to_string(flat) +
                               " out of bounds for array of size " + std::to_string(size));
}

}  // namespace

Value ArrayObject::get(int64_t flat) const {
  if (flat < 0 || flat >= size()) flatOutOfRange(flat, size());
  const auto k = static_cast<size_t>(flat);
  switch (dtype) {
    case DType::Double: return Value::number(d[k]);
    case DType::Int: return Value::integer(i[k]);
    case DType::Bool: return Value::boolean(b[k] != 0);
  }
  return Value();
}

void ArrayObject::set(int64_t flat, const Value& v) {
  if (flat < 0 || flat >= size()) flatOutOfRange(flat, size());
  const auto k = static_cast<size_t>(flat);
  switch (dtype) {
    case DType::Double:
      if (v.isDouble()) { d[k] = v.asDouble(); return; }
      if (v.isInt()) { d[k] = static_cast<double>(v.asInt()); return; }
      break;
    case DType::Int:
      if (v.isInt()) { i[k] = v.asInt(); return; }
      break;
    case DType::Bool:
      if (v.isBool()) { b[k] = v.asBool() ? 1 : 0; return; }
      break;
  }
  throwError(errc::Type, "cannot store " + runtimeTypeName(v) + " in array<" +
                             dtypeName(dtype) + ">");
}

double ArrayObject::getDouble(int64_t flat) const {
  if (flat < 0 || flat >= size()) flatOutOfRange(flat, size());
  const auto k = static_cast<size_t>(flat);
  switch (dtype) {
    case DType::Double: return d[k];
    case DType::Int: return static_cast<double>(i[k]);
    case DType::Bool: return b[k] ? 1.0 : 0.0;
  }
  return 0.0;
}

void ArrayObject::resizeFlat(int64_t n) {
  if (n < 0) throwError(errc::Value, "cannot resize an array to " + std::to_string(n) + " elements");
  const auto un = static_cast<size_t>(n);
  heap::checkAllocation(un > SIZE_MAX / 8 ? SIZE_MAX : un * (dtype == DType::Bool ? 1 : 8));
  switch (dtype) {
    case DType::Double: d.resize(un, 0.0); break;
    case DType::Int: i.resize(un, 0); break;
    case DType::Bool: b.resize(un, 0); break;
  }
  if (shape.size() <= 1) {
    shape.assign(1, n);
    return;
  }
  // Higher rank: grow/shrink along axis 0 when the trailing block divides n, else flatten.
  const int64_t trailing = shapeElementCount(shape.data() + 1, shape.size() - 1);
  if (trailing > 0 && n % trailing == 0) {
    shape[0] = n / trailing;
  } else {
    shape.assign(1, n);
  }
}

Ref<ArrayObject> makeArray(DType t, std::vector<int64_t> dims) {
  return make<ArrayObject>(t, std::move(dims));
}

template <class T>
Ref<ArrayObject> makeArrayView(const T* data, std::vector<int64_t> dims, Value owner,
                               ViewedMemory* memory) {
  constexpr DType t = std::is_same_v<T, double> ? DType::Double
                      : std::is_same_v<T, int64_t> ? DType::Int : DType::Bool;
  const int64_t n = shapeElementCount(dims);
  auto a = make<ArrayObject>(t, std::vector<int64_t>{0});
  a->shape = std::move(dims);
  bufferOf<T>(*a).setView(data, static_cast<size_t>(n), std::move(owner), memory);
  return a;
}
template Ref<ArrayObject> makeArrayView(const double*, std::vector<int64_t>, Value, ViewedMemory*);
template Ref<ArrayObject> makeArrayView(const int64_t*, std::vector<int64_t>, Value, ViewedMemory*);
template Ref<ArrayObject> makeArrayView(const uint8_t*, std::vector<int64_t>, Value, ViewedMemory*);

namespace {
// Containers whose last reference a container's destructor dropped, waiting to be freed by
// the outermost destructor's loop: freeing stays one level deep however deep the nesting.
thread_local std::vector<Value> tDoomed;
thread_local bool tDraining = false;

bool isLastRefToContainer(const Value& v) {
  if (!v.isObject()) return false;
  const Object* o = v.asObject();
  return (o->kind == ObjKind::Collection || o->kind == ObjKind::Table || o->kind == ObjKind::Special) &&
         o->refs.load(std::memory_order_relaxed) == 1;
}
}  // namespace

void releaseElements(std::vector<Value>& values) {
  for (Value& v : values) {
    if (!isLastRefToContainer(v)) continue;  // freed by the vector's destructor, no recursion
    try {
      tDoomed.push_back(std::move(v));
    } catch (...) {  // no memory for the list: v stays and is freed recursively
    }
  }
  if (tDraining) return;
  tDraining = true;
  while (!tDoomed.empty()) {
    Value doomed = std::move(tDoomed.back());
    tDoomed.pop_back();
    // `doomed` dies here; its destructor's releaseElements only appends to tDoomed
  }
  tDraining = false;
}

TableObject::~TableObject() {
  releaseElements(values_);
  std::vector<Value> entryValues;
  try {
    for (Entry& e : entries_) {
      if (isLastRefToContainer(e.value)) entryValues.push_back(std::move(e.value));
    }
  } catch (...) {  // out of memory: the rest are freed recursively
  }
  releaseElements(entryValues);
}

Ref<CollectionObject> makeCollection(std::vector<Value> items) {
  auto c = make<CollectionObject>();
  c->items = std::move(items);
  return c;
}

// ---------------------------------------------------------------------------- tables

namespace {

[[noreturn]] void badKey(const Value& key) {
  throwError(errc::Type, "table keys must be int or string, got " + runtimeTypeName(key));
}

}  // namespace

void TableObject::clear() {
  std::vector<Value> oldValues;  // released after the table is consistent again
  std::vector<Entry> oldEntries;
  oldValues.swap(values_);
  oldEntries.swap(entries_);
  intIndex_.clear();
  strIndex_.clear();
  liveCount_ = 0;
  dense_ = true;
}

void TableObject::leaveDenseMode() {
  dense_ = false;
  entries_.reserve(values_.size() + 1);
  for (size_t k = 0; k < values_.size(); ++k) {
    entries_.push_back(Entry{Value::integer(static_cast<int64_t>(k)), std::move(values_[k])});
    intIndex_.emplace(static_cast<int64_t>(k), static_cast<uint32_t>(k));
  }
  liveCount_ = values_.size();
  std::vector<Value>().swap(values_);
}

Value* TableObject::find(const Value& key) {
  if (dense_) {
    if (key.isInt()) return denseSlot(key.asInt());
    if (key.isKind(ObjKind::String)) return nullptr;
    badKey(key);
  }
  if (key.isInt()) {
    auto it = intIndex_.find(key.asInt());
    if (it == intIndex_.end()) return nullptr;
    return &entries_[it->second].value;
  }
  if (key.isKind(ObjKind::String)) {
    auto it = strIndex_.find(stringOf(key));
    if (it == strIndex_.end()) return nullptr;
    return &entries_[it->second].value;
  }
  badKey(key);
}

const Value& TableObject::at(const Value& key) {
  if (Value* v = find(key)) return *v;
  throwError(errc::Bounds, "key not found: " + formatNested(key));
}

void TableObject::put(const Value& key, Value value) {
  if (Value* v = find(key)) {  // validates the key
    *v = std::move(value);
    return;
  }
  if (dense_) {
    if (key.isInt() && appendDense(key.asInt(), value)) return;
    leaveDenseMode();
  }
  const auto pos = static_cast<uint32_t>(entries_.size());
  if (key.isInt()) {
    intIndex_.emplace(key.asInt(), pos);
  } else {
    strIndex_.emplace(stringOf(key), pos);
  }
  pushBackHuge(entries_, Entry{key, std::move(value)});
  ++liveCount_;
}

bool TableObject::remove(const Value& key) {
  if (dense_) {
    if (!find(key)) return false;  // (validates the key)
    leaveDenseMode();
  }
  uint32_t pos = 0;
  if (key.isInt()) {
    auto it = intIndex_.find(key.asInt());
    if (it == intIndex_.end()) return false;
    pos = it->second;
    intIndex_.erase(it);
  } else if (key.isKind(ObjKind::String)) {
    auto it = strIndex_.find(stringOf(key));
    if (it == strIndex_.end()) return false;
    pos = it->second;
    strIndex_.erase(it);
  } else {
    badKey(key);
  }
  Entry dead = std::move(entries_[pos]);  // released once the table is consistent again
  entries_[pos] = Entry{};
  --liveCount_;
  // Compact once tombstones dominate, so removal stays amortised O(1).
  const size_t tombstones = entries_.size() - liveCount_;
  if ((tombstones >= 16 && tombstones * 2 >= entries_.size()) || liveCount_ == 0) compact();
  return true;
}

void TableObject::compact() {
  std::vector<Entry> kept;
  kept.reserve(liveCount_);
  for (auto& e : entries_) {
    if (!e.key.isNone()) kept.push_back(std::move(e));
  }
  entries_ = std::move(kept);
  intIndex_.clear();
  strIndex_.clear();
  for (size_t k = 0; k < entries_.size(); ++k) {
    const Value& key = entries_[k].key;
    if (key.isInt()) intIndex_.emplace(key.asInt(), static_cast<uint32_t>(k));
    else strIndex_.emplace(stringOf(key), static_cast<uint32_t>(k));
  }
}

Ref<TableObject> makeTable() { return make<TableObject>(); }

// ---------------------------------------------------------------------------- type names

std::string runtimeTypeName(const Value& v) {
  switch (v.type()) {
    case ValueType::None: return "none";
    case ValueType::Bool: return "bool";
    case ValueType::Int: return "int";
    case ValueType::Double: return "double";
    case ValueType::Object: break;
  }
  Object* o = v.asObject();
  switch (o->kind) {
    case ObjKind::String: return "string";
    case ObjKind::Array: return "array";
    case ObjKind::Collection: return "collection";
    case ObjKind::Table: return "table";
    case ObjKind::Special: return static_cast<SpecialObject*>(o)->layout->name;
    case ObjKind::Error: return "error";
    case ObjKind::Native: return static_cast<NativeObject*>(o)->type->name();
  }
  return "none";
}

}  // namespace tg
