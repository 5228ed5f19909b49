// Plane fill (DESIGN.md step 8): a specular region (glass, water) reflects something else, so
// the matcher's disparities inside it are those of the reflection. Its surroundings are usually
// matte and matched well: fit a plane d = a x + b y + c to the ring of good disparities around
// the region and fill the region with it.
//
// Per region:
//   ring     the band of width ring_width just outside the region (the region dilated by a
//            (2 ring_width + 1)^2 square, minus the region), keeping pixels of no specular region,
//            with DoLP < ring_max_dolp and a finite disparity. Too sparse (fewer than
//            min_ring_pixels, or fewer than min_ring_per_perimeter times the region's perimeter:
//            its pixels with a 4-neighbour outside it, inside the image) -> left alone. Rings
//            larger than max_ring_points are thinned evenly (every k-th pixel in raster order).
//   fit      RANSAC over triples of ring pixels (splitmix64 seeded with seed and the label, so
//            the result does not depend on the order of the regions or on the machine), inliers
//            within inlier_threshold px; then least squares (Eigen) on the inliers of the best
//            triple, and once more on the inliers of that fit. Rejected as a poor fit when the
//            inliers lie (nearly) on a line (spread across it below min_spread px), their share
//            of the ring is below min_inlier_share or their RMS residual above max_rms.
//   check    a plane that goes negative at a pixel of the region is rejected (a disparity
//            d = f b / Z >= 0; a wrong extrapolation across a large region does this first).
//   fill     every pixel of the region gets the plane's disparity (the input image is written),
//            except, with keep_in_front >= 0, those whose disparity lies more than that above the
//            plane: a mirror's reflection and what is seen through glass lie behind it, so a
//            disparity in front of it belongs to something that occludes it (a tree, a pole).
//   reflections (reflection_reach > 0) glass polarizes too little to be labelled in places
//            (face-on, or reflecting something dark), and there the matcher sees the reflection:
//            a patch lying behind the filled plane, framed by the region and by mullions on the
//            plane. An opaque facade shows nothing behind itself, so each 4-connected component
//            of unlabelled pixels within reflection_reach px of the region's box whose
//            disparities lie more than reflection_margin behind the plane gets the plane too,
//            when at least reflection_support of its border pixels are the region or lie on the
//            plane (within reflection_margin). What is behind the facade past its edge has a
//            border of other surfaces and stays.
//
// It needs only a float disparity image (+inf or NaN invalid), the DoLP image and the labels of
// specular_regions, so it works after any dense matcher. A plane_fill object is built for one
// image size: its constructor checks the parameters and takes all its memory (its own, or the
// caller's: required_bytes()), and compute() never allocates. The fit is plane_fit.hpp, the
// reflections step plane_reflections.hpp.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../core/workspace.hpp"
#include "binary_morphology.hpp"
#include "plane_fit.hpp"
#include "plane_reflections.hpp"
#include "specular_regions.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct plane_fill_parameters {
  int ring_width = 3;                   // px, 1..32
  float ring_max_dolp = 0.15f;          // ring pixels must be less polarized than this
  int min_ring_pixels = 24;             // usable ring pixels, at least 3
  float min_ring_per_perimeter = 0.5f;  // usable ring pixels per perimeter pixel, >= 0
  int max_ring_points = 8192;           // larger rings are thinned; >= 3
  float min_inlier_share = 0.5f;        // of the (thinned) ring, in [0, 1]
  float max_rms = 0.5f;                 // px, RMS residual of the inliers
  ransac_parameters ransac;
  // px: a disparity more than this above the plane (in front of the surface) is kept; < 0
  // replaces every pixel of the region
  float keep_in_front = -1.0f;
  // the reflections step (see the top): 0 turns it off
  int reflection_reach = 0;         // px, 0..4096
  float reflection_margin = 2.0f;   // px, > 0
  float reflection_support = 0.6f;  // share of a component's border, in [0, 1]
  // the smallest disparity the reflections step gives (the matcher's min_disparity: a plane
  // extrapolated below it lies beyond the range searched)
  float min_disparity = 0.0f;
};

enum class fill_outcome : std::uint8_t {
  filled,              // the region holds the plane's disparities
  sparse_ring,         // too few usable ring pixels: left alone
  poor_fit,            // degenerate ring, too few inliers or too large residuals: left alone
  negative_disparity,  // the plane is below 0 somewhere in the region: left alone
};

inline constexpr const char* to_string(fill_outcome o) noexcept {
  switch (o) {
    case fill_outcome::filled:
      return "filled";
    case fill_outcome::sparse_ring:
      return "ring too sparse";
    case fill_outcome::poor_fit:
      return "poor fit";
    case fill_outcome::negative_disparity:
      return "negative disparity";
  }
  return "unknown";
}

struct plane_fill_result {
  std::int32_t label = 0;
  fill_outcome outcome = fill_outcome::sparse_ring;
  int perimeter = 0;    // region pixels with a 4-neighbour outside it
  int ring_pixels = 0;  // usable ring pixels found
  int fit_points = 0;   // of them, given to the fit (after thinning)
  int inliers = 0;
  float inlier_share = 0.0f;
  float rms = 0.0f;
  disparity_plane plane;      // when a fit was made
  int filled_pixels = 0;      // of the region
  int reflection_pixels = 0;  // outside it (the reflections step)
};

class plane_fill {
 public:
  // Checks the parameters and allocates everything compute() needs; state() says how it went.
  plane_fill(int width, int height, const plane_fill_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_) state_ = detail::allocate_stage(*this, memory_, "plane fill: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  plane_fill(int width, int height, const plane_fill_parameters& parameters, std::byte* memory,
             std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::place_stage(*this, memory, bytes,
                                   "plane fill: memory smaller than required_bytes()");
  }
  plane_fill(const plane_fill&) = delete;
  plane_fill& operator=(const plane_fill&) = delete;
  // Movable: every pointer it holds points into its heap block or the caller's memory.
  plane_fill(plane_fill&&) noexcept = default;
  plane_fill& operator=(plane_fill&&) noexcept = default;

  // Bytes of caller memory the second constructor needs (0 when the arguments are invalid).
  static std::size_t required_bytes(int width, int height,
                                    const plane_fill_parameters& parameters = {}) noexcept {
    plane_fill probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const plane_fill_parameters& parameters) noexcept {
    plane_fill probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const plane_fill_parameters& parameters() const noexcept { return params_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // Fills the regions (as found by specular_regions on the same image) in `disparity`.
  // results: `count` entries, one per region in the given order. filled, when not empty, is set
  // to 255 at every filled pixel and 0 elsewhere.
  status compute(image_view<float> disparity, image_view<const float> dolp,
                 image_view<const std::int32_t> labels, const specular_region* regions, int count,
                 plane_fill_result* results, image_view<std::uint8_t> filled = {}) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_images(disparity, dolp, labels, filled); !s) return s;
    if (status s = check_regions(regions, count, results); !s) return s;
    if (filled.data != nullptr)
      for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) filled(x, y) = 0;
    for (int i = 0; i < count; ++i)
      results[i] = fill_region(disparity, dolp, labels, regions[i], filled);
    if (params_.reflection_reach > 0) {
      const std::size_t pixels =
          static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
      for (std::size_t k = 0; k < pixels; ++k) visited_by_[k] = 0;
      const detail::plane_reflections reflections{width_,
                                                  height_,
                                                  params_.reflection_reach,
                                                  params_.reflection_margin,
                                                  params_.reflection_support,
                                                  params_.min_disparity,
                                                  visited_by_,
                                                  component_};
      for (int i = 0; i < count; ++i)
        if (results[i].outcome == fill_outcome::filled)
          results[i].reflection_pixels =
              reflections.fill(disparity, labels, regions[i], results[i].plane, i + 1, filled);
    }
    return {};
  }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const std::size_t pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    const std::size_t points = static_cast<std::size_t>(params_.max_ring_points);
    region_band_ = ws.take<std::uint8_t>(pixels);
    morph_scratch_ = ws.take<std::uint8_t>(pixels);
    morph_row_scratch_ =
        ws.take<std::uint8_t>(static_cast<std::size_t>(width_ + 2 * params_.ring_width));
    ring_x_ = ws.take<float>(points);
    ring_y_ = ws.take<float>(points);
    ring_d_ = ws.take<float>(points);
    if (params_.reflection_reach > 0) {
      visited_by_ = ws.take<std::int32_t>(pixels);
      component_ = ws.take<std::int32_t>(pixels);
      if (!visited_by_ || !component_) return false;
    }
    return region_band_ && morph_scratch_ && morph_row_scratch_ && ring_x_ && ring_y_ && ring_d_;
  }

 private:
  plane_fill() noexcept = default;

  status configure(int width, int height, const plane_fill_parameters& p) noexcept {
    if (status s = check_parameters(width, height, p); !s) return s;
    width_ = width;
    height_ = height;
    params_ = p;
    return {};
  }
  static status check_parameters(int width, int height, const plane_fill_parameters& p) noexcept {
    if (width < 1 || height < 1)
      return {errc::empty_image, "plane fill: image size must be positive"};
    if (p.ring_width < 1 || p.ring_width > 32)
      return {errc::bad_parameter, "plane fill: ring width must be 1 to 32"};
    if (!(p.ring_max_dolp > 0.0f))
      return {errc::bad_parameter, "plane fill: ring DoLP limit must be positive"};
    if (p.min_ring_pixels < 3)
      return {errc::bad_parameter, "plane fill: a ring needs at least 3 pixels"};
    if (!(p.min_ring_per_perimeter >= 0.0f))
      return {errc::bad_parameter, "plane fill: ring per perimeter must be >= 0"};
    if (p.max_ring_points < 3)
      return {errc::bad_parameter, "plane fill: at least 3 ring points must be kept"};
    if (!(p.min_inlier_share >= 0.0f && p.min_inlier_share <= 1.0f))
      return {errc::bad_parameter, "plane fill: inlier share must be in [0, 1]"};
    if (!(p.max_rms >= 0.0f)) return {errc::bad_parameter, "plane fill: RMS limit must be >= 0"};
    return check_fit_and_reflections(p);
  }
  static status check_fit_and_reflections(const plane_fill_parameters& p) noexcept {
    if (p.ransac.iterations < 1 || p.ransac.iterations > 1000000)
      return {errc::bad_parameter, "plane fill: RANSAC iterations must be 1 to 1000000"};
    if (!(p.ransac.inlier_threshold > 0.0f))
      return {errc::bad_parameter, "plane fill: inlier threshold must be positive"};
    if (!(p.ransac.min_spread >= 0.0f))
      return {errc::bad_parameter, "plane fill: minimum spread must be >= 0"};
    if (std::isnan(p.keep_in_front))
      return {errc::bad_parameter, "plane fill: keep-in-front margin is NaN"};
    if (p.reflection_reach < 0 || p.reflection_reach > 4096)
      return {errc::bad_parameter, "plane fill: reflection reach must be 0 to 4096"};
    if (!(p.reflection_margin > 0.0f))
      return {errc::bad_parameter, "plane fill: reflection margin must be positive"};
    if (!(p.reflection_support >= 0.0f && p.reflection_support <= 1.0f))
      return {errc::bad_parameter, "plane fill: reflection support must be in [0, 1]"};
    return {};
  }

  status check_images(image_view<float> disparity, image_view<const float> dolp,
                      image_view<const std::int32_t> labels,
                      image_view<std::uint8_t> filled) const noexcept {
    const int w = width_, h = height_;
    if (status s = check_view(disparity, "plane fill: empty disparity image",
                              "plane fill: disparity stride smaller than width");
        !s)
      return s;
    if (status s = check_view(dolp, "plane fill: empty DoLP image",
                              "plane fill: DoLP stride smaller than width");
        !s)
      return s;
    if (status s = check_view(labels, "plane fill: empty label image",
                              "plane fill: label stride smaller than width");
        !s)
      return s;
    if (!disparity.same_size(w, h) || !dolp.same_size(w, h) || !labels.same_size(w, h))
      return {errc::size_mismatch, "plane fill: images differ from the configured size"};
    if (filled.data != nullptr) {
      if (!filled.same_size(w, h))
        return {errc::size_mismatch, "plane fill: filled mask differs from the configured size"};
      if (filled.stride < filled.width)
        return {errc::bad_stride, "plane fill: filled mask stride smaller than width"};
    }
    return {};
  }
  status check_regions(const specular_region* regions, int count,
                       const plane_fill_result* results) const noexcept {
    if (count < 0 || (count > 0 && (regions == nullptr || results == nullptr)))
      return {errc::bad_parameter, "plane fill: regions and results must hold count entries"};
    for (int i = 0; i < count; ++i) {
      const pixel_box& b = regions[i].box;
      if (regions[i].label < 1 || b.x0 < 0 || b.y0 < 0 || b.x1 >= width_ || b.y1 >= height_ ||
          b.x0 > b.x1 || b.y0 > b.y1)
        return {errc::bad_parameter, "plane fill: a region's label or box is outside the image"};
    }
    return {};
  }

  // The usable ring pixels of one region: in its dilated band (over `window`), in no region,
  // matte, with a disparity.
  struct ring_pixels {
    image_view<const float> disparity, dolp;
    image_view<const std::int32_t> labels;
    image_view<const std::uint8_t> band;
    pixel_box window;
    float max_dolp;
    bool usable(int x, int y) const noexcept {
      return band(x - window.x0, y - window.y0) && labels(x, y) == 0 && dolp(x, y) < max_dolp &&
             std::isfinite(disparity(x, y));
    }
    int count() const noexcept {
      int n = 0;
      for (int y = window.y0; y <= window.y1; ++y)
        for (int x = window.x0; x <= window.x1; ++x) n += usable(x, y);
      return n;
    }
  };

  // One region: ring, fit, check and fill (see the top).
  plane_fill_result fill_region(image_view<float> disparity, image_view<const float> dolp,
                                image_view<const std::int32_t> labels,
                                const specular_region& region,
                                image_view<std::uint8_t> filled) noexcept {
    const plane_fill_parameters& p = params_;
    plane_fill_result out;
    out.label = region.label;
    const ring_pixels ring = find_ring(disparity, dolp, labels, region, out.perimeter);
    out.ring_pixels = ring.count();
    if (out.ring_pixels < p.min_ring_pixels ||
        static_cast<double>(out.ring_pixels) <
            static_cast<double>(p.min_ring_per_perimeter) * out.perimeter) {
      out.outcome = fill_outcome::sparse_ring;
      return out;
    }
    const int n = sample_ring(ring, out.ring_pixels);
    out.fit_points = n;
    ransac_parameters rp = p.ransac;
    rp.seed ^= static_cast<std::uint64_t>(region.label) * 0xd1b54a32d192ed03ull;
    const plane_fit fit = fit_plane(ring_x_, ring_y_, ring_d_, n, rp);
    out.outcome = fill_outcome::poor_fit;
    if (!fit.ok) return out;
    out.plane = fit.plane;
    out.inliers = fit.inliers;
    out.inlier_share = static_cast<float>(fit.inliers) / static_cast<float>(n);
    out.rms = fit.rms;
    if (out.inlier_share < p.min_inlier_share || fit.rms > p.max_rms) return out;
    if (negative_inside(fit.plane, labels, region)) {
      out.outcome = fill_outcome::negative_disparity;
      return out;
    }
    out.filled_pixels = write_plane(fit.plane, disparity, labels, region, filled);
    out.outcome = fill_outcome::filled;
    return out;
  }

  // Marks the region in region_band_ over its window (the box grown by ring_width), counts its
  // perimeter and dilates the mark into the band the ring comes from.
  ring_pixels find_ring(image_view<const float> disparity, image_view<const float> dolp,
                        image_view<const std::int32_t> labels, const specular_region& region,
                        int& perimeter) noexcept {
    const int w = width_, h = height_, r = params_.ring_width;
    const std::int32_t id = region.label;
    const pixel_box window = detail::grown(region.box, r, w, h);
    const int bw = window.x1 - window.x0 + 1, bh = window.y1 - window.y0 + 1;
    const image_view<std::uint8_t> band(region_band_, bw, bh, bw),
        scratch(morph_scratch_, bw, bh, bw);
    perimeter = 0;
    for (int y = window.y0; y <= window.y1; ++y)
      for (int x = window.x0; x <= window.x1; ++x) {
        const bool in = labels(x, y) == id;
        band(x - window.x0, y - window.y0) = in;
        if (in && ((x > 0 && labels(x - 1, y) != id) || (x + 1 < w && labels(x + 1, y) != id) ||
                   (y > 0 && labels(x, y - 1) != id) || (y + 1 < h && labels(x, y + 1) != id)))
          ++perimeter;
      }
    detail::binary_morph_square(band, band, scratch, r, false, morph_row_scratch_);
    return {disparity, dolp, labels, band, window, params_.ring_max_dolp};
  }

  // The fit's points: every step-th usable ring pixel in raster order, at most max_ring_points.
  int sample_ring(const ring_pixels& ring, int usable) noexcept {
    const int step = (usable + params_.max_ring_points - 1) / params_.max_ring_points;
    int n = 0, seen = 0;
    for (int y = ring.window.y0; y <= ring.window.y1; ++y)
      for (int x = ring.window.x0; x <= ring.window.x1; ++x)
        if (ring.usable(x, y) && seen++ % step == 0) {
          ring_x_[n] = static_cast<float>(x);
          ring_y_[n] = static_cast<float>(y);
          ring_d_[n] = ring.disparity(x, y);
          ++n;
        }
    return n;
  }

  static bool negative_inside(const disparity_plane& plane, image_view<const std::int32_t> labels,
                              const specular_region& region) noexcept {
    const pixel_box& b = region.box;
    for (int y = b.y0; y <= b.y1; ++y)
      for (int x = b.x0; x <= b.x1; ++x)
        if (labels(x, y) == region.label && plane.at(x, y) < 0.0) return true;
    return false;
  }

  // The plane's disparity at the region's pixels but those kept in front; returns how many.
  int write_plane(const disparity_plane& plane, image_view<float> disparity,
                  image_view<const std::int32_t> labels, const specular_region& region,
                  image_view<std::uint8_t> filled) const noexcept {
    const float keep_in_front = params_.keep_in_front;
    const pixel_box& b = region.box;
    int pixels = 0;
    for (int y = b.y0; y <= b.y1; ++y)
      for (int x = b.x0; x <= b.x1; ++x)
        if (labels(x, y) == region.label) {
          const float d = static_cast<float>(plane.at(x, y));
          const float own = disparity(x, y);
          if (keep_in_front >= 0.0f && std::isfinite(own) && own > d + keep_in_front) continue;
          disparity(x, y) = d;
          if (filled.data != nullptr) filled(x, y) = 255;
          ++pixels;
        }
    return pixels;
  }

  status state_{errc::not_initialized, "plane fill: not constructed"};
  plane_fill_parameters params_;
  int width_ = 0, height_ = 0;
  std::uint8_t* region_band_ = nullptr;        // one region's mark, dilated into its band
  std::uint8_t* morph_scratch_ = nullptr;      // the dilation's intermediate image
  std::uint8_t* morph_row_scratch_ = nullptr;  // one row with the square's reach
  float* ring_x_ = nullptr;                    // the fit's points: ring pixel columns,
  float* ring_y_ = nullptr;                    // rows
  float* ring_d_ = nullptr;                    // and disparities
  std::int32_t* visited_by_ = nullptr;  // reflections step: the last region that visited a pixel
  std::int32_t* component_ = nullptr;   // reflections step: a component's pixels
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
