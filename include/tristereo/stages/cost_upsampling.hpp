// Hierarchical costs (the paper's Algorithm 1): cost volumes at full, half and quarter
// resolution, the disparity range halved at each level, added coarse to fine. Coarse costs are
// added, never used to bound the finer search, so a coarse mistake cannot force the fine level.
//
// Fine disparity d reads coarse disparity d/2 (d even) or the mean of (d-1)/2 and (d+1)/2
// (d odd): `unbiased`. The paper's literal pseudocode reads the mean of d/2 and d/2+1 for every
// d, half a pixel off: `paper`, kept for comparison. A coarse level searches
// coarser_disparities(N) = ceil(N/2) + 1 disparities, so every fine d has its coarse partners
// under either rule.
// Fine pixel (x, y) reads coarse pixel (x/2, y/2) (`nearest`), or the bilinear blend of the
// four coarse pixels around its centre, weights 9, 3, 3, 1 over 16 (`bilinear`).
// Means round half up, (a + b + 1) / 2, in integers: the result is exact on every arch.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

#include "../simd/ops.hpp"
#include "cost_volume.hpp"
#include "pyramid.hpp"

TRISTEREO_NAMESPACE_BEGIN

enum class disparity_interpolation : std::uint8_t { unbiased, paper };
enum class spatial_interpolation : std::uint8_t { nearest, bilinear };

struct upsampling {
  disparity_interpolation disparity = disparity_interpolation::unbiased;
  spatial_interpolation spatial = spatial_interpolation::nearest;
};

constexpr int coarser_disparities(int disparities) noexcept {
  return (disparities + 1) / 2 + 1;
}

namespace detail {

// fine[d] += up(coarse)[d] for the whole padded run of the fine pixel (lanes past the
// disparity count receive garbage). Reads coarse[0 .. fine_padded/2 + lanes].
template <class A>
TRISTEREO_ALWAYS_INLINE void add_upsampled_run(const std::uint8_t* coarse, std::uint8_t* fine,
                                               int fine_padded,
                                               disparity_interpolation mode) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  for (int d0 = 0; d0 < fine_padded; d0 += n) {
    const b8 a = simd::load<std::uint8_t, A>(coarse + d0 / 2);      // coarse[d0/2 + i]
    const b8 b = simd::load<std::uint8_t, A>(coarse + d0 / 2 + 1);  // coarse[d0/2 + i + 1]
    const b8 mean = simd::average<A>(a, b);
    // unbiased: even d take coarse[d/2], odd d the mean; paper: every d takes the mean
    const b8 up = mode == disparity_interpolation::unbiased ? simd::interleave_low<A>(a, mean)
                                                            : simd::interleave_low<A>(mean, mean);
    simd::store(fine + d0, simd::load<std::uint8_t, A>(fine + d0) + up);
  }
}

// The bilinear blend of four coarse runs into out (n_coarse entries, rounded).
template <class A>
TRISTEREO_ALWAYS_INLINE void blend_runs(const std::uint8_t* p00, const std::uint8_t* p10,
                                        const std::uint8_t* p01, const std::uint8_t* p11,
                                        int n_coarse, std::uint8_t* out) noexcept {
  using b16 = simd::batch<std::uint16_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint16_t, A>());
  const b16 nine(std::uint16_t{9}), three(std::uint16_t{3}), eight(std::uint16_t{8});
  for (int i = 0; i < n_coarse; i += 2 * n) {
    b16 half[2];
    for (int h = 0; h < 2; ++h) {
      const int e = i + h * n;
      const b16 v = simd::load_widen<A>(p00 + e) * nine +
                    (simd::load_widen<A>(p10 + e) + simd::load_widen<A>(p01 + e)) * three +
                    simd::load_widen<A>(p11 + e) + eight;
      half[h] = v >> 4;
    }
    simd::store(out + i, simd::narrow<A>(half[0], half[1]));
  }
}

}  // namespace detail

// Bytes of scratch add_upsampled_row needs (for the bilinear blend of one coarse run).
inline std::size_t upsampling_scratch_bytes(std::ptrdiff_t coarse_pixel_stride) noexcept {
  return round_up(static_cast<std::size_t>(coarse_pixel_stride), cache_line) + 2 * cache_line;
}

// Adds the upsampled coarse volume to row y of a finer level (fine_width pixels, runs of
// fine_stride bytes, of which the first round_up(fine disparities, lanes) are written).
// The coarse volume must be readable one vector past its last run (cost_volume adds that).
// x0, x1: the pixels to do ([0, fine_width) by default); pixel x is at fine + (x - x0) *
// fine_stride.
template <class A = simd::default_arch>
inline void add_upsampled_row(const cost_volume_view<const std::uint8_t>& coarse, int y,
                              std::uint8_t* fine, std::ptrdiff_t fine_stride, int fine_width,
                              int fine_disparities, const upsampling& mode, std::uint8_t* scratch,
                              int x0 = 0, int x1 = -1) noexcept {
  const int fine_padded = padded_disparities<std::uint8_t, A>(fine_disparities);
  const int cy = y / 2;
  if (x1 < 0) x1 = fine_width;
  if (mode.spatial == spatial_interpolation::nearest) {
    for (int x = x0; x < x1; ++x)
      detail::add_upsampled_run<A>(coarse.at(x / 2, cy), fine + (x - x0) * fine_stride, fine_padded,
                                   mode.disparity);
    return;
  }
  // bilinear: the fine pixel centre lies a quarter coarse pixel from (x/2, y/2), towards the
  // neighbour on its side
  const int ny = y % 2 == 0 ? (cy > 0 ? cy - 1 : cy) : (cy + 1 < coarse.height ? cy + 1 : cy);
  for (int x = x0; x < x1; ++x) {
    const int cx = x / 2;
    const int nx = x % 2 == 0 ? (cx > 0 ? cx - 1 : cx) : (cx + 1 < coarse.width ? cx + 1 : cx);
    detail::blend_runs<A>(coarse.at(cx, cy), coarse.at(nx, cy), coarse.at(cx, ny),
                          coarse.at(nx, ny), static_cast<int>(coarse.pixel_stride), scratch);
    detail::add_upsampled_run<A>(scratch, fine + (x - x0) * fine_stride, fine_padded,
                                 mode.disparity);
  }
}

// bytes *= weight (saturating): a level's own weight in the sum. bytes: whole vectors.
template <class A = simd::default_arch>
inline void scale_bytes(std::uint8_t* data, std::ptrdiff_t bytes, int weight) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  for (std::ptrdiff_t i = 0; i < bytes; i += n) {
    const b8 v = simd::load<std::uint8_t, A>(data + i);
    b8 sum(std::uint8_t{0});
    for (int k = 0; k < weight; ++k) sum = simd::sadd(sum, v);
    simd::store(data + i, sum);
  }
}

// costs *= weight, the whole volume.
template <class A = simd::default_arch>
inline void scale_costs(const cost_volume_view<std::uint8_t>& costs, int weight) noexcept {
  if (weight == 1) return;
  for (int y = 0; y < costs.height; ++y)
    scale_bytes<A>(costs.row(y), costs.width * costs.pixel_stride, weight);
}

// fine += up(coarse), the whole volume.
template <class A = simd::default_arch>
inline status add_upsampled(const cost_volume_view<const std::uint8_t>& coarse,
                            const cost_volume_view<std::uint8_t>& fine, const upsampling& mode,
                            std::uint8_t* scratch) noexcept {
  if (coarse.width != coarser_size(fine.width) || coarse.height != coarser_size(fine.height))
    return {errc::size_mismatch,
            "upsampling: coarse volume must be half the fine size, rounded up"};
  if (coarse.disparities != coarser_disparities(fine.disparities))
    return {errc::bad_disparity_range,
            "upsampling: coarse level must search ceil(N/2) + 1 disparities"};
  if (fine.pixel_stride < padded_disparities<std::uint8_t, A>(fine.disparities))
    return {errc::bad_stride, "upsampling: fine runs must hold whole vectors"};
  if (coarse.pixel_stride % static_cast<std::ptrdiff_t>(simd::lanes<std::uint8_t, A>()) != 0)
    return {errc::bad_stride, "upsampling: coarse runs must hold whole vectors"};
  for (int y = 0; y < fine.height; ++y)
    add_upsampled_row<A>(coarse, y, fine.row(y), fine.pixel_stride, fine.width, fine.disparities,
                         mode, scratch);
  return {};
}

TRISTEREO_NAMESPACE_END
