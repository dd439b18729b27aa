#include "object/compare.h"

#include <string>
#include <vector>

#include "object/errors.h"
#include "object/format.h"
#include "object/nesting_limit.h"
#include "object/objects.h"

namespace tg {

namespace {

// Equality walks an explicit stack, so any depth a program can build compares correctly;
// the limit only stops a cyclic container (a collection inside itself) with an error
// instead of looping forever or answering a silent wrong `false`.
constexpr int64_t kMaxDepth = 1000000;

struct Pending {
  const Value* a;
  const Value* b;
  int64_t depth;
};

bool arraysEqual(const ArrayObject* x, const ArrayObject* y) {
  if (x->shape != y->shape) return false;
  const bool xb = x->dtype == DType::Bool, yb = y->dtype == DType::Bool;
  if (xb != yb) return false;
  const int64_t n = x->size();
  if (x->dtype == y->dtype) {
    switch (x->dtype) {
      case DType::Int: return x->i == y->i;
      case DType::Bool: return x->b == y->b;
      case DType::Double:
        for (int64_t k = 0; k < n; ++k) {
          if (!(x->d[static_cast<size_t>(k)] == y->d[static_cast<size_t>(k)])) return false;
        }
        return true;
    }
  }
  for (int64_t k = 0; k < n; ++k) {
    if (!(x->getDouble(k) == y->getDouble(k))) return false;
  }
  return true;
}

// Compares a and b themselves; containers push their element pairs onto `todo` instead of
// recursing (they are equal when every pushed pair is).
bool equalShallow(const Value& a, const Value& b, int64_t depth, std::vector<Pending>& todo) {
  if (a.isNumber() && b.isNumber()) {
    if (a.isInt() && b.isInt()) return a.asInt() == b.asInt();
    return a.toDouble() == b.toDouble();
  }
  if (a.type() != b.type()) return false;
  switch (a.type()) {
    case ValueType::None: return true;
    case ValueType::Bool: return a.asBool() == b.asBool();
    case ValueType::Int:
    case ValueType::Double: return false;  // handled above
    case ValueType::Object: break;
  }
  Object* x = a.asObject();
  Object* y = b.asObject();
  if (x->kind != y->kind) return false;
  const bool container = x->kind == ObjKind::Collection || x->kind == ObjKind::Table ||
                         x->kind == ObjKind::Special;
  if (container && depth >= kMaxDepth) {
    throwError(errc::Runtime, "nesting too deep to compare (more than " + std::to_string(kMaxDepth) +
                                  " levels; a container that contains itself?)");
  }
  switch (x->kind) {
    case ObjKind::String:
      return x == y || static_cast<StringObject*>(x)->str == static_cast<StringObject*>(y)->str;
    case ObjKind::Array:
      return arraysEqual(static_cast<ArrayObject*>(x), static_cast<ArrayObject*>(y));
    case ObjKind::Collection: {
      auto& p = static_cast<CollectionObject*>(x)->items;
      auto& q = static_cast<CollectionObject*>(y)->items;
      if (p.size() != q.size()) return false;
      for (size_t k = p.size(); k-- > 0;) todo.push_back({&p[k], &q[k], depth + 1});
      return true;
    }
    case ObjKind::Table: {
      auto* p = static_cast<TableObject*>(x);
      auto* q = static_cast<TableObject*>(y);
      if (p->size() != q->size()) return false;
      return p->forEach([&](const Value& key, const Value& value) {
        const Value* other = q->find(key);
        if (!other) return false;
        todo.push_back({&value, other, depth + 1});
        return true;
      });
    }
    case ObjKind::Special: {
      auto* p = static_cast<SpecialObject*>(x);
      auto* q = static_cast<SpecialObject*>(y);
      if (p->layout != q->layout && p->layout->name != q->layout->name) return false;
      if (p->fields.size() != q->fields.size()) return false;
      for (size_t k = p->fields.size(); k-- > 0;) todo.push_back({&p->fields[k], &q->fields[k], depth + 1});
      return true;
    }
    case ObjKind::Error: {
      auto* p = static_cast<ErrorObject*>(x);
      auto* q = static_cast<ErrorObject*>(y);
      return p->category == q->category && p->message == q->message;
    }
    case ObjKind::Native: return x == y;
  }
  return false;
}

template <class T>
void appendRaw(std::string& k, const T& v) {
  k.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void appendKeyAt(std::string& k, const Value& v, size_t depth) {
  k += static_cast<char>('0' + static_cast<int>(v.type()));
  switch (v.type()) {
    case ValueType::None: return;
    case ValueType::Bool: k += v.asBool() ? '1' : '0'; return;
    case ValueType::Int: appendRaw(k, v.asInt()); return;
    case ValueType::Double: appendRaw(k, v.asDouble()); return;
    case ValueType::Object: break;
  }
  Object* o = v.asObject();
  k += static_cast<char>('a' + static_cast<int>(o->kind));
  const bool container = o->kind == ObjKind::Collection || o->kind == ObjKind::Table ||
                         o->kind == ObjKind::Special;
  if (container && depth >= maxPrintDepth()) {
    throwError(errc::Runtime, "nesting too deep for a cached function's argument (more than " +
                                  std::to_string(maxPrintDepth()) + " levels)");
  }
  auto appendStr = [&k](const std::string& s) {
    appendRaw(k, static_cast<uint64_t>(s.size()));
    k += s;
  };
  switch (o->kind) {
    case ObjKind::String: appendStr(static_cast<StringObject*>(o)->str); return;
    case ObjKind::Array: {
      auto* a = static_cast<ArrayObject*>(o);
      k += static_cast<char>(a->dtype);
      appendRaw(k, static_cast<uint64_t>(a->shape.size()));
      for (int64_t d : a->shape) appendRaw(k, d);
      switch (a->dtype) {  // the size is implied by the shape
        case DType::Double: k.append(reinterpret_cast<const char*>(a->d.data()), a->d.size() * sizeof(double)); break;
        case DType::Int: k.append(reinterpret_cast<const char*>(a->i.data()), a->i.size() * sizeof(int64_t)); break;
        case DType::Bool: k.append(reinterpret_cast<const char*>(a->b.data()), a->b.size()); break;
      }
      return;
    }
    case ObjKind::Collection: {
      auto& items = static_cast<CollectionObject*>(o)->items;
      appendRaw(k, static_cast<uint64_t>(items.size()));
      for (const Value& x : items) appendKeyAt(k, x, depth + 1);
      return;
    }
    case ObjKind::Table: {
      auto* t = static_cast<TableObject*>(o);
      appendRaw(k, static_cast<uint64_t>(t->size()));
      t->forEach([&](const Value& key, const Value& value) {  // insertion order is observable
        appendKeyAt(k, key, depth + 1);
        appendKeyAt(k, value, depth + 1);
      });
      return;
    }
    case ObjKind::Special: {
      auto* sp = static_cast<SpecialObject*>(o);
      appendStr(sp->layout->name);
      appendRaw(k, static_cast<uint64_t>(sp->fields.size()));
      for (const Value& x : sp->fields) appendKeyAt(k, x, depth + 1);
      return;
    }
    case ObjKind::Error: {
      auto* e = static_cast<ErrorObject*>(o);
      appendStr(e->category);
      appendStr(e->message);
      return;
    }
    case ObjKind::Native: appendRaw(k, static_cast<const void*>(o)); return;  // no readable contents
  }
}

}  // namespace

void appendValueKey(std::string& key, const Value& v) { appendKeyAt(key, v, 0); }

bool valuesEqual(const Value& a, const Value& b) {
  if (!a.isObject() || !b.isObject()) {  // scalars: no stack needed
    std::vector<Pending> none;
    return equalShallow(a, b, 0, none);
  }
  std::vector<Pending> todo;
  if (!equalShallow(a, b, 0, todo)) return false;
  while (!todo.empty()) {
    const Pending p = todo.back();
    todo.pop_back();
    if (!equalShallow(*p.a, *p.b, p.depth, todo)) return false;
  }
  return true;
}

}  // namespace tg
