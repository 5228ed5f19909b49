// Executors that leave SGM strips without a thread of their own, and helpers, for the thread
// tests.
#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include <tristereo/core/image.hpp>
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

// A thread pool whose item `held` begins only once every other item has returned: its thread
// as if the host had descheduled it for the whole sweep. After 10 s it begins anyway and sets
// timed_out (the other items waited for it: no strip did its rows).
struct held_back {
  tristereo::thread_pool& pool;
  int held;
  bool timed_out = false;
  int concurrency() const noexcept { return pool.concurrency(); }
  template <class F>
  void parallel_for(int count, const F& f) {
    std::atomic<int> returned{0};
    pool.parallel_for(count, [&](int i) {
      if (i == held) {
        const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
        while (returned.load() < count - 1) {
          if (std::chrono::steady_clock::now() > until) {
            timed_out = true;
            break;
          }
          std::this_thread::yield();
        }
      }
      current_item = i;
      f(i);
      current_item = -1;
      if (i != held) returned.fetch_add(1);
    });
  }
};

// Runs f() (which must not throw: no REQUIRE inside), and ends the program with a message if
// it has not returned within 60 s: a strip that waited for a row nobody does would wait for ever.
template <class F>
void finish_within_a_minute(const char* what, const F& f) {
  std::atomic<bool> finished{false};
  std::thread watchdog([&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (!finished.load() && std::chrono::steady_clock::now() < until)
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    if (finished.load()) return;
    std::fprintf(stderr, "%s: did not finish in 60 s\n", what);
    std::_Exit(1);
  });
  f();
  finished.store(true);
  watchdog.join();
}

// NaN in every pixel (the rows' padding, which compute() never writes, left as it is), so that
// a run that leaves pixels unwritten cannot pass on the run before's output.
inline void poison(tristereo::image<float>& img) {
  for (int y = 0; y < img.height(); ++y)
    std::fill(img.row(y), img.row(y) + img.width(), std::nanf(""));
}

}  // namespace tristereo_test
