// Heap memory owned by arrays and native objects, against a limit the host sets, so that
// the Studio can show memory in use and a runaway allocation is a catchable "out of memory"
// tgRuntimeError on every target (natively the address-space cap backs this up; in wasm
// this is the only cap short of the engine's own).
#pragma once
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace tg::heap {

// Bytes currently charged (arrays' element buffers and native objects' byteSize()).
size_t bytesInUse();
// The limit; 0 means none (the default).
size_t limit();
void setLimit(size_t bytes);

// Adds n bytes; throws tgRuntimeError "out of memory" when that passes the limit (the
// bytes stay charged, so the caller's release path stays symmetric).
void charge(size_t n);
void discharge(size_t n);

// The largest single buffer the runtime may ask for (0: no limit, the default). Arrays and
// strings check it before allocating, so a host (the fuzzer, a sandbox) gets a catchable
// tgRuntimeError "out of memory" instead of an allocation the system or a sanitizer
// cannot survive.
size_t allocationLimit();
void setAllocationLimit(size_t bytes);
void checkAllocation(size_t bytes);

}  // namespace tg::heap
