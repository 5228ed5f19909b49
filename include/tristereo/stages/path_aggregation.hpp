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
// top-right and stores their sum S_f, one uint16 per cell; the backward sweep (bottom to top,
// right to left) runs the other half and adds S_f, leaving the total S one row at a time for
// selection. Disparities are padded to whole vectors; padded lanes hold 0xFFFF so they never
// win a minimum, and sums saturate there.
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
  static constexpr int lanes = static_cast<int>(simd::lanes<std::uint16_t, A>());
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
    stride_ = padded_disparities<std::uint16_t, A>(disparities);
    penalties_ = penalties;
    for (int i = 0; i < 256; ++i) {
      int p2 = penalties.p2;
      if (penalties.adaptive_scale != 0)
        p2 = penalties.p2 * penalties.adaptive_scale / (penalties.adaptive_scale + i);
      p2_[i] = static_cast<std::uint16_t>(p2 < penalties.p1 ? penalties.p1 : p2);
    }
    return {};
  }

  // Takes the row state from ws (a sizing workspace only counts). Call after configure().
  // A row of path state holds width + 2 blocks (a zero block either side stands for "the path
  // starts here"); each block is followed by a vector of 0xFFFF guard lanes, and a guard vector
  // precedes the first, so that d-1 and d+1 of any block can be loaded directly.
  bool bind(workspace& ws) noexcept {
    const std::size_t blocks = static_cast<std::size_t>(width_) + 2;
    const std::size_t row = static_cast<std::size_t>(lanes) + blocks * static_cast<std::size_t>(block_stride());
    bool ok = true;
    for (int r = 0; r < row_paths; ++r)
      for (int i = 0; i < 2; ++i) {
        row_memory_[r][i] = ws.take<std::uint16_t>(row);
        mins_[r][i] = ws.take<std::uint16_t>(blocks);
        ok = ok && row_memory_[r][i] != nullptr && mins_[r][i] != nullptr;
        rows_[r][i] = row_memory_[r][i] + lanes;
      }
    horizontal_ = ws.take<std::uint16_t>(3 * static_cast<std::size_t>(stride_));
    return ok && horizontal_ != nullptr;
  }

  // Elements between pixels of a sum row (S_f or S).
  std::ptrdiff_t sum_stride() const noexcept { return stride_; }

  // Resets the path state (zero blocks, 0xFFFF guards); call before the first row of each sweep.
  void start_sweep() noexcept {
    const int blocks = width_ + 2;
    for (int r = 0; r < row_paths; ++r)
      for (int i = 0; i < 2; ++i) {
        std::uint16_t* row = row_memory_[r][i];
        for (int e = 0; e < lanes; ++e) row[e] = 0xFFFF;
        for (int b = 0; b < blocks; ++b) {
          std::uint16_t* block = rows_[r][i] + b * block_stride();
          std::memset(block, 0, static_cast<std::size_t>(stride_) * sizeof(std::uint16_t));
          for (int e = 0; e < lanes; ++e) block[stride_ + e] = 0xFFFF;
        }
        std::memset(mins_[r][i], 0, static_cast<std::size_t>(blocks) * sizeof(std::uint16_t));
      }
    std::memset(horizontal_, 0, 3 * static_cast<std::size_t>(stride_) * sizeof(std::uint16_t));
  }

  // Forward sweep, row y (rows in increasing order): S_f of the row into sum.
  // cost: the row's costs, cost_stride bytes per pixel. guide: row y of the base image and the
  // row above it (nullptr at y = 0); used only by the adaptive P2.
  void forward_row(const std::uint8_t* cost, std::ptrdiff_t cost_stride, const std::uint8_t* guide,
                   const std::uint8_t* guide_previous, std::uint16_t* sum) noexcept {
    sweep_row<+1>(cost, cost_stride, guide, guide_previous, nullptr, sum);
  }
  // Backward sweep, row y (rows in decreasing order): sum_out = forward + the other paths.
  // guide_previous is the row below (nullptr at the last row). sum_out may equal forward.
  void backward_row(const std::uint8_t* cost, std::ptrdiff_t cost_stride, const std::uint8_t* guide,
                    const std::uint8_t* guide_previous, const std::uint16_t* forward, std::uint16_t* sum_out) noexcept {
    sweep_row<-1>(cost, cost_stride, guide, guide_previous, forward, sum_out);
  }

 private:
  using b16 = simd::batch<std::uint16_t, A>;

  // One pixel of one sweep: every path of the sweep, and their sum (plus sum_in when given).
  // Path 0 is the horizontal one: its predecessor was stored a moment ago, so its d-1 / d+1
  // neighbours come from register shifts (an overlapping load would miss store forwarding).
  // The row paths read a row written long before; their blocks carry guard lanes, so the
  // neighbours are plain unaligned loads, which keeps the shuffle port free.
  template <int NP>
  TRISTEREO_ALWAYS_INLINE static void pixel(const std::uint8_t* cost, int vectors,
                                            const simd::batch_bool<std::uint16_t, A>* last_valid,
                                            const std::uint16_t* const (&prev)[NP], const std::uint16_t (&prev_min)[NP],
                                            const std::uint16_t (&p2)[NP], std::uint16_t p1,
                                            std::uint16_t* const (&out)[NP], std::uint16_t (&out_min)[NP],
                                            const std::uint16_t* sum_in, std::uint16_t* sum_out) noexcept {
    const b16 guard(std::uint16_t{0xFFFF});
    const b16 vp1(p1);
    b16 base[NP], limit[NP], low[NP];
    for (int p = 0; p < NP; ++p) {
      base[p] = b16(prev_min[p]);
      limit[p] = b16(static_cast<std::uint16_t>(prev_min[p] + p2[p]));
      low[p] = guard;
    }
    for (int k = 0; k < vectors; ++k) {
      const int e = k * lanes;
      const b16 c = simd::load_widen<A>(cost + e);
      b16 s = sum_in != nullptr ? simd::load_aligned<std::uint16_t, A>(sum_in + e) : b16(std::uint16_t{0});
      for (int p = 0; p < NP; ++p) {
        const std::uint16_t* q = prev[p] + e;
        const b16 here = simd::load_aligned<std::uint16_t, A>(q);
        b16 neighbours;
        if (p == 0) {
          const b16 before = k > 0 ? simd::load_aligned<std::uint16_t, A>(q - lanes) : guard;
          const b16 after = k + 1 < vectors ? simd::load_aligned<std::uint16_t, A>(q + lanes) : guard;
          neighbours = xsimd::min(simd::shift_in_first<A>(before, here), simd::shift_in_last<A>(here, after));
        } else {
          neighbours = xsimd::min(simd::load<std::uint16_t, A>(q - 1), simd::load<std::uint16_t, A>(q + 1));
        }
        const b16 t = xsimd::min(xsimd::min(here, xsimd::sadd(neighbours, vp1)), limit[p]);
        b16 l = c + (t - base[p]);
        if (last_valid != nullptr && k + 1 == vectors) l = xsimd::select(*last_valid, l, guard);
        simd::store_aligned(out[p] + e, l);
        low[p] = xsimd::min(low[p], l);
        s = xsimd::sadd(s, l);
      }
      simd::store_aligned(sum_out + e, s);
    }
    for (int p = 0; p < NP; ++p) out_min[p] = simd::reduce_min<A>(low[p]);
  }

  template <int Dir>
  void sweep_row(const std::uint8_t* cost, std::ptrdiff_t cost_stride, const std::uint8_t* guide,
                 const std::uint8_t* guide_previous, const std::uint16_t* sum_in, std::uint16_t* sum_out) noexcept {
    constexpr int np = sweep_paths;
    const int w = width_;
    const std::ptrdiff_t block = stride_;
    const int vectors = static_cast<int>(stride_ / lanes);
    const int tail = disparities_ - (vectors - 1) * lanes;
    const simd::batch_bool<std::uint16_t, A> tail_mask = simd::iota<std::uint16_t, A>() < b16(static_cast<std::uint16_t>(tail));
    const simd::batch_bool<std::uint16_t, A>* last_valid = tail < lanes ? &tail_mask : nullptr;
    const bool adaptive = penalties_.adaptive_scale != 0;
    std::uint16_t* const zero_block = horizontal_ + 2 * block;
    std::uint16_t horizontal_min[2] = {0, 0};

    for (int i = 0; i < w; ++i) {
      const int x = Dir > 0 ? i : w - 1 - i;
      const std::uint16_t* prev[np];
      std::uint16_t prev_min[np];
      std::uint16_t p2[np];
      std::uint16_t* out[np];
      std::uint16_t out_min[np];
      // the horizontal path: its predecessor is the pixel just done
      prev[0] = i == 0 ? zero_block : horizontal_ + ((i - 1) & 1) * block;
      prev_min[0] = i == 0 ? 0 : horizontal_min[(i - 1) & 1];
      out[0] = horizontal_ + (i & 1) * block;
      p2[0] = adaptive && i > 0 ? p2_[absdiff(guide[x], guide[x - Dir])] : penalties_.p2;
      for (int r = 0; r < row_paths; ++r) {
        // predecessor column in the previous row (-1 and w are the zero guards): the forward
        // sweep reads x-1, x, x+1 (8 paths) or x (4 paths), the backward sweep the mirror image
        const int xp = x + (row_paths == 3 ? (r - 1) * Dir : 0);
        prev[r + 1] = rows_[r][0] + (xp + 1) * block_stride();
        prev_min[r + 1] = mins_[r][0][xp + 1];
        out[r + 1] = rows_[r][1] + (x + 1) * block_stride();
        const bool inside = guide_previous != nullptr && xp >= 0 && xp < w;
        p2[r + 1] = adaptive && inside ? p2_[absdiff(guide[x], guide_previous[xp])] : penalties_.p2;
      }
      pixel<np>(cost + x * cost_stride, vectors, last_valid, prev, prev_min, p2, penalties_.p1, out, out_min,
                sum_in != nullptr ? sum_in + x * block : nullptr, sum_out + x * block);
      horizontal_min[i & 1] = out_min[0];
      for (int r = 0; r < row_paths; ++r) mins_[r][1][x + 1] = out_min[r + 1];
    }
    for (int r = 0; r < row_paths; ++r) {
      std::swap(rows_[r][0], rows_[r][1]);
      std::swap(row_memory_[r][0], row_memory_[r][1]);
      std::swap(mins_[r][0], mins_[r][1]);
    }
  }

  static int absdiff(std::uint8_t a, std::uint8_t b) noexcept { return a > b ? a - b : b - a; }
  std::ptrdiff_t block_stride() const noexcept { return stride_ + lanes; }

  int width_ = 0;
  int disparities_ = 0;
  std::ptrdiff_t stride_ = 0;
  sgm_penalties penalties_{};
  std::uint16_t p2_[256] = {};
  std::uint16_t* row_memory_[3][2] = {};  // [row path][previous, current], with the leading guard
  std::uint16_t* rows_[3][2] = {};        // the first block of each
  std::uint16_t* mins_[3][2] = {};
  std::uint16_t* horizontal_ = nullptr;  // two alternating blocks and a zero block
};

// Aggregates a whole cost volume (pixel_stride: whole uint8 vectors of A) into S (pixel_stride
// path_aggregation::sum_stride()). ws must hold workspace_bytes(); guide is the base image.
template <int Paths, class A = simd::default_arch>
inline std::size_t aggregation_workspace_bytes(int width, int disparities) noexcept {
  path_aggregation<Paths, A> sgm;
  if (!sgm.configure(width, disparities, sgm_penalties{}, 0)) return 0;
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
