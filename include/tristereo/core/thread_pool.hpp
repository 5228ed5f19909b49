// A small std::thread pool that satisfies the executor interface (see executor.hpp).
// The calling thread takes part in the work; items are handed out through one atomic counter.
#pragma once

#include "config.hpp"

#include <atomic>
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
      ++generation_;
    }
    wake_.notify_all();
    work_on(j);
    // Wait until every worker that joined this job has left it.
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [&] { return j.finished.load() == j.count && j.active == 0; });
    job_ = nullptr;
  }

 private:
  struct job {
    void (*run)(const void*, int) = nullptr;
    const void* fn = nullptr;
    int count = 0;
    std::atomic<int> next{0};
    std::atomic<int> finished{0};
    int active = 0;  // workers inside work_on, guarded by mutex_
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
      wake_.wait(lock, [&] { return stopping_ || (job_ != nullptr && generation_ != seen); });
      if (stopping_) return;
      seen = generation_;
      job* j = job_;
      ++j->active;
      lock.unlock();
      work_on(*j);
      lock.lock();
      --j->active;
      done_.notify_all();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable done_;
  job* job_ = nullptr;
  unsigned generation_ = 0;
  bool stopping_ = false;
};

TRISTEREO_NAMESPACE_END
