// Wire regions and wire edge pixels (DESIGN.md step 7). A wire probability map from any source
// (a CNN, or ridge_detector) is thresholded and dilated into regions; the wire edge pixels
// are the Canny edges inside them, the only pixels the wire matcher looks at.
//
//   maps         uint8 with 255 = 1.0 (as the command-line tool reads them), or float in [0, 1].
//                A float map holding NaN or a value outside [0, 1] is refused (bad_parameter),
//                and so is a map of another size than configured (size_mismatch).
//   threshold    a pixel is a region seed when p >= threshold (uint8: when v / 255 >= threshold).
//   dilation     a disc: a pixel is in the region when a seed lies within Euclidean distance
//                dilation_radius of it. Per row, the distance to the nearest seed of the row
//                (two scalar sweeps, saturated at 255); per pixel, a vectorised test of the
//                rows within the radius against sqrt(r^2 - dy^2).
//   edges        any nonzero pixel of the edge map is an edge; the output is 255 on edges inside
//                the regions and 0 elsewhere, so an edge outside a region is never returned.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "../core/workspace.hpp"
#include "gradients.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct wire_region_parameters {
  float threshold = 0.5f;   // in (0, 1]
  int dilation_radius = 3;  // px, 0 ... 100
};

// out = 255 where edges and regions are both nonzero, else 0 (all three the same size).
template <class A = simd::default_arch>
inline status mask_edges(image_view<const std::uint8_t> edges,
                         image_view<const std::uint8_t> regions,
                         image_view<std::uint8_t> out) noexcept {
  if (status s =
          check_view(edges, "mask edges: empty edge map", "mask edges: stride smaller than width");
      !s)
    return s;
  if (status s = check_view(regions, "mask edges: empty region map",
                            "mask edges: stride smaller than width");
      !s)
    return s;
  if (status s =
          check_view(out, "mask edges: empty output", "mask edges: stride smaller than width");
      !s)
    return s;
  if (!regions.same_size(edges) || !out.same_size(edges))
    return {errc::size_mismatch, "mask edges: edge map, regions and output differ in size"};
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  const b8 zero(std::uint8_t{0}), on(std::uint8_t{255});
  for (int y = 0; y < edges.height; ++y) {
    const std::uint8_t* e = edges.row(y);
    const std::uint8_t* r = regions.row(y);
    std::uint8_t* o = out.row(y);
    for (int x = 0; x < edges.width; x += n) {
      const int count = edges.width - x;
      const b8 ev = detail::load_part<std::uint8_t, A>(e + x, count),
               rv = detail::load_part<std::uint8_t, A>(r + x, count);
      detail::store_part<std::uint8_t, A>(
          o + x, simd::select((ev != zero) & (rv != zero), on, zero), count);
    }
  }
  return {};
}

template <class A = simd::default_arch>
class wire_regions {
 public:
  wire_regions(int width, int height, const wire_region_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_) state_ = detail::allocate_stage(*this, memory_, "wire regions: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  wire_regions(int width, int height, const wire_region_parameters& parameters, std::byte* memory,
               std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::place_stage(*this, memory, bytes,
                                   "wire regions: memory smaller than required_bytes()");
  }
  wire_regions(const wire_regions&) = delete;
  wire_regions& operator=(const wire_regions&) = delete;

  static std::size_t required_bytes(int width, int height,
                                    const wire_region_parameters& parameters = {}) noexcept {
    wire_regions probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const wire_region_parameters& parameters) noexcept {
    wire_regions probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const wire_region_parameters& parameters() const noexcept { return parameters_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }
  // The dilated regions of the last successful call (255 inside, 0 outside).
  image_view<const std::uint8_t> regions() const noexcept { return regions_; }

  // The regions of a probability map. On an error the previous regions are kept.
  status compute_regions(image_view<const std::uint8_t> probability) noexcept {
    return regions_of(probability);
  }
  status compute_regions(image_view<const float> probability) noexcept {
    return regions_of(probability);
  }

  // The wire edge pixels: 255 where edges (nonzero = edge) lie inside the regions of probability.
  status compute(image_view<const std::uint8_t> probability, image_view<const std::uint8_t> edges,
                 image_view<std::uint8_t> wire_edges) noexcept {
    if (status s = check_edges(edges, wire_edges); !s) return s;
    if (status s = regions_of(probability); !s) return s;
    return mask_edges<A>(edges, regions_, wire_edges);
  }
  status compute(image_view<const float> probability, image_view<const std::uint8_t> edges,
                 image_view<std::uint8_t> wire_edges) noexcept {
    if (status s = check_edges(edges, wire_edges); !s) return s;
    if (status s = regions_of(probability); !s) return s;
    return mask_edges<A>(edges, regions_, wire_edges);
  }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const std::ptrdiff_t stride = padded_stride<std::uint8_t>(width_);
    auto* d = ws.take<std::uint8_t>(static_cast<std::size_t>(stride) * height_);
    auto* r = ws.take<std::uint8_t>(static_cast<std::size_t>(stride) * height_);
    if (ws.sizing() || ws.overflowed()) return false;
    distance_ = {d, width_, height_, stride};
    regions_ = {r, width_, height_, stride};
    std::memset(d, 0xFF, static_cast<std::size_t>(stride) * height_);
    std::memset(r, 0, static_cast<std::size_t>(stride) * height_);
    return true;
  }

 private:
  using b8 = simd::batch<std::uint8_t, A>;
  static constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  static constexpr int max_radius = 100;

  wire_regions() noexcept = default;

  status configure(int width, int height, const wire_region_parameters& p) noexcept {
    if (width <= 0 || height <= 0)
      return {errc::empty_image, "wire regions: image size must be positive"};
    if (!(p.threshold > 0.0f && p.threshold <= 1.0f))
      return {errc::bad_parameter, "wire regions: threshold must lie in (0, 1]"};
    if (p.dilation_radius < 0 || p.dilation_radius > max_radius)
      return {errc::bad_parameter, "wire regions: dilation radius must lie in [0, 100]"};
    width_ = width;
    height_ = height;
    parameters_ = p;
    // the smallest byte whose probability v / 255 reaches the threshold (computed as a float map
    // would be compared, so both kinds of map agree)
    threshold8_ = 256;
    for (int v = 255; v >= 0; --v)
      if (static_cast<float>(v) / 255.0f >= p.threshold) threshold8_ = v;
    const int r = p.dilation_radius;
    for (int dy = 0; dy <= r; ++dy)
      reach_[dy] = static_cast<std::uint8_t>(std::floor(std::sqrt(double(r * r - dy * dy)) + 1e-9));
    return {};
  }

  status check_edges(image_view<const std::uint8_t> edges,
                     image_view<std::uint8_t> wire_edges) const noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_view(edges, "wire regions: empty edge map",
                              "wire regions: edge stride smaller than width");
        !s)
      return s;
    if (status s = check_view(wire_edges, "wire regions: empty output",
                              "wire regions: output stride smaller than width");
        !s)
      return s;
    if (!edges.same_size(width_, height_) || !wire_edges.same_size(width_, height_))
      return {errc::size_mismatch,
              "wire regions: edge map or output differs from the configured size"};
    return {};
  }

  // Distance along the row to the nearest seed, saturated at 255 (forward then backward sweep).
  template <class Seed>
  void row_distance(std::uint8_t* d, Seed&& seed) const noexcept {
    int run = 255;
    for (int x = 0; x < width_; ++x) {
      run = seed(x) ? 0 : (run < 255 ? run + 1 : 255);
      d[x] = static_cast<std::uint8_t>(run);
    }
    run = 255;
    for (int x = width_ - 1; x >= 0; --x) {
      run = seed(x) ? 0 : (run < 255 ? run + 1 : 255);
      if (run < d[x]) d[x] = static_cast<std::uint8_t>(run);
    }
  }

  template <class T>
  status regions_of(image_view<const T> probability) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_view(probability, "wire regions: empty probability map",
                              "wire regions: map stride smaller than width");
        !s)
      return s;
    if (!probability.same_size(width_, height_))
      return {errc::size_mismatch,
              "wire regions: probability map differs from the configured size"};
    if constexpr (std::is_same<T, float>::value) {
      // checked whole before anything is written: a refused map leaves the last regions intact
      for (int y = 0; y < height_; ++y) {
        const float* p = probability.row(y);
        for (int x = 0; x < width_; ++x)
          if (!(p[x] >= 0.0f && p[x] <= 1.0f))
            return {errc::bad_parameter,
                    "wire regions: probability map holds NaN or a value outside [0, 1]"};
      }
      const float t = parameters_.threshold;
      for (int y = 0; y < height_; ++y) {
        const float* p = probability.row(y);
        row_distance(distance_.row(y), [&](int x) { return p[x] >= t; });
      }
    } else {
      const int t = threshold8_;
      for (int y = 0; y < height_; ++y) {
        const std::uint8_t* p = probability.row(y);
        row_distance(distance_.row(y), [&](int x) { return p[x] >= t; });
      }
    }
    dilate();
    return {};
  }

  void dilate() noexcept {
    const int r = parameters_.dilation_radius;
    const b8 on(std::uint8_t{255}), off(std::uint8_t{0});
    for (int y = 0; y < height_; ++y) {
      const int y0 = y - r < 0 ? 0 : y - r, y1 = y + r >= height_ ? height_ - 1 : y + r;
      std::uint8_t* out = regions_.row(y);
      for (int x = 0; x < width_; x += n) {
        auto inside = simd::load<std::uint8_t, A>(distance_.row(y0) + x) <=
                      b8(reach_[y - y0 < 0 ? y0 - y : y - y0]);
        for (int yy = y0 + 1; yy <= y1; ++yy)
          inside = inside | (simd::load<std::uint8_t, A>(distance_.row(yy) + x) <=
                             b8(reach_[yy < y ? y - yy : yy - y]));
        detail::store_part<std::uint8_t, A>(out + x, simd::select(inside, on, off), width_ - x);
      }
    }
  }

  status state_{errc::not_initialized, "wire regions not constructed"};
  wire_region_parameters parameters_{};
  int width_ = 0, height_ = 0;
  int threshold8_ = 256;
  std::uint8_t reach_[max_radius + 1] = {};
  image_view<std::uint8_t> distance_{}, regions_{};
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
