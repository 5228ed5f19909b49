// The binocular matcher: census -> Hamming costs (1 to 3 pyramid levels, added coarse to fine;
// one by default, measured best on Middlebury and the synthetic set, see README)
// -> SGM (4 or 8 paths) -> winner-takes-all, uniqueness, sub-pixel parabola, optional
// left-right check, optional speckle filter. Composed at compile time:
//
//     tristereo::binocular<tristereo::census_9x7, tristereo::sgm<8>, tristereo::levels<3>> m(w, h,
//     params); if (!m.state()) ...                      // all checks and the one allocation are
//     here m.compute(left, right, disparity);       // no allocation, noexcept
//
// Memory: one block at construction (required_bytes()): the forward path sum, one uint16 per
// (pixel, padded disparity); the coarse levels' cost volumes (1/8 and 1/64 of the cells, one
// byte each, runs padded to whole vectors); O(width x disparities) of row state and the census
// codes; with the speckle filter, 8 bytes per pixel. Full-resolution costs are recomputed from
// the census codes in each sweep instead of being stored.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

#include "../core/executor.hpp"
#include "matcher_core.hpp"
#include "stereo_pair.hpp"

TRISTEREO_NAMESPACE_BEGIN

template <class Census = census_9x7, class Aggregation = sgm<8>, class Hierarchy = levels<1>,
          class A = simd::default_arch>
class binocular {
 public:
  using census_type = Census;
  using arch_type = A;
  static constexpr int paths = Aggregation::paths;
  static constexpr int level_count = Hierarchy::count;
  static constexpr int cameras = 2;
  // The summed cost of all levels is a byte (with unit weights: 3 x 62 = 186 for 9x7).
  static_assert(level_count * Census::max_cost <= 255, "summed census costs must fit uint8");

  binocular(int width, int height, const matcher_parameters& parameters) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::allocate_stage(*this, memory_, "cannot allocate the matcher's workspace");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned): no heap at all.
  binocular(int width, int height, const matcher_parameters& parameters, std::byte* memory,
            std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ =
          detail::place_stage(*this, memory, bytes, "matcher memory smaller than required_bytes()");
  }

  // Bytes of workspace for this size and parameters (0 when they are invalid).
  static std::size_t required_bytes(int width, int height,
                                    const matcher_parameters& parameters) noexcept {
    binocular probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  // Checks parameters without building anything.
  static status validate(int width, int height, const matcher_parameters& parameters) noexcept {
    binocular probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const matcher_parameters& parameters() const noexcept { return core_.parameters(); }
  const matcher_timing& timing() const noexcept { return timing_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // Disparity of the base (left) image; +inf where invalid.
  template <class Executor = serial_executor, detail::not_outputs<Executor> = 0>
  status compute(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 image_view<float> disparity, Executor&& executor = Executor{}) noexcept {
    return run(left, right, disparity, {}, executor);
  }
  // Fixed-point disparity (4 fractional bits); invalid_fixed_disparity_for(min_disparity) where
  // invalid (-16 unless min_disparity < 0).
  template <class Executor = serial_executor, detail::not_outputs<Executor> = 0>
  status compute(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 image_view<std::int16_t> disparity, Executor&& executor = Executor{}) noexcept {
    return run(left, right, disparity, {}, executor);
  }
  // Either, with the optional outputs (parameters.hpp: the confidence, the right view).
  template <class T, class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 image_view<T> disparity, const matcher_outputs& more,
                 Executor&& executor = Executor{}) noexcept {
    return run(left, right, disparity, more, executor);
  }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const bool core = core_.layout(ws);  // both, also when sizing (where each reports false)
    const bool pair = pair_.layout(ws);
    scratch_ =
        ws.take<std::uint8_t>(static_cast<std::size_t>(core_.strips()) * pair_.row_scratch_bytes());
    return core && pair && (scratch_ || pair_.row_scratch_bytes() == 0) && !ws.overflowed();
  }

 private:
  binocular() noexcept = default;

  status configure(int width, int height, const matcher_parameters& p) noexcept {
    if (status s = core_.configure(width, height, p); !s) return s;
    width_ = width;
    height_ = height;
    pair_.configure(width, height, p.disparities, p.hierarchy(), p.min_disparity);
    return {};
  }

  // The stages in order (DESIGN.md): census -> cost volume / hierarchy -> aggregation ->
  // selection -> consistency check -> speckle filter.
  template <class T, class Executor>
  status run(const image_view<const std::uint8_t>& left,
             const image_view<const std::uint8_t>& right, const image_view<T>& out,
             const matcher_outputs& more, Executor& executor) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = detail::check_images(width_, height_, {left, right}, out); !s) return s;
    if (status s = detail::check_outputs(width_, height_, more, core_.parameters().right_view); !s)
      return s;
    const auto t0 = detail::clock::now();
    // census of both images, and the coarse levels' cost volumes (the hierarchy) with it
    pair_.build(left, right, executor);
    timing_.census = detail::ms_since(t0);
    timing_.hierarchy = 0;  // inside census: the coarse levels are built with it
    // the full-resolution costs (plus the coarse levels'), a row at a time as the sweeps ask
    auto cost_rows = [this](int y, int x0, int x1, std::uint8_t* row, std::ptrdiff_t stride,
                            int strip) noexcept { cost_row(y, x0, x1, row, stride, strip); };
    // SGM: the forward half of the paths, into S_f
    core_.aggregate_forward(cost_rows, left, executor, timing_);
    // SGM: the backward half, and each row of S through winner-takes-all, uniqueness, sub-pixel
    // and the left-right check into out
    core_.aggregate_backward_and_select(cost_rows, left, out, more, executor, timing_);
    // the speckle filter (speckle_size > 0): small regions of disparity become invalid
    core_.filter_speckles(out, timing_);
    timing_.total = detail::ms_since(t0);
    return {};
  }

  // Costs of pixels [x0, x1) of row y (see matcher_core::aggregate_forward), in strip's scratch.
  void cost_row(int y, int x0, int x1, std::uint8_t* row, std::ptrdiff_t stride,
                int strip) noexcept {
    pair_.cost_row(y, x0, x1, row, stride, scratch_ + strip * pair_.row_scratch_bytes());
  }

  status state_{errc::not_initialized, "matcher not constructed"};
  matcher_timing timing_{};
  int width_ = 0, height_ = 0;
  detail::matcher_core<Census, paths, level_count, A> core_{};
  stereo_pair<Census, level_count, pair_orientation::horizontal, A> pair_{};
  std::uint8_t* scratch_ = nullptr;  // the pair's row scratch, one per strip
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
