// Speckle filter, as OpenCV's filterSpeckles: small patches of disparity that disagree with
// everything around them are mostly mismatches, so each region of at most max_size pixels
// becomes invalid. A region is a 4-connected set of valid pixels in which neighbours differ by
// at most max_difference pixels (chained: its extremes may differ by more). As in OpenCV
// (`count <= maxSpeckleSize`), a region of exactly max_size pixels goes too. Pixels that touch
// only diagonally are not neighbours.
//
// Both encodings of the pipelines' output (disparity_encoding.hpp) are filtered in place:
// float, where a pixel that is not finite (+inf, NaN) is invalid, joins no region and is left
// as it is, and removed pixels become +inf; int16 with 4 fractional bits, where invalid_fixed
// (invalid_fixed_disparity, or a pipeline's invalid_fixed_disparity_for its range) is invalid.
// Differences are measured in 1/16 px in both: float disparities are rounded as the fixed-point
// output rounds them (half away from zero), so a float image and its fixed-point encoding lose the
// same pixels. The test is then |round(16 a) - round(16 b)| <= 16 max_difference, which is OpenCV's
// on StereoSGBM's CV_16S output with speckleRange = max_difference. (A float disparity that rounds
// to -1, whose encoding is the invalid sentinel, is the one case where the two can differ.)
//
// Regions are the connected components of the input image, found before anything is removed,
// so the result does not depend on the order of the search.
//
// A speckle_filter object is built for one image size: its constructor checks the parameters
// and takes its memory (its own, or the caller's: required_bytes()), two int32 per pixel and two
// rows; compute() never allocates.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../core/workspace.hpp"
#include "disparity_encoding.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct speckle_parameters {
  int max_size = 100;           // pixels, >= 1: regions of at most this many become invalid
  float max_difference = 2.0f;  // pixels, >= 0 (+inf: any valid neighbour joins)
  // the invalid value of fixed-point images (disparity_encoding.hpp)
  std::int16_t invalid_fixed = invalid_fixed_disparity;
};

namespace detail {

inline bool speckle_valid(float d, std::int16_t) noexcept {
  return std::isfinite(d);
}
inline bool speckle_valid(std::int16_t d, std::int16_t invalid) noexcept {
  return d != invalid;
}
// A disparity in 1/16 px, as the fixed-point output holds it (see the top): rounded half away
// from zero as std::lround, written out because std::round is a library call on most targets.
inline float speckle_units(float d) noexcept {
  const float x = d * static_cast<float>(1 << disparity_fraction_bits);
  if (!(std::fabs(x) < 8388608.0f)) return x;  // 2^23: floats this large are whole (or inf)
  const float t = static_cast<float>(static_cast<std::int32_t>(x));  // toward zero
  const float f = x - t;                                             // exact
  return t + static_cast<float>(int{f >= 0.5f} - int{f <= -0.5f});   // no branch: f is random
}
inline float speckle_units(std::int16_t d) noexcept {
  return d;
}
inline void speckle_invalidate(float& d, std::int16_t) noexcept {
  d = invalid_disparity;
}
inline void speckle_invalidate(std::int16_t& d, std::int16_t invalid) noexcept {
  d = invalid;
}

struct speckle_scratch {
  std::int32_t* labels = nullptr;  // a provisional region label per pixel, -1: invalid
  // per label: its parent, or minus the region's size at a root (union by size)
  std::int32_t* parent = nullptr;
  float* units = nullptr;  // two rows of disparities in 1/16 px, NaN where invalid

  bool take(workspace& ws, int width, int height) noexcept {
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    labels = ws.take<std::int32_t>(pixels);
    parent = ws.take<std::int32_t>(pixels);  // a label per pixel at most
    units = ws.take<float>(2 * static_cast<std::size_t>(width));
    return labels && parent && units;
  }
};

// The checks of the parameters (the pipelines make their own, with their names, first).
inline status check_speckle_parameters(int width, int height,
                                       const speckle_parameters& p) noexcept {
  if (width < 1 || height < 1)
    return {errc::empty_image, "speckle filter: image size must be positive"};
  if (static_cast<std::int64_t>(width) * height > std::numeric_limits<std::int32_t>::max())
    return {errc::bad_parameter,
            "speckle filter: images of at most 2^31 - 1 pixels (int32 labels)"};
  if (p.max_size < 1)
    return {errc::bad_parameter, "speckle filter: max_size must be at least 1 pixel"};
  if (!(p.max_difference >= 0.0f))
    return {errc::bad_parameter, "speckle filter: max_difference must be a number >= 0 (pixels)"};
  return {};
}

inline std::int32_t speckle_root(std::int32_t* parent, std::int32_t i) noexcept {
  std::int32_t root = i;
  while (parent[root] >= 0) root = parent[root];
  while (parent[i] >= 0) {  // path compression
    const std::int32_t next = parent[i];
    parent[i] = root;
    i = next;
  }
  return root;
}
inline std::int32_t speckle_unite(std::int32_t* parent, std::int32_t a, std::int32_t b) noexcept {
  a = speckle_root(parent, a);
  b = speckle_root(parent, b);
  if (a == b) return a;
  if (parent[a] > parent[b]) {  // the larger region stays the root
    const std::int32_t t = a;
    a = b;
    b = t;
  }
  parent[a] += parent[b];
  parent[b] = a;
  return a;
}

// Two raster passes with union-find (about twice as fast as a flood fill, whose neighbour
// visits jump between rows): the first joins each valid pixel to its left and upper neighbours
// and counts each region's size at its root, the second invalidates the pixels of the small
// ones. Returns the pixels removed.
template <class T>
std::size_t remove_speckles(const image_view<T>& d, const speckle_parameters& p,
                            const speckle_scratch& s) noexcept {
  const int w = d.width, h = d.height;
  // units are whole: |a - b| <= 16 r exactly when |a - b| <= floor(16 r)
  const float limit =
      std::floor(p.max_difference * static_cast<float>(1 << disparity_fraction_bits));
  const float none = std::numeric_limits<float>::quiet_NaN();  // joins nothing
  std::int32_t next = 0;
  for (int y = 0; y < h; ++y) {
    const T* row = d.row(y);
    float* units = s.units + (y & 1) * static_cast<std::ptrdiff_t>(w);
    const float* up = s.units + ((y + 1) & 1) * static_cast<std::ptrdiff_t>(w);
    for (int x = 0; x < w; ++x)
      units[x] = speckle_valid(row[x], p.invalid_fixed) ? speckle_units(row[x]) : none;
    std::int32_t* label = s.labels + static_cast<std::ptrdiff_t>(y) * w;
    const std::int32_t* label_up = label - w;
    for (int x = 0; x < w; ++x) {
      const float u = units[x];
      if (std::isnan(u)) {
        label[x] = -1;
        continue;
      }
      // (a NaN difference, of two units overflowed to inf, fails these too)
      std::int32_t id = -1;
      if (x > 0 && std::fabs(u - units[x - 1]) <= limit) id = label[x - 1];
      if (y > 0 && std::fabs(u - up[x]) <= limit)
        id = id < 0 ? label_up[x] : speckle_unite(s.parent, id, label_up[x]);
      if (id < 0) {
        id = next++;
        s.parent[id] = -1;
      } else {
        id = speckle_root(s.parent, id);
        --s.parent[id];
      }
      label[x] = id;
    }
  }
  const std::int32_t max_size = p.max_size;
  std::size_t removed = 0;
  for (int y = 0; y < h; ++y) {
    T* row = d.row(y);
    const std::int32_t* label = s.labels + static_cast<std::ptrdiff_t>(y) * w;
    for (int x = 0; x < w; ++x) {
      if (label[x] < 0 || -s.parent[speckle_root(s.parent, label[x])] > max_size) continue;
      speckle_invalidate(row[x], p.invalid_fixed);
      ++removed;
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

  // In place: float disparities (+inf invalid) or fixed point (parameters().invalid_fixed).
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
