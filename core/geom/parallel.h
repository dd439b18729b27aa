// A static-chunk parallel loop for the geometry kernels. Each index is handled by exactly
// one call, and callers write only their own output slots, so results do not depend on the
// thread count. Without threads (the wasm build, TG_HAVE_THREADS=0) it runs serially.
#pragma once
#include <cstdint>
#include <functional>

namespace tg::geom {

// Calls body(begin, end) over consecutive chunks covering [0, n), on up to `threads`
// threads (threads <= 1: on the calling thread). The first exception thrown by any chunk
// (in chunk order) is rethrown after every thread has finished.
void parallelFor(int64_t n, int threads, const std::function<void(int64_t, int64_t)>& body);

}  // namespace tg::geom
