// The polarization-aware pipeline (DESIGN.md step 8): the base camera is a micropolarizer
// camera. Its mosaic is demosaiced into the intensity S0 (matched by any dense pipeline of the
// library, with the ordinary right camera and optionally the top one) and the degree of linear
// polarization. Connected regions of high DoLP are specular (glass, water): a dense matcher
// finds the depth of what they reflect there, so each region is refitted as the plane through
// the valid disparities of the low-DoLP ring around it.
//
//     tristereo::polarized<tristereo::binocular<>> m(raw_width, raw_height, params);
//     m.compute(raw_mosaic, right, disparity);                 // trinocular<>: raw, right, top
//
// The speckle filter (matcher.speckle_size > 0) runs last, after the plane fill, rather than in
// the dense matcher: the fill's reflections step repairs patches of reflection by their
// disparities, which the filter would have made invalid first (facade_office_1: bad-2 2.4 % ->
// 12.9 % with the filter before the fill, see docs/ACCURACY.md).
//
// The dense matcher, the specular-region stage and the plane fill keep their own memory; this
// pipeline's images (and the speckle filter's labels) are one more block, all allocated at
// construction. Output is float disparity (+inf invalid) at the demosaiced size.
#pragma once

#include "../core/config.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../polarization/plane_fill.hpp"
#include "../polarization/stokes.hpp"
#include "../polarization/specular_regions.hpp"
#include "matcher_core.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct polarized_parameters {
  matcher_parameters matcher{};  // the dense matcher's
  mosaic_format mosaic{};        // filter pattern and significant bits
  demosaic_mode demosaic = demosaic_mode::bilinear;
  // Measured on the synthetic window scenes (README): glass seen nearly face-on polarizes
  // little (Fresnel), so the DoLP threshold is 0.10 rather than the stage's generic 0.25 and
  // regions are filled across their weakly polarized gaps; occluders in front of the glass keep
  // their disparities, a ring 40 % of whose pixels agree is enough for a plane, and patches
  // behind a plane framed by it (unlabelled panes showing a reflection) get the plane too
  specular_parameters specular = [] {
    specular_parameters s;
    s.dolp_threshold = 0.10f;
    s.fill_spans = true;
    return s;
  }();
  plane_fill_parameters fill = [] {
    plane_fill_parameters f;
    f.keep_in_front = 1.0f;
    f.min_inlier_share = 0.4f;
    f.reflection_reach = 24;
    return f;
  }();
  bool fill_planes = true;  // false: only demosaic and match (DoLP and regions still computed)
};

struct polarized_timing {
  double demosaic = 0, match = 0, fill = 0, speckle = 0, total = 0;
};

template <class Dense>
class polarized {
 public:
  static constexpr int cameras = Dense::cameras;

  // raw_width x raw_height: the mosaic's size (even); the other images have the demosaiced size.
  polarized(int raw_width, int raw_height, const polarized_parameters& p) noexcept
      : params_(p),
        width_(demosaiced_width(raw_width, p.demosaic)),
        height_(demosaiced_height(raw_height, p.demosaic)),
        dense_(width_ > 0 ? width_ : 1, height_ > 0 ? height_ : 1, without_speckle(p.matcher)),
        specular_(width_, height_, p.specular),
        fill_(width_, height_, in_range(p.fill, p.matcher)) {
    state_ = configure(raw_width, raw_height);
  }

  const status& state() const noexcept { return state_; }
  const polarized_parameters& parameters() const noexcept { return params_; }
  const polarized_timing& timing() const noexcept { return timing_; }
  const Dense& dense() const noexcept { return dense_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // The last frame's products.
  image_view<const std::uint8_t> intensity() const noexcept { return intensity_; }
  image_view<const float> dolp() const noexcept { return dolp_; }
  image_view<const std::int32_t> labels() const noexcept { return labels_; }  // 0: not specular
  image_view<const std::uint8_t> filled() const noexcept { return filled_; }  // 255: plane-filled
  const specular_region* regions() const noexcept { return specular_.regions(); }
  const plane_fill_result* fill_results() const noexcept { return results_; }
  int region_count() const noexcept { return specular_.count(); }

  // Binocular: the mosaic (16-bit samples, or 8-bit ones with an 8-bit format) and the right image.
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint16_t> raw, image_view<const std::uint8_t> right,
                 image_view<float> disparity, Executor&& executor = Executor{}) noexcept {
    static_assert(cameras == 2, "a trinocular matcher needs the top image too");
    return run(raw, right, {}, disparity, executor);
  }
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> raw, image_view<const std::uint8_t> right,
                 image_view<float> disparity, Executor&& executor = Executor{}) noexcept {
    static_assert(cameras == 2, "a trinocular matcher needs the top image too");
    return run(raw, right, {}, disparity, executor);
  }
  // Trinocular: the mosaic, the right and the top image.
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint16_t> raw, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity,
                 Executor&& executor = Executor{}) noexcept {
    static_assert(cameras == 3, "a binocular matcher takes no top image");
    return run(raw, right, top, disparity, executor);
  }
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> raw, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity,
                 Executor&& executor = Executor{}) noexcept {
    static_assert(cameras == 3, "a binocular matcher takes no top image");
    return run(raw, right, top, disparity, executor);
  }

 private:
  // The dense matcher's parameters: the speckle filter runs here, after the fill.
  static matcher_parameters without_speckle(matcher_parameters p) noexcept {
    p.speckle_size = 0;
    return p;
  }
  // the plane fill's reflections step stays in the matcher's range
  static plane_fill_parameters in_range(plane_fill_parameters f,
                                        const matcher_parameters& m) noexcept {
    f.min_disparity = static_cast<float>(m.min_disparity);
    return f;
  }

  status configure(int raw_width, int raw_height) noexcept {
    if (raw_width <= 0 || raw_height <= 0)
      return {errc::empty_image, "mosaic size must be positive"};
    if (raw_width % 2 != 0 || raw_height % 2 != 0)
      return {errc::bad_format, "mosaic width and height must be even"};
    if (status s = check_demosaic_mode(params_.demosaic); !s) return s;
    if (status s = check_mosaic_format(params_.mosaic); !s) return s;
    if (status s = detail::check_speckle(width_, height_, params_.matcher); !s) return s;
    if (!specular_.state()) return specular_.state();
    if (!fill_.state()) return fill_.state();
    if (!dense_.state()) return dense_.state();
    raw_width_ = raw_width;
    raw_height_ = raw_height;
    region_capacity_ = static_cast<std::size_t>(width_) * height_ /
                           static_cast<std::size_t>(params_.specular.min_area) +
                       1;
    workspace sizing;
    layout(sizing);
    if (!memory_.reset(sizing.used()))
      return {errc::out_of_memory, "cannot allocate the polarized pipeline"};
    workspace ws(memory_.data(), memory_.size());
    if (!layout(ws)) return {errc::out_of_memory, "cannot lay out the polarized pipeline"};
    return {};
  }

  template <class T>
  static image_view<T> take_image(workspace& ws, int w, int h) noexcept {
    const std::ptrdiff_t stride = padded_stride<T>(w);
    return {ws.take<T>(static_cast<std::size_t>(stride) * h), w, h, stride};
  }

  bool layout(workspace& ws) noexcept {
    intensity_ = take_image<std::uint8_t>(ws, width_, height_);
    dolp_ = take_image<float>(ws, width_, height_);
    labels_ = take_image<std::int32_t>(ws, width_, height_);
    filled_ = take_image<std::uint8_t>(ws, width_, height_);
    results_ = ws.take<plane_fill_result>(region_capacity_);
    const bool speckle = params_.matcher.speckle_size == 0 || speckle_.take(ws, width_, height_);
    return !ws.sizing() && !ws.overflowed() && intensity_.data && dolp_.data && labels_.data &&
           filled_.data && results_ && speckle;
  }

  template <class T, class Executor>
  status run(image_view<const T> raw, image_view<const std::uint8_t> right,
             image_view<const std::uint8_t> top, image_view<float> disparity,
             Executor& executor) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (!raw.same_size(raw_width_, raw_height_))
      return {errc::size_mismatch, "mosaic differs from the size the pipeline was built for"};
    using clock = std::chrono::steady_clock;
    const auto t0 = clock::now();
    polarization_images out;
    out.intensity = intensity_;
    out.dolp = dolp_;
    if (status s = demosaic<typename Dense::arch_type>(raw, params_.mosaic, params_.demosaic, out,
                                                       executor);
        !s)
      return s;
    const auto t1 = clock::now();
    status s;
    if constexpr (cameras == 3)
      s = dense_.compute(intensity_, right, top, disparity, executor);
    else
      s = dense_.compute(intensity_, right, disparity, executor);
    if (!s) return s;
    const auto t2 = clock::now();
    if (status r = specular_.compute(dolp_, labels_); !r) return r;
    if (params_.fill_planes) {
      if (status r = fill_.compute(disparity, dolp_, labels_, specular_.regions(),
                                   specular_.count(), results_, filled_);
          !r)
        return r;
    } else {
      for (int y = 0; y < height_; ++y)
        for (int x = 0; x < width_; ++x) filled_(x, y) = 0;
    }
    const auto t3 = clock::now();
    if (params_.matcher.speckle_size > 0)
      detail::remove_speckles(disparity, detail::speckle_of(params_.matcher), speckle_);
    const auto t4 = clock::now();
    auto ms = [](clock::time_point a, clock::time_point b) {
      return std::chrono::duration<double, std::milli>(b - a).count();
    };
    timing_.demosaic = ms(t0, t1);
    timing_.match = ms(t1, t2);
    timing_.fill = ms(t2, t3);
    timing_.speckle = ms(t3, t4);
    timing_.total = ms(t0, t4);
    return {};
  }

  polarized_parameters params_;
  int width_ = 0, height_ = 0, raw_width_ = 0, raw_height_ = 0;
  Dense dense_;
  status state_{errc::not_initialized, "pipeline not constructed"};
  polarized_timing timing_{};
  aligned_buffer memory_{};
  std::size_t region_capacity_ = 0;
  image_view<std::uint8_t> intensity_{};
  image_view<float> dolp_{};
  image_view<std::int32_t> labels_{};
  image_view<std::uint8_t> filled_{};
  plane_fill_result* results_ = nullptr;
  detail::speckle_scratch speckle_{};  // when matcher.speckle_size > 0
  specular_regions specular_;
  plane_fill fill_;
};

TRISTEREO_NAMESPACE_END
