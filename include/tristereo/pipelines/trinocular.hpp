// The trinocular matcher (DESIGN.md step 6): the binocular pair plus a top camera displaced
// perpendicular to the baseline. Both pairs get census costs (with the same hierarchy); per
// pixel they are weighted by how much image structure lies across each pair's baseline
// (structure tensor over the census window) or simply averaged, then one SGM runs on the
// combined costs. Where one pair has no partner pixel the other pair's cost is used alone.
//
//     tristereo::trinocular<> m(w, h, params);           // params.weighting, .vertical_ratio
//     m.compute(base, right, top, disparity);
//
// A vertical baseline other than the horizontal one (vertical_ratio != 1) matches the top image
// over ratio x the disparity range and resamples those costs along the disparity axis (linear,
// in 64ths); that path is scalar and slower than ratio 1.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "../core/executor.hpp"
#include "../stages/trinocular_weights.hpp"
#include "matcher_core.hpp"
#include "stereo_pair.hpp"

TRISTEREO_NAMESPACE_BEGIN

template <class Census = census_9x7, class Aggregation = sgm<8>, class Hierarchy = levels<1>,
          class A = simd::default_arch>
class trinocular {
 public:
  using census_type = Census;
  using arch_type = A;
  static constexpr int paths = Aggregation::paths;
  static constexpr int level_count = Hierarchy::count;
  static constexpr int cameras = 3;
  static_assert(level_count * Census::max_cost <= 255, "summed census costs must fit uint8");

  trinocular(int width, int height, const matcher_parameters& parameters) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::allocate_stage(*this, memory_, "cannot allocate the matcher's workspace");
  }
  trinocular(int width, int height, const matcher_parameters& parameters, std::byte* memory,
             std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ =
          detail::place_stage(*this, memory, bytes, "matcher memory smaller than required_bytes()");
  }
  static std::size_t required_bytes(int width, int height,
                                    const matcher_parameters& parameters) noexcept {
    trinocular probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }

  const status& state() const noexcept { return state_; }
  const matcher_parameters& parameters() const noexcept { return core_.parameters(); }
  const matcher_timing& timing() const noexcept { return timing_; }
  // The last frame's per-pixel weights of the horizontal pair, in 64ths.
  image_view<const std::uint8_t> weights() const noexcept { return weights_; }

  // Disparity of the base image (+inf where invalid) from the base, right and top images.
  template <class Executor = serial_executor, detail::not_outputs<Executor> = 0>
  status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity,
                 Executor&& executor = Executor{}) noexcept {
    return run(base, right, top, disparity, {}, executor);
  }
  template <class Executor = serial_executor, detail::not_outputs<Executor> = 0>
  status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<std::int16_t> disparity,
                 Executor&& executor = Executor{}) noexcept {
    return run(base, right, top, disparity, {}, executor);
  }
  // Either, with the optional outputs (parameters.hpp: the confidence, the right view).
  template <class T, class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<T> disparity,
                 const matcher_outputs& more, Executor&& executor = Executor{}) noexcept {
    return run(base, right, top, disparity, more, executor);
  }

  bool layout(workspace& ws) noexcept {
    const bool core = core_.layout(ws);
    const bool h = horizontal_.layout(ws);
    const bool v = vertical_.layout(ws);
    // per strip: both pairs' costs of a chunk and the pairs' row scratch; shared: two blocks of
    // vertical cost rows (each strip fills its own pixels)
    strip_bytes_ =
        2 * chunk_bytes() + horizontal_.row_scratch_bytes() + vertical_.row_scratch_bytes();
    strip_scratch_ = ws.take<std::uint8_t>(static_cast<std::size_t>(core_.strips()) * strip_bytes_);
    for (auto& b : block_)
      b = ws.take<std::uint8_t>(static_cast<std::size_t>(block_rows) * block_row_bytes());
    const std::ptrdiff_t ws_stride = padded_stride<std::uint8_t>(width_);
    weights_ = image_view<std::uint8_t>(
        ws.take<std::uint8_t>(static_cast<std::size_t>(ws_stride) * height_), width_, height_,
        ws_stride);
    weights_scratch_ = ws.take<std::byte>(weights_scratch_bytes(width_));
    return core && h && v && strip_scratch_ && block_[0] && block_[1] && weights_.data &&
           weights_scratch_ && !ws.overflowed();
  }

 private:
  trinocular() noexcept = default;

  bool resampled() const noexcept { return ratio64_ != weight_one; }
  // the costs of a chunk of pixels
  std::size_t chunk_bytes() const noexcept {
    return round_up(static_cast<std::size_t>(chunk) * static_cast<std::size_t>(core_.cost_stride()),
                    cache_line);
  }
  // a row of the vertical cost block (raw top-camera costs when resampled)
  std::ptrdiff_t block_stride() const noexcept {
    return resampled() ? raw_stride_ : core_.cost_stride();
  }
  std::size_t block_row_bytes() const noexcept {
    return round_up(static_cast<std::size_t>(width_) * static_cast<std::size_t>(block_stride()),
                    cache_line);
  }

  status configure(int width, int height, const matcher_parameters& p) noexcept {
    if (status s = core_.configure(width, height, p); !s) return s;
    // the vertical costs are made block_rows rows at a time for a strip's pixels (below), so
    // a strip's pixels must stay the same from row to row
    core_.set_borders(strip_borders::fixed);
    if (!(p.vertical_ratio >= 0.125f && p.vertical_ratio <= 8.0f))
      return {errc::bad_parameter, "vertical baseline ratio must be in [0.125, 8]"};
    if (p.weight_regularization < 1)
      return {errc::bad_parameter, "weight regularization must be at least 1"};
    width_ = width;
    height_ = height;
    ratio64_ = static_cast<int>(std::lround(p.vertical_ratio * weight_one));
    const int m = p.min_disparity, step = 1 << (level_count - 1);
    if (resampled()) {
      // the top camera's range: ratio x [m, m + N - 1] in whole disparities, from a multiple
      // of the hierarchy's step, plus one for the interpolation partner
      vertical_min_ = floor_div(floor_div(ratio64_ * m, weight_one), step) * step;
      vertical_disparities_ =
          -floor_div(-ratio64_ * (m + p.disparities - 1), weight_one) - vertical_min_ + 2;
    } else {
      vertical_min_ = m;
      vertical_disparities_ = p.disparities;
    }
    if (vertical_disparities_ > height)
      return {errc::bad_disparity_range,
              "disparity range of the top camera exceeds the image height"};
    if (vertical_min_ <= -height || vertical_min_ + vertical_disparities_ > height)
      return {errc::bad_disparity_range,
              "disparity range of the top camera must lie inside (-height, height)"};
    raw_stride_ = padded_disparities<std::uint8_t, A>(vertical_disparities_);
    horizontal_.configure(width, height, p.disparities, p.hierarchy(), m);
    vertical_.configure(width, height, vertical_disparities_, p.hierarchy(), vertical_min_);
    return {};
  }

  static int floor_div(int a, int b) noexcept {  // b > 0
    return a >= 0 ? a / b : -((-a + b - 1) / b);
  }

  // Vertical costs at ratio x d, d = min_disparity + k, linear between the two nearest
  // top-camera disparities (the raw costs start at vertical_min_).
  void resample_row(const std::uint8_t* raw_row, std::uint8_t* vertical_row, int count, int n,
                    int min_disparity) const noexcept {
    for (int x = 0; x < count; ++x) {
      const std::uint8_t* raw = raw_row + x * raw_stride_;
      std::uint8_t* out = vertical_row + x * core_.cost_stride();
      for (int k = 0; k < n; ++k) {
        const int pos = ratio64_ * (min_disparity + k) - weight_one * vertical_min_,
                  i = pos / weight_one, f = pos % weight_one;
        out[k] = static_cast<std::uint8_t>(
            ((weight_one - f) * raw[i] + f * raw[i + 1] + weight_one / 2) / weight_one);
      }
    }
  }

  // The vertical costs are made block_rows rows at a time, in one pass over the pixels (the
  // partner's census runs of a row outgrow the cache otherwise, see vertical_cost_rows). Each
  // strip keeps two blocks of its pixels, in two shared buffers: the block its sweep is in, and
  // the next one, which it makes a slice of pixels per row served, so that every row costs the
  // same and no strip holds up its neighbours with a burst. Blocks are aligned to multiples of
  // block_rows. Both pairs' costs are then combined a chunk of pixels at a time, in L1.
  static constexpr int block_rows = 8;
  static constexpr int chunk = 32;
  struct vertical_blocks {
    int x0 = 0, x1 = -1;                      // the strip's pixels
    int dir = 0;                              // +1: rows top to bottom, -1: bottom to top
    int last_y = 0;                           // the row served last
    int first[2] = {0, 0}, rows[2] = {0, 0};  // buffer b holds rows [first, first + rows)
    int current = 0;                          // the buffer of the block the sweep is in
  };

  void aim(vertical_blocks& v, int b, int first) const noexcept {
    v.first[b] = first;
    v.rows[b] = first < 0 || first >= height_
                    ? 0
                    : (first + block_rows < height_ ? block_rows : height_ - first);
  }
  // A strip's scratch (see layout()).
  struct strip_scratch {
    std::uint8_t *horizontal, *vertical, *horizontal_pair, *vertical_pair;
  };
  strip_scratch scratch_of(int strip) const noexcept {
    std::uint8_t* p = strip_scratch_ + static_cast<std::size_t>(strip) * strip_bytes_;
    return {p, p + chunk_bytes(), p + 2 * chunk_bytes(),
            p + 2 * chunk_bytes() + horizontal_.row_scratch_bytes()};
  }
  // Pixels [x0, x1) of buffer b's block.
  void fill(const vertical_blocks& v, int b, int x0, int x1, int strip) noexcept {
    vertical_.cost_rows(v.first[b], v.rows[b], x0, x1, block_[b] + x0 * block_stride(),
                        static_cast<std::ptrdiff_t>(block_row_bytes()), block_stride(),
                        scratch_of(strip).vertical_pair);
  }

  // Row y of the vertical costs of pixels [x0, x1): pixel x at the result + (x - x0) *
  // block_stride(). Rows come in sweep order, each once; a sweep starts at the top or the bottom
  // row.
  const std::uint8_t* vertical_costs(int y, int x0, int x1, int strip) noexcept {
    vertical_blocks& v = blocks_[strip];
    if (v.x0 != x0 || v.x1 != x1 || v.dir == 0 || y != v.last_y + v.dir) {  // a new sweep
      v = vertical_blocks{};
      v.x0 = x0;
      v.x1 = x1;
      v.dir = y == 0 ? 1 : -1;
      aim(v, 0, y / block_rows * block_rows);
      fill(v, 0, x0, x1, strip);
      aim(v, 1, v.first[0] + v.dir * block_rows);
    } else if (y < v.first[v.current] || y >= v.first[v.current] + v.rows[v.current]) {
      v.current ^= 1;  // into the next block, complete by now
      aim(v, v.current ^ 1, v.first[v.current] + v.dir * block_rows);
    }
    v.last_y = y;
    const int next = v.current ^ 1, rows = v.rows[v.current];
    if (v.rows[next] >
        0) {  // this row's slice of the next block: the block's k-th row in sweep order, slice k
      const int k = v.dir > 0 ? y - v.first[v.current] : v.first[v.current] + rows - 1 - y;
      const int slice = (x1 - x0 + rows - 1) / rows;
      const int a = x0 + k * slice, b = a + slice < x1 ? a + slice : x1;
      if (a < b) fill(v, next, a, b, strip);
    }
    return block_[v.current] +
           (y - v.first[v.current]) * static_cast<std::ptrdiff_t>(block_row_bytes()) +
           x0 * block_stride();
  }

  void cost_row(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride,
                int strip) noexcept {
    const int n = core_.parameters().disparities, m = core_.parameters().min_disparity;
    const strip_scratch scratch = scratch_of(strip);
    const std::uint8_t* vertical = vertical_costs(y, x0, x1, strip);
    // the k whose top-camera row y + ratio x (m + k) is inside the image
    const int v_first = -floor_div(weight_one * y, ratio64_) - m,
              v_last = floor_div(weight_one * (height_ - 1 - y), ratio64_) - m;
    for (int c0 = x0; c0 < x1; c0 += chunk) {
      const int c1 = c0 + chunk < x1 ? c0 + chunk : x1;
      horizontal_.cost_row(y, c0, c1, scratch.horizontal, stride, scratch.horizontal_pair);
      const std::uint8_t* v = vertical + (c0 - x0) * block_stride();
      if (resampled()) resample_row(v, scratch.vertical, c1 - c0, n, m);
      combine_pair_costs<A>(scratch.horizontal, resampled() ? scratch.vertical : v, weights_.row(y),
                            width_, v_first, v_last, n, stride, out + (c0 - x0) * stride, c0, c1,
                            m);
    }
  }

  // The stages in order (DESIGN.md): census -> cost volumes / hierarchy (both pairs) ->
  // trinocular weights -> aggregation -> selection -> consistency check -> speckle
  // filter.
  template <class T, class Executor>
  status run(const image_view<const std::uint8_t>& base,
             const image_view<const std::uint8_t>& right, const image_view<const std::uint8_t>& top,
             const image_view<T>& out, const matcher_outputs& more, Executor& executor) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = detail::check_images(width_, height_, {base, right, top}, out); !s) return s;
    if (status s = detail::check_outputs(width_, height_, more, core_.parameters().right_view); !s)
      return s;
    const auto t0 = detail::clock::now();
    // census of the three images, and each pair's coarse cost volumes (the hierarchy) with it
    horizontal_.build(base, right, executor);
    vertical_.build(base, top, executor);
    // how much each pair's costs count at each pixel
    weigh_pairs(base);
    timing_.census = detail::ms_since(t0);
    timing_.hierarchy = 0;
    // the combined costs of both pairs, a row at a time as the sweeps ask
    for (auto& b : blocks_) b = vertical_blocks{};  // new images
    auto cost_rows = [this](int y, int x0, int x1, std::uint8_t* row, std::ptrdiff_t stride,
                            int strip) noexcept { cost_row(y, x0, x1, row, stride, strip); };
    // SGM: the forward half of the paths, into S_f
    core_.aggregate_forward(cost_rows, base, executor, timing_);
    // SGM: the backward half, and each row of S through winner-takes-all, uniqueness, sub-pixel
    // and the left-right check into out
    core_.aggregate_backward_and_select(cost_rows, base, out, more, executor, timing_);
    // the speckle filter (speckle_size > 0): small regions of disparity become invalid
    core_.filter_speckles(out, timing_);
    timing_.total = detail::ms_since(t0);
    return {};
  }

  // The per-pixel weights of the horizontal pair (weights_): from the structure tensor over
  // the census window, or equal.
  void weigh_pairs(const image_view<const std::uint8_t>& base) noexcept {
    const matcher_parameters& p = core_.parameters();
    if (p.weighting == trinocular_weighting::structure_tensor) {
      structure_tensor_weights(base, weights_, Census::width, Census::height,
                               p.weight_regularization, weights_scratch_,
                               weights_scratch_bytes(width_));
    } else {
      for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) weights_(x, y) = weight_one / 2;
    }
  }

  status state_{errc::not_initialized, "matcher not constructed"};
  matcher_timing timing_{};
  int width_ = 0, height_ = 0;
  int ratio64_ = weight_one;                         // vertical baseline ratio in 64ths
  int vertical_disparities_ = 0, vertical_min_ = 0;  // the top camera's range
  std::ptrdiff_t raw_stride_ = 0;
  detail::matcher_core<Census, paths, level_count, A> core_{};
  stereo_pair<Census, level_count, pair_orientation::horizontal, A> horizontal_{};
  stereo_pair<Census, level_count, pair_orientation::vertical, A> vertical_{};
  std::uint8_t* strip_scratch_ = nullptr;  // per strip: see layout()
  std::size_t strip_bytes_ = 0;
  std::uint8_t* block_[2] = {};  // block_rows rows of vertical costs each
  vertical_blocks blocks_[path_aggregation<paths, A>::max_strips]{};  // per strip
  image_view<std::uint8_t> weights_{};
  std::byte* weights_scratch_ = nullptr;
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
