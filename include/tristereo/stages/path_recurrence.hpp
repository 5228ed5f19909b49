// The SGM path recurrence on one pixel, a vector of disparities at a time, and the adaptive P2
// of a row: the arithmetic of path_aggregation.hpp (which holds the formulas, the storage modes
// and the sweeps), in internal functions of the arch A.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../simd/ops.hpp"

TRISTEREO_NAMESPACE_BEGIN
namespace detail {

// At most this many lanes in a vector (AVX-512 bytes).
inline constexpr int max_path_lanes = 64;

// A vector's worth of zero lanes of bytes or uint16.
template <class T>
const T* zero_lanes() noexcept {
  static_assert(sizeof(T) <= sizeof(std::uint16_t), "bytes or uint16");
  alignas(64) static constexpr std::uint16_t zeros[max_path_lanes] = {};
  return reinterpret_cast<const T*>(zeros);
}

// All ones in lanes [tail, max_path_lanes) of a vector past the disparities, of bytes and of
// uint16.
inline void fill_pad_masks(int tail, std::uint8_t (&pad8)[max_path_lanes],
                           std::uint16_t (&pad16)[max_path_lanes]) noexcept {
  for (int i = 0; i < max_path_lanes; ++i) {
    pad8[i] = i < tail ? 0 : 0xFF;
    pad16[i] = i < tail ? 0 : 0xFFFF;
  }
}

// The P2 across an intensity step a - b at 255 + a - b: max(P1, P2 s / (s + |a - b|)), s the
// adaptive scale (0: P2), in uint16 and in bytes (used when P2 < 255).
inline void fill_p2_tables(int p1, int p2, int scale, std::uint16_t (&wide)[511],
                           std::uint8_t (&bytes)[511]) noexcept {
  for (int i = 0; i < 256; ++i) {
    const int jump = scale != 0 ? p2 * scale / (scale + i) : p2;
    wide[255 + i] = wide[255 - i] = static_cast<std::uint16_t>(jump < p1 ? p1 : jump);
    bytes[255 + i] = bytes[255 - i] = static_cast<std::uint8_t>(wide[255 + i]);
  }
}

// A row of path state as "no predecessor": a leading guard vector of all ones, then blocks of
// zero costs (data bytes), each with its guard vector of all ones whose second lane, the
// block's minimum, is zero.
inline void clear_path_row(std::uint8_t* row, int blocks, std::size_t data, std::size_t guard,
                           std::size_t path_bytes) noexcept {
  std::memset(row, 0xFF, guard);
  for (int b = 0; b < blocks; ++b) {
    std::uint8_t* block = row + guard + static_cast<std::size_t>(b) * (data + guard);
    std::memset(block, 0, data);
    std::memset(block + data, 0xFF, guard);
    std::memset(block + data + path_bytes, 0, path_bytes);  // the minimum
  }
}

// Costs of path type P, read from the uint8 cost row.
template <class P, class A>
TRISTEREO_ALWAYS_INLINE simd::batch<P, A> load_path_cost(const std::uint8_t* p) noexcept {
  if constexpr (sizeof(P) == 1)
    return simd::load<std::uint8_t, A>(p);
  else
    return simd::load_widen<A>(p);
}

// What stays the same along a row of a sweep.
template <class P, class A>
struct path_row_constants {
  int vectors;                   // vectors of P per pixel (used when not known at compile time)
  const P* pad;                  // all ones in the padded lanes of the last vector, of type P
  const std::uint16_t* sum_pad;  // the same lanes as uint16, for the sums
  simd::batch<P, A> p1;          // P1 in every lane
};

// One pixel's step on the NP paths of a sweep: what each path reads and where it writes.
template <int NP, class P, class A>
struct path_pixel {
  const P* previous[NP];       // the predecessor's block (path 0: the horizontal one)
  P* out[NP];                  // the new block
  simd::batch<P, A> base[NP];  // the predecessor's minimum, in every lane
  simd::batch<P, A> jump[NP];  // the path's P2, in every lane
  simd::batch<P, A>
      low[NP];  // left holding the minima of the new costs (lane-wise, over the vectors)
};

// Where the paths of a strip's row read and write (path_aggregation's strip_row).
template <class P>
struct path_row_state {
  P* horizontal;   // two alternating blocks, then a zero block
  P* handoff_in;   // the previous strip's last horizontal block of this row, or the zero block
  P* handoff_out;  // this strip's, for the next strip
  P* rows[3][2];   // [row path][0: the previous row, 1: this row], past the leading guard
  const P* p2;     // the P2 of each path and pixel (path k, pixel x at p2[k * width + x - x0])
  std::ptrdiff_t block;    // elements from a pixel's block to the next
  std::ptrdiff_t minimum;  // where a block holds its minimum over d
  int width, x0, count;    // the image's width, the row's first column and its pixels
  bool hand_off;           // a strip follows: the row's last horizontal block goes to handoff_out
};

// Points pixel j (column x) of a strip's row at its predecessors and outputs: the horizontal
// path's predecessor is the pixel just done, or the previous strip's last; the row paths'
// are in the previous row (-1 and w are the zero guards): the forward sweep reads x-1, x,
// x+1 (8 paths) or x (4 paths), the backward sweep the mirror image.
template <int Dir, int RowPaths, class P, class A>
TRISTEREO_ALWAYS_INLINE void aim_path_pixel(path_pixel<RowPaths + 1, P, A>& px,
                                            const path_row_state<P>& r, int j, int x,
                                            const simd::batch<P, A>& horizontal_base) noexcept {
  using bp = simd::batch<P, A>;
  px.previous[0] = j == 0 ? r.handoff_in : r.horizontal + ((j - 1) & 1) * r.block;
  px.out[0] = j + 1 == r.count && r.hand_off ? r.handoff_out : r.horizontal + (j & 1) * r.block;
  px.base[0] = horizontal_base;
  px.jump[0] = bp(r.p2[x - r.x0]);
  TRISTEREO_UNROLL for (int k = 0; k < RowPaths; ++k) {
    const int xp = x + (RowPaths == 3 ? (k - 1) * Dir : 0);
    px.previous[k + 1] = r.rows[k][0] + (xp + 1) * r.block;
    px.out[k + 1] = r.rows[k][1] + (x + 1) * r.block;
    px.base[k + 1] = bp(px.previous[k + 1][r.minimum]);  // broadcast straight from memory
    px.jump[k + 1] = bp(r.p2[(k + 1) * r.width + x - r.x0]);
  }
}

// The sums of the sweep's paths l[] of vector k (d = e ...) that path_vector computed: the
// forward sweep stores S_f (uint16, or the compact average), the backward sweep adds S_f and
// stores S in total. s[0] holds the uint16 paths' running sum (exact uint16 mode).
template <int NP, int Dir, class P, class F, class A>
TRISTEREO_ALWAYS_INLINE void store_path_sums(const simd::batch<P, A> (&l)[NP],
                                             simd::batch<std::uint16_t, A> (&s)[2], int e,
                                             bool last, const std::uint16_t* sum_pad, F* forward,
                                             std::uint16_t* total) noexcept {
  using bp = simd::batch<P, A>;
  constexpr int lanes16 = static_cast<int>(simd::lanes<std::uint16_t, A>());
  constexpr int sums =
      static_cast<int>(simd::lanes<P, A>()) / lanes16;  // uint16 vectors per path vector
  constexpr bool compact = sizeof(F) == 1, wide = sizeof(P) == 2;
  constexpr int compact_shift =
      NP == 4 ? 2 : 1;  // compact S_f is the paths' average: S_f / 4 (or / 2)
  if constexpr (!wide && !compact) {
    simd::widening_sum<0>(l, bp(P{0}), s[0], s[1]);
    if constexpr (Dir < 0)
      for (int h = 0; h < sums; ++h)
        s[h] = s[h] + simd::load_aligned<std::uint16_t, A>(forward + e + h * lanes16);
  } else if constexpr (compact &&
                       Dir < 0) {  // the compact S_f times the paths it averages, plus ours
    simd::widening_sum<compact_shift>(l, simd::load_aligned<std::uint8_t, A>(forward + e), s[0],
                                      s[1]);
  }
  if constexpr (Dir > 0 && compact) {
    // the paths' average, rounded up at each halving
    const bp f = NP == 4
                     ? simd::average<A>(simd::average<A>(l[0], l[1]), simd::average<A>(l[2], l[3]))
                     : simd::average<A>(l[0], l[NP - 1]);
    simd::store_stream(forward + e, f);
  } else {
    for (int h = 0; h < sums; ++h)  // padded lanes of S hold all ones
      s[h] = s[h] | simd::load<std::uint16_t, A>(last ? sum_pad + h * lanes16
                                                      : zero_lanes<std::uint16_t>());
    // the forward sums go to a volume read again only a whole sweep later: stream them
    for (int h = 0; h < sums; ++h) {
      if constexpr (Dir > 0)
        simd::store_stream(reinterpret_cast<std::uint16_t*>(forward) + e + h * lanes16, s[h]);
      else
        simd::store_aligned(total + e + h * lanes16, s[h]);
    }
  }
}

// Vector k of one pixel (d = k * lanes ...) on every path of the sweep, then its sums.
// Path 0 is the horizontal one: its predecessor was stored a moment ago, so its d-1 / d+1
// neighbours come from register shifts (an overlapping load would miss store forwarding).
// The row paths read a row written long before; their blocks carry guard lanes, so the
// neighbours are plain unaligned loads, which keeps the shuffle port free.
// A jump from any disparity costs P2 over the predecessor's minimum: min(m, base + P2) - base,
// m the other terms, is min(m - base, P2), also where base + P2 would saturate (m never
// exceeds the type), and takes no add.
// Padded lanes: the last vector's costs are ORed with all ones there (pad), which saturates
// every path cost to the guard, and its sums likewise (sum_pad, the uint16 mask of the same
// lanes); branch-free, so that the compiler keeps the paths in registers.
template <int NP, int Dir, class P, class F, class A>
TRISTEREO_ALWAYS_INLINE void path_vector(int k, int vectors, const std::uint8_t* cost,
                                         const path_row_constants<P, A>& row,
                                         path_pixel<NP, P, A>& px, F* forward,
                                         std::uint16_t* total) noexcept {
  using bp = simd::batch<P, A>;
  constexpr int lanes = static_cast<int>(simd::lanes<P, A>());
  // uint16 paths (exact mode only) are summed as they come, byte paths after the loop
  // (simd::widening_sum); the compact forward sweep averages instead
  constexpr bool wide = sizeof(P) == 2;
  const bp guard(static_cast<P>(~P{0}));
  const int e = k * lanes;
  const bool last = k + 1 == vectors;
  const bp c = load_path_cost<P, A>(cost + e) | simd::load<P, A>(last ? row.pad : zero_lanes<P>());
  simd::batch<std::uint16_t, A> s[2];
  bp l[NP];
  if constexpr (wide)
    s[0] = Dir > 0 ? simd::batch<std::uint16_t, A>(std::uint16_t{0})
                   : simd::load_aligned<std::uint16_t, A>(forward + e);
  TRISTEREO_UNROLL for (int p = 0; p < NP; ++p) {
    const P* q = px.previous[p] + e;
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
    const bp t =
        xsimd::min(xsimd::min(here, simd::sadd(neighbours, row.p1)) - px.base[p], px.jump[p]);
    l[p] = simd::sadd(c, t);
    simd::store_aligned(px.out[p] + e, l[p]);
    px.low[p] = xsimd::min(px.low[p], l[p]);
    if constexpr (wide) s[0] = simd::sadd(s[0], l[p]);
  }
  store_path_sums<NP, Dir, P, F, A>(l, s, e, last, row.sum_pad, forward, total);
}

// One pixel of one sweep: every path of the sweep, and their sum. The forward sweep stores
// S_f (F: uint16, or uint8 when compact); the backward sweep adds it to its own paths and
// stores S in total. V: vectors per pixel, or 0 when known only at run time (row.vectors).
template <int V, int NP, int Dir, class P, class F, class A>
TRISTEREO_ALWAYS_INLINE void path_step(const std::uint8_t* cost,
                                       const path_row_constants<P, A>& row,
                                       path_pixel<NP, P, A>& px, F* forward,
                                       std::uint16_t* total) noexcept {
  static_assert(sizeof(F) == 2 || sizeof(P) == 1, "compact sums come from byte paths");
  const int vectors = V > 0 ? V : row.vectors;
  const simd::batch<P, A> guard(static_cast<P>(~P{0}));
  TRISTEREO_UNROLL for (int p = 0; p < NP; ++p) px.low[p] = guard;
  if constexpr (V > 0) {  // unrolled whole: the count is a small constant
    TRISTEREO_UNROLL for (int k = 0; k < V; ++k)
        path_vector<NP, Dir, P, F, A>(k, vectors, cost, row, px, forward, total);
  } else {
    for (int k = 0; k < vectors; ++k)
      path_vector<NP, Dir, P, F, A>(k, vectors, cost, row, px, forward, total);
  }
}

// out[x - x0] for pixels [x0, x1): P2 from the step between guide[x] and other[x + offset]
// (offset -1, 0 or 1; step: the table of P2 by a - b), P2 itself (constant) where x + offset
// lies outside a row of width pixels or there is no other row.
template <class P, class A>
void fill_p2_run(P* out, const std::uint8_t* guide, const std::uint8_t* other, int offset, int x0,
                 int x1, int width, P constant, const P* step) noexcept {
  const int lo = other == nullptr ? x1 : (x0 > -offset ? x0 : -offset);
  const int hi = other == nullptr ? x1 : (x1 < width - offset ? x1 : width - offset);
  for (int x = x0; x < lo; ++x) out[x - x0] = constant;
  int x = lo;
  if constexpr (sizeof(P) == 1) {  // a vector at a time: |a - b| and a table lookup
    using b8 = simd::batch<std::uint8_t, A>;
    constexpr int vector_bytes = static_cast<int>(simd::lanes<std::uint8_t, A>());
    for (; x + vector_bytes <= hi; x += vector_bytes) {
      const b8 a = simd::load<std::uint8_t, A>(guide + x),
               b = simd::load<std::uint8_t, A>(other + x + offset);
      simd::store(out + x - x0, simd::lookup256<A>(step, simd::ssub(a, b) | simd::ssub(b, a)));
    }
  }
  for (; x < hi; ++x) out[x - x0] = step[guide[x] - other[x + offset]];
  for (x = hi; x < x1; ++x) out[x - x0] = constant;
}

// The P2 of every path of a sweep for pixels [x0, x1) of a row (pixel x of path k at p2[k *
// width + x - x0]; path 0 the horizontal one, then the RowPaths row paths), from the guide's
// steps; guide_previous: the row before in sweep order, or nullptr.
template <int Dir, int RowPaths, class P, class A>
void fill_adaptive_p2(const std::uint8_t* guide, const std::uint8_t* guide_previous, int x0, int x1,
                      int width, P constant, const P* step, P* p2) noexcept {
  fill_p2_run<P, A>(p2, guide, guide, -Dir, x0, x1, width, constant, step);
  for (int r = 0; r < RowPaths; ++r)
    fill_p2_run<P, A>(p2 + (r + 1) * width, guide, guide_previous,
                      RowPaths == 3 ? (r - 1) * Dir : 0, x0, x1, width, constant, step);
}

}  // namespace detail
TRISTEREO_NAMESPACE_END
