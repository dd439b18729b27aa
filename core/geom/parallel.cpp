#include "geom/parallel.h"

#include <algorithm>
#include <exception>
#include <vector>
#if !defined(TG_HAVE_THREADS) || TG_HAVE_THREADS
#include <thread>
#endif

namespace tg::geom {

void parallelFor(int64_t n, int threads, const std::function<void(int64_t, int64_t)>& body) {
  if (n <= 0) return;
#if defined(TG_HAVE_THREADS) && TG_HAVE_THREADS == 0
  threads = 1;
#endif
  const int64_t minChunk = 256;  // below this a thread costs more than it saves
  int64_t chunks = std::min<int64_t>(threads, (n + minChunk - 1) / minChunk);
  if (chunks <= 1) {
    body(0, n);
    return;
  }
#if !defined(TG_HAVE_THREADS) || TG_HAVE_THREADS
  std::vector<std::exception_ptr> errors(static_cast<size_t>(chunks));
  std::vector<std::thread> pool;
  pool.reserve(static_cast<size_t>(chunks - 1));
  auto run = [&](int64_t c) {
    const int64_t begin = n * c / chunks, end = n * (c + 1) / chunks;
    try {
      body(begin, end);
    } catch (...) {
      errors[static_cast<size_t>(c)] = std::current_exception();
    }
  };
  for (int64_t c = 1; c < chunks; ++c) pool.emplace_back(run, c);
  run(0);
  for (auto& t : pool) t.join();
  for (auto& e : errors)
    if (e) std::rethrow_exception(e);
#endif
}

}  // namespace tg::geom
