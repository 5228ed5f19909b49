// Executors: how a pipeline spreads independent work items over threads.
//
// An executor is any object with
//     template <class F> void parallel_for(int count, const F& f);
// that calls f(i) once for every i in [0, count), in any order and on any thread, and returns
// when all calls have returned. Work items never share outputs, so results are bit-identical
// for every executor and thread count. serial_executor is the default; thread_pool (in
// thread_pool.hpp) is one std::thread implementation; firmware can pass its own scheduler.
#pragma once

namespace tristereo {

struct serial_executor {
  template <class F>
  void parallel_for(int count, const F& f) const {
    for (int i = 0; i < count; ++i) f(i);
  }
  int concurrency() const noexcept { return 1; }
};

}  // namespace tristereo
