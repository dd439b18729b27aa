#include "object/compare.h"

#include "object/objects.h"

namespace tg {

namespace {

constexpr int kMaxDepth = 256;  // cyclic containers compare unequal instead of overflowing

bool equalAt(const Value& a, const Value& b, int depth);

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

bool equalAt(const Value& a, const Value& b, int depth) {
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
  if (depth > kMaxDepth) return false;
  switch (x->kind) {
    case ObjKind::String:
      return x == y || static_cast<StringObject*>(x)->str == static_cast<StringObject*>(y)->str;
    case ObjKind::Array:
      return arraysEqual(static_cast<ArrayObject*>(x), static_cast<ArrayObject*>(y));
    case ObjKind::Collection: {
      auto& p = static_cast<CollectionObject*>(x)->items;
      auto& q = static_cast<CollectionObject*>(y)->items;
      if (p.size() != q.size()) return false;
      for (size_t k = 0; k < p.size(); ++k) {
        if (!equalAt(p[k], q[k], depth + 1)) return false;
      }
      return true;
    }
    case ObjKind::Table: {
      auto* p = static_cast<TableObject*>(x);
      auto* q = static_cast<TableObject*>(y);
      if (p->size() != q->size()) return false;
      return p->forEach([&](const Value& key, const Value& value) {
        const Value* other = q->find(key);
        return other && equalAt(value, *other, depth + 1);
      });
    }
    case ObjKind::Special: {
      auto* p = static_cast<SpecialObject*>(x);
      auto* q = static_cast<SpecialObject*>(y);
      if (p->layout != q->layout && p->layout->name != q->layout->name) return false;
      if (p->fields.size() != q->fields.size()) return false;
      for (size_t k = 0; k < p->fields.size(); ++k) {
        if (!equalAt(p->fields[k], q->fields[k], depth + 1)) return false;
      }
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

}  // namespace

bool valuesEqual(const Value& a, const Value& b) { return equalAt(a, b, 0); }

}  // namespace tg
