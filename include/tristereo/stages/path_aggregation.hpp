// Semi-global matching path aggregation (Hirschmüller 2008), 4 or 8 paths.
//
//   L_r(p, d) = C(p, d) + min(L_r(p-r, d), L_r(p-r, d-1) + P1, L_r(p-r, d+1) + P1,
//                             min_k L_r(p-r, k) + P2) - min_k L_r(p-r, k)
//   S(p, d)   = sum_r L_r(p, d)
//
// Subtracting the predecessor's minimum keeps L_r <= C + P2, so uint16 holds S for 8 paths as
// long as 8 * (max cost + P2) < 65535 (checked by configure()). A path starts with L_r = C.
//
// Two sweeps cover all paths with only a few rows of path state: the forward sweep (rows top to
// bottom, pixels left to right) runs the paths arriving from the left, top-left, top and
// top-right and stores their sum S_f for every cell; the backward sweep (bottom to top, right
// to left) runs the other half and adds S_f, leaving the total S one row at a time for
// selection.
//
// Two storage modes:
//   exact    S_f in uint16 (2 bytes per cell); the path costs in bytes when max cost + P2 < 255
//            (one census level: 62 + 160), else in uint16. The textbook recurrence, exactly.
//   compact  the path costs always in saturating bytes (needs P2 < 255), and S_f as a byte per
//            cell: the average of the sweep's k = 4 (or 2) paths, rounded up at each halving
//            (avg(avg(L0, L1), avg(L2, L3))), so k times it lies within k - 1 above S_f. The
//            path costs are exact wherever max cost + P2 < 255 (one census level: 62 + 160),
//            and elsewhere exact around each path's minimum (a saturated 255 never wins a
//            minimum while the predecessor's minimum + P2 < 255). On Middlebury no error
//            figure changes. Half the memory and half the traffic of the largest array, and
//            byte lanes for the hierarchy's summed costs.
// Both are what tests/reference/sgm.hpp computes, bit for bit.
//
// Threads: a sweep can be split into column strips that run as a wavefront, strip s one row
// behind strip s-1: a row of strip s starts from strip s-1's horizontal path at their border
// (that row of s-1 done), and its last pixels read the previous row's state of strip s+1's
// first two pixels (only those of s+1 done, so that neighbours overlap by almost a whole row
// instead of taking turns). Row state lives in two rows, written in turn, for any number of
// strips (strip_row says why that is enough). A border may move a
// pixel from one row to the next (its left strip chooses, before it begins the row, and the
// two pixels cover a move to the right): strip_borders::adaptive moves it towards the strip
// that keeps the other waiting, since on a shared host one thread often runs slower than
// another, and the strips of a wavefront go at the pace of the slowest. A thread kept waiting
// for a row that no thread has begun does that row itself (try_row), so a thread that the host
// deschedules holds up the others only while it is inside a row. The numbers depend
// neither on the number of strips nor on where their borders lie. Disparities are padded to
// whole vectors; padded lanes of L and S hold all ones so they never win a minimum.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../simd/ops.hpp"
#include "cost_volume.hpp"

TRISTEREO_NAMESPACE_BEGIN

// Defaults measured on the four Middlebury scenes with the 9x7 census (README, "Choosing
// parameters"); penalties are in units of census bits.
struct sgm_penalties {
  std::uint16_t p1 = 24;
  std::uint16_t p2 = 160;
  // Intensity-adaptive P2: across an intensity step |dI| the penalty for a jump shrinks to
  // max(P1, P2 * s / (s + |dI|)), s = adaptive_scale, because depth edges tend to lie on
  // intensity edges. 0 keeps P2 constant.
  std::uint16_t adaptive_scale = 32;
};

// Where the column strips of a sweep on several threads meet (see the top of this file).
enum class strip_borders {
  adaptive,  // equal strips to begin with; each border then moves a pixel a row towards the
             // strip that waits for the other (the host decides each thread's speed)
  fixed,     // equal strips, every row
  wander,    // a pseudo-random step of a pixel or none each row: for tests (the numbers do not
             // depend on where the borders lie)
};

// Whether S fits uint16 with these penalties, paths and largest per-pixel cost.
constexpr bool sgm_sum_fits(int paths, int max_cost, int p2) noexcept {
  return static_cast<long>(paths) * (static_cast<long>(max_cost) + p2) < 0xFFFF;
}

template <int Paths, class A = simd::default_arch>
class path_aggregation {
  static_assert(Paths == 4 || Paths == 8, "SGM aggregates 4 or 8 paths");

 public:
  static constexpr int paths = Paths;
  // Paths per sweep: the horizontal one plus those from the previous row.
  static constexpr int sweep_paths = Paths / 2;
  static constexpr int row_paths = sweep_paths - 1;
  static constexpr int max_strips = 64;

  // Checks the parameters and remembers them. max_cost: the largest cost C can hold.
  // strips: the most column strips a sweep will be split into (one per thread). compact: the
  // storage mode (see the top of this file).
  status configure(int width, int disparities, const sgm_penalties& penalties, int max_cost, int strips = 1,
                   bool compact = false) noexcept {
    if (width < 1) return {errc::empty_image, "sgm: width must be positive"};
    if (disparities < 1) return {errc::bad_disparity_range, "sgm: disparities must be at least 1"};
    if (penalties.p2 < penalties.p1) return {errc::bad_parameter, "sgm: P2 must be at least P1"};
    if (!sgm_sum_fits(Paths, max_cost, penalties.p2))
      return {errc::bad_parameter, "sgm: P2 too large, path sums would overflow 16 bits"};
    if (compact && penalties.p2 >= 0xFF)
      return {errc::bad_parameter, "sgm: compact path sums need P2 < 255 (use exact sums)"};
    if (strips < 1 || strips > max_strips) return {errc::bad_parameter, "sgm: threads must be in [1, 64]"};
    width_ = width;
    disparities_ = disparities;
    compact_ = compact;
    bytes_ = compact || max_cost + penalties.p2 < 0xFF;
    stride_ = bytes_ ? padded_disparities<std::uint8_t, A>(disparities) : padded_disparities<std::uint16_t, A>(disparities);
    penalties_ = penalties;
    {
      // all ones in the lanes of the last vector past the disparities (of the path type)
      const int tail = static_cast<int>(disparities - (stride_ - static_cast<std::ptrdiff_t>(lanes_of_path())));
      for (int i = 0; i < max_lanes; ++i) {
        pad8_[i] = i < tail ? 0 : 0xFF;
        pad16_[i] = i < tail ? 0 : 0xFFFF;
      }
    }
    for (int i = 0; i < 256; ++i) {
      int p2 = penalties.p2;
      if (penalties.adaptive_scale != 0)
        p2 = penalties.p2 * penalties.adaptive_scale / (penalties.adaptive_scale + i);
      p2_[255 + i] = p2_[255 - i] = static_cast<std::uint16_t>(p2 < penalties.p1 ? penalties.p1 : p2);
      p2_bytes_[255 + i] = p2_bytes_[255 - i] = static_cast<std::uint8_t>(p2_[255 + i]);  // used when P2 < 255
    }
    // strips narrower than a few dozen pixels would spend more time waiting than working
    max_strips_ = strips < (width + minimum_strip - 1) / minimum_strip ? strips : (width + minimum_strip - 1) / minimum_strip;
    if (max_strips_ < 1) max_strips_ = 1;
    return {};
  }

  // How the strips' borders move (adaptive unless set).
  void set_borders(strip_borders borders) noexcept { borders_ = borders; }
  strip_borders borders() const noexcept { return borders_; }

  // Whether the path costs run in bytes, and whether S_f is stored compact (see the top).
  bool byte_paths() const noexcept { return bytes_; }
  bool compact() const noexcept { return compact_; }
  // Elements between pixels of a sum row (S_f: uint16, or uint8 when compact; S: uint16).
  std::ptrdiff_t sum_stride() const noexcept { return stride_; }
  // Bytes of one row of S_f.
  std::size_t forward_row_bytes() const noexcept {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(stride_) * (compact_ ? 1 : 2);
  }
  // The strips a sweep would use with this many threads, and the most it can use.
  int strips_for(int threads) const noexcept { return threads < max_strips_ ? (threads < 1 ? 1 : threads) : max_strips_; }
  int strips() const noexcept { return max_strips_; }
  // Bytes of cost row a strip needs (the source's cost() writes into it): a whole row, since
  // a sweep may use fewer strips than configured.
  std::size_t strip_cost_bytes(std::ptrdiff_t cost_stride) const noexcept {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(cost_stride);
  }

  // Takes the row state from ws (a sizing workspace only counts). Call after configure().
  // A row of path state holds width + 2 blocks (a zero block either side stands for "the path
  // starts here"); each block is followed by a vector of all-ones guard lanes, and a guard
  // vector precedes the first, so that d-1 and d+1 of any block can be loaded directly. The
  // block's minimum over d sits in its guard vector's second lane, which no load reads: in the
  // lines the pixel's loads touch anyway, written only by the strip that owns the pixel (an
  // array of minima would share a cache line between the strips at each border).
  bool bind(workspace& ws, std::ptrdiff_t cost_stride) noexcept {
    const std::size_t blocks = static_cast<std::size_t>(width_) + 2;
    const std::size_t row = guard_bytes() + blocks * static_cast<std::size_t>(block_bytes());
    bool ok = true;
    for (int k = 0; k < 2; ++k)
      for (int r = 0; r < row_paths; ++r) {
        rows_[k][r] = ws.take<std::uint8_t>(row);
        ok = ok && rows_[k][r] != nullptr;
      }
    for (int s = 0; s < max_strips_; ++s) {
      strip& t = strips_[s];
      t.horizontal = ws.take<std::uint8_t>(3 * static_cast<std::size_t>(block_bytes()));
      t.handoff = ws.take<std::uint8_t>(2 * static_cast<std::size_t>(block_bytes()));
      t.costs = ws.take<std::uint8_t>(strip_cost_bytes(cost_stride));
      t.p2 = ws.take<std::uint8_t>(static_cast<std::size_t>(sweep_paths) * static_cast<std::size_t>(width_) * path_bytes());
      ok = ok && t.horizontal && t.handoff && t.costs && t.p2;
    }
    return ok;
  }

  // A sweep over all rows. Dir = +1: forward (rows 0 .. height-1, pixels left to right), -1:
  // backward. The source supplies, for row y:
  //   void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride, int strip)
  //       costs of pixels [x0, x1), pixel x at out + (x - x0) * stride (whole vectors); strip
  //       says whose scratch to use (strips run at the same time; a strip's rows come one
  //       at a time, but not always from the same thread);
  //   const std::uint8_t* guide(int y)       the base image row (adaptive P2), or nullptr;
  //   std::uint8_t* forward(int y)           the row of S_f (forward_row_bytes()), written by
  //                                          the forward sweep and read by the backward one;
  //   std::uint16_t* total(int y, int strip) where the backward sweep leaves the row of S, pixel
  //                                          x at total + x * sum_stride() (may be forward(y)
  //                                          itself in exact mode; strips' borders move from row
  //                                          to row, so a row shared by strips must be one per
  //                                          row, or one per strip);
  //   void row_done(int y, int x0, int x1, int strip)
  //                                          the backward sweep has left S of pixels [x0, x1)
  //                                          of row y in total(y, strip) (called by the strip
  //                                          that did them, right after; not by the forward
  //                                          sweep).
  // strips > 1 gains only with an executor that runs that many items at once; one that runs
  // them late, or one after another, costs speed (strips do each other's rows), never progress.
  template <int Dir, class Source, class Executor>
  void sweep(int height, std::ptrdiff_t cost_stride, Source& source, Executor& executor, int strips) noexcept {
    strips = strips_for(strips);
    reset(strips);
    if (strips == 1) {
      for (int i = 0; i < height; ++i) sweep_strip<Dir>(height, i, 0, 1, 0, width_, width_, cost_stride, source);
      return;
    }
    for (int s = 0; s < strips; ++s) {
      strip& t = strips_[s];
      t.progress.store(0, std::memory_order_relaxed);
      t.head.store(0, std::memory_order_relaxed);
      t.starved.store(0, std::memory_order_relaxed);
      t.starved_seen = 0;
      t.late = false;
    }
    executor.parallel_for(strips, [&](int s) {
      // the rows of strip s that no other thread has taken, in order
      std::atomic<int>& progress = strips_[s].progress;
      for (int p = progress.load(std::memory_order_acquire); p < 2 * height; p = progress.load(std::memory_order_acquire)) {
        if (p & 1)  // another thread does our row (it found us late): wait for it
          wait_until([&] { return progress.load(std::memory_order_acquire) != p; }, [] { return false; });
        else
          try_row<Dir>(height, p / 2, s, strips, cost_stride, source);
      }
    });
  }

 private:
  using b16 = simd::batch<std::uint16_t, A>;
  static constexpr int lanes16 = static_cast<int>(simd::lanes<std::uint16_t, A>());
  static constexpr std::size_t vector_bytes = simd::lanes<std::uint8_t, A>();
  static_assert(vector_bytes >= 3 * sizeof(std::uint16_t), "a guard vector holds the two lanes loads read and a minimum");
  static constexpr int minimum_strip = 48;
  // the narrowest a strip gets when the borders move (see sweep)
  static constexpr int minimum_width = 4;
  // compact S_f is the average of the sweep's paths: S_f / 4 (or / 2)
  static constexpr int compact_shift = sweep_paths == 4 ? 2 : 1;

  // A cache line of its own: only its strip writes it (neighbours read it every row).
  struct alignas(64) strip {
    std::uint8_t* horizontal = nullptr;  // two alternating blocks and a zero block
    std::uint8_t* handoff = nullptr;     // the last horizontal block of a row, for the next strip (2 rows)
    std::uint8_t* costs = nullptr;
    std::uint8_t* p2 = nullptr;  // the P2 of each path and pixel of the row (see fill_p2)
    std::uint16_t handoff_min[2] = {0, 0};
    int border[2] = {0, 0};      // this strip's end, the next one's begin, per row (2 rows)
    int starved_seen = 0;        // the next strip's starved when this one last moved its border
    bool late = false;           // the next strip kept this one waiting in the row before
    std::atomic<int> starved{0};  // rows whose start waited for the strip before
    std::atomic<int> progress{0};  // 2 x rows done, plus 1 while a thread does the next row
    std::atomic<int> head{0};      // rows whose first two pixels (in sweep order) are done
  };
  static_assert(sizeof(strip) == 64, "a strip's state fills one cache line");

  // Costs of path type P, read from the uint8 cost row.
  template <class P>
  static TRISTEREO_ALWAYS_INLINE simd::batch<P, A> load_cost(const std::uint8_t* p) noexcept {
    if constexpr (sizeof(P) == 1)
      return simd::load<std::uint8_t, A>(p);
    else
      return simd::load_widen<A>(p);
  }
  // One pixel of one sweep: every path of the sweep, and their sum. The forward sweep stores
  // S_f (F: uint16, or uint8 when compact); the backward sweep adds it to its own paths and
  // stores S in total.
  // Path 0 is the horizontal one: its predecessor was stored a moment ago, so its d-1 / d+1
  // neighbours come from register shifts (an overlapping load would miss store forwarding).
  // The row paths read a row written long before; their blocks carry guard lanes, so the
  // neighbours are plain unaligned loads, which keeps the shuffle port free. base[p]: the
  // predecessor's minimum in every lane; jump[p]: the path's P2 in every lane; low[p] is left
  // holding the minima of the new costs (lane-wise, over the vectors). V: vectors per pixel,
  // or 0 when known only at run time.
  // A jump from any disparity costs P2 over the predecessor's minimum: min(m, base + P2) - base,
  // m the other terms, is min(m - base, P2), also where base + P2 would saturate (m never
  // exceeds the type), and takes no add.
  // Padded lanes: the last vector's costs are ORed with all ones there (pad), which saturates
  // every path cost to the guard, and its sums likewise (sum_pad, the uint16 mask of the same
  // lanes); branch-free, so that the compiler keeps the paths in registers.
  template <int V, int NP, int Dir, class P, class F>
  TRISTEREO_ALWAYS_INLINE static void pixel(const std::uint8_t* cost, int vectors_at_run_time, const P* pad,
                                            const std::uint16_t* sum_pad, const P* const (&prev)[NP],
                                            const simd::batch<P, A> (&base)[NP], const simd::batch<P, A> (&jump)[NP],
                                            const simd::batch<P, A>& vp1, P* const (&out)[NP],
                                            simd::batch<P, A> (&low)[NP], F* forward, std::uint16_t* total) noexcept {
    using bp = simd::batch<P, A>;
    constexpr int lanes = static_cast<int>(simd::lanes<P, A>());
    constexpr int sums = lanes / lanes16;  // uint16 vectors per path vector
    constexpr bool compact = sizeof(F) == 1;
    static_assert(!compact || sizeof(P) == 1, "compact sums come from byte paths");
    const int vectors = V > 0 ? V : vectors_at_run_time;
    const bp guard(static_cast<P>(~P{0}));
    TRISTEREO_UNROLL for (int p = 0; p < NP; ++p) low[p] = guard;
    // vector k of the pixel (d = k * lanes ...)
    auto vector_step = [&](int k) TRISTEREO_INLINE_LAMBDA {
      const int e = k * lanes;
      const bool last = k + 1 == vectors;
      const bp c = load_cost<P>(cost + e) | simd::load<P, A>(last ? pad : zero_lanes<P>());
      // uint16 paths (exact mode only) are summed as they come, byte paths after the loop
      // (simd::widening_sum); the compact forward sweep averages instead
      constexpr bool wide = sizeof(P) == 2;
      b16 s[sums];
      bp l[NP];
      if constexpr (wide)
        s[0] = Dir > 0 ? b16(std::uint16_t{0}) : simd::load_aligned<std::uint16_t, A>(forward + e);
      TRISTEREO_UNROLL for (int p = 0; p < NP; ++p) {
        const P* q = prev[p] + e;
        const bp here = simd::load_aligned<P, A>(q);
        bp neighbours;
        if (p == 0) {
          const bp before = k > 0 ? simd::load_aligned<P, A>(q - lanes) : guard;
          const bp after = k + 1 < vectors ? simd::load_aligned<P, A>(q + lanes) : guard;
          neighbours = xsimd::min(simd::shift_in_first(before, here), simd::shift_in_last(here, after));
        } else {
          neighbours = xsimd::min(simd::load<P, A>(q - 1), simd::load<P, A>(q + 1));
        }
        // (here and the neighbours are at least base; the add saturates only in compact mode
        // and padding)
        const bp t = xsimd::min(xsimd::min(here, simd::sadd(neighbours, vp1)) - base[p], jump[p]);
        l[p] = simd::sadd(c, t);
        simd::store_aligned(out[p] + e, l[p]);
        low[p] = xsimd::min(low[p], l[p]);
        if constexpr (wide) s[0] = simd::sadd(s[0], l[p]);
      }
      if constexpr (!wide && !compact) {
        simd::widening_sum<0>(l, bp(P{0}), s[0], s[1]);
        if constexpr (Dir < 0)
          for (int h = 0; h < sums; ++h) s[h] = s[h] + simd::load_aligned<std::uint16_t, A>(forward + e + h * lanes16);
      } else if constexpr (compact && Dir < 0) {  // the compact S_f times the paths it averages, plus ours
        simd::widening_sum<compact_shift>(l, simd::load_aligned<std::uint8_t, A>(forward + e), s[0], s[1]);
      }
      if constexpr (Dir > 0 && compact) {
        // the paths' average, rounded up at each halving
        const bp f = NP == 4 ? simd::average<A>(simd::average<A>(l[0], l[1]), simd::average<A>(l[2], l[3]))
                             : simd::average<A>(l[0], l[NP - 1]);
        simd::store_stream(forward + e, f);
      } else {
        for (int h = 0; h < sums; ++h)  // padded lanes of S hold all ones
          s[h] = s[h] | simd::load<std::uint16_t, A>(last ? sum_pad + h * lanes16 : zero_lanes<std::uint16_t>());
        // the forward sums go to a volume read again only a whole sweep later: stream them
        for (int h = 0; h < sums; ++h) {
          if constexpr (Dir > 0)
            simd::store_stream(reinterpret_cast<std::uint16_t*>(forward) + e + h * lanes16, s[h]);
          else
            simd::store_aligned(total + e + h * lanes16, s[h]);
        }
      }
    };
    if constexpr (V > 0) {  // unrolled whole: the count is a small constant
      TRISTEREO_UNROLL for (int k = 0; k < V; ++k) vector_step(k);
    } else {
      for (int k = 0; k < vectors; ++k) vector_step(k);
    }
  }

  // Zero blocks and all-ones guards in every row slot, and the previous row of step 0 as "no
  // predecessor" (all zero).
  void reset(int strips) noexcept {
    const int blocks = width_ + 2;
    const std::size_t data = static_cast<std::size_t>(stride_) * path_bytes();
    for (int k = 0; k < 2; ++k)
      for (int r = 0; r < row_paths; ++r) {
        std::uint8_t* row = rows_[k][r];
        std::memset(row, 0xFF, guard_bytes());
        for (int b = 0; b < blocks; ++b) {
          std::uint8_t* block = row + guard_bytes() + static_cast<std::size_t>(b) * block_bytes();
          std::memset(block, 0, data);
          std::memset(block + data, 0xFF, guard_bytes());
          std::memset(block + data + path_bytes(), 0, path_bytes());  // the minimum
        }
      }
    for (int s = 0; s < strips; ++s) {
      std::memset(strips_[s].horizontal, 0, 3 * static_cast<std::size_t>(block_bytes()));
      if (penalties_.adaptive_scale == 0) {
        const int n = sweep_paths * width_;
        if (bytes_)
          std::memset(strips_[s].p2, penalties_.p2, static_cast<std::size_t>(n));
        else
          for (int k = 0; k < n; ++k) reinterpret_cast<std::uint16_t*>(strips_[s].p2)[k] = penalties_.p2;
      }
    }
  }

  // Row i of strip s, unless another thread takes it first (false then); the rows before it
  // are done. Every field of a strip that lasts from row to row lives in strips_[s], so any
  // thread may do any row: a row is claimed by moving progress from 2i to 2i + 1, after the
  // strip before has done row i (its horizontal path reaches our border). A thread kept
  // waiting does the row it waits for itself when no thread has claimed it, here for the strip
  // before and in strip_row for the next: a strip whose thread is descheduled holds up the
  // others only while it is inside a row. The waits go one way along the strips (here to the
  // left, in strip_row to the right), so a thread is never inside two rows of one strip.
  template <int Dir, class Source>
  bool try_row(int height, int i, int s, int strips, std::ptrdiff_t cost_stride, Source& source) noexcept {
    strip& t = strips_[s];
    bool waited = false;
    if (s > 0 && !reached(strips_[s - 1].progress, 2 * i + 2)) {
      waited = true;
      strip& before = strips_[s - 1];
      wait_until([&] { return reached(before.progress, 2 * i + 2); },
                 [&] {
                   return before.progress.load(std::memory_order_relaxed) == 2 * i &&
                          try_row<Dir>(height, i, s - 1, strips, cost_stride, source);
                 });
    }
    int unclaimed = 2 * i;
    if (!t.progress.compare_exchange_strong(unclaimed, 2 * i + 1, std::memory_order_acq_rel)) return false;
    if (waited) t.starved.store(t.starved.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);
    const int begin = s > 0 ? strips_[s - 1].border[i & 1] : 0;  // chosen by the strip before
    // this strip's right border (in sweep order) in the row before, and the band it may move in
    const bool last = s + 1 == strips;
    const int home = (s + 1) * width_ / strips, reach = (width_ / strips - minimum_width) / 2;
    const int previous_end = last ? width_ : (i > 0 ? t.border[(i - 1) & 1] : home);
    int end = previous_end;
    if (!last) {
      // adaptive: a pixel more when the next strip kept us waiting, a pixel less when we kept it
      // waiting; within a band that leaves every strip minimum_width pixels
      const int starved = strips_[s + 1].starved.load(std::memory_order_relaxed);
      if (borders_ == strip_borders::adaptive) {
        end += (t.late ? 1 : 0) - (starved != t.starved_seen ? 1 : 0);
      } else if (borders_ == strip_borders::wander) {
        const unsigned hash = (static_cast<unsigned>(i) * 2654435761u) ^ (static_cast<unsigned>(s) * 40503u);
        end += static_cast<int>((hash >> 20) % 3) - 1;
      }
      t.starved_seen = starved;
      end = end < home - reach ? home - reach : (end > home + reach ? home + reach : end);
      t.border[i & 1] = end;
    }
    t.late = sweep_strip<Dir>(height, i, s, strips, begin, end, previous_end, cost_stride, source);
    t.progress.store(2 * i + 2, std::memory_order_release);
    return true;
  }

  template <int Dir, class Source>
  bool sweep_strip(int height, int i, int s, int strips, int begin, int end, int previous_end, std::ptrdiff_t cost_stride,
                   Source& source) noexcept {
    if (!compact_) {
      if (bytes_)
        return strip_row<0, Dir, std::uint8_t, std::uint16_t>(height, i, s, strips, begin, end, previous_end, cost_stride,
                                                              source);
      return strip_row<0, Dir, std::uint16_t, std::uint16_t>(height, i, s, strips, begin, end, previous_end, cost_stride,
                                                             source);
    }
    // the default mode's common vector counts get a pixel loop with the count known at
    // compile time (unrolled, no tail test: about a tenth faster); others take the general one
    // (each more instance costs compile time)
    auto row = [&](auto vectors) {
      return strip_row<decltype(vectors)::value, Dir, std::uint8_t, std::uint8_t>(height, i, s, strips, begin, end,
                                                                                  previous_end, cost_stride, source);
    };
    switch (stride_ / static_cast<std::ptrdiff_t>(vector_bytes)) {
      case 1: return row(std::integral_constant<int, 1>{});
      case 2: return row(std::integral_constant<int, 2>{});
      case 4: return row(std::integral_constant<int, 4>{});
      default: return row(std::integral_constant<int, 0>{});
    }
  }

  // The P2 of every path for pixels [x0, x1) of a row (pixel x of path k at p2[k * width +
  // x - x0]; path 0 the horizontal one, then the row paths as strip_row numbers them), from
  // the guide's steps; P2 itself where the predecessor lies outside the image or there is no
  // previous row. Constant when P2 is not adaptive (filled by reset() instead).
  template <int Dir, class P>
  void fill_p2(const std::uint8_t* guide, const std::uint8_t* guide_previous, int x0, int x1, P* p2) const noexcept {
    const int w = width_;
    const P constant = static_cast<P>(penalties_.p2);
    const P* step = p2_step<P>();
    // out[x - x0] from guide[x] and other[x + offset]; [lo, hi): the pixels whose x + offset
    // lies in the image (offset is -1, 0 or 1)
    auto fill = [&](P* out, const std::uint8_t* other, int offset) {
      const int lo = other == nullptr ? x1 : (x0 > -offset ? x0 : -offset);
      const int hi = other == nullptr ? x1 : (x1 < w - offset ? x1 : w - offset);
      for (int x = x0; x < lo; ++x) out[x - x0] = constant;
      int x = lo;
      if constexpr (sizeof(P) == 1) {  // a vector at a time: |a - b| and a table lookup
        using b8 = simd::batch<std::uint8_t, A>;
        for (; x + static_cast<int>(vector_bytes) <= hi; x += static_cast<int>(vector_bytes)) {
          const b8 a = simd::load<std::uint8_t, A>(guide + x), b = simd::load<std::uint8_t, A>(other + x + offset);
          simd::store(out + x - x0, simd::lookup256<A>(step, simd::ssub(a, b) | simd::ssub(b, a)));
        }
      }
      for (; x < hi; ++x) out[x - x0] = step[guide[x] - other[x + offset]];
      for (x = hi; x < x1; ++x) out[x - x0] = constant;
    };
    fill(p2, guide, -Dir);
    for (int r = 0; r < row_paths; ++r) fill(p2 + (r + 1) * w, guide_previous, row_paths == 3 ? (r - 1) * Dir : 0);
  }

  // Step i of the sweep (row y), pixels [first, last) in sweep order of strip s, whose right
  // border was at `previous` in the row before; P: path cost type, F: S_f type, V: vectors
  // per pixel (0: known only at run time). Whether the next strip kept it waiting.
  template <int V, int Dir, class P, class F, class Source>
  bool strip_row(int height, int i, int s, int strips, int first, int last, int previous, std::ptrdiff_t cost_stride,
                 Source& source) noexcept {
    using bp = simd::batch<P, A>;
    constexpr int np = sweep_paths;
    constexpr int lanes = static_cast<int>(simd::lanes<P, A>());
    const int w = width_;
    const int y = Dir > 0 ? i : height - 1 - i;
    // strips in sweep order: forward from the left edge, backward from the right edge
    const int x0 = Dir > 0 ? first : w - last, x1 = Dir > 0 ? last : w - first;  // image columns
    const int count = last - first;
    strip& t = strips_[s];
    source.cost(y, x0, x1, t.costs, cost_stride, s);
    P* const p2 = reinterpret_cast<P*>(t.p2);
    if (penalties_.adaptive_scale != 0)
      fill_p2<Dir>(source.guide(y), i > 0 ? source.guide(y - Dir) : nullptr, x0, x1, p2);
    F* const forward = reinterpret_cast<F*>(source.forward(y));
    std::uint16_t* const total = Dir < 0 ? source.total(y, s) : nullptr;
    const F* const next_forward = Dir < 0 && y > 0 ? reinterpret_cast<const F*>(source.forward(y - 1)) : nullptr;
    const std::size_t forward_pixel_bytes = static_cast<std::size_t>(stride_) * sizeof(F);

    const std::ptrdiff_t block = block_bytes() / static_cast<std::ptrdiff_t>(sizeof(P));  // in elements
    const int vectors = static_cast<int>(stride_ / lanes);
    const P* const pad = reinterpret_cast<const P*>(sizeof(P) == 1 ? pad8_ : reinterpret_cast<const std::uint8_t*>(pad16_));
    P* const horizontal = reinterpret_cast<P*>(t.horizontal);
    P* const zero_block = horizontal + 2 * block;
    P* const handoff_in = s > 0 ? reinterpret_cast<P*>(strips_[s - 1].handoff) + (i & 1) * block : zero_block;
    P* const handoff_out = reinterpret_cast<P*>(t.handoff) + (i & 1) * block;
    // Two rows of state serve any number of strips. Row i overwrites row i - 2, which the
    // next strip (a row or two behind: in row i - 1 we waited only for its first two pixels of
    // row i - 2) may still be writing, in row i - 2, or reading, in row i - 1, but only from
    // our border of that row minus one on. Until the wait below this row writes left of that
    // (a border moves a pixel a row); after it the next strip's first two pixels of row i - 1
    // are done, and the rest of that row reads right of where this row ends. Strips further
    // apart never touch the same pixels (each keeps minimum_width of its own).
    const int slot = i & 1, previous_slot = slot ^ 1;
    P* rows[3][2];
    const std::ptrdiff_t minimum = stride_ + 1;  // in each block (see bind)
    for (int r = 0; r < row_paths; ++r) {
      rows[r][0] = reinterpret_cast<P*>(rows_[previous_slot][r] + guard_bytes());
      rows[r][1] = reinterpret_cast<P*>(rows_[slot][r] + guard_bytes());
    }
    const bp vp1(static_cast<P>(penalties_.p1));
    // the horizontal path's predecessor minimum, in every lane: none at the image edge (a
    // path starts with L = C), else the previous strip's last pixel
    bp horizontal_base(static_cast<P>(s > 0 ? strips_[s - 1].handoff_min[i & 1] : 0));

    // from this pixel on the row paths read the previous row of the next strip: its first two
    // pixels (the border moves a pixel at most), waited for also where the border moved left so
    // that the strips stay within a row of each other (the ring of row state)
    const int reach_next = previous - 1 - first;  // the pixel that reads the next strip's first
    const int wait_at = s + 1 == strips ? count : (reach_next < 0 ? 0 : (reach_next < count ? reach_next : count - 1));
    bool late = false;
    for (int j = 0; j < count; ++j) {
      if (j == wait_at) {
        // (row i - 1 of the next strip needs only row i - 1 of this one, done)
        strip& next = strips_[s + 1];
        late = !reached(next.head, i);
        wait_until([&] { return reached(next.head, i); },
                   [&] {
                     return next.progress.load(std::memory_order_relaxed) == 2 * (i - 1) &&
                            try_row<Dir>(height, i - 1, s + 1, strips, cost_stride, source);
                   });
      }
      const int x = Dir > 0 ? x0 + j : x1 - 1 - j;
      const P* prev[np];
      P* out[np];
      bp base[np], jump[np], low[np];
      // the horizontal path: its predecessor is the pixel just done, or the previous strip's last
      prev[0] = j == 0 ? handoff_in : horizontal + ((j - 1) & 1) * block;
      out[0] = j + 1 == count && s + 1 < strips ? handoff_out : horizontal + (j & 1) * block;
      base[0] = horizontal_base;
      jump[0] = bp(p2[x - x0]);
      TRISTEREO_UNROLL for (int r = 0; r < row_paths; ++r) {
        // predecessor column in the previous row (-1 and w are the zero guards): the forward
        // sweep reads x-1, x, x+1 (8 paths) or x (4 paths), the backward sweep the mirror image
        const int xp = x + (row_paths == 3 ? (r - 1) * Dir : 0);
        prev[r + 1] = rows[r][0] + (xp + 1) * block;
        out[r + 1] = rows[r][1] + (x + 1) * block;
        base[r + 1] = bp(prev[r + 1][minimum]);  // broadcast straight from memory
        jump[r + 1] = bp(p2[(r + 1) * w + x - x0]);
      }
      // S_f of the next row comes from memory (the forward sweep streamed it out): asked for a
      // row ahead, into L2, while this row's work hides the wait
      if constexpr (Dir < 0)
        if (next_forward != nullptr) simd::prefetch_l2(next_forward + x * stride_, forward_pixel_bytes);
      pixel<V, np, Dir, P, F>(t.costs + (x - x0) * cost_stride, vectors, pad, pad16_, prev, base, jump, vp1, out, low,
                              forward + x * stride_, total != nullptr ? total + x * stride_ : nullptr);
      // the horizontal minimum is wanted at once (the next pixel): it stays in a vector
      horizontal_base = simd::min_broadcast<A>(low[0]);
      TRISTEREO_UNROLL for (int r = 0; r < row_paths; ++r) out[r + 1][minimum] = simd::reduce_min<A>(low[r + 1]);
      if (j == 1 && strips > 1) t.head.store(i + 1, std::memory_order_release);
    }
    if (s + 1 < strips) t.handoff_min[i & 1] = simd::reduce_min<A>(horizontal_base);
    if constexpr (Dir > 0)
      simd::stream_fence();
    else
      source.row_done(y, x0, x1, s);
    return late;
  }

  // Lanes of the path type, and a vector's worth of zero lanes of any type.
  std::size_t lanes_of_path() const noexcept { return bytes_ ? simd::lanes<std::uint8_t, A>() : simd::lanes<std::uint16_t, A>(); }
  template <class T>
  static const T* zero_lanes() noexcept {
    static_assert(sizeof(T) <= sizeof(std::uint16_t), "bytes or uint16");
    alignas(64) static constexpr std::uint16_t zeros[max_lanes] = {};
    return reinterpret_cast<const T*>(zeros);
  }
  std::size_t path_bytes() const noexcept { return bytes_ ? 1 : 2; }
  // a block: the disparity run and one guard vector
  std::ptrdiff_t block_bytes() const noexcept {
    return stride_ * static_cast<std::ptrdiff_t>(path_bytes()) + static_cast<std::ptrdiff_t>(vector_bytes);
  }
  static constexpr std::size_t guard_bytes() noexcept { return vector_bytes; }

  int width_ = 0;
  int disparities_ = 0;
  bool compact_ = false;
  bool bytes_ = false;
  std::ptrdiff_t stride_ = 0;  // disparities padded to whole vectors of the path type
  sgm_penalties penalties_{};
  // the adaptive P2 across an intensity step a - b, at 255 + a - b (and in bytes, for byte paths)
  std::uint16_t p2_[511] = {};
  std::uint8_t p2_bytes_[511] = {};
  template <class P>
  const P* p2_step() const noexcept {  // p2_step<P>()[a - b]
    if constexpr (sizeof(P) == 1)
      return p2_bytes_ + 255;
    else
      return p2_ + 255;
  }
  // the padded lanes' masks (see pixel): pad8_ for byte paths, pad16_ for uint16 paths and for
  // S (the same lanes; read with unaligned loads: the object may live in memory aligned only
  // for its members)
  static constexpr int max_lanes = 64;
  static_assert(simd::lanes<std::uint8_t, A>() <= max_lanes, "at most 64 byte lanes");
  std::uint8_t pad8_[max_lanes] = {};
  std::uint16_t pad16_[max_lanes] = {};
  int max_strips_ = 1;
  strip_borders borders_ = strip_borders::adaptive;
  std::uint8_t* rows_[2][3] = {};  // [row i & 1][row path], from the leading guard
  strip strips_[max_strips]{};
};

// Bytes of workspace aggregate_paths needs for these arguments.
template <int Paths, class A = simd::default_arch>
inline std::size_t aggregation_workspace_bytes(int width, int disparities, const sgm_penalties& penalties,
                                               int max_cost, int threads = 1) noexcept {
  path_aggregation<Paths, A> sgm;
  if (!sgm.configure(width, disparities, penalties, max_cost, threads)) return 0;
  workspace sizing;
  sgm.bind(sizing, padded_disparities<std::uint8_t, A>(disparities));
  return sizing.used();
}

// Aggregates a whole cost volume (pixel_stride: whole uint8 vectors of A) into S (pixel_stride
// path_aggregation::sum_stride()). ws must hold aggregation_workspace_bytes() for the same
// arguments; guide is the base image.
template <int Paths, class A = simd::default_arch, class Executor = serial_executor>
inline status aggregate_paths(const cost_volume_view<const std::uint8_t>& cost, image_view<const std::uint8_t> guide,
                              const sgm_penalties& penalties, int max_cost, const cost_volume_view<std::uint16_t>& sum,
                              workspace& ws, Executor&& executor = Executor{}, int threads = 1) noexcept {
  if (cost.width != sum.width || cost.height != sum.height || cost.disparities != sum.disparities ||
      (penalties.adaptive_scale != 0 && !guide.same_size(cost.width, cost.height)))
    return {errc::size_mismatch, "sgm: cost, guide and sum volumes differ in size"};
  path_aggregation<Paths, A> sgm;
  if (status s = sgm.configure(cost.width, cost.disparities, penalties, max_cost, threads); !s) return s;
  if (sum.pixel_stride != sgm.sum_stride()) return {errc::bad_stride, "sgm: sum pixel stride must be sum_stride()"};
  if (!sgm.bind(ws, cost.pixel_stride)) return {errc::out_of_memory, "sgm: workspace too small"};
  struct source_type {
    const cost_volume_view<const std::uint8_t>& cost;
    image_view<const std::uint8_t> guide;
    const cost_volume_view<std::uint16_t>& sum;
    bool adaptive;
    void cost_fn(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride) const noexcept {
      std::memcpy(out, cost.at(x0, y), static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(stride));
    }
  } src{cost, guide, sum, penalties.adaptive_scale != 0};
  struct adapter {
    source_type& s;
    void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride, int) noexcept { s.cost_fn(y, x0, x1, out, stride); }
    const std::uint8_t* guide(int y) const noexcept { return s.adaptive ? s.guide.row(y) : nullptr; }
    // exact sums, and S in the place of S_f
    std::uint8_t* forward(int y) const noexcept { return reinterpret_cast<std::uint8_t*>(s.sum.row(y)); }
    std::uint16_t* total(int y, int) const noexcept { return s.sum.row(y); }
    void row_done(int, int, int, int) const noexcept {}
  } a{src};
  sgm.template sweep<+1>(cost.height, cost.pixel_stride, a, executor, threads);
  sgm.template sweep<-1>(cost.height, cost.pixel_stride, a, executor, threads);
  return {};
}

TRISTEREO_NAMESPACE_END
