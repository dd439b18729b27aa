// Methods on collections (heterogeneous, growable lists of values).
#include <algorithm>
#include <cstring>
#include <string>
#include <vector>

#include "object/compare.h"
#include "object/format.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"
#include "object/huge_pages.h"

namespace tg {

namespace {

using native::Args;

// Index in [0, size) (or [0, size] when `end` may be addressed, for insert).
size_t checkedIndex(const CollectionObject* c, int64_t k, bool allowEnd = false) {
  const auto size = static_cast<int64_t>(c->items.size());
  if (k < 0 || k > size || (k == size && !allowEnd)) {
    throwError(errc::Bounds, "index " + std::to_string(k) + " out of bounds for collection of size " +
                                 std::to_string(size));
  }
  return static_cast<size_t>(k);
}

Value cAppend(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.append", true);
  pushBackHuge(g.collection(0)->items, std::move(a[1]));  // the argument slot is released anyway
  return Value();
}

Value cGet(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.get", true);
  CollectionObject* c = g.collection(0);
  return c->items[checkedIndex(c, g.integer(1))];
}

Value cSet(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.set", true);
  CollectionObject* c = g.collection(0);
  c->items[checkedIndex(c, g.integer(1))] = g[2];
  return Value();
}

Value cSize(NativeContext&, Value* a, int n) {
  return Value::integer(static_cast<int64_t>(Args(a, n, "collection.size", true).collection(0)->items.size()));
}

Value cInsert(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.insert", true);
  CollectionObject* c = g.collection(0);
  const size_t k = checkedIndex(c, g.integer(1), true);
  c->items.insert(c->items.begin() + static_cast<std::ptrdiff_t>(k), g[2]);
  return Value();
}

Value cRemoveAt(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.removeAt", true);
  CollectionObject* c = g.collection(0);
  const size_t k = checkedIndex(c, g.integer(1));
  Value out = std::move(c->items[k]);
  c->items.erase(c->items.begin() + static_cast<std::ptrdiff_t>(k));
  return out;
}

Value cPop(NativeContext&, Value* a, int n) {
  CollectionObject* c = Args(a, n, "collection.pop", true).collection(0);
  if (c->items.empty()) throwError(errc::Bounds, "pop from an empty collection");
  Value out = std::move(c->items.back());
  c->items.pop_back();
  return out;
}

int64_t indexOf(const CollectionObject* c, const Value& v) {
  for (size_t k = 0; k < c->items.size(); ++k) {
    if (valuesEqual(c->items[k], v)) return static_cast<int64_t>(k);
  }
  return -1;
}

Value cContains(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.contains", true);
  return Value::boolean(indexOf(g.collection(0), g[1]) >= 0);
}

Value cIndexOf(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.indexOf", true);
  return Value::integer(indexOf(g.collection(0), g[1]));
}

Value cReverse(NativeContext&, Value* a, int n) {
  auto& items = Args(a, n, "collection.reverse", true).collection(0)->items;
  std::reverse(items.begin(), items.end());
  return Value();
}

Value cClear(NativeContext&, Value* a, int n) {
  // Swap out first: releasing items may run destructors that touch this collection.
  std::vector<Value> old;
  old.swap(Args(a, n, "collection.clear", true).collection(0)->items);
  return Value();
}

Value cCopy(NativeContext&, Value* a, int n) {
  return makeCollection(Args(a, n, "collection.copy", true).collection(0)->items).value();
}

Value cJoin(NativeContext&, Value* a, int n) {
  Args g(a, n, "collection.join", true);
  const std::vector<Value>& items = g.collection(0)->items;
  const std::string_view sep = g.str(1);
  const size_t count = items.size();
  // One pass for the length, one copy pass. Strings are used as they are; other items by
  // their printed form.
  std::vector<std::string> printed;
  size_t bytes = count ? sep.size() * (count - 1) : 0;
  for (const Value& v : items) {
    if (v.isKind(ObjKind::String)) {
      bytes += stringOf(v).size();
    } else {
      printed.push_back(formatValue(v));
      bytes += printed.back().size();
    }
  }
  std::string out(bytes, '\0');
  // Items are typically short: copying them byte by byte beats a memcpy call per item
  // (slow under wasm). Everything the loop reads is in locals, as a char store may alias
  // anything and would force reloads.
  auto put = [](char* dst, std::string_view s) {
    if (s.size() > 16) return static_cast<char*>(std::memcpy(dst, s.data(), s.size())) + s.size();
    for (char ch : s) *dst++ = ch;
    return dst;
  };
  char* dst = out.data();
  const Value* item = items.data();
  const std::string* nextPrinted = printed.data();
  for (size_t k = 0; k < count; ++k) {
    if (k && !sep.empty()) dst = put(dst, sep);
    dst = put(dst, item[k].isKind(ObjKind::String) ? std::string_view(stringOf(item[k])) : std::string_view(*nextPrinted++));
  }
  return makeString(std::move(out));
}

}  // namespace

void registerCollectionMethods(Registry& r) {
  native::addMethods(r, "collection", {
      {"append", "(any) -> none", cAppend, "Adds a value at the end."},
      {"get", "(int) -> any", cGet, "The item at the index; tgBoundsError out of range."},
      {"set", "(int, any) -> none", cSet, "Replaces the item at the index; tgBoundsError out of range."},
      {"size", "() -> int", cSize, "Number of items."},
      {"insert", "(int, any) -> none", cInsert, "insert(i, v): v becomes item i (0 <= i <= size)."},
      {"removeAt", "(int) -> any", cRemoveAt, "Removes and returns the item at the index."},
      {"pop", "() -> any", cPop, "Removes and returns the last item; tgBoundsError if empty."},
      {"contains", "(any) -> bool", cContains, "Whether an item equals the value (deep, 1 == 1.0)."},
      {"indexOf", "(any) -> int", cIndexOf, "Index of the first item equal to the value, or -1."},
      {"reverse", "() -> none", cReverse, "Reverses the items in place."},
      {"clear", "() -> none", cClear, "Removes every item."},
      {"copy", "() -> collection", cCopy, "A shallow copy (the items themselves are shared)."},
      {"join", "(string) -> string", cJoin, "Printed forms of the items separated by the text ([1, \"a\"].join(\"-\") -> \"1-a\")."},
  });
}

}  // namespace tg
