#include "object/heap_account.h"

#include <string>

#include "object/errors.h"

namespace tg::heap {

namespace {
std::atomic<size_t> inUse{0};
std::atomic<size_t> cap{0};
std::atomic<size_t> allocationCap{0};

std::string megabytes(size_t b) { return std::to_string((b + (1u << 20) - 1) >> 20); }
}  // namespace

size_t bytesInUse() { return inUse.load(std::memory_order_relaxed); }
size_t limit() { return cap.load(std::memory_order_relaxed); }
void setLimit(size_t bytes) { cap.store(bytes, std::memory_order_relaxed); }

void charge(size_t n) {
  const size_t now = inUse.fetch_add(n, std::memory_order_relaxed) + n;
  const size_t c = cap.load(std::memory_order_relaxed);
  if (c != 0 && now > c) {
    inUse.fetch_sub(n, std::memory_order_relaxed);
    const auto mb = [](size_t b) { return std::to_string((b + (1u << 20) - 1) >> 20); };
    throwError(errc::Runtime, "out of memory: " + mb(n) + " MB more would pass the heap limit of " +
                                  mb(c) + " MB (" + mb(now - n) + " MB in use)");
  }
}

void discharge(size_t n) { inUse.fetch_sub(n, std::memory_order_relaxed); }

size_t allocationLimit() { return allocationCap.load(std::memory_order_relaxed); }
void setAllocationLimit(size_t bytes) { allocationCap.store(bytes, std::memory_order_relaxed); }

void checkAllocation(size_t bytes) {
  const size_t c = allocationCap.load(std::memory_order_relaxed);
  if (c != 0 && bytes > c)
    throwError(errc::Runtime, "out of memory: a buffer of " + megabytes(bytes) + " MB is larger than the limit of " +
                                  megabytes(c) + " MB");
}

}  // namespace tg::heap
