// Semi-global matching path aggregation (Hirschmüller 2008), 4 or 8 paths.
//
//   L_r(p, d) = C(p, d) + min(L_r(p-r, d), L_r(p-r, d-1) + P1, L_r(p-r, d+1) + P1,
//                             min_k L_r(p-r, k) + P2) - min_k L_r(p-r, k)
//   S(p, d)   = sum_r L_r(p, d)
//
// Subtracting the predecessor's minimum keeps L_r <= C + P2, so uint16 holds S for 8 paths as
// long as 8 * (max cost + P2) < 65535 (checked by configure()). A path starts with L_r = C.
// When max cost + P2 < 255 (one census level: 62 + 160) the path costs themselves are bytes,
// twice the lanes per instruction; S stays uint16. Both widths give the same numbers.
//
// Two sweeps cover all paths with only a few rows of path state: the forward sweep (rows top to
// bottom, pixels left to right) runs the paths arriving from the left, top-left, top and
// top-right and stores their sum S_f, one uint16 per cell; the backward sweep (bottom to top,
// right to left) runs the other half and adds S_f, leaving the total S one row at a time for
// selection. Disparities are padded to whole vectors; padded lanes of L and S hold all ones so
// they never win a minimum.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../simd/ops.hpp"
#include "cost_volume.hpp"

namespace tristereo {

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

template <int Paths, class A = simd::default_arch>
class path_aggregation {
  static_assert(Paths == 4 || Paths == 8, "SGM aggregates 4 or 8 paths");

 public:
  static constexpr int paths = Paths;
  // Paths per sweep: the horizontal one plus those from the previous row.
  static constexpr int sweep_paths = Paths / 2;
  static constexpr int row_paths = sweep_paths - 1;

  // Checks the parameters and remembers them. max_cost: the largest cost C can hold.
  status configure(int width, int disparities, const sgm_penalties& penalties, int max_cost) noexcept {
    if (width < 1) return {errc::empty_image, "sgm: width must be positive"};
    if (disparities < 1) return {errc::bad_disparity_range, "sgm: disparities must be at least 1"};
    if (penalties.p2 < penalties.p1) return {errc::bad_parameter, "sgm: P2 must be at least P1"};
    if (!sgm_sum_fits(Paths, max_cost, penalties.p2))
      return {errc::bad_parameter, "sgm: P2 too large, path sums would overflow 16 bits"};
    width_ = width;
    disparities_ = disparities;
    bytes_ = max_cost + penalties.p2 < 0xFF;
    stride_ = bytes_ ? padded_disparities<std::uint8_t, A>(disparities) : padded_disparities<std::uint16_t, A>(disparities);
    penalties_ = penalties;
    for (int i = 0; i < 256; ++i) {
      int p2 = penalties.p2;
      if (penalties.adaptive_scale != 0)
        p2 = penalties.p2 * penalties.adaptive_scale / (penalties.adaptive_scale + i);
      p2_[i] = static_cast<std::uint16_t>(p2 < penalties.p1 ? penalties.p1 : p2);
    }
    return {};
  }

  // Whether the path costs run in bytes (see the top of this file).
  bool byte_paths() const noexcept { return bytes_; }

  // Takes the row state from ws (a sizing workspace only counts). Call after configure().
  // A row of path state holds width + 2 blocks (a zero block either side stands for "the path
  // starts here"); each block is followed by a vector of all-ones guard lanes, and a guard
  // vector precedes the first, so that d-1 and d+1 of any block can be loaded directly.
  bool bind(workspace& ws) noexcept {
    const std::size_t blocks = static_cast<std::size_t>(width_) + 2;
    const std::size_t row = guard_bytes() + blocks * static_cast<std::size_t>(block_bytes());
    bool ok = true;
    for (int r = 0; r < row_paths; ++r)
      for (int i = 0; i < 2; ++i) {
        row_memory_[r][i] = ws.take<std::uint8_t>(row);
        mins_[r][i] = ws.take<std::uint16_t>(blocks);
        ok = ok && row_memory_[r][i] != nullptr && mins_[r][i] != nullptr;
      }
    horizontal_ = ws.take<std::uint8_t>(3 * static_cast<std::size_t>(block_bytes()));
    return ok && horizontal_ != nullptr;
  }

  // Elements (uint16) between pixels of a sum row (S_f or S).
  std::ptrdiff_t sum_stride() const noexcept { return stride_; }

  // Resets the path state (zero blocks, all-ones guards); call before the first row of each sweep.
  void start_sweep() noexcept {
    const int blocks = width_ + 2;
    const std::size_t data = static_cast<std::size_t>(stride_) * path_bytes();
    for (int r = 0; r < row_paths; ++r)
      for (int i = 0; i < 2; ++i) {
        std::uint8_t* row = row_memory_[r][i];
        std::memset(row, 0xFF, guard_bytes());
        for (int b = 0; b < blocks; ++b) {
          std::uint8_t* block = row + guard_bytes() + static_cast<std::size_t>(b) * block_bytes();
          std::memset(block, 0, data);
          std::memset(block + data, 0xFF, guard_bytes());
        }
        std::memset(mins_[r][i], 0, static_cast<std::size_t>(blocks) * sizeof(std::uint16_t));
      }
    std::memset(horizontal_, 0, 3 * static_cast<std::size_t>(block_bytes()));
  }

  // Forward sweep, row y (rows in increasing order): S_f of the row into sum.
  // cost: the row's costs, cost_stride bytes per pixel. guide: row y of the base image and the
  // row above it (nullptr at y = 0); used only by the adaptive P2.
  void forward_row(const std::uint8_t* cost, std::ptrdiff_t cost_stride, const std::uint8_t* guide,
                   const std::uint8_t* guide_previous, std::uint16_t* sum) noexcept {
    if (bytes_)
      sweep_row<+1, std::uint8_t>(cost, cost_stride, guide, guide_previous, nullptr, sum);
    else
      sweep_row<+1, std::uint16_t>(cost, cost_stride, guide, guide_previous, nullptr, sum);
  }
  // Backward sweep, row y (rows in decreasing order): sum_out = forward + the other paths.
  // guide_previous is the row below (nullptr at the last row). sum_out may equal forward.
  void backward_row(const std::uint8_t* cost, std::ptrdiff_t cost_stride, const std::uint8_t* guide,
                    const std::uint8_t* guide_previous, const std::uint16_t* forward, std::uint16_t* sum_out) noexcept {
    if (bytes_)
      sweep_row<-1, std::uint8_t>(cost, cost_stride, guide, guide_previous, forward, sum_out);
    else
      sweep_row<-1, std::uint16_t>(cost, cost_stride, guide, guide_previous, forward, sum_out);
  }

 private:
  using b16 = simd::batch<std::uint16_t, A>;
  static constexpr int lanes16 = static_cast<int>(simd::lanes<std::uint16_t, A>());
  static constexpr std::size_t vector_bytes = simd::lanes<std::uint8_t, A>();

  // Costs of path type P, read from the uint8 cost row.
  template <class P>
  static TRISTEREO_ALWAYS_INLINE simd::batch<P, A> load_cost(const std::uint8_t* p) noexcept {
    if constexpr (sizeof(P) == 1)
      return simd::load<std::uint8_t, A>(p);
    else
      return simd::load_widen<A>(p);
  }
  // s += l, in uint16 (a byte vector feeds two uint16 vectors).
  static TRISTEREO_ALWAYS_INLINE void accumulate(b16* s, const simd::batch<std::uint16_t, A>& l) noexcept {
    s[0] = xsimd::sadd(s[0], l);
  }
  static TRISTEREO_ALWAYS_INLINE void accumulate(b16* s, const simd::batch<std::uint8_t, A>& l) noexcept {
    // no overflow: at most 8 x 254 (padded lanes are set afterwards)
    s[0] = s[0] + simd::widen_low<A>(l);
    s[1] = s[1] + simd::widen_high<A>(l);
  }

  // One pixel of one sweep: every path of the sweep, and their sum (plus sum_in when given).
  // Path 0 is the horizontal one: its predecessor was stored a moment ago, so its d-1 / d+1
  // neighbours come from register shifts (an overlapping load would miss store forwarding).
  // The row paths read a row written long before; their blocks carry guard lanes, so the
  // neighbours are plain unaligned loads, which keeps the shuffle port free. limit[p] is the
  // predecessor's minimum plus P2, saturated to the type (the saturation never decides a min:
  // every real L is smaller).
  template <int NP, bool Stream, class P>
  TRISTEREO_ALWAYS_INLINE static void pixel(const std::uint8_t* cost, int vectors, int tail,
                                            const P* const (&prev)[NP], const std::uint16_t (&prev_min)[NP],
                                            const std::uint16_t (&limit)[NP], std::uint16_t p1, P* const (&out)[NP],
                                            std::uint16_t (&out_min)[NP], const std::uint16_t* sum_in,
                                            std::uint16_t* sum_out) noexcept {
    using bp = simd::batch<P, A>;
    constexpr int lanes = static_cast<int>(simd::lanes<P, A>());
    constexpr int sums = lanes / lanes16;  // uint16 vectors per path vector
    const bp guard(static_cast<P>(~P{0}));
    const bp vp1(static_cast<P>(p1));
    const bp iota = simd::iota<P, A>();
    bp base[NP], cap[NP], low[NP];
    for (int p = 0; p < NP; ++p) {
      base[p] = bp(static_cast<P>(prev_min[p]));
      cap[p] = bp(static_cast<P>(limit[p]));
      low[p] = guard;
    }
    for (int k = 0; k < vectors; ++k) {
      const int e = k * lanes;
      const bool last = k + 1 == vectors && tail < lanes;
      const bp c = load_cost<P>(cost + e);
      b16 s[sums];
      for (int h = 0; h < sums; ++h)
        s[h] = sum_in != nullptr ? simd::load_aligned<std::uint16_t, A>(sum_in + e + h * lanes16) : b16(std::uint16_t{0});
      for (int p = 0; p < NP; ++p) {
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
        const bp t = xsimd::min(xsimd::min(here, xsimd::sadd(neighbours, vp1)), cap[p]);
        bp l = c + (t - base[p]);
        if (last) l = xsimd::select(iota < bp(static_cast<P>(tail)), l, guard);
        simd::store_aligned(out[p] + e, l);
        low[p] = xsimd::min(low[p], l);
        accumulate(s, l);
      }
      for (int h = 0; h < sums; ++h) {
        if (last)  // padded lanes of S hold all ones
          s[h] = xsimd::select(simd::iota<std::uint16_t, A>() + b16(static_cast<std::uint16_t>(h * lanes16)) <
                                   b16(static_cast<std::uint16_t>(tail)),
                               s[h], b16(std::uint16_t{0xFFFF}));
        if (Stream)
          simd::store_stream(sum_out + e + h * lanes16, s[h]);
        else
          simd::store_aligned(sum_out + e + h * lanes16, s[h]);
      }
    }
    for (int p = 0; p < NP; ++p) out_min[p] = simd::reduce_min<A>(low[p]);
  }

  template <int Dir, class P>
  void sweep_row(const std::uint8_t* cost, std::ptrdiff_t cost_stride, const std::uint8_t* guide,
                 const std::uint8_t* guide_previous, const std::uint16_t* sum_in, std::uint16_t* sum_out) noexcept {
    constexpr int np = sweep_paths;
    constexpr int lanes = static_cast<int>(simd::lanes<P, A>());
    constexpr std::uint16_t saturated = static_cast<P>(~P{0});
    const int w = width_;
    const std::ptrdiff_t block = block_bytes() / static_cast<std::ptrdiff_t>(sizeof(P));  // in elements
    const int vectors = static_cast<int>(stride_ / lanes);
    const int tail = disparities_ - (vectors - 1) * lanes;
    const bool adaptive = penalties_.adaptive_scale != 0;
    P* const horizontal = reinterpret_cast<P*>(horizontal_);
    P* const zero_block = horizontal + 2 * block;
    P* rows[3][2];
    for (int r = 0; r < row_paths; ++r)
      for (int i = 0; i < 2; ++i) rows[r][i] = reinterpret_cast<P*>(row_memory_[r][i] + guard_bytes());
    std::uint16_t horizontal_min[2] = {0, 0};
    auto limit_of = [&](std::uint16_t prev_min, std::uint16_t p2) {
      const int v = prev_min + p2;
      return static_cast<std::uint16_t>(v < saturated ? v : saturated);
    };

    for (int i = 0; i < w; ++i) {
      const int x = Dir > 0 ? i : w - 1 - i;
      const P* prev[np];
      std::uint16_t prev_min[np];
      std::uint16_t limit[np];
      P* out[np];
      std::uint16_t out_min[np];
      // the horizontal path: its predecessor is the pixel just done
      prev[0] = i == 0 ? zero_block : horizontal + ((i - 1) & 1) * block;
      prev_min[0] = i == 0 ? 0 : horizontal_min[(i - 1) & 1];
      out[0] = horizontal + (i & 1) * block;
      limit[0] = limit_of(prev_min[0], adaptive && i > 0 ? p2_[absdiff(guide[x], guide[x - Dir])] : penalties_.p2);
      for (int r = 0; r < row_paths; ++r) {
        // predecessor column in the previous row (-1 and w are the zero guards): the forward
        // sweep reads x-1, x, x+1 (8 paths) or x (4 paths), the backward sweep the mirror image
        const int xp = x + (row_paths == 3 ? (r - 1) * Dir : 0);
        prev[r + 1] = rows[r][0] + (xp + 1) * block;
        prev_min[r + 1] = mins_[r][0][xp + 1];
        out[r + 1] = rows[r][1] + (x + 1) * block;
        const bool inside = guide_previous != nullptr && xp >= 0 && xp < w;
        limit[r + 1] = limit_of(prev_min[r + 1], adaptive && inside ? p2_[absdiff(guide[x], guide_previous[xp])] : penalties_.p2);
      }
      // the forward sums go to a volume read again only a whole sweep later: stream them
      pixel<np, (Dir > 0), P>(cost + x * cost_stride, vectors, tail, prev, prev_min, limit, penalties_.p1, out, out_min,
                              sum_in != nullptr ? sum_in + x * stride_ : nullptr, sum_out + x * stride_);
      horizontal_min[i & 1] = out_min[0];
      for (int r = 0; r < row_paths; ++r) mins_[r][1][x + 1] = out_min[r + 1];
    }
    if (Dir > 0) simd::stream_fence();
    for (int r = 0; r < row_paths; ++r) {
      std::swap(row_memory_[r][0], row_memory_[r][1]);
      std::swap(mins_[r][0], mins_[r][1]);
    }
  }

  static int absdiff(std::uint8_t a, std::uint8_t b) noexcept { return a > b ? a - b : b - a; }
  std::size_t path_bytes() const noexcept { return bytes_ ? 1 : 2; }
  // a block: the disparity run and one guard vector
  std::ptrdiff_t block_bytes() const noexcept {
    return stride_ * static_cast<std::ptrdiff_t>(path_bytes()) + static_cast<std::ptrdiff_t>(vector_bytes);
  }
  static constexpr std::size_t guard_bytes() noexcept { return vector_bytes; }

  int width_ = 0;
  int disparities_ = 0;
  bool bytes_ = false;
  std::ptrdiff_t stride_ = 0;  // disparities padded to whole vectors of the path type
  sgm_penalties penalties_{};
  std::uint16_t p2_[256] = {};
  std::uint8_t* row_memory_[3][2] = {};  // [row path][previous, current], from the leading guard
  std::uint16_t* mins_[3][2] = {};
  std::uint8_t* horizontal_ = nullptr;  // two alternating blocks and a zero block
};

// Aggregates a whole cost volume (pixel_stride: whole uint8 vectors of A) into S (pixel_stride
// path_aggregation::sum_stride()). ws must hold aggregation_workspace_bytes() for the same
// arguments; guide is the base image.
template <int Paths, class A = simd::default_arch>
inline std::size_t aggregation_workspace_bytes(int width, int disparities, const sgm_penalties& penalties,
                                               int max_cost) noexcept {
  path_aggregation<Paths, A> sgm;
  if (!sgm.configure(width, disparities, penalties, max_cost)) return 0;
  workspace sizing;
  sgm.bind(sizing);
  return sizing.used();
}

template <int Paths, class A = simd::default_arch>
inline status aggregate_paths(const cost_volume_view<const std::uint8_t>& cost, image_view<const std::uint8_t> guide,
                              const sgm_penalties& penalties, int max_cost,
                              const cost_volume_view<std::uint16_t>& sum, workspace& ws) noexcept {
  if (cost.width != sum.width || cost.height != sum.height || cost.disparities != sum.disparities ||
      (penalties.adaptive_scale != 0 && !guide.same_size(cost.width, cost.height)))
    return {errc::size_mismatch, "sgm: cost, guide and sum volumes differ in size"};
  path_aggregation<Paths, A> sgm;
  if (status s = sgm.configure(cost.width, cost.disparities, penalties, max_cost); !s) return s;
  if (sum.pixel_stride != sgm.sum_stride()) return {errc::bad_stride, "sgm: sum pixel stride must be sum_stride()"};
  if (!sgm.bind(ws)) return {errc::out_of_memory, "sgm: workspace too small"};
  const bool g = penalties.adaptive_scale != 0;
  sgm.start_sweep();
  for (int y = 0; y < cost.height; ++y)
    sgm.forward_row(cost.row(y), cost.pixel_stride, g ? guide.row(y) : nullptr,
                    g && y > 0 ? guide.row(y - 1) : nullptr, sum.row(y));
  sgm.start_sweep();
  for (int y = cost.height - 1; y >= 0; --y)
    sgm.backward_row(cost.row(y), cost.pixel_stride, g ? guide.row(y) : nullptr,
                     g && y + 1 < cost.height ? guide.row(y + 1) : nullptr, sum.row(y), sum.row(y));
  return {};
}

}  // namespace tristereo
