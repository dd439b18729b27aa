// libFuzzer target for the .tgb reader (CBOR decoder, Program decoder, verifier), the
// disassembler, and the VM on what they accept. decodeProgram must either return a
// verified Program or throw TgbError; a Program it returns must disassemble, re-encode to
// bytes that decode again, and link and run without crashing the VM, whatever its bytes
// (a tgLang error, a link error or running out of budget or memory is fine). A crash, any
// other exception, a sanitizer report, a leak outside the VM run or a hang is a bug.
//
// The run is bounded: VMOptions::maxTicks (back-edges and calls, natives' callbacks
// included), resume() slices, a small VM stack and frame limit, single allocations capped
// by the allocator (allocator_may_return_null, so they become tgRuntimeError "out of
// memory"), and an interrupt raised once the process holds more than kMemoryCap bytes.
// Program output is discarded. Leak checking is off while the VM runs: a reference cycle
// (a collection holding itself) is never reclaimed, by design (docs/architecture.md).
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <new>
#include <stdexcept>
#include <vector>

#include <sanitizer/allocator_interface.h>
#include <sanitizer/lsan_interface.h>

#include "bytecode/disasm.h"
#include "bytecode/tgb.h"
#include "object/heap_account.h"
#include "runtime/registry.h"
#include "stdlib/stdlib.h"
#include "vm/vm.h"

extern "C" const char* __asan_default_options() {
  return "allocator_may_return_null=1:max_allocation_size_mb=64";
}

namespace {

constexpr size_t kMemoryCap = size_t(512) << 20;
constexpr int64_t kTicks = int64_t(1) << 16;
std::atomic<bool> overMemory{false};

void onMalloc(const volatile void*, size_t) {
  if (__sanitizer_get_current_allocated_bytes() > kMemoryCap)
    overMemory.store(true, std::memory_order_relaxed);
}
void onFree(const volatile void*) {}

// Runs `function` (no arguments, or the args collection for main) in slices.
void runBounded(tg::VM& vm, int function, bool withArgs) {
  std::vector<tg::Value> args;
  if (withArgs) {
    auto c = tg::makeCollection();
    c->items.push_back(tg::makeString("fuzz.tgb"));
    args.push_back(c.value());
  }
  try {
    vm.start(function, std::move(args));
  } catch (const tg::ThrownError&) {
    return;  // e.g. the function takes parameters
  }
  for (int slice = 0; slice < 64; ++slice)
    if (vm.resume(1 << 12) != tg::RunState::Suspended) return;
}

void run(const tg::Program& program) {
  std::shared_ptr<const tg::LinkedProgram> lp;
  try {
    lp = tg::linkProgram(program, tg::standardRegistry());
  } catch (const std::exception&) {
    return;  // an unknown native, a malformed type descriptor, a bad native arity
  }
  overMemory.store(false);
  // Arrays and strings refuse single buffers over 16 MB with a catchable error (a quarter of the 64 MB
  // cap in __asan_default_options, as a growing string may ask for twice its size): ASan's
  // operator new cannot fail softly, so a huge request must never reach it.
  tg::heap::setAllocationLimit(size_t(16) << 20);
  tg::VMOptions vo;
  vo.threads = 1;
  vo.maxFrames = 256;
  vo.stackSlots = 1 << 16;
  vo.maxTicks = kTicks;
  vo.interrupt = &overMemory;
  vo.out = [](std::string_view) {};
  std::unique_ptr<tg::VM> made;
  try {
    made = std::make_unique<tg::VM>(lp, vo);  // globals get their types' defaults: may be huge
  } catch (const std::bad_alloc&) {
    return;
  } catch (const std::length_error&) {
    return;
  } catch (const tg::ThrownError&) {
    return;
  }
  tg::VM& vm = *made;
  runBounded(vm, program.scriptFunction, false);
  if (program.mainFunction >= 0) runBounded(vm, program.mainFunction, program.mainTakesArgs);
  for (const tg::TestProto& t : program.tests) runBounded(vm, t.function, false);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  __sanitizer_install_malloc_and_free_hooks(onMalloc, onFree);
  (void)tg::standardRegistry();  // built once, outside any run
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tg::Program program;
  try {
    program = tg::decodeProgram(data, size);
  } catch (const tg::TgbError&) {
    return 0;
  }
  (void)tg::disassemble(program, true);
  const std::vector<std::uint8_t> again = tg::encodeProgram(program);
  try {
    (void)tg::decodeProgram(again);
  } catch (const tg::TgbError&) {
    std::abort();  // a verified program must survive a round trip
  }
  __lsan_disable();
  run(program);
  __lsan_enable();
  return 0;
}
