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
// specular_regions, so it works after any dense matcher. A plane_fill object is configured once
// for an image size and takes all its memory then; compute() never allocates.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include <Eigen/Dense>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../core/workspace.hpp"
#include "specular_regions.hpp"

TRISTEREO_NAMESPACE_BEGIN

// d = a x + b y + c, x and y in pixels of the disparity image.
struct disparity_plane {
  double a = 0, b = 0, c = 0;
  double at(double x, double y) const noexcept { return a * x + b * y + c; }
};

struct ransac_parameters {
  int iterations = 200;           // triples tried; 1..1000000
  float inlier_threshold = 1.0f;  // px of disparity, > 0
  float min_spread = 1.0f;  // px: the inliers' standard deviation across their thinnest direction
  std::uint64_t seed = 0x5eed;
};

struct plane_fit {
  bool ok = false;  // false: fewer than 3 points, no usable triple, or inliers (nearly) on a line
  disparity_plane plane;
  int inliers = 0;   // points within the threshold of the final plane
  float rms = 0.0f;  // RMS residual of those inliers, px
};

namespace detail {

// splitmix64: small, fast, and the same sequence on every machine.
class plane_rng {
 public:
  explicit plane_rng(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) noexcept { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t state_;
};

inline bool is_inlier(const disparity_plane& m, float x, float y, float d,
                      double threshold) noexcept {
  return std::fabs(m.at(x, y) - d) <= threshold;  // NaN is never an inlier
}

inline int count_inliers(const float* xs, const float* ys, const float* ds, int n,
                         const disparity_plane& m, double threshold) noexcept {
  int count = 0;
  for (int i = 0; i < n; ++i) count += is_inlier(m, xs[i], ys[i], ds[i], threshold);
  return count;
}

// Least squares plane through the inliers of `model`; false when they do not span a plane.
inline bool refit_plane(const float* xs, const float* ys, const float* ds, int n,
                        const disparity_plane& model, double threshold, double min_spread,
                        disparity_plane& out) noexcept {
  // centred coordinates keep the normal equations well conditioned
  double sx = 0, sy = 0;
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (is_inlier(model, xs[i], ys[i], ds[i], threshold)) {
      sx += xs[i];
      sy += ys[i];
      ++k;
    }
  if (k < 3) return false;
  const double mx = sx / k, my = sy / k;
  // DontAlign: 3x3 systems gain nothing from packets, and Eigen's AVX-512 reductions trip
  // GCC 12's -Wmaybe-uninitialized when inlined here
  using matrix3 = Eigen::Matrix<double, 3, 3, Eigen::DontAlign>;
  using vector3 = Eigen::Matrix<double, 3, 1, Eigen::DontAlign>;
  matrix3 ata = matrix3::Zero();
  vector3 atb = vector3::Zero();
  for (int i = 0; i < n; ++i)
    if (is_inlier(model, xs[i], ys[i], ds[i], threshold)) {
      const vector3 r(xs[i] - mx, ys[i] - my, 1.0);
      ata.noalias() += r * r.transpose();
      atb.noalias() += r * static_cast<double>(ds[i]);
    }
  // smallest eigenvalue of the inliers' 2x2 position covariance: their spread across a line
  const double cxx = ata(0, 0) / k, cyy = ata(1, 1) / k, cxy = ata(0, 1) / k;
  const double half = 0.5 * (cxx - cyy);
  const double smallest = 0.5 * (cxx + cyy) - std::sqrt(half * half + cxy * cxy);
  if (!(smallest >= min_spread * min_spread)) return false;
  const Eigen::LDLT<matrix3> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return false;
  const vector3 s = ldlt.solve(atb);
  if (!s.allFinite()) return false;
  out.a = s(0);
  out.b = s(1);
  out.c = s(2) - s(0) * mx - s(1) * my;
  return true;
}

}  // namespace detail

// Robust plane fit of d over (x, y): RANSAC, then least squares on the inliers (twice).
inline plane_fit fit_plane(const float* xs, const float* ys, const float* ds, int n,
                           const ransac_parameters& p) noexcept {
  plane_fit fit;
  if (n < 3 || p.iterations < 1 || !(p.inlier_threshold > 0.0f)) return fit;
  const double threshold = p.inlier_threshold;
  detail::plane_rng rng(p.seed);
  disparity_plane best;
  int best_count = 0;
  for (int it = 0; it < p.iterations; ++it) {
    // three distinct indices, without rejection loops
    const int i = rng.below(n);
    int j = rng.below(n - 1);
    j += j >= i;
    int k = rng.below(n - 2);
    const int lo = i < j ? i : j, hi = i < j ? j : i;
    k += k >= lo;
    k += k >= hi;
    const double x0 = xs[i], y0 = ys[i], d0 = ds[i];
    const double ux = xs[j] - x0, uy = ys[j] - y0, ud = ds[j] - d0;
    const double vx = xs[k] - x0, vy = ys[k] - y0, vd = ds[k] - d0;
    const double det = ux * vy - vx * uy;
    if (!(std::fabs(det) > 1e-9)) continue;  // collinear in the image: no plane
    disparity_plane m;
    m.a = (ud * vy - vd * uy) / det;
    m.b = (ux * vd - vx * ud) / det;
    m.c = d0 - m.a * x0 - m.b * y0;
    const int count = detail::count_inliers(xs, ys, ds, n, m, threshold);
    if (count > best_count) {
      best = m;
      best_count = count;
      if (count == n) break;
    }
  }
  if (best_count < 3) return fit;
  disparity_plane plane = best;
  for (int round = 0; round < 2; ++round)
    if (!detail::refit_plane(xs, ys, ds, n, plane, threshold, p.min_spread, plane)) return fit;
  double sum = 0;
  int inliers = 0;
  for (int i = 0; i < n; ++i)
    if (detail::is_inlier(plane, xs[i], ys[i], ds[i], threshold)) {
      const double r = plane.at(xs[i], ys[i]) - ds[i];
      sum += r * r;
      ++inliers;
    }
  if (inliers < 3) return fit;
  fit.ok = true;
  fit.plane = plane;
  fit.inliers = inliers;
  fit.rms = static_cast<float>(std::sqrt(sum / inliers));
  return fit;
}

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
  int reflection_reach = 0;          // px, 0..4096
  float reflection_margin = 2.0f;    // px, > 0
  float reflection_support = 0.6f;   // share of a component's border, in [0, 1]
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
  disparity_plane plane;  // when a fit was made
  int filled_pixels = 0;       // of the region
  int reflection_pixels = 0;   // outside it (the reflections step)
};

class plane_fill {
 public:
  plane_fill() noexcept = default;
  plane_fill(const plane_fill&) = delete;
  plane_fill& operator=(const plane_fill&) = delete;
  plane_fill(plane_fill&&) noexcept = default;
  plane_fill& operator=(plane_fill&&) noexcept = default;

  static status check(int width, int height, const plane_fill_parameters& p) noexcept {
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
    if (p.ransac.iterations < 1 || p.ransac.iterations > 1000000)
      return {errc::bad_parameter, "plane fill: RANSAC iterations must be 1 to 1000000"};
    if (!(p.ransac.inlier_threshold > 0.0f))
      return {errc::bad_parameter, "plane fill: inlier threshold must be positive"};
    if (!(p.ransac.min_spread >= 0.0f))
      return {errc::bad_parameter, "plane fill: minimum spread must be >= 0"};
    if (std::isnan(p.keep_in_front)) return {errc::bad_parameter, "plane fill: keep-in-front margin is NaN"};
    if (p.reflection_reach < 0 || p.reflection_reach > 4096)
      return {errc::bad_parameter, "plane fill: reflection reach must be 0 to 4096"};
    if (!(p.reflection_margin > 0.0f)) return {errc::bad_parameter, "plane fill: reflection margin must be positive"};
    if (!(p.reflection_support >= 0.0f && p.reflection_support <= 1.0f))
      return {errc::bad_parameter, "plane fill: reflection support must be in [0, 1]"};
    return {};
  }

  // Bytes of workspace configure(..., ws) takes (0 when the arguments are invalid).
  static std::size_t workspace_bytes(int width, int height,
                                     const plane_fill_parameters& p) noexcept {
    if (!check(width, height, p)) return 0;
    plane_fill probe;
    workspace sizing;
    probe.layout(width, height, p, sizing);
    return sizing.used();
  }

  status configure(int width, int height, const plane_fill_parameters& p) noexcept {
    state_ = check(width, height, p);
    if (!state_) return state_;
    memory_.release();
    if (!memory_.reset(workspace_bytes(width, height, p)))
      return state_ = {errc::out_of_memory, "plane fill: cannot allocate"};
    workspace ws(memory_.data(), memory_.size());
    return configure(width, height, p, ws);
  }
  status configure(int width, int height, const plane_fill_parameters& p, workspace& ws) noexcept {
    state_ = check(width, height, p);
    if (!state_) return state_;
    if (!layout(width, height, p, ws) || ws.overflowed())
      return state_ = {errc::out_of_memory, "plane fill: workspace too small"};
    return state_;
  }
  const status& state() const noexcept { return state_; }
  const plane_fill_parameters& parameters() const noexcept { return params_; }

  // Fills the regions (as found by specular_regions on the same image) in `disparity`.
  // results: `count` entries, one per region in the given order. filled, when not empty, is set
  // to 255 at every filled pixel and 0 elsewhere.
  status compute(image_view<float> disparity, image_view<const float> dolp,
                 image_view<const std::int32_t> labels, const specular_region* regions, int count,
                 plane_fill_result* results, image_view<std::uint8_t> filled = {}) noexcept {
    if (!state_) return {errc::not_initialized, "plane fill: not configured"};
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
    if (count < 0 || (count > 0 && (regions == nullptr || results == nullptr)))
      return {errc::bad_parameter, "plane fill: regions and results must hold count entries"};
    for (int i = 0; i < count; ++i) {
      const pixel_box& b = regions[i].box;
      if (regions[i].label < 1 || b.x0 < 0 || b.y0 < 0 || b.x1 >= w || b.y1 >= h || b.x0 > b.x1 ||
          b.y0 > b.y1)
        return {errc::bad_parameter, "plane fill: a region's label or box is outside the image"};
    }
    if (filled.data != nullptr)
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) filled(x, y) = 0;
    for (int i = 0; i < count; ++i)
      results[i] = fill_region(disparity, dolp, labels, regions[i], filled);
    if (params_.reflection_reach > 0) {
      for (std::size_t k = 0, n = static_cast<std::size_t>(w) * static_cast<std::size_t>(h); k < n; ++k) seen_[k] = 0;
      for (int i = 0; i < count; ++i)
        if (results[i].outcome == fill_outcome::filled)
          results[i].reflection_pixels = fill_reflections(disparity, labels, regions[i], results[i].plane, i + 1, filled);
    }
    return {};
  }

 private:
  bool layout(int width, int height, const plane_fill_parameters& p, workspace& ws) noexcept {
    width_ = width;
    height_ = height;
    params_ = p;
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    const std::size_t points = static_cast<std::size_t>(p.max_ring_points);
    band_ = ws.take<std::uint8_t>(pixels);
    tmp_ = ws.take<std::uint8_t>(pixels);
    pad_ = ws.take<std::uint8_t>(static_cast<std::size_t>(width + 2 * p.ring_width));
    xs_ = ws.take<float>(points);
    ys_ = ws.take<float>(points);
    ds_ = ws.take<float>(points);
    if (p.reflection_reach > 0) {
      seen_ = ws.take<std::int32_t>(pixels);
      queue_ = ws.take<std::int32_t>(pixels);
      if (!seen_ || !queue_) return false;
    }
    return band_ && tmp_ && pad_ && xs_ && ys_ && ds_;
  }

  // The reflections step for one filled region (see the top); stamp marks the pixels this
  // region has visited in seen_. Returns the pixels given the plane.
  int fill_reflections(image_view<float> disparity, image_view<const std::int32_t> labels, const specular_region& region,
                       const disparity_plane& plane, std::int32_t stamp, image_view<std::uint8_t> filled) noexcept {
    const plane_fill_parameters& p = params_;
    const int w = width_, h = height_, reach = p.reflection_reach;
    const float margin = p.reflection_margin;
    const pixel_box& b = region.box;
    const int x0 = b.x0 - reach < 0 ? 0 : b.x0 - reach, x1 = b.x1 + reach >= w ? w - 1 : b.x1 + reach;
    const int y0 = b.y0 - reach < 0 ? 0 : b.y0 - reach, y1 = b.y1 + reach >= h ? h - 1 : b.y1 + reach;
    auto inside = [&](int x, int y) { return x >= x0 && x <= x1 && y >= y0 && y <= y1; };
    auto seen = [&](int x, int y) -> std::int32_t& { return seen_[static_cast<std::size_t>(y) * w + x]; };
    // unlabelled, not given a plane yet (-1), and behind the plane (NaN and +inf compare
    // false), where it is not negative
    auto behind = [&](int x, int y) {
      const float d = static_cast<float>(plane.at(x, y));
      return labels(x, y) == 0 && seen(x, y) >= 0 && d >= 0.0f && disparity(x, y) < d - margin;
    };
    int given = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (seen(x, y) == stamp || !behind(x, y)) continue;
        // breadth first over the component; queue_[0, n) ends up holding all of it
        int n = 0, head = 0;
        long support = 0, other = 0;
        queue_[n++] = y * w + x;
        seen(x, y) = stamp;
        while (head < n) {
          const int q = queue_[head++], qx = q % w, qy = q / w;
          const int nx[4] = {qx - 1, qx + 1, qx, qx}, ny[4] = {qy, qy, qy - 1, qy + 1};
          for (int k = 0; k < 4; ++k) {
            const int u = nx[k], v = ny[k];
            if (u < 0 || v < 0 || u >= w || v >= h) continue;  // the image's edge says nothing
            if (inside(u, v) && behind(u, v)) {
              if (seen(u, v) != stamp) {
                seen(u, v) = stamp;
                queue_[n++] = v * w + u;
              }
              continue;
            }
            const float d = disparity(u, v);
            const bool on_plane = std::fabs(d - static_cast<float>(plane.at(u, v))) <= margin;  // NaN: false
            if (inside(u, v) && (labels(u, v) == region.label || on_plane))
              ++support;
            else
              ++other;
          }
        }
        if (support + other == 0 || static_cast<double>(support) < static_cast<double>(p.reflection_support) * (support + other))
          continue;
        for (int i = 0; i < n; ++i) {
          const int qx = queue_[i] % w, qy = queue_[i] / w;
          disparity(qx, qy) = static_cast<float>(plane.at(qx, qy));
          seen(qx, qy) = -1;
          if (filled.data != nullptr) filled(qx, qy) = 255;
        }
        given += n;
      }
    return given;
  }

  plane_fill_result fill_region(image_view<float> disparity, image_view<const float> dolp,
                                image_view<const std::int32_t> labels,
                                const specular_region& region,
                                image_view<std::uint8_t> filled) noexcept {
    const plane_fill_parameters& p = params_;
    const int w = width_, h = height_, r = p.ring_width;
    const std::int32_t id = region.label;
    const pixel_box& b = region.box;
    plane_fill_result out;
    out.label = id;
    // the window that holds the region and its band
    const int x0 = b.x0 - r < 0 ? 0 : b.x0 - r, x1 = b.x1 + r >= w ? w - 1 : b.x1 + r;
    const int y0 = b.y0 - r < 0 ? 0 : b.y0 - r, y1 = b.y1 + r >= h ? h - 1 : b.y1 + r;
    const int bw = x1 - x0 + 1, bh = y1 - y0 + 1;
    const image_view<std::uint8_t> band(band_, bw, bh, bw), tmp(tmp_, bw, bh, bw);
    int perimeter = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const bool in = labels(x, y) == id;
        band(x - x0, y - y0) = in;
        if (in && ((x > 0 && labels(x - 1, y) != id) || (x + 1 < w && labels(x + 1, y) != id) ||
                   (y > 0 && labels(x, y - 1) != id) || (y + 1 < h && labels(x, y + 1) != id)))
          ++perimeter;
      }
    out.perimeter = perimeter;
    detail::binary_morph_square(band, band, tmp, r, false, pad_);
    // usable ring pixels: in the band, in no region, matte, with a disparity
    auto usable = [&](int x, int y) {
      return band(x - x0, y - y0) && labels(x, y) == 0 && dolp(x, y) < p.ring_max_dolp &&
             std::isfinite(disparity(x, y));
    };
    int ring = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) ring += usable(x, y);
    out.ring_pixels = ring;
    if (ring < p.min_ring_pixels ||
        static_cast<double>(ring) < static_cast<double>(p.min_ring_per_perimeter) * perimeter) {
      out.outcome = fill_outcome::sparse_ring;
      return out;
    }
    const int step = (ring + p.max_ring_points - 1) / p.max_ring_points;
    int n = 0, seen = 0;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        if (usable(x, y) && seen++ % step == 0) {
          xs_[n] = static_cast<float>(x);
          ys_[n] = static_cast<float>(y);
          ds_[n] = disparity(x, y);
          ++n;
        }
    out.fit_points = n;
    ransac_parameters rp = p.ransac;
    rp.seed ^= static_cast<std::uint64_t>(id) * 0xd1b54a32d192ed03ull;
    const plane_fit fit = fit_plane(xs_, ys_, ds_, n, rp);
    out.outcome = fill_outcome::poor_fit;
    if (!fit.ok) return out;
    out.plane = fit.plane;
    out.inliers = fit.inliers;
    out.inlier_share = static_cast<float>(fit.inliers) / static_cast<float>(n);
    out.rms = fit.rms;
    if (out.inlier_share < p.min_inlier_share || fit.rms > p.max_rms) return out;
    for (int y = b.y0; y <= b.y1; ++y)
      for (int x = b.x0; x <= b.x1; ++x)
        if (labels(x, y) == id && fit.plane.at(x, y) < 0.0) {
          out.outcome = fill_outcome::negative_disparity;
          return out;
        }
    int pixels = 0;
    for (int y = b.y0; y <= b.y1; ++y)
      for (int x = b.x0; x <= b.x1; ++x)
        if (labels(x, y) == id) {
          const float d = static_cast<float>(fit.plane.at(x, y));
          const float own = disparity(x, y);
          if (p.keep_in_front >= 0.0f && std::isfinite(own) && own > d + p.keep_in_front) continue;
          disparity(x, y) = d;
          if (filled.data != nullptr) filled(x, y) = 255;
          ++pixels;
        }
    out.filled_pixels = pixels;
    out.outcome = fill_outcome::filled;
    return out;
  }

  aligned_buffer memory_;
  status state_{errc::not_initialized, "plane fill: not configured"};
  plane_fill_parameters params_;
  int width_ = 0, height_ = 0;
  std::uint8_t* band_ = nullptr;
  std::uint8_t* tmp_ = nullptr;
  std::uint8_t* pad_ = nullptr;
  float* xs_ = nullptr;
  float* ys_ = nullptr;
  float* ds_ = nullptr;
  std::int32_t* seen_ = nullptr;   // reflections step: the last region that visited a pixel
  std::int32_t* queue_ = nullptr;  // reflections step: a component's pixels
};

TRISTEREO_NAMESPACE_END
