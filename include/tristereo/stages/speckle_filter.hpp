// Speckle filter, as OpenCV's filterSpeckles: small patches of disparity that disagree with
// everything around them are mostly mismatches, so each region of at most max_size pixels
// becomes invalid. A region is a 4-connected set of valid pixels in which neighbours differ by
// at most max_difference pixels (chained: its extremes may differ by more). As in OpenCV
// (`count <= maxSpeckleSize`), a region of exactly max_size pixels goes too. Pixels that touch
// only diagonally are not neighbours.
//
// Both encodings of the pipelines' output (disparity_encoding.hpp) are filtered in place:
// float, where a pixel that is not finite (+inf, NaN) is invalid, joins no region and is left
// as it is, and removed pixels become +inf; int16 with 4 fractional bits, where
// invalid_fixed_disparity is invalid. Differences are measured in 1/16 px in both: float
// disparities are rounded as the fixed-point output rounds them (half away from zero), so a
// float image and its fixed-point encoding lose the same pixels. The test is then
// |round(16 a) - round(16 b)| <= 16 max_difference, which is OpenCV's on StereoSGBM's CV_16S
// output with speckleRange = max_difference. (A float disparity of -1, whose encoding is the
// invalid sentinel, is the one value on which the two can differ.)
//
// Every region is a connected component of the input, whatever order the flood fill takes:
// a pixel joins at most one region, and only pixels already assigned are removed.
//
// A speckle_filter object is built for one image size: its constructor checks the parameters
// and takes its memory (its own, or the caller's: required_bytes()), a byte and a queue slot per
// pixel; compute() never allocates.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../core/workspace.hpp"
#include "disparity_encoding.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct speckle_parameters {
  int max_size = 100;           // pixels, >= 1: regions of at most this many become invalid
  float max_difference = 2.0f;  // pixels, >= 0 (+inf: any valid neighbour joins)
};

namespace detail {

// Queue slots hold two 16-bit coordinates (half the memory of a pair of ints), hence the
// largest image side.
inline constexpr int speckle_max_side = 65535;

struct speckle_pixel {
  std::uint16_t x, y;
};

inline bool speckle_valid(float d) noexcept {
  return std::isfinite(d);
}
inline bool speckle_valid(std::int16_t d) noexcept {
  return d != invalid_fixed_disparity;
}
// A disparity in 1/16 px, as the fixed-point output holds it (see the top).
inline double speckle_units(float d) noexcept {
  return std::round(d * static_cast<float>(1 << disparity_fraction_bits));
}
inline double speckle_units(std::int16_t d) noexcept {
  return d;
}
inline void speckle_invalidate(float& d) noexcept {
  d = invalid_disparity;
}
inline void speckle_invalidate(std::int16_t& d) noexcept {
  d = invalid_fixed_disparity;
}

struct speckle_scratch {
  std::uint8_t* visited = nullptr;  // a byte per pixel: assigned to a region
  speckle_pixel* queue = nullptr;   // a slot per pixel: a region can be the whole image

  bool take(workspace& ws, int width, int height) noexcept {
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    visited = ws.take<std::uint8_t>(pixels);
    queue = ws.take<speckle_pixel>(pixels);
    return visited && queue;
  }
};

// The checks of the parameters (the pipelines make their own, with their names, first).
inline status check_speckle_parameters(int width, int height,
                                       const speckle_parameters& p) noexcept {
  if (width < 1 || height < 1)
    return {errc::empty_image, "speckle filter: image size must be positive"};
  if (width > speckle_max_side || height > speckle_max_side)
    return {errc::bad_parameter, "speckle filter: image width and height must be at most 65535"};
  if (p.max_size < 1)
    return {errc::bad_parameter, "speckle filter: max_size must be at least 1 pixel"};
  if (!(p.max_difference >= 0.0f))
    return {errc::bad_parameter, "speckle filter: max_difference must be a number >= 0 (pixels)"};
  return {};
}

// Breadth-first flood fill from each valid pixel not yet in a region, in raster order; a
// region's pixels stay in the queue, so a small one is invalidated from there. Returns the
// pixels removed.
template <class T>
std::size_t remove_speckles(const image_view<T>& d, const speckle_parameters& p,
                            const speckle_scratch& s) noexcept {
  const int w = d.width, h = d.height;
  // units are whole: |a - b| <= 16 r exactly when |a - b| <= floor(16 r)
  const double limit = std::floor(static_cast<double>(p.max_difference) *
                                  static_cast<double>(1 << disparity_fraction_bits));
  const std::size_t max_size = static_cast<std::size_t>(p.max_size);
  std::memset(s.visited, 0, static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  std::size_t removed = 0;
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t& seed = s.visited[static_cast<std::size_t>(y) * w + x];
      if (seed || !speckle_valid(d.row(y)[x])) continue;
      seed = 1;
      s.queue[0] = {static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y)};
      std::size_t tail = 1;
      for (std::size_t head = 0; head < tail; ++head) {
        const int px = s.queue[head].x, py = s.queue[head].y;
        const double units = speckle_units(d.row(py)[px]);
        auto visit = [&](int nx, int ny) noexcept {
          std::uint8_t& v = s.visited[static_cast<std::size_t>(ny) * w + nx];
          const T n = d.row(ny)[nx];
          // written so that a NaN difference (units overflowed to inf) joins nothing
          if (v || !speckle_valid(n) || !(std::fabs(speckle_units(n) - units) <= limit)) return;
          v = 1;
          s.queue[tail++] = {static_cast<std::uint16_t>(nx), static_cast<std::uint16_t>(ny)};
        };
        if (px > 0) visit(px - 1, py);
        if (px + 1 < w) visit(px + 1, py);
        if (py > 0) visit(px, py - 1);
        if (py + 1 < h) visit(px, py + 1);
      }
      if (tail > max_size) continue;
      for (std::size_t i = 0; i < tail; ++i) speckle_invalidate(d.row(s.queue[i].y)[s.queue[i].x]);
      removed += tail;
    }
  }
  return removed;
}

}  // namespace detail

class speckle_filter {
 public:
  // Checks the parameters and allocates everything compute() needs; state() says how it went.
  speckle_filter(int width, int height, const speckle_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_) state_ = detail::allocate_stage(*this, memory_, "speckle filter: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  speckle_filter(int width, int height, const speckle_parameters& parameters, std::byte* memory,
                 std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::place_stage(*this, memory, bytes,
                                   "speckle filter: memory smaller than required_bytes()");
  }
  speckle_filter(const speckle_filter&) = delete;
  speckle_filter& operator=(const speckle_filter&) = delete;
  // Movable: its pointers point into its heap block or the caller's memory.
  speckle_filter(speckle_filter&&) noexcept = default;
  speckle_filter& operator=(speckle_filter&&) noexcept = default;

  // Bytes of caller memory the second constructor needs (0 when the arguments are invalid).
  static std::size_t required_bytes(int width, int height,
                                    const speckle_parameters& parameters = {}) noexcept {
    speckle_filter probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const speckle_parameters& parameters) noexcept {
    return detail::check_speckle_parameters(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const speckle_parameters& parameters() const noexcept { return params_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  // Pixels the last compute() made invalid.
  std::size_t removed() const noexcept { return removed_; }

  // In place: float disparities (+inf invalid) or fixed point (invalid_fixed_disparity).
  status compute(image_view<float> disparity) noexcept { return run(disparity); }
  status compute(image_view<std::int16_t> disparity) noexcept { return run(disparity); }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept { return scratch_.take(ws, width_, height_); }

 private:
  speckle_filter() noexcept = default;

  status configure(int width, int height, const speckle_parameters& p) noexcept {
    if (status s = detail::check_speckle_parameters(width, height, p); !s) return s;
    width_ = width;
    height_ = height;
    params_ = p;
    return {};
  }

  template <class T>
  status run(const image_view<T>& d) noexcept {
    removed_ = 0;
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_view(d, "speckle filter: empty disparity image",
                              "speckle filter: disparity stride smaller than its width");
        !s)
      return s;
    if (!d.same_size(width_, height_))
      return {errc::size_mismatch, "speckle filter: image differs from the size it was built for"};
    removed_ = detail::remove_speckles(d, params_, scratch_);
    return {};
  }

  status state_{errc::not_initialized, "speckle filter: not constructed"};
  speckle_parameters params_;
  int width_ = 0, height_ = 0;
  std::size_t removed_ = 0;
  detail::speckle_scratch scratch_;
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
