// Executors that leave SGM strips without a thread of their own, for the thread tests.
#pragma once

#include <atomic>
#include <chrono>
#include <thread>

#include <tristereo/core/thread_pool.hpp>

namespace tristereo_test {

inline thread_local int current_item = -1;  // the item of a parallel_for this thread is in

// Says it runs `strips` items at once, but runs them one after another on the calling thread,
// in order or in reverse: a strip then finishes only by doing the other strips' rows itself.
struct one_after_another {
  int strips;
  bool reverse;
  int concurrency() const noexcept { return strips; }
  template <class F>
  void parallel_for(int count, const F& f) const {
    for (int k = 0; k < count; ++k) {
      current_item = reverse ? count - 1 - k : k;
      f(current_item);
    }
    current_item = -1;
  }
};

// A thread pool whose item `held` begins only once every other item has returned (10 s at
// most): its thread as if the host had descheduled it for the whole sweep.
struct held_back {
  tristereo::thread_pool& pool;
  int held;
  int concurrency() const noexcept { return pool.concurrency(); }
  template <class F>
  void parallel_for(int count, const F& f) {
    std::atomic<int> returned{0};
    pool.parallel_for(count, [&](int i) {
      if (i == held) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (returned.load() < count - 1 && std::chrono::steady_clock::now() < until) std::this_thread::yield();
      }
      current_item = i;
      f(i);
      current_item = -1;
      if (i != held) returned.fetch_add(1);
    });
  }
};

}  // namespace tristereo_test
