// Trinocular weighting (DESIGN.md step 6). A pair sees depth only through image structure
// across its baseline: the horizontal pair through vertical edges (strong Ix), the vertical
// pair through horizontal ones (wires, slats, roof lines; strong Iy). Per pixel, over the
// census window,
//     w_h = (sum Ix^2 + e) / (sum Ix^2 + sum Iy^2 + 2 e),   w_v = 1 - w_h,
// in 64ths. e keeps flat regions at an even split instead of handing them to one pair.
// Ix = I(x+1, y) - I(x-1, y), Iy = I(x, y+1) - I(x, y-1), borders replicated.
//
// The combined cost is (w C_h + (64 - w) C_v + 32) / 64 per disparity. Where one pair has no
// partner pixel (x - d < 0 for the horizontal one, y + d past the last row for the vertical
// one) the other pair's cost is used alone. Plain summation is the special case w = 32.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"
#include "../simd/ops.hpp"

TRISTEREO_NAMESPACE_BEGIN

inline constexpr int weight_one = 64;  // weights are in 64ths

enum class trinocular_weighting : std::uint8_t { structure_tensor, sum };

// Scratch for structure_tensor_weights: six int64 rows.
inline std::size_t weights_scratch_bytes(int width) noexcept {
  return 6 * static_cast<std::size_t>(width) * sizeof(std::int64_t) + cache_line;
}

// Per-pixel weight of the horizontal pair, in 64ths, over a window_w x window_h window.
// regularization: e per window pixel (the e above is regularization x window area).
// Running box sums over clamped rows and columns: exact integers, O(width x height).
inline status structure_tensor_weights(image_view<const std::uint8_t> base,
                                       image_view<std::uint8_t> weights, int window_w, int window_h,
                                       int regularization, std::byte* scratch,
                                       std::size_t scratch_bytes) noexcept {
  if (status s = check_view(base, "weights: empty image", "weights: stride smaller than width"); !s)
    return s;
  if (!weights.same_size(base))
    return {errc::size_mismatch, "weights: weight image differs in size"};
  if (window_w < 1 || window_h < 1 || window_w % 2 == 0 || window_h % 2 == 0 || regularization < 1)
    return {errc::bad_parameter,
            "weights: window sides must be odd and the regularization positive"};
  const int w = base.width, h = base.height;
  if (scratch == nullptr || scratch_bytes < weights_scratch_bytes(w))
    return {errc::bad_parameter, "weights: scratch too small"};
  auto clamp = [](int v, int lo, int hi) { return v < lo ? lo : (v > hi ? hi : v); };
  auto* col_x =
      reinterpret_cast<std::int64_t*>(scratch);  // column sums of Ix^2 over the window rows
  std::int64_t* col_y = col_x + w;
  std::int64_t* add_x = col_y + w;  // squared gradients of one row
  std::int64_t* add_y = add_x + w;
  std::int64_t* sub_x = add_y + w;
  std::int64_t* sub_y = sub_x + w;
  auto squared_gradients = [&](int y, std::int64_t* gx2, std::int64_t* gy2) {
    const std::uint8_t* r = base.row(y);
    const std::uint8_t* up = base.row(clamp(y - 1, 0, h - 1));
    const std::uint8_t* down = base.row(clamp(y + 1, 0, h - 1));
    for (int x = 0; x < w; ++x) {
      const int gx = r[clamp(x + 1, 0, w - 1)] - r[clamp(x - 1, 0, w - 1)];
      const int gy = down[x] - up[x];
      gx2[x] = gx * gx;
      gy2[x] = gy * gy;
    }
  };
  const int rx = window_w / 2, ry = window_h / 2;
  const std::int64_t e = static_cast<std::int64_t>(regularization) * window_w * window_h;
  for (int x = 0; x < w; ++x) col_x[x] = col_y[x] = 0;
  for (int dy = -ry; dy <= ry; ++dy) {
    squared_gradients(clamp(dy, 0, h - 1), add_x, add_y);
    for (int x = 0; x < w; ++x) {
      col_x[x] += add_x[x];
      col_y[x] += add_y[x];
    }
  }
  for (int y = 0; y < h; ++y) {
    if (y > 0) {  // slide the window down one row
      squared_gradients(clamp(y + ry, 0, h - 1), add_x, add_y);
      squared_gradients(clamp(y - ry - 1, 0, h - 1), sub_x, sub_y);
      for (int x = 0; x < w; ++x) {
        col_x[x] += add_x[x] - sub_x[x];
        col_y[x] += add_y[x] - sub_y[x];
      }
    }
    std::int64_t sx = 0, sy = 0;
    for (int dx = -rx; dx <= rx; ++dx) {
      sx += col_x[clamp(dx, 0, w - 1)];
      sy += col_y[clamp(dx, 0, w - 1)];
    }
    std::uint8_t* out = weights.row(y);
    for (int x = 0; x < w; ++x) {
      if (x > 0) {
        sx += col_x[clamp(x + rx, 0, w - 1)] - col_x[clamp(x - rx - 1, 0, w - 1)];
        sy += col_y[clamp(x + rx, 0, w - 1)] - col_y[clamp(x - rx - 1, 0, w - 1)];
      }
      const std::int64_t num = weight_one * (sx + e), den = sx + sy + 2 * e;
      out[x] = static_cast<std::uint8_t>((2 * num + den) / (2 * den));  // rounded
    }
  }
  return {};
}

namespace detail {
// The lanes i with lo <= k0 + i <= hi, k0 the vector's first disparity.
template <class A>
inline simd::batch_bool<std::uint8_t, A> lanes_within(const simd::batch<std::uint8_t, A>& iota,
                                                      int k0, int lo, int hi) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  const int a = lo - k0, b = hi - k0;
  if (b < 0 || a > n - 1) return iota > b8(std::uint8_t{255});  // none
  return (iota >= b8(static_cast<std::uint8_t>(a > 0 ? a : 0))) &
         (iota <= b8(static_cast<std::uint8_t>(b < n ? b : n)));
}
}  // namespace detail

// Combines the horizontal and vertical cost rows of a base row into out, at the disparities
// min_disparity + k. weights: the row's horizontal weights in 64ths. Where one pair has no
// partner pixel the other's cost stands alone: the horizontal pair has one for the k with
// 0 <= x - min_disparity - k < width, the vertical pair for k in [v_first, v_last] (the row's,
// which the pipeline knows: the top camera's range and resampling are its). Runs of `stride`
// bytes, whole vectors. x0, x1: the pixels to do ([0, width) by default); pixel x of the three
// cost rows is at (x - x0) * stride, weights[x] is its weight.
template <class A = simd::default_arch>
inline void combine_pair_costs(const std::uint8_t* horizontal, const std::uint8_t* vertical,
                               const std::uint8_t* weights, int width, int v_first, int v_last,
                               int disparities, std::ptrdiff_t stride, std::uint8_t* out,
                               int x0 = 0, int x1 = -1, int min_disparity = 0) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  const b8 iota = simd::iota<std::uint8_t, A>();
  const b8 one(static_cast<std::uint8_t>(weight_one)), none(std::uint8_t{0});
  if (x1 < 0) x1 = width;
  for (int x = x0; x < x1; ++x) {
    const std::ptrdiff_t o = (x - x0) * stride;
    const b8 w(weights[x]);
    const int h_last = x - min_disparity, h_first = h_last - (width - 1);
    for (int k0 = 0; k0 < disparities; k0 += n) {
      b8 lane_weight = w;
      if (k0 < h_first || k0 + n - 1 > h_last || k0 < v_first || k0 + n - 1 > v_last) {
        const auto h_ok = detail::lanes_within<A>(iota, k0, h_first, h_last);
        const auto v_ok = detail::lanes_within<A>(iota, k0, v_first, v_last);
        lane_weight = simd::select(h_ok, simd::select(v_ok, w, one), simd::select(v_ok, none, w));
      }
      simd::store(out + o + k0, simd::weighted_average<A>(
                                    simd::load<std::uint8_t, A>(horizontal + o + k0),
                                    simd::load<std::uint8_t, A>(vertical + o + k0), lane_weight));
    }
  }
}

TRISTEREO_NAMESPACE_END
