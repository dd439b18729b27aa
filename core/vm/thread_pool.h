// A process-wide pool of worker threads for parfor and parallel:: (created on first use,
// grown on demand). run(n, job) calls job(0..n-1), job(0) on the calling thread, and
// returns when all are done. Work is split by the caller into fixed chunks, so which
// thread runs a chunk never changes a result.
#pragma once
#include <functional>

namespace tg {

void runOnPool(int n, const std::function<void(int)>& job);

}  // namespace tg
