#include "vm/thread_pool.h"

#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace tg {
namespace {

class ThreadPool {
 public:
  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    wake_.notify_all();
    for (std::thread& t : threads_) t.join();
  }

  void run(int n, const std::function<void(int)>& job) {
    std::lock_guard<std::mutex> serial(runMutex_);  // one parallel region at a time
    ensure(n - 1);
    {
      std::lock_guard<std::mutex> lock(m_);
      job_ = &job;
      next_ = 1;
      count_ = n;
      pending_ = n - 1;
      ++generation_;
    }
    wake_.notify_all();
    job(0);
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return pending_ == 0; });
    job_ = nullptr;
  }

 private:
  void ensure(int workers) {
    while (static_cast<int>(threads_.size()) < workers) threads_.emplace_back([this] { loop(); });
  }

  void loop() {
    unsigned long seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return stop_ || (generation_ != seen && next_ < count_); });
      if (stop_) return;
      if (next_ >= count_) {
        seen = generation_;
        continue;
      }
      int k = next_++;
      const std::function<void(int)>* job = job_;
      lock.unlock();
      (*job)(k);
      lock.lock();
      if (--pending_ == 0) done_.notify_all();
    }
  }

  std::mutex runMutex_;
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* job_ = nullptr;
  int next_ = 0, count_ = 0, pending_ = 0;
  unsigned long generation_ = 0;
  bool stop_ = false;
};

}  // namespace

void runOnPool(int n, const std::function<void(int)>& job) {
  if (n <= 1) {
    if (n == 1) job(0);
    return;
  }
  static ThreadPool pool;
  pool.run(n, job);
}

}  // namespace tg
