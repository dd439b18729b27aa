// Growing large buffers without a page fault per 4 KiB.
//
// Big arrays, collections and tables are filled right after they are allocated, so on
// Linux every fresh 4 KiB page costs a (paravirtualised, expensive) page fault. Asking for
// transparent huge pages on the 2 MiB-aligned interior of a big buffer cuts that 512-fold,
// as NumPy does for its arrays. Elsewhere (wasm, macOS) the hint is a no-op.
#pragma once
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <utility>
#include <vector>

#include "object/heap_account.h"

#if defined(__linux__) && !defined(__EMSCRIPTEN__)
#include <sys/mman.h>
#define TG_HUGEPAGE_HINT 1
#endif

namespace tg {

inline void adviseHugePages(const void* data, size_t bytes) {
#ifdef TG_HUGEPAGE_HINT
  constexpr uintptr_t kHuge = uintptr_t{2} << 20;
  if (bytes < 2 * kHuge) return;
  const auto p = reinterpret_cast<uintptr_t>(data);
  const uintptr_t lo = (p + kHuge - 1) & ~(kHuge - 1);
  const uintptr_t hi = (p + bytes) & ~(kHuge - 1);
  if (hi > lo) (void)madvise(reinterpret_cast<void*>(lo), hi - lo, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

// v.reserve(n), with the huge-page hint given before any element is moved in (a page the
// move touches first would already be a small one).
template <class T>
void reserveHuge(std::vector<T>& v, size_t n) {
  if (n <= v.capacity()) return;
  heap::checkAllocation(n > SIZE_MAX / sizeof(T) ? SIZE_MAX : n * sizeof(T));
  std::vector<T> fresh;
  fresh.reserve(n);
  adviseHugePages(fresh.data(), n * sizeof(T));
  fresh.insert(fresh.end(), std::make_move_iterator(v.begin()), std::make_move_iterator(v.end()));
  v.swap(fresh);
}

// v.push_back(x), doubling the capacity through reserveHuge when it is full.
// (x may alias an element of v: it is moved out before the buffer is reallocated.)
template <class T>
[[gnu::noinline]] void growAndPushBack(std::vector<T>& v, T item) {
  reserveHuge(v, v.empty() ? 8 : v.size() * 2);
  v.push_back(std::move(item));
}
template <class T, class U>
inline void pushBackHuge(std::vector<T>& v, U&& x) {
  if (v.size() < v.capacity()) v.push_back(std::forward<U>(x));
  else growAndPushBack(v, T(std::forward<U>(x)));
}

}  // namespace tg
