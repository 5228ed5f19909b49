// What every SGM pipeline shares: the forward path sums, the two sweeps and the selection
// (the parameters are in parameters.hpp). A pipeline supplies the cost row of each image row
// (from one camera pair, or several combined) and the guide image for the adaptive P2, and
// runs the stages in order: aggregate_forward, then aggregate_backward_and_select.
#pragma once

#include "../core/config.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <type_traits>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../stages/consistency_check.hpp"
#include "../stages/cost_volume.hpp"
#include "../stages/path_aggregation.hpp"
#include "../stages/speckle_filter.hpp"
#include "../stages/subpixel.hpp"
#include "../stages/trinocular_weights.hpp"
#include "../stages/winner_takes_all.hpp"
#include "parameters.hpp"
#include "stereo_pair.hpp"

TRISTEREO_NAMESPACE_BEGIN

namespace detail {

using clock = std::chrono::steady_clock;
inline double ms_since(clock::time_point t0) noexcept {
  return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
}

inline speckle_parameters speckle_of(const matcher_parameters& p) noexcept {
  return {p.speckle_size, p.speckle_range, invalid_fixed_disparity_for(p.min_disparity)};
}

// The disparity range's checks, against the image's extent along the baseline (width, or
// height for a vertical pair; the fixed-point output's int16 bounds them too).
inline status check_disparity_range(int extent, int min_disparity, int disparities,
                                    int levels) noexcept {
  if (disparities < 1)
    return {errc::bad_disparity_range, "number of disparities must be at least 1"};
  if (disparities > extent)
    return {errc::bad_disparity_range, "number of disparities exceeds the image width"};
  if (min_disparity <= -extent || min_disparity > extent - disparities)
    return {errc::bad_disparity_range,
            "disparity range min_disparity .. min_disparity + N - 1 must lie inside "
            "(-width, width)"};
  constexpr int fixed_limit = 32767 >> disparity_fraction_bits;  // 2047 px
  if (min_disparity - 1 < -fixed_limit - 1 || min_disparity + disparities - 1 > fixed_limit)
    return {errc::bad_disparity_range,
            "disparities must lie in [-2047, 2047] (the int16 fixed-point output)"};
  if (min_disparity % (1 << (levels - 1)) != 0)
    return {errc::bad_disparity_range,
            levels == 2 ? "with 2 pyramid levels min_disparity must be even"
                        : "with 3 pyramid levels min_disparity must be a multiple of 4"};
  return {};
}

// The speckle options' checks (the polarized pipeline, which runs the filter itself, makes
// them too).
inline status check_speckle(int width, int height, const matcher_parameters& p) noexcept {
  if (p.speckle_size < 0)
    return {errc::bad_parameter, "speckle size must be at least 0 pixels (0: no speckle filter)"};
  if (!(p.speckle_range >= 0.0f))
    return {errc::bad_parameter, "speckle range must be a number >= 0 (pixels)"};
  if (p.speckle_size > 0) return speckle_filter::validate(width, height, speckle_of(p));
  return {};
}

template <class Census, int Paths, int Levels, class A>
class matcher_core {
 public:
  // The checks of every pipeline; max_cost: the largest summed cost of a cell.
  status configure(int width, int height, const matcher_parameters& p) noexcept {
    if (width <= 0 || height <= 0) return {errc::empty_image, "image size must be positive"};
    if (status s = check_disparity_range(width, p.min_disparity, p.disparities, Levels); !s)
      return s;
    if (!(p.uniqueness >= 0.0f && p.uniqueness < 1.0f))
      return {errc::bad_parameter, "uniqueness ratio must be in [0, 1)"};
    if (status s = check_speckle(width, height, p); !s) return s;
    int weight = 0;
    for (int l = 0; l < Levels; ++l) weight += p.level_weights[l];
    if (p.level_weights[0] < 1)
      return {errc::bad_parameter, "the full-resolution level weight must be at least 1"};
    if (weight * Census::max_cost > 255)
      return {errc::bad_parameter,
              "level weights too large: the summed census cost must fit a byte"};
    if (status s = sgm_.configure(width, p.disparities, p.penalties, weight * Census::max_cost,
                                  p.max_threads, !p.exact_sums);
        !s)
      return s;
    sgm_.set_borders(p.borders);
    width_ = width;
    height_ = height;
    parameters_ = p;
    cost_stride_ = padded_disparities<std::uint8_t, A>(p.disparities);
    return {};
  }

  bool layout(workspace& ws) noexcept {
    const std::size_t sum_row = static_cast<std::size_t>(width_) * sgm_.sum_stride();
    forward_ = ws.take<std::uint8_t>(sgm_.forward_row_bytes() * height_);
    // the left-right check and the right view with several strips select whole rows from a
    // ring of totals; without them each strip selects its own pixels from a row of its own (the
    // strips' borders move from row to row, so that pixels of a row shared by two strips a row
    // apart could mix)
    ring_ = whole_rows() && sgm_.strips() > 1 ? 2 * sgm_.strips() + 2 : sgm_.strips();
    total_ = ws.take<std::uint16_t>(sum_row * ring_);
    bool ok = forward_ && total_;
    for (int s = 0; s < sgm_.strips(); ++s) {
      candidates_[s] = ws.take<disparity_candidate>(static_cast<std::size_t>(width_));
      right_[s] = ws.take<std::uint16_t>(static_cast<std::size_t>(width_));
      ok = ok && candidates_[s] && right_[s];
      if (parameters_.right_view) {
        right_candidates_[s] = ws.take<disparity_candidate>(static_cast<std::size_t>(width_));
        ok = ok && right_candidates_[s];
      }
    }
    if (parameters_.speckle_size > 0) ok = speckle_scratch_.take(ws, width_, height_) && ok;
    return sgm_.bind(ws, cost_stride_) && ok;
  }

  const matcher_parameters& parameters() const noexcept { return parameters_; }
  void set_borders(strip_borders borders) noexcept {
    parameters_.borders = borders;
    sgm_.set_borders(borders);
  }
  std::ptrdiff_t cost_stride() const noexcept { return cost_stride_; }
  // The most strips (threads) a sweep uses: per-strip scratch of the pipelines.
  int strips() const noexcept { return sgm_.strips(); }

  // SGM aggregation, the forward sweep: S_f of every cell. cost_rows(y, x0, x1, out, stride,
  // strip) fills the costs of pixels [x0, x1) of row y (pixel x at out + (x - x0) * stride,
  // strip's scratch); guide is the base image (for the adaptive P2).
  template <class CostRows, class Executor>
  void aggregate_forward(CostRows& cost_rows, image_view<const std::uint8_t> guide,
                         Executor& executor, matcher_timing& timing) noexcept {
    const int strips = sgm_.strips_for(concurrency_of(executor));
    pipeline_rows<CostRows, float> rows{*this, cost_rows,  guide, {},
                                        {},    adaptive(), 0};  // (no selection)
    const auto t0 = clock::now();
    sgm_.template sweep<+1>(height_, cost_stride_, rows, executor, strips);
    timing.forward = ms_since(t0);
  }

  // SGM aggregation, the backward sweep, with selection and the left-right check: the other
  // half of the paths plus S_f give S a row at a time, and each row of S goes straight to
  // select_row, into out. Each strip selects its own pixels (the totals of a row never reach
  // memory); the left-right check and the right view need whole rows: with more than one
  // strip the backward sweep leaves them in a ring, and the strip that completes a row
  // selects it.
  // more: the optional outputs (confidence, the right view: see parameters.hpp).
  template <class CostRows, class T, class Executor>
  void aggregate_backward_and_select(CostRows& cost_rows, image_view<const std::uint8_t> guide,
                                     const image_view<T>& out, const matcher_outputs& more,
                                     Executor& executor, matcher_timing& timing) noexcept {
    const int strips = sgm_.strips_for(concurrency_of(executor));
    const int sharing_strips = strips == 1 || !whole_rows() ? 0 : strips;
    pipeline_rows<CostRows, T> rows{*this, cost_rows, guide, out, more, adaptive(), sharing_strips};
    for (int k = 0; k < ring_; ++k) {
      finished_[k].store(0, std::memory_order_relaxed);
      selected_[k].store(k - ring_, std::memory_order_relaxed);
    }
    const auto t0 = clock::now();
    sgm_.template sweep<-1>(height_, cost_stride_, rows, executor, strips);
    timing.backward = ms_since(t0);
  }

  // The speckle filter on the selected disparities (when speckle_size > 0), in one thread: a
  // region can span the whole image.
  template <class T>
  void filter_speckles(const image_view<T>& out, matcher_timing& timing) noexcept {
    timing.speckle = 0;
    if (parameters_.speckle_size == 0) return;
    const auto t0 = clock::now();
    remove_speckles(out, speckle_of(parameters_), speckle_scratch_);
    timing.speckle = ms_since(t0);
  }

 private:
  static constexpr int max_ring = 2 * path_aggregation<Paths, A>::max_strips + 2;

  // The sweep source (path_aggregation.hpp) of a pipeline: its cost rows, the guide, S_f in the
  // core's memory and the rows of S that the backward sweep leaves for selection: one per
  // strip (sharing_strips == 0), or the ring of whole rows (see aggregate_backward_and_select).
  template <class CostRows, class T>
  struct pipeline_rows {
    matcher_core& core;
    CostRows& cost_rows;
    image_view<const std::uint8_t> guide_image;
    image_view<T> out;
    matcher_outputs more;
    bool adaptive;       // the adaptive P2 reads the guide
    int sharing_strips;  // strips that complete each row of the ring; 0: no ring
    void cost(int y, int x0, int x1, std::uint8_t* row, std::ptrdiff_t stride, int strip) noexcept {
      cost_rows(y, x0, x1, row, stride, strip);
    }
    const std::uint8_t* guide(int y) const noexcept {
      return adaptive ? guide_image.row(y) : nullptr;
    }
    std::uint8_t* forward(int y) const noexcept {
      return core.forward_ + static_cast<std::size_t>(y) * core.sgm_.forward_row_bytes();
    }
    std::uint16_t* total(int y, int strip) noexcept {
      return sharing_strips == 0 ? core.total_row(strip) : core.ring_row_to_fill(y);
    }
    void row_done(int y, int x0, int x1, int strip) noexcept {
      if (sharing_strips == 0)
        core.select_row(core.total_row(strip), out, more, y, strip, x0, x1);
      else
        core.ring_row_done(y, strip, sharing_strips, out, more);
    }
  };

  bool adaptive() const noexcept { return parameters_.penalties.adaptive_scale != 0; }
  // selection needs whole rows of S: the left-right check and the right view read them along
  // their diagonals
  bool whole_rows() const noexcept {
    return parameters_.lr_tolerance >= 0 || parameters_.right_view;
  }
  std::uint16_t* total_row(int slot) const noexcept {
    return total_ + static_cast<std::ptrdiff_t>(slot) * width_ * sgm_.sum_stride();
  }
  // The ring slot for row y of the backward sweep, once the slot's previous row is selected.
  std::uint16_t* ring_row_to_fill(int y) noexcept {
    const int step = height_ - 1 - y, slot = step % ring_;
    wait_for(selected_[slot], step - ring_);
    return total_row(slot);
  }
  // A strip has left its pixels of row y in the ring: the last of the sharing strips selects it.
  template <class T>
  void ring_row_done(int y, int strip, int sharing_strips, const image_view<T>& out,
                     const matcher_outputs& more) noexcept {
    const int step = height_ - 1 - y, slot = step % ring_;
    if (finished_[slot].fetch_add(1, std::memory_order_acq_rel) + 1 < sharing_strips) return;
    finished_[slot].store(0, std::memory_order_relaxed);
    select_row(total_row(slot), out, more, y, strip, 0, width_);
    selected_[slot].store(step, std::memory_order_release);
  }

  // Selection on pixels [x0, x1) of row y's totals (the whole row with the left-right check or
  // the right view): winner-takes-all with the uniqueness test, the sub-pixel parabola, the
  // left-right check; the confidence and the right view where asked for.
  template <class T>
  void select_row(const std::uint16_t* total, const image_view<T>& out_image,
                  const matcher_outputs& more, int y, int strip, int x0, int x1) noexcept {
    const int n = parameters_.disparities, m = parameters_.min_disparity;
    const float ratio = parameters_.uniqueness;
    disparity_candidate* candidates = candidates_[strip];
    std::uint16_t* right = right_[strip];
    T* out = out_image.row(y);
    float* confidence = more.confidence.empty() ? nullptr : more.confidence.row(y);
    float* right_out = more.right_disparity.empty() || !parameters_.right_view
                           ? nullptr
                           : more.right_disparity.row(y);
    winner_takes_all_row<A>(total + x0 * sgm_.sum_stride(), x1 - x0, n, sgm_.sum_stride(),
                            candidates, ratio > 0.0f || confidence);
    const bool lr = parameters_.lr_tolerance >= 0;
    if (right_out) {  // the right image's candidates: their D_R serves the left-right check too
      disparity_candidate* r = right_candidates_[strip];
      right_candidates_row(total, width_, n, sgm_.sum_stride(), r, m);
      for (int xr = 0; xr < width_; ++xr)
        right[xr] = r[xr].disparity == no_cost ? 0 : r[xr].disparity;
    } else if (lr) {
      right_disparity_row(total, width_, n, sgm_.sum_stride(), right, m);
    }
    for (int x = x0; x < x1; ++x) {
      const disparity_candidate& c = candidates[x - x0];
      const bool valid =
          is_unique(c, ratio) &&
          (!lr || is_consistent(x, c.disparity, right, parameters_.lr_tolerance, width_, m));
      // the candidate's disparity counts from min_disparity
      const float k =
          parameters_.subpixel ? subpixel_disparity(c) : static_cast<float>(c.disparity);
      out[x] = encoded<T>(valid, k, m);
      if (confidence) confidence[x] = valid ? margin(c) : 0.0f;
    }
    if (right_out) {
      const disparity_candidate* r = right_candidates_[strip];
      for (int xr = 0; xr < width_; ++xr) {
        const disparity_candidate& c = r[xr];
        bool valid = c.disparity != no_cost && is_unique(c, ratio);
        if (valid && lr) {  // the left-right check's mirror: the base pixel it sees agrees
          const int diff = c.disparity - candidates[xr + m + c.disparity].disparity;
          valid = (diff < 0 ? -diff : diff) <= parameters_.lr_tolerance;
        }
        const float k =
            parameters_.subpixel ? subpixel_disparity(c) : static_cast<float>(c.disparity);
        right_out[xr] = valid ? k + static_cast<float>(m) : invalid_disparity;
      }
    }
  }
  // The confidence of a selected disparity (parameters.hpp, matcher_outputs).
  static float margin(const disparity_candidate& c) noexcept {
    if (c.second == no_cost) return 1.0f;
    return c.second > c.cost ? static_cast<float>(c.second - c.cost) / static_cast<float>(c.second)
                             : 0.0f;
  }
  // A disparity, min_disparity + k, as the output type holds it: float (+inf where invalid) or
  // that float in fixed point.
  template <class T>
  static T encoded(bool valid, float k, int min_disparity) noexcept {
    const float d = k + static_cast<float>(min_disparity);
    if constexpr (std::is_same<T, float>::value)
      return valid ? d : invalid_disparity;
    else
      return valid ? static_cast<std::int16_t>(std::lround(d * (1 << disparity_fraction_bits)))
                   : invalid_fixed_disparity_for(min_disparity);
  }

  matcher_parameters parameters_{};
  int width_ = 0, height_ = 0, cost_stride_ = 0;
  path_aggregation<Paths, A> sgm_{};
  std::uint8_t* forward_ = nullptr;  // S_f, forward_row_bytes() per row
  std::uint16_t* total_ = nullptr;   // ring_ rows of S
  int ring_ = 1;
  std::atomic<int> finished_[max_ring]{};  // strips done with the ring slot's row
  std::atomic<int> selected_[max_ring]{};  // the step last selected from the slot
  speckle_scratch speckle_scratch_{};      // the speckle filter's, when speckle_size > 0
  disparity_candidate* candidates_[path_aggregation<Paths, A>::max_strips] = {};
  disparity_candidate* right_candidates_[path_aggregation<Paths, A>::max_strips] = {};
  std::uint16_t* right_[path_aggregation<Paths, A>::max_strips] = {};
};

// The checks of compute()'s optional outputs.
inline status check_outputs(int width, int height, const matcher_outputs& more,
                            bool right_view) noexcept {
  for (const image_view<float>* v : {&more.confidence, &more.right_disparity}) {
    if (v->empty()) continue;
    if (v->stride < v->width) return {errc::bad_stride, "output stride smaller than its width"};
    if (!v->same_size(width, height))
      return {errc::size_mismatch, "output differs from the size the matcher was built for"};
  }
  if (!more.right_disparity.empty() && !right_view)
    return {
        errc::bad_parameter,
        "the right image's disparity needs matcher_parameters::right_view (set at construction)"};
  return {};
}

// The checks every compute() makes on its images.
template <class T>
status check_images(int width, int height,
                    std::initializer_list<image_view<const std::uint8_t>> inputs,
                    const image_view<T>& out) noexcept {
  for (const auto& in : inputs) {
    if (in.empty()) return {errc::empty_image, "empty image"};
    if (in.stride < in.width) return {errc::bad_stride, "image stride smaller than its width"};
    if (!in.same_size(width, height))
      return {errc::size_mismatch, "images differ from the size the matcher was built for"};
  }
  if (out.empty()) return {errc::empty_image, "empty output image"};
  if (out.stride < out.width) return {errc::bad_stride, "output stride smaller than its width"};
  if (!out.same_size(width, height))
    return {errc::size_mismatch, "output differs from the size the matcher was built for"};
  return {};
}

}  // namespace detail
TRISTEREO_NAMESPACE_END
