// Module "testing": assertions for `test` blocks and scripts. Failures raise tgAssertionError.
#include <cmath>
#include <optional>
#include <string>

#include "object/compare.h"
#include "object/format.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

[[noreturn]] void assertionFailed(const std::string& what, const std::string& detail) {
  throwError(errc::Assertion, what + " failed" + (detail.empty() ? "" : ": " + detail));
}

std::string indexText(const ArrayObject* a, int64_t flat) {
  std::vector<int64_t> idx(a->shape.size());
  for (size_t k = a->shape.size(); k-- > 0;) {
    const int64_t dim = a->shape[k];
    idx[k] = dim ? flat % dim : 0;
    flat = dim ? flat / dim : 0;
  }
  std::string s = "[";
  for (size_t k = 0; k < idx.size(); ++k) {
    if (k) s += ", ";
    s += std::to_string(idx[k]);
  }
  return s + "]";
}

std::string shapeText(const ArrayObject* a) {
  std::string s = "[";
  for (size_t k = 0; k < a->shape.size(); ++k) {
    if (k) s += ",";
    s += std::to_string(a->shape[k]);
  }
  return s + "]";
}

// Why two numbers differ (nullopt if equal). Two ints compare exactly; anything else with
// the tolerance when one is given.
std::optional<std::string> numberDiff(const Value& a, const Value& b, const double* tol) {
  if (a.isInt() && b.isInt()) {
    if (a.asInt() == b.asInt()) return std::nullopt;
    return std::to_string(a.asInt()) + " != " + std::to_string(b.asInt());
  }
  const double x = a.toDouble(), y = b.toDouble();
  if (!tol) {
    if (x == y) return std::nullopt;
    return formatNested(a) + " != " + formatNested(b);
  }
  const double d = std::fabs(x - y);
  if (d <= *tol || x == y) return std::nullopt;  // x == y: equal infinities
  return formatNested(a) + " != " + formatNested(b) + " (|a - b| = " + formatDouble(d) +
         " > tol " + formatDouble(*tol) + ")";
}

// Why a and b differ, or nullopt if they are equal (deeply, numbers with `tol` if given).
std::optional<std::string> valueDiff(const Value& a, const Value& b, const double* tol, int depth) {
  if (a.isNumber() && b.isNumber()) return numberDiff(a, b, tol);
  if (depth < 64 && a.isKind(ObjKind::Array) && b.isKind(ObjKind::Array)) {
    auto* x = a.as<ArrayObject>();
    auto* y = b.as<ArrayObject>();
    if (x->shape != y->shape) return "array shape " + shapeText(x) + " != " + shapeText(y);
    for (int64_t k = 0; k < x->size(); ++k) {
      if (auto why = valueDiff(x->get(k), y->get(k), tol, depth + 1)) {
        return "element " + indexText(x, k) + ": " + *why;
      }
    }
    return std::nullopt;
  }
  if (depth < 64 && a.isKind(ObjKind::Collection) && b.isKind(ObjKind::Collection)) {
    auto& x = a.as<CollectionObject>()->items;
    auto& y = b.as<CollectionObject>()->items;
    if (x.size() != y.size()) {
      return "collection size " + std::to_string(x.size()) + " != " + std::to_string(y.size());
    }
    for (size_t k = 0; k < x.size(); ++k) {
      if (auto why = valueDiff(x[k], y[k], tol, depth + 1)) return "item " + std::to_string(k) + ": " + *why;
    }
    return std::nullopt;
  }
  if (depth < 64 && a.isKind(ObjKind::Table) && b.isKind(ObjKind::Table)) {
    auto* x = a.as<TableObject>();
    auto* y = b.as<TableObject>();
    if (x->size() != y->size()) {
      return "table size " + std::to_string(x->size()) + " != " + std::to_string(y->size());
    }
    std::optional<std::string> diff;
    x->forEach([&](const Value& key, const Value& value) {
      const Value* other = y->find(key);
      if (!other) diff = "key " + formatNested(key) + " missing from the second table";
      else if (auto why = valueDiff(value, *other, tol, depth + 1)) diff = "key " + formatNested(key) + ": " + *why;
      return !diff;
    });
    return diff;
  }
  if (valuesEqual(a, b)) return std::nullopt;
  return formatNested(a) + " != " + formatNested(b);
}

Value tAssertTrue(NativeContext&, Value* a, int n) {
  Args g(a, n, "testing::assertTrue");
  if (!g.boolean(0)) assertionFailed("assertTrue", n > 1 ? g.str(1) : "");
  return Value();
}

Value tAssertFalse(NativeContext&, Value* a, int n) {
  Args g(a, n, "testing::assertFalse");
  if (g.boolean(0)) assertionFailed("assertFalse", n > 1 ? g.str(1) : "");
  return Value();
}

Value tAssertEqual(NativeContext&, Value* a, int n) {
  Args g(a, n, "testing::assertEqual");
  std::optional<std::string> why;
  if (n > 2) {
    const double tol = g.number(2);
    why = valueDiff(g[0], g[1], &tol, 0);
  } else {
    why = valueDiff(g[0], g[1], nullptr, 0);
  }
  if (why) assertionFailed("assertEqual", *why);
  return Value();
}

Value tAssertNotEqual(NativeContext&, Value* a, int n) {
  Args g(a, n, "testing::assertNotEqual");
  if (valuesEqual(g[0], g[1])) assertionFailed("assertNotEqual", "both are " + formatNested(g[0]));
  return Value();
}

Value tAssertNear(NativeContext&, Value* a, int n) {
  Args g(a, n, "testing::assertNear");
  const double x = g.number(0), y = g.number(1), tol = g.number(2);
  const double d = std::fabs(x - y);
  if (!(d <= tol || x == y)) {
    assertionFailed("assertNear", formatDouble(x) + " != " + formatDouble(y) + " (|a - b| = " +
                                      formatDouble(d) + " > tol " + formatDouble(tol) + ")");
  }
  return Value();
}

Value tAssertThrows(NativeContext& ctx, Value* a, int n) {
  Args g(a, n, "testing::assertThrows");
  const std::string category = g.str(0);
  const std::string fn = g.str(1);
  std::string got;
  // A name that resolves to nothing callable must not count as "it threw".
  if (!ctx.hasFunction(fn, 0))
    throwError(errc::Value, "testing::assertThrows: no function '" + fn + "' taking no arguments");
  try {
    ctx.callByName(fn, nullptr, 0);
  } catch (const ThrownError& e) {
    if (e.error->category == errc::Interrupt) throw;
    if (category.empty() || e.error->category == category) return Value();
    got = e.error->category + " (" + e.error->message + ")";
  }
  const std::string expected = category.empty() ? "an error" : category;
  if (got.empty()) assertionFailed("assertThrows", fn + "() did not throw " + expected);
  assertionFailed("assertThrows", fn + "() threw " + got + ", expected " + expected);
}

Value tFail(NativeContext&, Value* a, int n) {
  assertionFailed("fail", n > 0 ? Args(a, n, "testing::fail").str(0) : "");
}

}  // namespace

void registerTestingModule(Registry& r) {
  r.addModule("testing", "Assertions for test blocks; failures raise tgAssertionError.");
  native::addFunctions(r, "testing", {
      {"assertTrue", "(bool) -> none", tAssertTrue, "Fails unless the condition is true."},
      {"assertTrue", "(bool, string) -> none", tAssertTrue, "Fails with the message unless the condition is true."},
      {"assertFalse", "(bool) -> none", tAssertFalse, "Fails unless the condition is false."},
      {"assertFalse", "(bool, string) -> none", tAssertFalse, "Fails with the message unless the condition is false."},
      {"assertEqual", "(any, any) -> none", tAssertEqual,
       "Fails unless the values are deeply equal (1 == 1.0; arrays by shape and elements)."},
      {"assertEqual", "(any, any, double) -> none", tAssertEqual,
       "assertEqual(a, b, tol): as assertEqual, doubles (also inside arrays/collections) within tol."},
      {"assertNotEqual", "(any, any) -> none", tAssertNotEqual, "Fails if the values are deeply equal."},
      {"assertNear", "(double, double, double) -> none", tAssertNear, "assertNear(a, b, tol): fails unless |a - b| <= tol."},
      {"assertThrows", "(string, string) -> none", tAssertThrows,
       "assertThrows(category, fn): calls the zero-argument function fn; fails unless it raises category (\"\" = any)."},
      {"fail", "(string) -> none", tFail, "Fails unconditionally with the message."},
  });
}

}  // namespace tg
