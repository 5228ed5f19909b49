// A small std::thread pool that satisfies the executor interface (see executor.hpp).
// The calling thread takes part in the work; items are handed out through one atomic counter.
// Between jobs the workers, and the caller at a job's end, spin for up to 100 us before they
// sleep: a pipeline runs several parallel_fors back to back (census passes, then the sweeps),
// and a thread woken through the condition variable joins tens of microseconds late.
#pragma once

#include "config.hpp"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

TRISTEREO_NAMESPACE_BEGIN

class thread_pool {
 public:
  // threads: total number of threads working on a parallel_for, the caller included.
  explicit thread_pool(int threads) {
    const int workers = threads > 1 ? threads - 1 : 0;
    workers_.reserve(static_cast<std::size_t>(workers));
    for (int i = 0; i < workers; ++i) workers_.emplace_back([this] { worker_loop(); });
  }
  thread_pool(const thread_pool&) = delete;
  thread_pool& operator=(const thread_pool&) = delete;
  ~thread_pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    for (auto& t : workers_) t.join();
  }

  int concurrency() const noexcept { return static_cast<int>(workers_.size()) + 1; }

  template <class F>
  void parallel_for(int count, const F& f) {
    if (count <= 0) return;
    if (workers_.empty() || count == 1) {
      for (int i = 0; i < count; ++i) f(i);
      return;
    }
    job j;
    j.run = [](const void* fn, int i) { (*static_cast<const F*>(fn))(i); };
    j.fn = &f;
    j.count = count;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      job_ = &j;
      generation_.fetch_add(1, std::memory_order_release);
    }
    wake_.notify_all();
    work_on(j);
    // Wait until every worker that joined this job has left it (checked again under the lock,
    // so that no worker joins between the check and job_ = nullptr).
    spin([&] { return j.finished.load() == j.count && j.active.load() == 0; });
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return j.finished.load() == j.count && j.active.load() == 0; });
    job_ = nullptr;
  }

 private:
  struct job {
    void (*run)(const void*, int) = nullptr;
    const void* fn = nullptr;
    int count = 0;
    std::atomic<int> next{0};
    std::atomic<int> finished{0};
    std::atomic<int> active{0};  // workers inside work_on
  };

  static void work_on(job& j) {
    int done = 0;
    for (int i = j.next.fetch_add(1); i < j.count; i = j.next.fetch_add(1)) {
      j.run(j.fn, i);
      ++done;
    }
    j.finished.fetch_add(done);
  }

  void worker_loop() {
    unsigned seen = 0;
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      wake_.wait(lock,
                 [&] { return stopping_ || (job_ != nullptr && generation_.load() != seen); });
      if (stopping_) return;
      seen = generation_.load();
      job* j = job_;
      ++j->active;
      lock.unlock();
      work_on(*j);
      lock.lock();
      --j->active;
      done_.notify_all();
      lock.unlock();
      spin([&] { return generation_.load(std::memory_order_relaxed) != seen; });
      lock.lock();
    }
  }

  // Until done() or 100 us have passed.
  template <class Done>
  static void spin(const Done& done) noexcept {
    const auto until = std::chrono::steady_clock::now() + std::chrono::microseconds(100);
    for (int k = 1; !done(); ++k) {
      if (k % 64 == 0 && std::chrono::steady_clock::now() > until) return;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#elif defined(__aarch64__)
      __asm__ __volatile__("yield");
#endif
    }
  }
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  job* job_ = nullptr;
  std::atomic<unsigned> generation_{0};
  bool stopping_ = false;
};

TRISTEREO_NAMESPACE_END
