// What every SGM pipeline shares: the parameters, the forward path sums, the two sweeps and
// the selection. A pipeline supplies the cost row of each image row (from one camera pair, or
// several combined) and the guide image for the adaptive P2.
#pragma once

#include "../core/config.hpp"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <type_traits>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../stages/consistency_check.hpp"
#include "../stages/cost_volume.hpp"
#include "../stages/path_aggregation.hpp"
#include "../stages/subpixel.hpp"
#include "../stages/trinocular_weights.hpp"
#include "../stages/winner_takes_all.hpp"
#include "stereo_pair.hpp"

TRISTEREO_NAMESPACE_BEGIN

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
  // trinocular only: how the two pairs' costs are combined, the vertical baseline over the
  // horizontal one (the top camera's disparity is ratio x d), and the regularization e of the
  // structure-tensor weights per window pixel (trinocular_weights.hpp)
  trinocular_weighting weighting = trinocular_weighting::structure_tensor;
  float vertical_ratio = 1.0f;
  std::uint16_t weight_regularization = 256;
  // the most threads compute() will use (the row state is sized for them); an executor with
  // fewer uses fewer, one with more is held to this
  int max_threads = 8;
  // SGM storage (path_aggregation.hpp): false keeps the forward path sums compact, a byte per
  // (pixel, disparity) cell, with saturating byte path costs (needs P2 < 255); true keeps them
  // exact in uint16, twice the memory, and the hierarchy's path costs in uint16
  bool exact_sums = false;
  // where the SGM sweeps' column strips meet when several threads run them: adaptive moves
  // them towards the thread the host holds back (the numbers are the same for every choice;
  // binocular only: the trinocular pipeline makes its vertical costs for fixed strips)
  strip_borders borders = strip_borders::adaptive;

  hierarchy_parameters hierarchy() const noexcept {
    hierarchy_parameters h;
    h.upsample = upsample;
    for (int i = 0; i < 3; ++i) h.level_weights[i] = level_weights[i];
    return h;
  }
};

// Milliseconds spent in each part of the last compute().
struct matcher_timing {
  double census = 0, hierarchy = 0, forward = 0, backward = 0, total = 0;
};

namespace detail {

using clock = std::chrono::steady_clock;
inline double ms_since(clock::time_point t0) noexcept {
  return std::chrono::duration<double, std::milli>(clock::now() - t0).count();
}

template <class Census, int Paths, int Levels, class A>
class matcher_core {
 public:
  // The checks of every pipeline; max_cost: the largest summed cost of a cell.
  status configure(int width, int height, const matcher_parameters& p) noexcept {
    if (width <= 0 || height <= 0) return {errc::empty_image, "image size must be positive"};
    if (p.disparities < 1) return {errc::bad_disparity_range, "number of disparities must be at least 1"};
    if (p.disparities > width) return {errc::bad_disparity_range, "number of disparities exceeds the image width"};
    if (!(p.uniqueness >= 0.0f && p.uniqueness < 1.0f)) return {errc::bad_parameter, "uniqueness ratio must be in [0, 1)"};
    int weight = 0;
    for (int l = 0; l < Levels; ++l) weight += p.level_weights[l];
    if (p.level_weights[0] < 1) return {errc::bad_parameter, "the full-resolution level weight must be at least 1"};
    if (weight * Census::max_cost > 255)
      return {errc::bad_parameter, "level weights too large: the summed census cost must fit a byte"};
    if (status s = sgm_.configure(width, p.disparities, p.penalties, weight * Census::max_cost, p.max_threads,
                                  !p.exact_sums);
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
    // the left-right check with several strips selects whole rows from a ring of totals;
    // without it each strip selects its own pixels from a row of its own (the strips' borders
    // move from row to row, so that pixels of a row shared by two strips a row apart could mix)
    ring_ = parameters_.lr_tolerance >= 0 && sgm_.strips() > 1 ? 2 * sgm_.strips() + 2 : sgm_.strips();
    total_ = ws.take<std::uint16_t>(sum_row * ring_);
    bool ok = forward_ && total_;
    for (int s = 0; s < sgm_.strips(); ++s) {
      candidates_[s] = ws.take<disparity_candidate>(static_cast<std::size_t>(width_));
      right_[s] = ws.take<std::uint16_t>(static_cast<std::size_t>(width_));
      ok = ok && candidates_[s] && right_[s];
    }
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

  // Both sweeps and the selection. make_cost_row(y, x0, x1, out, stride, strip) fills the
  // costs of pixels [x0, x1) of row y; guide is the base image (for the adaptive P2).
  // The selection runs on the totals as the backward sweep leaves them, each strip on its own
  // pixels (the totals of a row never reach memory). The left-right check needs whole rows:
  // with more than one strip the backward sweep leaves them in a ring, and the strip that
  // completes a row selects it.
  template <class CostRow, class T, class Executor>
  void run(CostRow&& make_cost_row, image_view<const std::uint8_t> guide, const image_view<T>& out,
           matcher_timing& timing, Executor& executor) noexcept {
    const int strips = sgm_.strips_for(concurrency_of(executor));
    struct source {
      matcher_core& core;
      CostRow& make;
      image_view<const std::uint8_t> guide_image;
      const image_view<T>& out;
      bool adaptive;
      int busy;  // strips that complete a row; 0: each selects its own pixels
      void cost(int y, int x0, int x1, std::uint8_t* row, std::ptrdiff_t stride, int strip) noexcept {
        make(y, x0, x1, row, stride, strip);
      }
      const std::uint8_t* guide(int y) const noexcept { return adaptive ? guide_image.row(y) : nullptr; }
      std::uint8_t* forward(int y) const noexcept { return core.forward_ + static_cast<std::size_t>(y) * core.sgm_.forward_row_bytes(); }
      std::uint16_t* total(int y, int strip) noexcept {
        if (busy == 0) return core.total_row(strip);
        // the ring slot's previous row must have been selected
        const int step = core.height_ - 1 - y, slot = step % core.ring_;
        wait_for(core.selected_[slot], step - core.ring_);
        return core.total_row(slot);
      }
      void row_done(int y, int x0, int x1, int strip) noexcept {
        if (busy == 0) {
          core.select_row(core.total_row(strip), out.row(y), strip, x0, x1);
          return;
        }
        const int step = core.height_ - 1 - y, slot = step % core.ring_;
        if (core.finished_[slot].fetch_add(1, std::memory_order_acq_rel) + 1 < busy) return;
        core.finished_[slot].store(0, std::memory_order_relaxed);
        core.select_row(core.total_row(slot), out.row(y), strip, 0, core.width_);
        core.selected_[slot].store(step, std::memory_order_release);
      }
    } src{*this, make_cost_row, guide, out, parameters_.penalties.adaptive_scale != 0,
          strips == 1 || parameters_.lr_tolerance < 0 ? 0 : strips};
    for (int k = 0; k < ring_; ++k) {
      finished_[k].store(0, std::memory_order_relaxed);
      selected_[k].store(k - ring_, std::memory_order_relaxed);
    }

    const auto t1 = clock::now();
    sgm_.template sweep<+1>(height_, cost_stride_, src, executor, strips);
    timing.forward = ms_since(t1);
    const auto t2 = clock::now();
    sgm_.template sweep<-1>(height_, cost_stride_, src, executor, strips);
    timing.backward = ms_since(t2);
  }

 private:
  static constexpr int max_ring = 2 * path_aggregation<Paths, A>::max_strips + 2;
  std::uint16_t* total_row(int slot) const noexcept {
    return total_ + static_cast<std::ptrdiff_t>(slot) * width_ * sgm_.sum_stride();
  }

  // Selects pixels [x0, x1) of a row of totals (the whole row with the left-right check).
  template <class T>
  void select_row(const std::uint16_t* total, T* out, int strip, int x0, int x1) noexcept {
    const int n = parameters_.disparities;
    disparity_candidate* candidates = candidates_[strip];
    std::uint16_t* right = right_[strip];
    winner_takes_all_row<A>(total + x0 * sgm_.sum_stride(), x1 - x0, n, sgm_.sum_stride(), candidates,
                            parameters_.uniqueness > 0.0f);
    const bool lr = parameters_.lr_tolerance >= 0;
    if (lr) right_disparity_row(total, width_, n, sgm_.sum_stride(), right);
    for (int x = x0; x < x1; ++x) {
      const disparity_candidate& c = candidates[x - x0];
      const bool valid = is_unique(c, parameters_.uniqueness) &&
                         (!lr || is_consistent(x, c.disparity, right, parameters_.lr_tolerance));
      const float d = parameters_.subpixel ? subpixel_disparity(c) : static_cast<float>(c.disparity);
      if constexpr (std::is_same<T, float>::value) {
        out[x] = valid ? d : invalid_disparity;
      } else {
        out[x] = valid ? static_cast<std::int16_t>(std::lround(d * (1 << disparity_fraction_bits)))
                       : invalid_fixed_disparity;
      }
    }
  }

  matcher_parameters parameters_{};
  int width_ = 0, height_ = 0, cost_stride_ = 0;
  path_aggregation<Paths, A> sgm_{};
  std::uint8_t* forward_ = nullptr;    // S_f, forward_row_bytes() per row
  std::uint16_t* total_ = nullptr;     // ring_ rows of S
  int ring_ = 1;
  std::atomic<int> finished_[max_ring]{};  // strips done with the ring slot's row
  std::atomic<int> selected_[max_ring]{};  // the step last selected from the slot
  disparity_candidate* candidates_[path_aggregation<Paths, A>::max_strips] = {};
  std::uint16_t* right_[path_aggregation<Paths, A>::max_strips] = {};
};

// The checks every compute() makes on its images.
template <class T>
status check_images(int width, int height, std::initializer_list<image_view<const std::uint8_t>> inputs,
                    const image_view<T>& out) noexcept {
  for (const auto& in : inputs) {
    if (in.empty()) return {errc::empty_image, "empty image"};
    if (in.stride < in.width) return {errc::bad_stride, "image stride smaller than its width"};
    if (!in.same_size(width, height)) return {errc::size_mismatch, "images differ from the size the matcher was built for"};
  }
  if (out.empty()) return {errc::empty_image, "empty output image"};
  if (out.stride < out.width) return {errc::bad_stride, "output stride smaller than its width"};
  if (!out.same_size(width, height)) return {errc::size_mismatch, "output differs from the size the matcher was built for"};
  return {};
}

// One allocation (or caller memory) for a pipeline whose layout(workspace&) describes it.
template <class Pipeline>
status allocate(Pipeline& p, aligned_buffer& memory) noexcept {
  workspace sizing;
  p.layout(sizing);
  if (!memory.reset(sizing.used())) return {errc::out_of_memory, "cannot allocate the matcher's workspace"};
  workspace ws(memory.data(), memory.size());
  p.layout(ws);
  return {};
}
template <class Pipeline>
status place(Pipeline& p, std::byte* memory, std::size_t bytes) noexcept {
  if (reinterpret_cast<std::uintptr_t>(memory) % cache_line != 0)
    return {errc::bad_parameter, "matcher memory must be aligned to 64 bytes"};
  workspace ws(memory, bytes);
  if (!p.layout(ws) || ws.overflowed()) return {errc::out_of_memory, "matcher memory smaller than required_bytes()"};
  return {};
}

}  // namespace detail
TRISTEREO_NAMESPACE_END
