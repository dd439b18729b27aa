// Methods on tables (insertion-ordered maps with int or string keys).
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

Value tContains(NativeContext&, Value* a, int n) {
  Args g(a, n, "table.contains", true);
  return Value::boolean(g.table(0)->find(g[1]) != nullptr);
}

Value tSize(NativeContext&, Value* a, int n) {
  return Value::integer(static_cast<int64_t>(Args(a, n, "table.size", true).table(0)->size()));
}

Value tKeys(NativeContext&, Value* a, int n) {
  const TableObject* t = Args(a, n, "table.keys", true).table(0);
  auto out = makeCollection();
  out->items.reserve(t->size());
  t->forEach([&](const Value& key, const Value&) { out->items.push_back(key); });
  return out.value();
}

Value tValues(NativeContext&, Value* a, int n) {
  const TableObject* t = Args(a, n, "table.values", true).table(0);
  auto out = makeCollection();
  out->items.reserve(t->size());
  t->forEach([&](const Value&, const Value& value) { out->items.push_back(value); });
  return out.value();
}

Value tEntries(NativeContext&, Value* a, int n) {
  const TableObject* t = Args(a, n, "table.entries", true).table(0);
  auto out = makeCollection();
  out->items.reserve(t->size());
  t->forEach([&](const Value& key, const Value& value) {
    out->items.push_back(makeCollection({key, value}).value());
  });
  return out.value();
}

Value tRemove(NativeContext&, Value* a, int n) {
  Args g(a, n, "table.remove", true);
  return Value::boolean(g.table(0)->remove(g[1]));
}

Value tGet(NativeContext&, Value* a, int n) {
  Args g(a, n, "table.get", true);
  TableObject* t = g.table(0);
  if (n > 2) {
    if (const Value* v = t->find(g[1])) return *v;
    return g[2];
  }
  return t->at(g[1]);
}

Value tSet(NativeContext&, Value* a, int n) {
  Args g(a, n, "table.set", true);
  g.table(0)->put(g[1], g[2]);
  return Value();
}

Value tClear(NativeContext&, Value* a, int n) {
  Args(a, n, "table.clear", true).table(0)->clear();
  return Value();
}

Value tCopy(NativeContext&, Value* a, int n) {
  const TableObject* t = Args(a, n, "table.copy", true).table(0);
  auto out = makeTable();
  t->forEach([&](const Value& key, const Value& value) { out->put(key, value); });
  return out.value();
}

}  // namespace

void registerTableMethods(Registry& r) {
  native::addMethods(r, "table", {
      {"contains", "(any) -> bool", tContains, "Whether the key is present (keys are int or string)."},
      {"size", "() -> int", tSize, "Number of entries."},
      {"keys", "() -> collection", tKeys, "The keys in insertion order."},
      {"values", "() -> collection", tValues, "The values in insertion order."},
      {"entries", "() -> collection", tEntries, "[key, value] pairs in insertion order."},
      {"remove", "(any) -> bool", tRemove, "Removes the key; whether it was present."},
      {"get", "(any) -> any", tGet, "The value of the key; tgBoundsError if absent."},
      {"get", "(any, any) -> any", tGet, "get(key, default): the value of the key, or default if absent."},
      {"set", "(any, any) -> none", tSet, "set(key, value): adds or overwrites (an overwrite keeps its position)."},
      {"clear", "() -> none", tClear, "Removes every entry."},
      {"copy", "() -> table", tCopy, "A shallow copy (values are shared)."},
  });
}

}  // namespace tg
