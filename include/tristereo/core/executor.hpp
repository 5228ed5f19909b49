// Executors: how a pipeline spreads independent work items over threads.
//
// An executor is any object with
//     template <class F> void parallel_for(int count, const F& f);
// that calls f(i) once for every i in [0, count), in any order and on any thread, and returns
// when all calls have returned. Work items never share outputs, so results are bit-identical
// for every executor and thread count. serial_executor is the default; thread_pool (in
// thread_pool.hpp) is one std::thread implementation; firmware can pass its own scheduler.
//
// An executor may also report `int concurrency() const`: how many items of one parallel_for
// it runs at the same time. With concurrency n >= 2 the SGM sweeps are split into up to n
// column strips that wait for each other row by row. A strip kept waiting longer than a short
// spin does the row it waits for itself, when no thread has begun it, so an item that starts
// late (its thread descheduled on a loaded machine), or an executor that runs the items one
// after another, costs speed, never progress.
#pragma once

#include "config.hpp"

#include <atomic>
#include <type_traits>
#include <utility>
#if __has_include(<thread>)
#include <thread>
#endif

TRISTEREO_NAMESPACE_BEGIN

struct serial_executor {
  template <class F>
  void parallel_for(int count, const F& f) const {
    for (int i = 0; i < count; ++i) f(i);
  }
  int concurrency() const noexcept { return 1; }
};

namespace detail {
template <class E, class = void>
struct has_concurrency : std::false_type {};
template <class E>
struct has_concurrency<E, std::void_t<decltype(std::declval<const E&>().concurrency())>>
    : std::true_type {};
}  // namespace detail

// concurrency() of an executor that reports it, else 1.
template <class E>
int concurrency_of(const E& executor) noexcept {
  if constexpr (detail::has_concurrency<E>::value) {
    const int n = executor.concurrency();
    return n > 1 ? n : 1;
  } else {
    (void)executor;
    return 1;
  }
}

// Whether counter >= value already.
inline bool reached(const std::atomic<int>& counter, int value) noexcept {
  return counter.load(std::memory_order_acquire) >= value;
}

// Waits until done(): spins briefly (the partner is usually a few microseconds behind), then
// calls help(), which may do the partner's work and says whether it did, and yields when it
// did none, so that an oversubscribed machine still makes progress.
template <class Done, class Help>
void wait_until(const Done& done, const Help& help) noexcept {
  for (int spin = 0; !done();) {
    if (spin < 256) {
      ++spin;
      continue;
    }
    if (help()) continue;
#if __has_include(<thread>)
    std::this_thread::yield();
#endif
  }
}

// Waits until counter >= value, with nothing to help with.
inline void wait_for(const std::atomic<int>& counter, int value) noexcept {
  wait_until([&] { return reached(counter, value); }, [] { return false; });
}

TRISTEREO_NAMESPACE_END
