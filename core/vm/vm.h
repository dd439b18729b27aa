// tgVM: links a Program against the runtime registry and runs it.
//
// The VM is a stack machine with a fixed locals window per call frame (locals first, the
// operand stack above them) in one contiguous Value array. It can run to completion or in
// slices (resume(budget)) and polls an interrupt flag, so a host (the browser worker) can
// keep responding and stop a runaway script.
#pragma once
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "bytecode/bytecode.h"
#include "types/types.h"
#include "runtime/native.h"
#include "object/errors.h"
#include "runtime/registry.h"
#include "object/objects.h"

namespace tg {

// A Program bound to one registry: natives resolved to function pointers, type descriptors
// parsed, special layouts built. Immutable once linked and shared by worker VMs.
struct LinkedProgram {
  Program program;
  const Registry* registry = nullptr;
  std::vector<NativeFn> natives;
  // Per native index: whether the fast path runs it inline in its common case
  // (vm/fast_path.cpp); set by linkProgram from the registry function's receiver and name.
  enum class Inline : uint8_t { None, CollectionAppend, CollectionSize };
  std::vector<Inline> inlineNatives;
  std::vector<Value> constValues;  // the constant pool as Values (strings made once)
  std::vector<Type> types;
  std::vector<std::shared_ptr<const SpecialLayout>> layouts;
  std::vector<Type> globalTypes;
  std::vector<std::vector<Type>> functionParamTypes;  // per function, parsed paramTypes (Any if absent)
  std::vector<std::vector<Type>> specialFieldTypes;
  std::unordered_map<std::string, std::vector<int>> functionsByName;   // proto name -> indices
  // Registry methods by "recv.name", with their parsed parameter types, for CALL_METHOD on
  // a receiver of runtime type. Built on the first such call (thread-safe: workers share
  // the program): parsing every registry signature at link time was a fifth of the
  // start-up of a short script, which rarely makes a dynamic method call.
  struct MethodIndex {
    std::unordered_map<std::string, std::vector<int>> byKey;  // "recv.name" -> registry idx
    std::vector<std::vector<Type>> params;                    // per registry function
    std::vector<bool> variadic;
  };
  const MethodIndex& methodIndex() const;

 private:
  mutable std::once_flag methodIndexOnce_;
  mutable std::unique_ptr<const MethodIndex> methodIndex_;
};

// The registry's answer to "is this bare type name a library type?", for parsing type strings.
NativeTypeTest nativeTypeTest(const Registry& r);

// Throws std::runtime_error naming the first native the registry lacks.
std::shared_ptr<const LinkedProgram> linkProgram(Program p, const Registry& r);

enum class RunState { Suspended, Finished, Failed };

struct VMOptions {
  int threads = 1;                 // parfor / parallel:: worker count
  int maxFrames = 10000;           // deeper recursion raises "stack overflow"
  size_t stackSlots = 1 << 20;     // Values in the stack (locals + operands)
  std::function<void(std::string_view)> out;  // program stdout (default: std::cout)
  std::function<void(std::string_view)> err;  // natives' warnings (default: std::cerr)
  std::string scriptPath;
  std::atomic<bool>* interrupt = nullptr;     // host-owned stop flag, polled at back-edges
  // When > 0: back-edges and calls (the unit of resume()'s budget) after which the run
  // raises tgInterrupt "tick limit reached", counted over every execute() of this VM,
  // natives' callbacks included (for untrusted programs, e.g. the fuzzer).
  int64_t maxTicks = 0;
  // Count the calls of each native and the wall time spent in them (inclusive of any
  // callbacks into the VM); see VM::nativeTimes. Costs two clock reads per native call.
  bool profileNatives = false;
};

// Per native index of the LinkedProgram: calls and nanoseconds inside (profileNatives).
struct NativeTime {
  int64_t calls = 0;
  int64_t ns = 0;
};

struct FastRegs;  // vm/interpreter_support.h

class VM final : public NativeContext {
 public:
  VM(std::shared_ptr<const LinkedProgram> prog, VMOptions opts);
  ~VM() override;

  // Run a function to completion (used for the script, main, tests). Throws ThrownError
  // for an uncaught tgLang error.
  Value call(int function, std::vector<Value> args);

  // Sliced execution of one function: start(), then resume() until it is not Suspended.
  void start(int function, std::vector<Value> args);
  RunState resume(int64_t budget);
  // Budget the resume() calls have used so far (a host's "ticks run"; 4096 at a time).
  int64_t slicedTicks() const { return slicedTicks_; }
  Value result() const { return result_; }
  const Ref<ErrorObject>& error() const { return error_; }

  // REPL: swap in a re-compiled program; globals are kept by slot (new ones appended).
  void replaceProgram(std::shared_ptr<const LinkedProgram> prog);
  const LinkedProgram& linked() const { return *prog_; }
  std::vector<Value>& globals() { return *globals_; }

  void flushOutput();
  // Printed text not yet handed to opts.out (a crash handler writes it before dying).
  const std::string& pendingOutput() const { return outBuf_; }
  // VMOptions.profileNatives: per native index, on this VM's thread (parfor workers' calls
  // are not counted); empty when profiling is off.
  const std::vector<NativeTime>& nativeTimes() const { return nativeTimes_; }

  // NativeContext
  Value callByName(std::string_view name, const Value* args, int nargs) override;
  FunctionRef resolveFunction(std::string_view name, const Value* args, int nargs) override;
  Value callFunction(const FunctionRef& f, std::string_view name, const Value* args, int nargs) override;
  bool hasFunction(std::string_view name, int nargs) const override;
  void write(std::string_view text) override;
  void warn(std::string_view text) override;
  std::string scriptPath() const override { return opts_.scriptPath; }
  int threadCount() const override { return opts_.threads; }
  void parallelFor(int64_t n,
                   const std::function<void(NativeContext&, int64_t, int64_t)>& body) override;

  // Source location "file:line:col" of a trace frame, and a printable stack trace.
  static std::string formatError(const ErrorObject& e, const Program& p);

 private:
  struct Frame {
    const FunctionProto* proto;
    const int32_t* code;
    const int32_t* ip;
    Value* base;
    int function;
    std::string* cacheKey;  // cached functions: key to store the result under (owned)
  };
  struct Handler {
    size_t frame;
    Value* sp;
    const int32_t* target;
  };

  VM(std::shared_ptr<const LinkedProgram> prog, VMOptions opts,
     std::shared_ptr<std::vector<Value>> sharedGlobals, bool worker);

  void initGlobals();
  void pushFrame(int function, Value* base, int nargs);
  // Runs until the frame count drops to `entryDepth` (returns true) or the budget runs
  // out (returns false; only when budgeted).
  bool execute(size_t entryDepth, int64_t* budget);
  // The fast path (vm/fast_path.cpp): true when it handed back an opcode of its own for
  // execute() to run in full, false when it stopped at an opcode that is not its own.
  bool runFastPath(FastRegs& regs, size_t entryDepth);
  static constexpr int64_t kCallSlice = int64_t{1} << 20;  // budget per execute() entry in call() under wasm
  static constexpr size_t kStackMinSlots = size_t{1} << 12;  // the smallest stack (64 KiB)
  static constexpr size_t kStackChunk = size_t{1} << 8;       // slots zeroed up front (4 KiB: one page)
  // A native calling back into the VM (callByName, callbacks) nests another execute()
  // on the C++ stack, which maxFrames does not bound (one tgLang frame per level): past
  // this depth it is a "stack overflow" error, not a crash (SIGSEGV natively; under V8
  // its own stack limit, ~1 MB in Node and in workers, which unwinds wasm without its
  // clean-up). Measured under Node's default stack: parallel::map recursing failed at
  // 390 levels once V8 had optimised the interpreter loop (larger frames), so 200.
#ifdef __EMSCRIPTEN__
  static constexpr int kMaxNativeDepth = 200;
#else
  static constexpr int kMaxNativeDepth = 2000;
#endif
  int nativeDepth_ = 0;
  bool handleError(ThrownError& e, size_t entryDepth, Value*& sp);
  void captureTrace(ErrorObject& e);
  Value invokeFromNative(int function, const Value* args, int nargs, bool convert = false);
  int resolveByName(std::string_view name, const Value* args, int nargs) const;
  void runParfor(int function, int64_t lo, int64_t hi, bool inclusive, int64_t step, const Value* caps, int ncap);
  Value defaultValue(const Type& t) const;
  Value checkType(Value v, const Type& t) const;
  Value callMethodDynamic(const std::string& name, Value* args, int nargs);
  std::string cacheKeyOf(const Value* args, int n) const;

  std::shared_ptr<const LinkedProgram> prog_;
  VMOptions opts_;
  // The stack is reserved at full size (opts_.stackSlots) but zeroed in chunks as frames
  // reach them: all-zero bytes are `none` Values, and a page nobody zeroed or touched is
  // never committed (natively, and in V8's wasm memory), so a short script costs a few
  // pages instead of 16 MiB. Slots in [stack_, stackEnd_) are valid Values; the frame
  // checks compare against stackEnd_ and call growStack() before reporting an overflow.
  Value* stack_ = nullptr;
  Value* stackEnd_;
  Value* stackLimit_;  // end of the reservation
  bool growStack(const Value* need);
  // The one frame check: a call of fp with its locals at base fits when the frame count is
  // below the limit and the callee's locals and operand stack end inside the stack, zeroed
  // up to there (grown if need be). The fast path asks without growing and hands back.
  static constexpr int kFrameSlack = 8;  // slots a native called from the frame may push
  const Value* frameEnd(const FunctionProto& fp, const Value* base) const {
    return base + fp.numLocals + fp.maxStack + kFrameSlack;
  }
  bool frameFitsNow(const FunctionProto& fp, const Value* base) const {
    return static_cast<int>(frames_.size()) < opts_.maxFrames && frameEnd(fp, base) <= stackEnd_;
  }
  bool frameFits(const FunctionProto& fp, const Value* base) {
    return static_cast<int>(frames_.size()) < opts_.maxFrames &&
           (frameEnd(fp, base) <= stackEnd_ || growStack(frameEnd(fp, base)));
  }
  [[noreturn]] void stackOverflow() const;
  Value* sp_;  // synced with the interpreter's register at calls into natives
  // Fixed-capacity frame stack (maxFrames is checked before every push): a std::vector's
  // out-of-line push_back showed up in call-heavy profiles.
  class FrameStack {
   public:
    void reserve(size_t n) {
      data_.reset(new Frame[n]);
      cap_ = n;
    }
    size_t size() const { return n_; }
    bool empty() const { return n_ == 0; }
    Frame& back() { return data_[n_ - 1]; }
    Frame& operator[](size_t i) { return data_[i]; }
    const Frame& operator[](size_t i) const { return data_[i]; }
    void push_back(const Frame& f) { data_[n_++] = f; }
    void pop_back() { --n_; }
    void resize(size_t n) { n_ = n; }  // shrink only

   private:
    std::unique_ptr<Frame[]> data_;
    size_t n_ = 0, cap_ = 0;
  };
  FrameStack frames_;
  std::vector<Handler> handlers_;
  std::shared_ptr<std::vector<Value>> globals_;
  std::vector<std::unordered_map<std::string, Value>> caches_;
  std::string outBuf_;
  bool worker_ = false;
  // parallelFor running its iterations on this VM itself (1 thread, wasm): global stores
  // fail as on a worker, so the rule does not depend on the thread count
  int serialParallel_ = 0;
  // Inside a parallel iteration (on a worker, or serially on this VM): globals are read-only.
  bool inParallelIteration() const { return worker_ || serialParallel_ != 0; }
  Value result_;
  Ref<ErrorObject> error_;
  size_t sliceDepth_ = 0;
  int64_t ticksUsed_ = 0;  // towards opts_.maxTicks
  int64_t slicedTicks_ = 0;
  std::vector<NativeTime> nativeTimes_;  // profileNatives
  Value callNativeProfiled(int k, Value* args, int n);
};

}  // namespace tg
