// The interface natives see while they run: output, host facts, and calling back into
// tgLang code (parallel::map and friends take functions by name).
#pragma once
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "object/value.h"

namespace tg {

class NativeContext {
 public:
  virtual ~NativeContext() = default;
  // Call a user function by name (resolved by exact arity; overloads by runtime types).
  virtual Value callByName(std::string_view name, const Value* args, int nargs) = 0;
  // A user function chosen once for a call site: parallel::map resolves its function from
  // the first item and calls it for every item without a name lookup or an allocation.
  // A name with several overloads of that arity stays unresolved (index -1), and each call
  // resolves by its own runtime types, as callByName does.
  struct FunctionRef {
    int index = -1;
  };
  virtual FunctionRef resolveFunction(std::string_view name, const Value* args, int nargs) {
    (void)name;
    (void)args;
    (void)nargs;
    return {};
  }
  virtual Value callFunction(const FunctionRef& f, std::string_view name, const Value* args, int nargs) {
    (void)f;
    return callByName(name, args, nargs);
  }
  // Whether a user function of that name takes `nargs` arguments (hosts without user code
  // may keep the default).
  virtual bool hasFunction(std::string_view name, int nargs) const {
    (void)name;
    (void)nargs;
    return true;
  }
  virtual void write(std::string_view text) = 0;  // the program's stdout
  // A warning for stderr (a mesh loaded with repairs): after the stdout written so far.
  virtual void warn(std::string_view text) { (void)text; }
  virtual std::string scriptPath() const = 0;     // "" in the REPL
  virtual int threadCount() const = 0;            // 1 in wasm
  // Run body(ctx, begin, end) over [0, n) split into threadCount() fixed, contiguous
  // chunks (chunk k gets indices [k*n/T, (k+1)*n/T)); each chunk gets its own context
  // so that callbacks run on a worker VM. Results must be written to per-index slots,
  // never appended, so output is identical for any thread count.
  virtual void parallelFor(int64_t n,
                           const std::function<void(NativeContext&, int64_t, int64_t)>& body) = 0;
};

using NativeFn = Value (*)(NativeContext& ctx, Value* args, int nargs);

}  // namespace tg
