// SGM in column strips on several threads (the [threads] tests, run under TSan by `make
// check-threads`): S equals the reference wherever the borders go and whichever strip's thread
// starts late or never (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "executors.hpp"
#include "reference/random.hpp"
#include "reference/sgm.hpp"
#include "stage_checks.hpp"

using tristereo_test::current_item;
using tristereo_test::held_back;
using tristereo_test::one_after_another;

namespace {

// Random costs and a guide for the strip tests, and the reference S.
struct strip_scene {
  static constexpr int max_cost = 62;
  static constexpr int most = 8;  // strips
  int w, h, n;
  sgm_penalties pen{10, 120, 20};
  std::vector<int> flat;
  cost_volume<std::uint8_t> costs;
  std::vector<std::uint8_t> guide_storage;
  image_view<const std::uint8_t> guide;
  std::vector<long> expected;
  strip_scene(int w_, int h_, int n_, std::uint64_t seed)
      : w(w_),
        h(h_),
        n(n_),
        costs(random_costs(w, h, n, max_cost, seed, flat)),
        guide(reference::random_image(guide_storage, w, h, w, seed + 1)),
        expected(reference::sgm(flat, w, h, n, 8, pen.p1, pen.p2, pen.adaptive_scale, guide)) {}
  // S_f and S in one volume, and per row and strip what a test records: the pixels of the
  // backward sweep's rows (spans: x0, x1) or the item that asked for the row's costs (doer)
  struct source {
    const cost_volume_view<const std::uint8_t> costs;
    image_view<const std::uint8_t> base;
    const cost_volume_view<std::uint16_t> sum;
    std::vector<int>* spans = nullptr;  // [y][strip][2]
    std::vector<int>* doer = nullptr;   // [y][strip]
    void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride,
              int strip) const noexcept {
      if (doer) (*doer)[static_cast<std::size_t>(y) * most + strip] = current_item;
      std::memcpy(out, costs.at(x0, y),
                  static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(stride));
    }
    const std::uint8_t* guide(int y) const noexcept { return base.row(y); }
    std::uint8_t* forward(int y) const noexcept {
      return reinterpret_cast<std::uint8_t*>(sum.row(y));
    }
    std::uint16_t* total(int y, int) const noexcept { return sum.row(y); }
    void row_done(int y, int x0, int x1, int strip) const noexcept {
      if (!spans) return;
      (*spans)[(static_cast<std::size_t>(y) * most + strip) * 2] = x0;
      (*spans)[(static_cast<std::size_t>(y) * most + strip) * 2 + 1] = x1;
    }
  };
  source source_for(const cost_volume<std::uint16_t>& sum) const {
    return {costs.view(), guide, sum.view()};
  }
  // an aggregation for this many strips, bound to memory; sum sized for it and zeroed (rows
  // no strip did would keep an earlier run's values)
  void prepare(path_aggregation<8, A>& sgm, int strips, aligned_buffer& memory,
               cost_volume<std::uint16_t>& sum) const {
    REQUIRE(sgm.configure(w, n, pen, max_cost, strips).ok());
    REQUIRE(sgm.strips_for(strips) == strips);
    REQUIRE(memory.reset(aggregation_workspace_bytes<8, A>(w, n, pen, max_cost, strips)));
    workspace ws(memory.data(), memory.size());
    REQUIRE(sgm.bind(ws, costs.view().pixel_stride));
    REQUIRE(sum.resize(w, h, n, sgm.sum_stride()).ok());
    clear(sum);
  }
  void clear(cost_volume<std::uint16_t>& sum) const {
    for (int y = 0; y < h; ++y)
      std::memset(
          sum.view().row(y), 0,
          static_cast<std::size_t>(w) * static_cast<std::size_t>(sum.view().pixel_stride) * 2);
  }
  long mismatches(const cost_volume<std::uint16_t>& sum) const {
    long m = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int d = 0; d < n; ++d)
          m += sum.view().at(x, y)[d] != expected[(static_cast<std::size_t>(y) * w + x) * n + d];
    return m;
  }
};

}  // namespace

TEST_CASE("SGM in column strips on several threads equals the reference, wherever the borders go",
          "[sgm][threads]") {
  TRISTEREO_REQUIRE_CPU();
  // A sweep split into strips that run as a wavefront, with borders that move every row
  // (wander) or where the threads' timing puts them (adaptive): S must not change, every row
  // must be covered once by strips of at least a few pixels, and wander must move the borders.
  const strip_scene scene(400, 40, 48, 4242);
  const int w = scene.w, h = scene.h, most = strip_scene::most;
  const std::ptrdiff_t pixel_stride = scene.costs.view().pixel_stride;
  for (strip_borders borders : {strip_borders::wander, strip_borders::adaptive})
    for (int threads : {2, 3, most}) {
      path_aggregation<8, A> sgm;
      aligned_buffer memory;
      cost_volume<std::uint16_t> sum;
      scene.prepare(sgm, threads, memory, sum);
      sgm.set_borders(borders);
      const int strips = threads;
      std::vector<int> spans(static_cast<std::size_t>(h) * most * 2, -1);
      strip_scene::source src = scene.source_for(sum);
      src.spans = &spans;
      thread_pool pool(threads);
      for (int round = 0; round < 4; ++round) {  // races, if any, get several chances
        INFO((borders == strip_borders::wander ? "wander" : "adaptive")
             << ", " << threads << " threads, round " << round);
        sgm.sweep<+1>(h, pixel_stride, src, pool, threads);
        sgm.sweep<-1>(h, pixel_stride, src, pool, threads);
        CHECK(scene.mismatches(sum) == 0);
        // the backward sweep's strips from the right edge: strip s + 1 ends where strip s begins
        int moved = 0, gaps = 0, narrow = 0;
        for (int y = 0; y < h; ++y) {
          auto x0 = [&](int s) { return spans[(static_cast<std::size_t>(y) * most + s) * 2]; };
          auto x1 = [&](int s) { return spans[(static_cast<std::size_t>(y) * most + s) * 2 + 1]; };
          gaps += x1(0) != w || x0(strips - 1) != 0;
          for (int s = 0; s < strips; ++s) {
            if (s > 0) gaps += x1(s) != x0(s - 1);
            narrow += x1(s) - x0(s) < 4;
            if (s + 1 < strips) moved += x0(s) != w - (s + 1) * w / strips;
          }
        }
        CHECK(gaps == 0);
        CHECK(narrow == 0);
        if (borders == strip_borders::wander) CHECK(moved > (strips - 1) * h / 2);  // most rows
      }
    }
}

TEST_CASE("SGM strips finish and equal the reference when a strip's thread starts late or never",
          "[sgm][threads]") {
  TRISTEREO_REQUIRE_CPU();
  // A strip kept waiting does the row it waits for when no thread has begun it: to the right
  // (inside its row) and to the left (before its row). The executors below leave strips
  // without a thread of their own, so a strip's rows are done in other strips' items (counted
  // from the source's cost(), which says whose row it is), and S must not change.
  const strip_scene scene(300, 40, 32, 777);
  const int h = scene.h, most = strip_scene::most;
  const std::ptrdiff_t pixel_stride = scene.costs.view().pixel_stride;
  for (int strips : {2, 3, 4}) {
    path_aggregation<8, A> sgm;
    aligned_buffer memory;
    cost_volume<std::uint16_t> sum;
    scene.prepare(sgm, strips, memory, sum);
    std::vector<int> forward_doer(static_cast<std::size_t>(h) * most),
        backward_doer(forward_doer.size());
    // rows of strip s that another strip's item did, in the forward and the backward sweep
    auto done_by_others = [&](const std::vector<int>& doer, int s) {
      int rows = 0;
      for (int y = 0; y < h; ++y) rows += doer[static_cast<std::size_t>(y) * most + s] != s;
      return rows;
    };
    auto run = [&](auto& executor, const std::string& what) {
      INFO(strips << " strips, " << what);
      scene.clear(sum);
      strip_scene::source forward_src = scene.source_for(sum), backward_src = forward_src;
      forward_src.doer = &forward_doer;
      backward_src.doer = &backward_doer;
      const std::string sweeps = "SGM sweeps, " + std::to_string(strips) + " strips, " + what;
      tristereo_test::finish_within_a_minute(sweeps.c_str(), [&] {
        sgm.sweep<+1>(h, pixel_stride, forward_src, executor, strips);
        sgm.sweep<-1>(h, pixel_stride, backward_src, executor, strips);
      });
      CHECK(scene.mismatches(sum) == 0);
    };
    // in order: item 0 can finish only by doing the rows of every strip to its right that its
    // own rows wait for (all but the last strip - 1 rows of each); in reverse: the last item,
    // by doing every row of every strip to its left
    for (bool reverse : {false, true}) {
      one_after_another serial{strips, reverse};
      run(serial, reverse ? "one after another, last first" : "one after another");
      for (int s = 0; s < strips; ++s) {
        INFO("strip " << s << (reverse ? ", last first" : ""));
        const bool helped = reverse ? s + 1 < strips : s > 0;
        const int least = !helped ? 0 : (reverse ? h : h - strips);
        CHECK(done_by_others(forward_doer, s) >= least);
        CHECK(done_by_others(backward_doer, s) >= least);
      }
    }
    // on threads, with the first, a middle or the last strip's thread held back
    thread_pool pool(strips);
    for (int held : {0, strips / 2, strips - 1}) {
      held_back executor{pool, held};
      run(executor, "strip " + std::to_string(held) + " held back");
      CHECK_FALSE(executor.timed_out);
      const int least = held == 0 ? h : h - strips;
      CHECK(done_by_others(forward_doer, held) >= least);
      CHECK(done_by_others(backward_doer, held) >= least);
    }
  }
}
