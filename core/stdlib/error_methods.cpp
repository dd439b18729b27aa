// Methods on error values (bound by `catch NAME as e`).
#include "object/format.h"
#include "stdlib/native_util.h"
#include "stdlib/stdlib.h"

namespace tg {

namespace {

using native::Args;

Value eCategory(NativeContext&, Value* a, int n) {
  return makeString(Args(a, n, "error.category", true).error(0)->category);
}

Value eMessage(NativeContext&, Value* a, int n) {
  return makeString(Args(a, n, "error.message", true).error(0)->message);
}

Value eToString(NativeContext&, Value* a, int n) {
  Args g(a, n, "error.toString", true);
  g.error(0);
  return makeString(formatValue(g[0]));
}

Value eTrace(NativeContext&, Value* a, int n) {
  const ErrorObject* e = Args(a, n, "error.trace", true).error(0);
  auto out = makeCollection();
  for (const auto& f : e->trace) {
    std::string s = f.function;
    if (!f.file.empty()) {
      s += " (" + f.file + ":" + std::to_string(f.line) + ":" + std::to_string(f.col) + ")";
    }
    out->items.push_back(makeString(std::move(s)));
  }
  return out.value();
}

}  // namespace

void registerErrorMethods(Registry& r) {
  native::addMethods(r, "error", {
      {"category", "() -> string", eCategory, "The error category (\"tgBoundsError\", ...)."},
      {"message", "() -> string", eMessage, "The error message."},
      {"toString", "() -> string", eToString, "\"category: message\"."},
      {"trace", "() -> collection", eTrace, "Stack frames as \"function (file:line:col)\", innermost first."},
  });
}

}  // namespace tg
