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
// selection. The rows come from and go to a sweep source (below).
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
// Threads: a sweep can be split into column strips that run as a wavefront (wavefront.hpp:
// who does which row, where the borders lie). Row state lives in two rows, written in turn, for
// any number of strips (row_state_of says why that is enough). The numbers depend neither on the
// number of strips nor on where their borders lie. Disparities are padded to whole vectors;
// padded lanes of L and S hold all ones so they never win a minimum. The arithmetic of a pixel
// is in path_recurrence.hpp.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../simd/ops.hpp"
#include "cost_volume.hpp"
#include "path_recurrence.hpp"
#include "wavefront.hpp"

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

// Whether S fits uint16 with these penalties, paths and largest per-pixel cost.
constexpr bool sgm_sum_fits(int paths, int max_cost, int p2) noexcept {
  return static_cast<long>(paths) * (static_cast<long>(max_cost) + p2) < 0xFFFF;
}

// The sweep source: what path_aggregation::sweep reads and writes, row by row. Any type with
//   void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride, int strip)
//       costs of pixels [x0, x1) of row y, pixel x at out + (x - x0) * stride (whole vectors);
//       strip says whose scratch to use (strips run at the same time; a strip's rows come one
//       at a time, but not always from the same thread);
//   const std::uint8_t* guide(int y)
//       the base image row (adaptive P2), or nullptr;
//   std::uint8_t* forward(int y)
//       the row of S_f (forward_row_bytes()), written by the forward sweep and read by the
//       backward one;
//   std::uint16_t* total(int y, int strip)
//       where the backward sweep leaves the row of S, pixel x at total + x * sum_stride() (may
//       be forward(y) itself in exact mode; strips' borders move from row to row, so a row
//       shared by strips must be one per row, or one per strip);
//   void row_done(int y, int x0, int x1, int strip)
//       the backward sweep has left S of pixels [x0, x1) of row y in total(y, strip) (called
//       by the strip that did them, right after; not by the forward sweep).
// is_sweep_source<S> says whether S has them; sweep() names the one that is missing.
namespace detail {
template <class S, template <class> class Member, class R, class = void>
struct has_member : std::false_type {};
template <class S, template <class> class Member, class R>
struct has_member<S, Member, R, std::void_t<Member<S>>>
    : std::bool_constant<std::is_void<R>::value || std::is_convertible<Member<S>, R>::value> {};
template <class S>
using source_cost =
    decltype(std::declval<S&>().cost(0, 0, 0, std::declval<std::uint8_t*>(), std::ptrdiff_t{}, 0));
template <class S>
using source_guide = decltype(std::declval<S&>().guide(0));
template <class S>
using source_forward = decltype(std::declval<S&>().forward(0));
template <class S>
using source_total = decltype(std::declval<S&>().total(0, 0));
template <class S>
using source_row_done = decltype(std::declval<S&>().row_done(0, 0, 0, 0));

template <class S>
struct sweep_source_members {
  static constexpr bool cost = has_member<S, source_cost, void>::value;
  static constexpr bool guide = has_member<S, source_guide, const std::uint8_t*>::value;
  static constexpr bool forward = has_member<S, source_forward, std::uint8_t*>::value;
  static constexpr bool total = has_member<S, source_total, std::uint16_t*>::value;
  static constexpr bool row_done = has_member<S, source_row_done, void>::value;
  static constexpr bool all = cost && guide && forward && total && row_done;
};
}  // namespace detail
template <class S>
struct is_sweep_source : std::bool_constant<detail::sweep_source_members<S>::all> {};

template <int Paths, class A = simd::default_arch>
class path_aggregation {
  static_assert(Paths == 4 || Paths == 8, "SGM aggregates 4 or 8 paths");

 public:
  static constexpr int paths = Paths;
  // Paths per sweep: the horizontal one plus those from the previous row.
  static constexpr int sweep_paths = Paths / 2;
  static constexpr int row_paths = sweep_paths - 1;
  static constexpr int max_strips = strip_wavefront::max_strips;

  // Checks the parameters and remembers them. max_cost: the largest cost C can hold.
  // strips: the most column strips a sweep will be split into (one per thread). compact: the
  // storage mode (see the top of this file).
  status configure(int width, int disparities, const sgm_penalties& penalties, int max_cost,
                   int strips = 1, bool compact = false) noexcept {
    if (width < 1) return {errc::empty_image, "sgm: width must be positive"};
    if (disparities < 1) return {errc::bad_disparity_range, "sgm: disparities must be at least 1"};
    if (penalties.p2 < penalties.p1) return {errc::bad_parameter, "sgm: P2 must be at least P1"};
    if (!sgm_sum_fits(Paths, max_cost, penalties.p2))
      return {errc::bad_parameter, "sgm: P2 too large, path sums would overflow 16 bits"};
    if (compact && penalties.p2 >= 0xFF)
      return {errc::bad_parameter, "sgm: compact path sums need P2 < 255 (use exact sums)"};
    if (strips < 1 || strips > max_strips)
      return {errc::bad_parameter, "sgm: threads must be in [1, 64]"};
    width_ = width;
    disparities_ = disparities;
    compact_ = compact;
    byte_paths_ = compact || max_cost + penalties.p2 < 0xFF;
    stride_ = byte_paths_ ? padded_disparities<std::uint8_t, A>(disparities)
                          : padded_disparities<std::uint16_t, A>(disparities);
    penalties_ = penalties;
    // all ones in the lanes of the last vector past the disparities (of the path type)
    detail::fill_pad_masks(
        static_cast<int>(disparities - (stride_ - static_cast<std::ptrdiff_t>(lanes_of_path()))),
        pad8_, pad16_);
    detail::fill_p2_tables(penalties.p1, penalties.p2, penalties.adaptive_scale, p2_, p2_bytes_);
    wavefront_.configure(width, strips);
    return {};
  }

  // How the strips' borders move (adaptive unless set).
  void set_borders(strip_borders borders) noexcept { wavefront_.set_borders(borders); }
  strip_borders borders() const noexcept { return wavefront_.borders(); }

  // Whether the path costs run in bytes, and whether S_f is stored compact (see the top).
  bool byte_paths() const noexcept { return byte_paths_; }
  bool compact() const noexcept { return compact_; }
  // Elements between pixels of a sum row (S_f: uint16, or uint8 when compact; S: uint16).
  std::ptrdiff_t sum_stride() const noexcept { return stride_; }
  // Bytes of one row of S_f.
  std::size_t forward_row_bytes() const noexcept {
    return static_cast<std::size_t>(width_) * static_cast<std::size_t>(stride_) *
           (compact_ ? 1 : 2);
  }
  // The strips a sweep would use with this many threads, and the most it can use.
  int strips_for(int threads) const noexcept { return wavefront_.strips_for(threads); }
  int strips() const noexcept { return wavefront_.strips(); }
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
    for (int s = 0; s < strips(); ++s) {
      strip_buffers& t = buffers_[s];
      t.horizontal = ws.take<std::uint8_t>(3 * static_cast<std::size_t>(block_bytes()));
      t.handoff = ws.take<std::uint8_t>(2 * static_cast<std::size_t>(block_bytes()));
      t.costs = ws.take<std::uint8_t>(strip_cost_bytes(cost_stride));
      t.p2 = ws.take<std::uint8_t>(static_cast<std::size_t>(sweep_paths) *
                                   static_cast<std::size_t>(width_) * path_bytes());
      ok = ok && t.horizontal && t.handoff && t.costs && t.p2;
    }
    return ok;
  }

  // A sweep over all rows, with a sweep source (see above). Dir = +1: forward (rows 0 ..
  // height-1, pixels left to right), -1: backward. strips > 1 gains only with an executor that
  // runs that many items at once; one that runs them late, or one after another, costs speed
  // (strips do each other's rows), never progress.
  template <int Dir, class Source, class Executor>
  void sweep(int height, std::ptrdiff_t cost_stride, Source& source, Executor& executor,
             int strips) noexcept {
    static_assert(Dir == 1 || Dir == -1, "a sweep runs forward (+1) or backward (-1)");
    using has =
        detail::sweep_source_members<Source>;  // the sweep source (see the top of this file)
    static_assert(has::cost,
                  "sweep source: needs void cost(int y, int x0, int x1, std::uint8_t* out, "
                  "std::ptrdiff_t stride, int strip)");
    static_assert(has::guide, "sweep source: needs const std::uint8_t* guide(int y)");
    static_assert(has::forward, "sweep source: needs std::uint8_t* forward(int y)");
    static_assert(has::total, "sweep source: needs std::uint16_t* total(int y, int strip)");
    static_assert(has::row_done,
                  "sweep source: needs void row_done(int y, int x0, int x1, int strip)");
    strips = strips_for(strips);
    clear_row_state(strips);
    sweep_rows<Dir, Source> rows{*this, height, cost_stride, source};
    wavefront_.run(height, strips, rows, executor);
  }

 private:
  static constexpr std::size_t vector_bytes = simd::lanes<std::uint8_t, A>();
  static_assert(vector_bytes >= 3 * sizeof(std::uint16_t),
                "a guard vector holds the two lanes loads read and a minimum");

  // The row worker of the wavefront (wavefront.hpp) for one sweep: row i of a strip.
  template <int Dir, class Source>
  struct sweep_rows {
    path_aggregation& sgm;
    int height;
    std::ptrdiff_t cost_stride;
    Source& source;
    bool operator()(int i, int s, int strips, const strip_span& span) noexcept {
      return sgm.template strip_row_of_mode<Dir>(*this, i, s, strips, span);
    }
  };

  // The buffers of a strip, a cache line of its own: only its strip writes handoff_min (the
  // next strip reads it every row).
  struct alignas(64) strip_buffers {
    std::uint8_t* horizontal = nullptr;  // two alternating blocks and a zero block
    std::uint8_t* handoff =
        nullptr;  // the last horizontal block of a row, for the next strip (2 rows)
    std::uint8_t* costs = nullptr;
    std::uint8_t* p2 = nullptr;  // the P2 of each path and pixel of the row (see fill_adaptive_p2)
    std::uint16_t handoff_min[2] = {0, 0};
  };

  // Every row slot as "no predecessor" (see bind), and the constant P2 when it is not adaptive.
  void clear_row_state(int strips) noexcept {
    const int blocks = width_ + 2;
    const std::size_t data = static_cast<std::size_t>(stride_) * path_bytes();
    for (int k = 0; k < 2; ++k)
      for (int r = 0; r < row_paths; ++r)
        detail::clear_path_row(rows_[k][r], blocks, data, guard_bytes(), path_bytes());
    for (int s = 0; s < strips; ++s) {
      std::memset(buffers_[s].horizontal, 0, 3 * static_cast<std::size_t>(block_bytes()));
      if (penalties_.adaptive_scale == 0) {
        const int n = sweep_paths * width_;
        if (byte_paths_)
          std::memset(buffers_[s].p2, penalties_.p2, static_cast<std::size_t>(n));
        else
          for (int k = 0; k < n; ++k)
            reinterpret_cast<std::uint16_t*>(buffers_[s].p2)[k] = penalties_.p2;
      }
    }
  }

  // strip_row for the storage mode: the path cost type P, the S_f type F, and V, vectors per
  // pixel known at compile time (0: at run time).
  template <int Dir, class Rows>
  bool strip_row_of_mode(Rows& rows, int i, int s, int strips, const strip_span& span) noexcept {
    if (!compact_) {
      if (byte_paths_)
        return strip_row<0, Dir, std::uint8_t, std::uint16_t>(rows, i, s, strips, span);
      return strip_row<0, Dir, std::uint16_t, std::uint16_t>(rows, i, s, strips, span);
    }
    // the default mode's common vector counts get a pixel loop with the count known at
    // compile time (unrolled, no tail test: about a tenth faster); others take the general one
    // (each more instance costs compile time)
    auto row = [&](auto vectors) {
      return strip_row<decltype(vectors)::value, Dir, std::uint8_t, std::uint8_t>(rows, i, s,
                                                                                  strips, span);
    };
    switch (stride_ / static_cast<std::ptrdiff_t>(vector_bytes)) {
      case 1:
        return row(std::integral_constant<int, 1>{});
      case 2:
        return row(std::integral_constant<int, 2>{});
      case 4:
        return row(std::integral_constant<int, 4>{});
      default:
        return row(std::integral_constant<int, 0>{});
    }
  }

  // Two rows of state serve any number of strips. Row i overwrites row i - 2, which the next
  // strip (a row or two behind: in row i - 1 we waited only for its first two pixels of row
  // i - 2) may still be writing, in row i - 2, or reading, in row i - 1, but only from our
  // border of that row minus one on. Until the wait this row writes left of that (a border
  // moves a pixel a row); after it the next strip's first two pixels of row i - 1 are done, and
  // the rest of that row reads right of where this row ends. Strips further apart never touch
  // the same pixels (each keeps minimum_width of its own).
  template <class P>
  detail::path_row_state<P> row_state_of(int i, int s, int strips, int x0, int count,
                                         const P* p2) const noexcept {
    const std::ptrdiff_t block =
        block_bytes() / static_cast<std::ptrdiff_t>(sizeof(P));  // in elements
    const strip_buffers& t = buffers_[s];
    detail::path_row_state<P> r{};
    r.block = block;
    r.minimum = stride_ + 1;  // in each block (see bind)
    r.width = width_;
    r.x0 = x0;
    r.count = count;
    r.hand_off = s + 1 < strips;
    r.p2 = p2;
    r.horizontal = reinterpret_cast<P*>(t.horizontal);
    r.handoff_in = s > 0 ? reinterpret_cast<P*>(buffers_[s - 1].handoff) + (i & 1) * block
                         : r.horizontal + 2 * block;
    r.handoff_out = reinterpret_cast<P*>(t.handoff) + (i & 1) * block;
    const int slot = i & 1, previous_slot = slot ^ 1;
    for (int k = 0; k < row_paths; ++k) {
      r.rows[k][0] = reinterpret_cast<P*>(rows_[previous_slot][k] + guard_bytes());
      r.rows[k][1] = reinterpret_cast<P*>(rows_[slot][k] + guard_bytes());
    }
    return r;
  }

  // Row i of the sweep (image row y) over span of strip s; P: path cost type, F: S_f type, V:
  // vectors per pixel (0: known only at run time). Whether the next strip kept it waiting.
  template <int V, int Dir, class P, class F, class Rows>
  bool strip_row(Rows& rows, int i, int s, int strips, const strip_span& span) noexcept {
    using bp = simd::batch<P, A>;
    const int y = Dir > 0 ? i : rows.height - 1 - i;
    // strips in sweep order: forward from the left edge, backward from the right edge
    const int x0 = Dir > 0 ? span.first : width_ - span.last,
              x1 = Dir > 0 ? span.last : width_ - span.first;
    const int count = span.last - span.first;
    strip_buffers& t = buffers_[s];
    rows.source.cost(y, x0, x1, t.costs, rows.cost_stride, s);
    P* const p2 = reinterpret_cast<P*>(t.p2);
    if (penalties_.adaptive_scale != 0)
      detail::fill_adaptive_p2<Dir, row_paths, P, A>(
          rows.source.guide(y), i > 0 ? rows.source.guide(y - Dir) : nullptr, x0, x1, width_,
          static_cast<P>(penalties_.p2), p2_step<P>(), p2);
    F* const forward = reinterpret_cast<F*>(rows.source.forward(y));
    std::uint16_t* const total = Dir < 0 ? rows.source.total(y, s) : nullptr;
    const F* const next_forward =
        Dir < 0 && y > 0 ? reinterpret_cast<const F*>(rows.source.forward(y - 1)) : nullptr;
    const detail::path_row_state<P> state = row_state_of<P>(i, s, strips, x0, count, p2);
    const detail::path_row_constants<P, A> constants{
        static_cast<int>(stride_ / static_cast<std::ptrdiff_t>(simd::lanes<P, A>())),
        reinterpret_cast<const P*>(sizeof(P) == 1 ? pad8_
                                                  : reinterpret_cast<const std::uint8_t*>(pad16_)),
        pad16_, bp(static_cast<P>(penalties_.p1))};
    // the horizontal path's predecessor minimum, in every lane: none at the image edge (a
    // path starts with L = C), else the previous strip's last pixel
    bp horizontal_base(static_cast<P>(s > 0 ? buffers_[s - 1].handoff_min[i & 1] : 0));
    bool late = false;
    for (int j = 0; j < count; ++j) {
      if (j == span.wait_at) late = wavefront_.wait_for_next(i, s, strips, rows);
      const int x = Dir > 0 ? x0 + j : x1 - 1 - j;
      detail::path_pixel<sweep_paths, P, A> px;
      detail::aim_path_pixel<Dir, row_paths>(px, state, j, x, horizontal_base);
      // S_f of the next row comes from memory (the forward sweep streamed it out): asked for a
      // row ahead, into L2, while this row's work hides the wait
      if constexpr (Dir < 0)
        if (next_forward != nullptr)
          simd::prefetch_l2(next_forward + x * stride_,
                            static_cast<std::size_t>(stride_) * sizeof(F));
      detail::path_step<V, sweep_paths, Dir, P, F, A>(
          t.costs + (x - x0) * rows.cost_stride, constants, px, forward + x * stride_,
          total != nullptr ? total + x * stride_ : nullptr);
      // the horizontal minimum is wanted at once (the next pixel): it stays in a vector
      horizontal_base = simd::min_broadcast<A>(px.low[0]);
      TRISTEREO_UNROLL for (int k = 0; k < row_paths; ++k) px.out[k + 1][stride_ + 1] =
          simd::reduce_min<A>(px.low[k + 1]);
      if (j == 1 && strips > 1) wavefront_.head_done(i, s);
    }
    if (s + 1 < strips) t.handoff_min[i & 1] = simd::reduce_min<A>(horizontal_base);
    if constexpr (Dir > 0)
      simd::stream_fence();
    else
      rows.source.row_done(y, x0, x1, s);
    return late;
  }

  // Lanes of the path type.
  std::size_t lanes_of_path() const noexcept {
    return byte_paths_ ? simd::lanes<std::uint8_t, A>() : simd::lanes<std::uint16_t, A>();
  }
  std::size_t path_bytes() const noexcept { return byte_paths_ ? 1 : 2; }
  // a block: the disparity run and one guard vector
  std::ptrdiff_t block_bytes() const noexcept {
    return stride_ * static_cast<std::ptrdiff_t>(path_bytes()) +
           static_cast<std::ptrdiff_t>(vector_bytes);
  }
  static constexpr std::size_t guard_bytes() noexcept { return vector_bytes; }
  template <class P>
  const P* p2_step() const noexcept {  // p2_step<P>()[a - b]
    if constexpr (sizeof(P) == 1)
      return p2_bytes_ + 255;
    else
      return p2_ + 255;
  }

  int width_ = 0;
  int disparities_ = 0;
  bool compact_ = false;
  bool byte_paths_ = false;    // the path costs L in bytes (else uint16)
  std::ptrdiff_t stride_ = 0;  // disparities padded to whole vectors of the path type
  sgm_penalties penalties_{};
  // the adaptive P2 across an intensity step a - b, at 255 + a - b (and in bytes, for byte paths)
  std::uint16_t p2_[511] = {};
  std::uint8_t p2_bytes_[511] = {};
  // the padded lanes' masks (see path_vector): pad8_ for byte paths, pad16_ for uint16 paths and
  // for S (the same lanes; read with unaligned loads: the object may live in memory aligned only
  // for its members)
  static constexpr int max_lanes = detail::max_path_lanes;
  static_assert(simd::lanes<std::uint8_t, A>() <= max_lanes, "at most 64 byte lanes");
  std::uint8_t pad8_[max_lanes] = {};
  std::uint16_t pad16_[max_lanes] = {};
  std::uint8_t* rows_[2][3] = {};  // [row i & 1][row path], from the leading guard
  strip_buffers buffers_[max_strips]{};
  strip_wavefront wavefront_{};
};

TRISTEREO_NAMESPACE_END
