// The binocular matcher: census -> Hamming costs -> SGM (4 or 8 paths) -> winner-takes-all,
// uniqueness, sub-pixel parabola, optional left-right check. Composed at compile time:
//
//     tristereo::binocular<tristereo::census_9x7, tristereo::sgm<8>> matcher(width, height, params);
//     if (!matcher.state()) ...                      // all checks and the one allocation are here
//     matcher.compute(left, right, disparity);       // no allocation, noexcept
//
// Memory: one block at construction (required_bytes()): the forward path sum, one uint16 per
// (pixel, padded disparity), plus O(width x disparities) of row state and the census codes.
// Costs are recomputed from the census codes in each sweep instead of being stored.
#pragma once

#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../stages/census_transform.hpp"
#include "../stages/consistency_check.hpp"
#include "../stages/cost_volume.hpp"
#include "../stages/path_aggregation.hpp"
#include "../stages/subpixel.hpp"
#include "../stages/winner_takes_all.hpp"

namespace tristereo {

// Aggregation tag: semi-global matching over 4 or 8 paths.
template <int Paths>
struct sgm {
  static_assert(Paths == 4 || Paths == 8, "SGM aggregates 4 or 8 paths");
  static constexpr int paths = Paths;
};

// Fixed-point disparities: int16 with 4 fractional bits; invalid pixels hold this sentinel
// (-1.0, the value OpenCV's StereoSGBM uses with minDisparity = 0).
inline constexpr int disparity_fraction_bits = 4;
inline constexpr std::int16_t invalid_fixed_disparity = -16;
inline constexpr float invalid_disparity = std::numeric_limits<float>::infinity();

struct matcher_parameters {
  int disparities = 64;            // N: disparities 0 .. N-1 are searched
  sgm_penalties penalties{};       // P1, P2 and the adaptive P2 scale
  float uniqueness = 0.0f;         // in [0, 1): see is_unique()
  int lr_tolerance = -1;           // left-right check tolerance in pixels; < 0 turns it off
  bool subpixel = true;            // parabola fit; false gives integer disparities
};

// Milliseconds spent in each part of the last compute().
struct matcher_timing {
  double census = 0, forward = 0, backward = 0, total = 0;
};

template <class Census = census_9x7, class Aggregation = sgm<8>, class A = simd::default_arch>
class binocular {
 public:
  using census_type = Census;
  using arch_type = A;
  static constexpr int paths = Aggregation::paths;

  binocular(int width, int height, const matcher_parameters& parameters) noexcept {
    state_ = configure(width, height, parameters);
    if (!state_) return;
    workspace sizing;
    layout(sizing);
    if (!memory_.reset(sizing.used())) {
      state_ = {errc::out_of_memory, "cannot allocate the matcher's workspace"};
      return;
    }
    workspace ws(memory_.data(), memory_.size());
    layout(ws);
  }

  // Runs in caller memory (at least required_bytes(), cache-line aligned): no heap at all.
  binocular(int width, int height, const matcher_parameters& parameters, std::byte* memory, std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (!state_) return;
    workspace ws(memory, bytes);
    if (reinterpret_cast<std::uintptr_t>(memory) % cache_line != 0) {
      state_ = {errc::bad_parameter, "matcher memory must be aligned to 64 bytes"};
      return;
    }
    if (!layout(ws)) state_ = {errc::out_of_memory, "matcher memory smaller than required_bytes()"};
  }

  // Bytes of workspace for this size and parameters (0 when they are invalid).
  static std::size_t required_bytes(int width, int height, const matcher_parameters& parameters) noexcept {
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
  const matcher_parameters& parameters() const noexcept { return parameters_; }
  const matcher_timing& timing() const noexcept { return timing_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // Disparity of the base (left) image; +inf where invalid.
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 image_view<float> disparity, Executor&& executor = Executor{}) noexcept {
    return run(left, right, disparity, executor);
  }
  // Fixed-point disparity (4 fractional bits); invalid_fixed_disparity where invalid.
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 image_view<std::int16_t> disparity, Executor&& executor = Executor{}) noexcept {
    return run(left, right, disparity, executor);
  }

 private:
  binocular() noexcept = default;
  using clock = std::chrono::steady_clock;

  static double ms_since(clock::time_point t0) noexcept {
    return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
  }

  status configure(int width, int height, const matcher_parameters& p) noexcept {
    if (width <= 0 || height <= 0) return {errc::empty_image, "image size must be positive"};
    if (p.disparities < 1) return {errc::bad_disparity_range, "number of disparities must be at least 1"};
    if (p.disparities > width) return {errc::bad_disparity_range, "number of disparities exceeds the image width"};
    if (!(p.uniqueness >= 0.0f && p.uniqueness < 1.0f)) return {errc::bad_parameter, "uniqueness ratio must be in [0, 1)"};
    if (status s = sgm_.configure(width, p.disparities, p.penalties, Census::max_cost); !s) return s;
    width_ = width;
    height_ = height;
    parameters_ = p;
    cost_stride_ = padded_disparities<std::uint8_t, A>(p.disparities);
    return {};
  }

  bool layout(workspace& ws) noexcept {
    const std::ptrdiff_t scratch_stride = census_scratch_stride<Census>(width_);
    scratch_ = image_view<std::uint8_t>(ws.take<std::uint8_t>(static_cast<std::size_t>(scratch_stride) * height_),
                                        width_ + 2 * Census::radius_x, height_, scratch_stride);
    base_census_ = make_census(ws, 0, false);
    partner_census_ = make_census(ws, cost_stride_, true);
    cost_row_ = ws.take<std::uint8_t>(static_cast<std::size_t>(width_) * cost_stride_);
    const std::size_t sum_row = static_cast<std::size_t>(width_) * sgm_.sum_stride();
    forward_sum_ = ws.take<std::uint16_t>(sum_row * height_);
    total_row_ = ws.take<std::uint16_t>(sum_row);
    candidates_ = ws.take<disparity_candidate>(static_cast<std::size_t>(width_));
    right_ = ws.take<std::uint16_t>(static_cast<std::size_t>(width_));
    const bool ok = sgm_.bind(ws);
    return ok && !ws.overflowed() && scratch_.data && base_census_.data && partner_census_.data && cost_row_ &&
           forward_sum_ && total_row_ && candidates_ && right_;
  }

  census_view make_census(workspace& ws, int overread, bool mirrored) noexcept {
    census_view c;
    c.width = width_;
    c.height = height_;
    c.planes = Census::planes;
    c.stride = census_stride(width_, overread);
    c.plane_stride = c.stride * height_;
    c.mirrored = mirrored;
    c.data = ws.take<std::uint8_t>(static_cast<std::size_t>(c.plane_stride) * Census::planes);
    return c;
  }

  template <class T>
  status check_inputs(const image_view<const std::uint8_t>& left, const image_view<const std::uint8_t>& right,
                      const image_view<T>& out) const noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (left.empty() || right.empty() || out.empty()) return {errc::empty_image, "empty image"};
    if (left.stride < left.width || right.stride < right.width || out.stride < out.width)
      return {errc::bad_stride, "image stride smaller than its width"};
    if (!left.same_size(width_, height_) || !right.same_size(width_, height_) || !out.same_size(width_, height_))
      return {errc::size_mismatch, "images differ from the size the matcher was built for"};
    return {};
  }

  template <class T, class Executor>
  status run(const image_view<const std::uint8_t>& left, const image_view<const std::uint8_t>& right,
             const image_view<T>& out, Executor& executor) noexcept {
    if (status s = check_inputs(left, right, out); !s) return s;
    const auto t0 = clock::now();
    census_transform<Census, A>(left, base_census_, scratch_, executor);
    census_transform<Census, A>(right, partner_census_, scratch_, executor);
    timing_.census = ms_since(t0);

    const auto t1 = clock::now();
    const std::ptrdiff_t sum_row = static_cast<std::ptrdiff_t>(width_) * sgm_.sum_stride();
    const bool guide = parameters_.penalties.adaptive_scale != 0;
    sgm_.start_sweep();
    for (int y = 0; y < height_; ++y) {
      horizontal_cost_row<Census, A>(base_census_, partner_census_, y, parameters_.disparities, cost_row_, cost_stride_);
      sgm_.forward_row(cost_row_, cost_stride_, guide ? left.row(y) : nullptr,
                       guide && y > 0 ? left.row(y - 1) : nullptr, forward_sum_ + y * sum_row);
    }
    timing_.forward = ms_since(t1);

    const auto t2 = clock::now();
    sgm_.start_sweep();
    for (int y = height_ - 1; y >= 0; --y) {
      horizontal_cost_row<Census, A>(base_census_, partner_census_, y, parameters_.disparities, cost_row_, cost_stride_);
      sgm_.backward_row(cost_row_, cost_stride_, guide ? left.row(y) : nullptr,
                        guide && y + 1 < height_ ? left.row(y + 1) : nullptr, forward_sum_ + y * sum_row, total_row_);
      select_row(out.row(y));
    }
    timing_.backward = ms_since(t2);
    timing_.total = ms_since(t0);
    return {};
  }

  template <class T>
  void select_row(T* out) noexcept {
    const int n = parameters_.disparities;
    winner_takes_all_row<A>(total_row_, width_, n, sgm_.sum_stride(), candidates_);
    const bool lr = parameters_.lr_tolerance >= 0;
    if (lr) right_disparity_row(total_row_, width_, n, sgm_.sum_stride(), right_);
    for (int x = 0; x < width_; ++x) {
      const disparity_candidate& c = candidates_[x];
      const bool valid = is_unique(c, parameters_.uniqueness) &&
                         (!lr || is_consistent(x, c.disparity, right_, parameters_.lr_tolerance));
      const float d = parameters_.subpixel ? subpixel_disparity(c) : static_cast<float>(c.disparity);
      if constexpr (std::is_same<T, float>::value) {
        out[x] = valid ? d : invalid_disparity;
      } else {
        out[x] = valid ? static_cast<std::int16_t>(std::lround(d * (1 << disparity_fraction_bits)))
                       : invalid_fixed_disparity;
      }
    }
  }

  status state_{errc::not_initialized, "matcher not constructed"};
  matcher_parameters parameters_{};
  matcher_timing timing_{};
  int width_ = 0;
  int height_ = 0;
  int cost_stride_ = 0;
  path_aggregation<paths, A> sgm_{};
  aligned_buffer memory_{};
  image_view<std::uint8_t> scratch_{};
  census_view base_census_{};
  census_view partner_census_{};
  std::uint8_t* cost_row_ = nullptr;
  std::uint16_t* forward_sum_ = nullptr;
  std::uint16_t* total_row_ = nullptr;
  disparity_candidate* candidates_ = nullptr;
  std::uint16_t* right_ = nullptr;
};

}  // namespace tristereo
