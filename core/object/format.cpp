// Printed forms of values. Arrays always print as a summary; containers quote strings.
#include "object/format.h"

#include <cstdlib>
#include <cmath>
#include <cstdio>
#include <vector>

#include "object/errors.h"
#include "object/nesting_limit.h"
#include "util/string_escape.h"
#include "object/objects.h"

namespace tg {

std::string formatDouble(double d) {
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d < 0 ? "-inf" : "inf";
  if (d == 0.0) return std::signbit(d) ? "-0" : "0";
  // Shortest digits that round-trip (as std::to_chars would give, but Emscripten 3.1.6 has
  // no floating-point to_chars), laid out like Python's repr: positional for exponents in
  // [-4, 16), scientific otherwise; integral values without ".0".
  char buf[64];
  int prec = 1;
  for (; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof buf, "%.*e", prec - 1, d);
    if (std::strtod(buf, nullptr) == d) break;
  }
  // buf = [-]D.DDDDe[+-]XX
  std::string s(buf);
  bool neg = s[0] == '-';
  if (neg) s.erase(0, 1);
  size_t e = s.find('e');
  int exp = std::atoi(s.c_str() + e + 1);
  std::string digits;
  for (size_t i = 0; i < e; ++i)
    if (s[i] != '.') digits += s[i];
  while (digits.size() > 1 && digits.back() == '0') digits.pop_back();
  std::string out;
  if (exp >= -4 && exp < 16) {
    if (exp < 0) {
      out = "0." + std::string(static_cast<size_t>(-exp - 1), '0') + digits;
    } else if (static_cast<int>(digits.size()) <= exp + 1) {
      out = digits + std::string(static_cast<size_t>(exp + 1 - static_cast<int>(digits.size())), '0');
    } else {
      out = digits.substr(0, static_cast<size_t>(exp + 1)) + "." + digits.substr(static_cast<size_t>(exp + 1));
    }
  } else {
    out = digits.substr(0, 1);
    if (digits.size() > 1) out += "." + digits.substr(1);
    char eb[16];
    std::snprintf(eb, sizeof eb, "e%c%02d", exp < 0 ? '-' : '+', exp < 0 ? -exp : exp);
    out += eb;
  }
  return neg ? "-" + out : out;
}

namespace {

// Containers currently being printed on this thread (cycle guard). Printing recurses once
// per level; past maxPrintDepth() it raises a tgRuntimeError rather than overflow the C++
// stack (about 200 bytes per level natively; V8's ~1 MB holding wasm frames is the tight one).
thread_local std::vector<const Object*> tActive;

struct ActiveGuard {
  explicit ActiveGuard(const Object* o) {
    if (tActive.size() >= maxPrintDepth()) {
      throwError(errc::Runtime, "nesting too deep to print (more than " + std::to_string(maxPrintDepth()) +
                                    " levels)");
    }
    tActive.push_back(o);
  }
  ~ActiveGuard() { tActive.pop_back(); }
};

bool isActive(const Object* o) {
  for (const Object* a : tActive) {
    if (a == o) return true;
  }
  return false;
}

void appendValue(std::string& out, const Value& v, bool nested);

void appendObject(std::string& out, Object* o, bool nested) {
  switch (o->kind) {
    case ObjKind::String: {
      const std::string& s = static_cast<StringObject*>(o)->str;
      if (nested) appendQuoted(out, s);
      else out += s;
      return;
    }
    case ObjKind::Array: {
      auto* a = static_cast<ArrayObject*>(o);
      out += "array{dtype=";
      out += dtypeName(a->dtype);
      out += ", shape=[";
      for (size_t k = 0; k < a->shape.size(); ++k) {
        if (k) out += ',';
        out += std::to_string(a->shape[k]);
      }
      out += "], size=";
      out += std::to_string(a->size());
      out += '}';
      return;
    }
    case ObjKind::Collection: {
      if (isActive(o)) { out += "[...]"; return; }
      ActiveGuard guard(o);
      auto* c = static_cast<CollectionObject*>(o);
      out += '[';
      for (size_t k = 0; k < c->items.size(); ++k) {
        if (k) out += ", ";
        appendValue(out, c->items[k], true);
      }
      out += ']';
      return;
    }
    case ObjKind::Table: {
      if (isActive(o)) { out += "{...}"; return; }
      ActiveGuard guard(o);
      auto* t = static_cast<TableObject*>(o);
      out += '{';
      bool first = true;
      t->forEach([&](const Value& key, const Value& value) {
        if (!first) out += ", ";
        first = false;
        appendValue(out, key, true);
        out += ": ";
        appendValue(out, value, true);
      });
      out += '}';
      return;
    }
    case ObjKind::Special: {
      auto* s = static_cast<SpecialObject*>(o);
      out += s->layout->name;
      if (isActive(o)) { out += "{...}"; return; }
      ActiveGuard guard(o);
      out += '{';
      for (size_t k = 0; k < s->fields.size(); ++k) {
        if (k) out += ", ";
        if (k < s->layout->fieldNames.size()) out += s->layout->fieldNames[k];
        out += '=';
        appendValue(out, s->fields[k], true);
      }
      out += '}';
      return;
    }
    case ObjKind::Error: {
      auto* e = static_cast<ErrorObject*>(o);
      out += e->category;
      out += ": ";
      out += e->message;
      return;
    }
    case ObjKind::Native:
      out += static_cast<NativeObject*>(o)->describe();
      return;
  }
}

void appendValue(std::string& out, const Value& v, bool nested) {
  switch (v.type()) {
    case ValueType::None: out += "none"; return;
    case ValueType::Bool: out += v.asBool() ? "true" : "false"; return;
    case ValueType::Int: out += std::to_string(v.asInt()); return;
    case ValueType::Double: out += formatDouble(v.asDouble()); return;
    case ValueType::Object: appendObject(out, v.asObject(), nested); return;
  }
}

}  // namespace

namespace {
size_t gMaxPrintDepth = kMaxPrintDepth;
}  // namespace

size_t maxPrintDepth() { return gMaxPrintDepth; }
void setMaxPrintDepth(size_t levels) { gMaxPrintDepth = levels; }

std::string formatValue(const Value& v) {
  std::string out;
  appendValue(out, v, false);
  return out;
}

std::string formatNested(const Value& v) {
  std::string out;
  appendValue(out, v, true);
  return out;
}

}  // namespace tg
