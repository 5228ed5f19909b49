// The binocular matcher: census -> Hamming costs (1 to 3 pyramid levels, added coarse to fine)
// -> SGM (4 or 8 paths) -> winner-takes-all, uniqueness, sub-pixel parabola, optional
// left-right check. Composed at compile time:
//
//     tristereo::binocular<tristereo::census_9x7, tristereo::sgm<8>, tristereo::levels<3>> m(w, h, params);
//     if (!m.state()) ...                      // all checks and the one allocation are here
//     m.compute(left, right, disparity);       // no allocation, noexcept
//
// Memory: one block at construction (required_bytes()): the forward path sum, one uint16 per
// (pixel, padded disparity); the coarse levels' cost volumes (1/8 and 1/64 of the cells, one
// byte each); O(width x disparities) of row state and the census codes. Full-resolution costs
// are recomputed from the census codes in each sweep instead of being stored.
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
#include "../stages/cost_upsampling.hpp"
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

// Hierarchy tag: the number of pyramid levels whose costs are summed (1 = no hierarchy).
template <int Levels>
struct levels {
  static_assert(Levels >= 1 && Levels <= 3, "1 to 3 pyramid levels");
  static constexpr int count = Levels;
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
  upsampling upsample{};           // hierarchy: disparity and spatial interpolation
  // hierarchy: the weight of each level's own costs (full resolution first; unused levels are
  // ignored) in w0 C0 + up(w1 C1 + up(w2 C2)); the sum must fit a byte: census bits x
  // (sum of the used weights) <= 255, and w0 >= 1
  std::uint8_t level_weights[3] = {1, 1, 1};
};

// Milliseconds spent in each part of the last compute().
struct matcher_timing {
  double census = 0, hierarchy = 0, forward = 0, backward = 0, total = 0;
};

template <class Census = census_9x7, class Aggregation = sgm<8>, class Hierarchy = levels<3>,
          class A = simd::default_arch>
class binocular {
 public:
  using census_type = Census;
  using arch_type = A;
  static constexpr int paths = Aggregation::paths;
  static constexpr int level_count = Hierarchy::count;
  // The summed cost of all levels is a byte (with unit weights: 3 x 62 = 186 for 9x7).
  static_assert(level_count * Census::max_cost <= 255, "summed census costs must fit uint8");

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
    int weight = 0;
    for (int l = 0; l < level_count; ++l) weight += p.level_weights[l];
    if (p.level_weights[0] < 1) return {errc::bad_parameter, "the full-resolution level weight must be at least 1"};
    if (weight * Census::max_cost > 255)
      return {errc::bad_parameter, "level weights too large: the summed census cost must fit a byte"};
    if (status s = sgm_.configure(width, p.disparities, p.penalties, weight * Census::max_cost); !s) return s;
    width_ = width;
    height_ = height;
    parameters_ = p;
    cost_stride_ = padded_disparities<std::uint8_t, A>(p.disparities);
    return {};
  }

  // A coarse level: its images, census codes and (summed) cost volume.
  struct level {
    image_view<std::uint8_t> left, right;
    census_view base, partner;
    cost_volume_view<std::uint8_t> costs;
  };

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
    bool ok = sgm_.bind(ws);
    int w = width_, h = height_, n = parameters_.disparities;
    std::ptrdiff_t largest_run = 0;
    for (int l = 1; l < level_count; ++l) {
      w = coarser_size(w);
      h = coarser_size(h);
      n = coarser_disparities(n);
      level& c = levels_[l];
      const std::ptrdiff_t image_stride = padded_stride<std::uint8_t>(w);
      c.left = image_view<std::uint8_t>(ws.take<std::uint8_t>(static_cast<std::size_t>(image_stride) * h), w, h, image_stride);
      c.right = image_view<std::uint8_t>(ws.take<std::uint8_t>(static_cast<std::size_t>(image_stride) * h), w, h, image_stride);
      const int run = padded_disparities<std::uint8_t, A>(n);
      c.base = make_census(ws, w, h, 0, false);
      c.partner = make_census(ws, w, h, run, true);
      const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(w) * run;
      // one spare vector past the last run: the upsampling reads whole vectors
      c.costs = {ws.take<std::uint8_t>(static_cast<std::size_t>(row) * h + cache_line), w, h, n, run, row};
      largest_run = run > largest_run ? run : largest_run;
      ok = ok && c.left.data && c.right.data && c.base.data && c.partner.data && c.costs.data;
    }
    upsampling_scratch_ = level_count > 1 ? ws.take<std::uint8_t>(upsampling_scratch_bytes(largest_run)) : nullptr;
    return ok && !ws.overflowed() && scratch_.data && base_census_.data && partner_census_.data && cost_row_ &&
           forward_sum_ && total_row_ && candidates_ && right_ && (level_count == 1 || upsampling_scratch_);
  }

  census_view make_census(workspace& ws, int overread, bool mirrored) noexcept {
    return make_census(ws, width_, height_, overread, mirrored);
  }
  static census_view make_census(workspace& ws, int w, int h, int overread, bool mirrored) noexcept {
    census_view c;
    c.width = w;
    c.height = h;
    c.planes = Census::planes;
    c.stride = census_stride(w, overread);
    c.plane_stride = c.stride * h;
    c.mirrored = mirrored;
    c.data = ws.take<std::uint8_t>(static_cast<std::size_t>(c.plane_stride) * Census::planes);
    return c;
  }

  // Coarse levels, coarsest last: images, census, costs; then each level gets the one above
  // it added (coarse to fine), so level 1 holds the sum the sweeps add to full resolution.
  template <class Executor>
  void build_hierarchy(const image_view<const std::uint8_t>& left, const image_view<const std::uint8_t>& right,
                       Executor& executor) noexcept {
    for (int l = 1; l < level_count; ++l) {
      level& c = levels_[l];
      const image_view<const std::uint8_t> fl = l == 1 ? left : image_view<const std::uint8_t>(levels_[l - 1].left);
      const image_view<const std::uint8_t> fr = l == 1 ? right : image_view<const std::uint8_t>(levels_[l - 1].right);
      downsample_box(fl, c.left);
      downsample_box(fr, c.right);
      census_transform<Census, A>(c.left, c.base, scratch_, executor);
      census_transform<Census, A>(c.right, c.partner, scratch_, executor);
      const cost_volume_view<std::uint8_t> v = c.costs;
      constexpr int rows_per_task = 8;
      executor.parallel_for((v.height + rows_per_task - 1) / rows_per_task, [&](int t) {
        for (int y = t * rows_per_task; y < v.height && y < (t + 1) * rows_per_task; ++y)
          horizontal_cost_row<Census, A>(c.base, c.partner, y, v.disparities, v.row(y), v.pixel_stride);
      });
      scale_costs<A>(v, parameters_.level_weights[l]);
    }
    for (int l = level_count - 2; l >= 1; --l)
      add_upsampled<A>(levels_[l + 1].costs, levels_[l].costs, parameters_.upsample, upsampling_scratch_);
  }

  // The summed cost row y of the full-resolution level.
  void cost_row(int y) noexcept {
    horizontal_cost_row<Census, A>(base_census_, partner_census_, y, parameters_.disparities, cost_row_, cost_stride_);
    if (parameters_.level_weights[0] != 1)
      scale_bytes<A>(cost_row_, static_cast<std::ptrdiff_t>(width_) * cost_stride_, parameters_.level_weights[0]);
    if (level_count > 1)
      add_upsampled_row<A>(levels_[1].costs, y, cost_row_, cost_stride_, width_, parameters_.disparities,
                           parameters_.upsample, upsampling_scratch_);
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

    const auto th = clock::now();
    build_hierarchy(left, right, executor);
    timing_.hierarchy = ms_since(th);

    const auto t1 = clock::now();
    const std::ptrdiff_t sum_row = static_cast<std::ptrdiff_t>(width_) * sgm_.sum_stride();
    const bool guide = parameters_.penalties.adaptive_scale != 0;
    sgm_.start_sweep();
    for (int y = 0; y < height_; ++y) {
      cost_row(y);
      sgm_.forward_row(cost_row_, cost_stride_, guide ? left.row(y) : nullptr,
                       guide && y > 0 ? left.row(y - 1) : nullptr, forward_sum_ + y * sum_row);
    }
    timing_.forward = ms_since(t1);

    const auto t2 = clock::now();
    sgm_.start_sweep();
    for (int y = height_ - 1; y >= 0; --y) {
      cost_row(y);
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
  level levels_[3]{};  // [1] and [2] used
  std::uint8_t* upsampling_scratch_ = nullptr;
};

}  // namespace tristereo
