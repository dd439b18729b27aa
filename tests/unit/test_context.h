// A NativeContext without a VM for unit tests of registry natives, and direct calls of a
// native by its registry key.
#pragma once
#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "object/errors.h"
#include "runtime/native.h"
#include "runtime/registry.h"

namespace tg::testsupport {

// User functions are C++ lambdas (`functions`), output is captured in `out`, and
// parallelFor runs serially but split into `chunks` fixed chunks exactly as the VM splits
// (chunk k = [k*n/T, (k+1)*n/T)), so chunking bugs show up without threads.
class TestContext : public NativeContext {
 public:
  explicit TestContext(int chunks = 1) : chunks_(chunks) {}
  std::map<std::string, std::function<Value(const Value*, int)>> functions;
  std::string out;
  std::string script;
  int calls = 0;  // callByName calls

  Value callByName(std::string_view name, const Value* args, int nargs) override {
    auto it = functions.find(std::string(name));
    if (it == functions.end()) throwError(errc::Runtime, "no function named " + std::string(name));
    ++calls;
    return it->second(args, nargs);
  }
  void write(std::string_view text) override { out += text; }
  std::string scriptPath() const override { return script; }
  int threadCount() const override { return chunks_; }
  void parallelFor(int64_t n, const std::function<void(NativeContext&, int64_t, int64_t)>& body) override {
    const int T = n < chunks_ ? static_cast<int>(n < 1 ? 1 : n) : chunks_;
    for (int k = 0; k < T; ++k) body(*this, n * k / T, n * (k + 1) / T);
  }

 private:
  int chunks_;
};

// Calls the native registered under exactly `key`; a test failure (and none) if absent.
inline Value callKey(const Registry& r, NativeContext& ctx, const std::string& key, std::vector<Value> args) {
  const int k = r.indexOfKey(key);
  if (k < 0) {
    ADD_FAILURE() << "no native " << key;
    return Value();
  }
  return r.functions()[static_cast<size_t>(k)].fn(ctx, args.data(), static_cast<int>(args.size()));
}

// "category: message" of the error that call throws, or "no error".
inline std::string errorOfKey(const Registry& r, NativeContext& ctx, const std::string& key, std::vector<Value> args) {
  try {
    callKey(r, ctx, key, std::move(args));
  } catch (const ThrownError& e) {
    return e.error->category + ": " + e.error->message;
  }
  return "no error";
}

}  // namespace tg::testsupport
