// Shared helpers of the array-library unit tests (test_array_ops.cpp, test_array_module.cpp):
// the VM-less TestContext and direct calls of registry natives by key prefix.
#pragma once
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "runtime/array_ops.h"
#include "object/errors.h"
#include "runtime/registry.h"
#include "stdlib/stdlib.h"
#include "test_context.h"
#include "object/objects.h"

namespace tg::arraytest {

using testsupport::TestContext;

inline const Registry& arrayRegistry() {
  static const Registry r = [] {
    Registry reg;
    registerArrayModule(reg);
    registerArrayMethods(reg);
    registerLinalgModule(reg);
    registerParallelModule(reg);
    return reg;
  }();
  return r;
}

// The native whose key ("data/array::zeros(string, int) -> array", "array.sum() -> elem")
// starts with `prefix`; the prefix must identify one overload.
inline NativeFn lookup(std::string prefix) {
  if (prefix.find('(') == std::string::npos) prefix += "(";  // "parallel::map" != "parallel::mapArray"
  NativeFn found = nullptr;
  int hits = 0;
  for (const NativeFunction& f : arrayRegistry().functions()) {
    const std::string key = Registry::keyOf(f);
    if (key.rfind(prefix, 0) == 0) {
      found = f.fn;
      ++hits;
    }
  }
  if (hits != 1) throw std::runtime_error("lookup(" + prefix + "): " + std::to_string(hits) + " matches");
  return found;
}

inline Value call(NativeContext& ctx, const std::string& prefix, std::vector<Value> args) {
  return lookup(prefix)(ctx, args.data(), static_cast<int>(args.size()));
}
inline Value call(const std::string& prefix, std::vector<Value> args) {
  TestContext ctx;
  return call(ctx, prefix, std::move(args));
}

// ---- value builders
inline Value D(double x) { return Value::number(x); }
inline Value I(int64_t x) { return Value::integer(x); }
inline Value B(bool x) { return Value::boolean(x); }
inline Value S(const std::string& s) { return makeString(s); }

inline Value darr(std::vector<int64_t> shape, std::vector<double> v) {
  auto a = makeArray(DType::Double, std::move(shape));
  if (static_cast<int64_t>(v.size()) != a->size()) throw std::runtime_error("darr: size mismatch");
  a->d = std::move(v);
  return a.value();
}
inline Value iarr(std::vector<int64_t> shape, std::vector<int64_t> v) {
  auto a = makeArray(DType::Int, std::move(shape));
  if (static_cast<int64_t>(v.size()) != a->size()) throw std::runtime_error("iarr: size mismatch");
  a->i = std::move(v);
  return a.value();
}
inline Value barr(std::vector<int64_t> shape, std::vector<uint8_t> v) {
  auto a = makeArray(DType::Bool, std::move(shape));
  if (static_cast<int64_t>(v.size()) != a->size()) throw std::runtime_error("barr: size mismatch");
  a->b = std::move(v);
  return a.value();
}
inline Value coll(std::vector<Value> items) { return makeCollection(std::move(items)).value(); }

inline ArrayObject& A(const Value& v) {
  if (!v.isKind(ObjKind::Array)) throw std::runtime_error("not an array: " + runtimeTypeName(v));
  return *v.as<ArrayObject>();
}

// Runs f, expecting a ThrownError of `category`; returns its message ("" if none thrown).
template <class F>
std::string errorOf(F&& f, const char* category) {
  try {
    f();
  } catch (const ThrownError& e) {
    EXPECT_EQ(e.error->category, category) << e.error->message;
    return e.error->message;
  }
  ADD_FAILURE() << "expected a " << category;
  return "";
}

}  // namespace tg::arraytest
