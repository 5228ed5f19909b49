// The default wire detector (DESIGN.md step 7, when no CNN segmentation is supplied): a
// multi-scale ridge filter on the Hessian, bright and dark lines, mapped to a probability.
//
// Per scale s (default 0.7, 1, 1.5, 2, 3 px: lines about 0.5 to 6 px wide), on the image
// smoothed by a Gaussian of that s (separable, each scale from the previous one by
// sqrt(s^2 - s_prev^2); taps exp(-k^2 / 2 s^2), |k| <= ceil(3 s), normalised; borders
// replicated):
//
//   Hessian      Lxx, Lyy, Lxy by central differences; m = (Lxx + Lyy)/2 and
//                r = sqrt(((Lxx - Lyy)/2)^2 + Lxy^2), so the eigenvalues are m +- r. The one of
//                larger magnitude, l1 = m + sign(m) r, is the curvature across the line, its
//                sign the polarity (l1 < 0: bright line, l1 > 0: dark line), and
//                |l1| - |l2| = 2 min(|m|, r) is large on lines and 0 on round blobs.
//                hessian = (s^2 + s0^2) (|l1| - |l2|), s0 = 0.5 px: the scale normalisation
//                makes scales comparable (a line of contrast c peaks near 0.5 c at s = width / 2
//                whatever its width); s0, the blur a sampled image already carries, keeps the
//                smallest scale from being undervalued. Measured on flat grey, R (below) is
//                0.38 c for a 1 px line, 0.44 c for 2 px, 0.47 c for 4 px (0.27 c at 0.5 px).
//   two-sided    a line is brighter (darker) than the image on *both* sides: with the normal
//   check        quantised to 0, 45, 90 or 135 degrees, the samples a and b at D = max(2, 2 s)
//                px on either side (rounded; D / sqrt 2 per axis on a diagonal, at least 1) give
//                bar = min(L - a, L - b) for a bright line (min(a - L, b - L) for a dark one).
//                A step edge, whose Hessian response is half a line's, has one side brighter
//                and one darker: bar <= 0.
//   response     R_s = max(0, min(hessian, 2 bar)), in grey levels.
//
// R is the largest R_s over the scales, with the line normal's doubled angle
// (cos 2t, sin 2t) at that scale.
//
// Width guard: the same response at guard_scale (default 5 px, beyond the wire scales), Rg,
// scales R by clamp(4 (1 - Rg / R), 0, 1): a structure that answers a wider scale nearly as
// well as its best wire scale (a brick course, a broad fold of texture) is wider than a wire.
// Measured: lines up to 4 px keep all of R, 6 px keep 68%, 8 px and wider get 0.
//
// Orientation coherence: the tensor (R^2, R^2 cos 2t, R^2 sin 2t) smoothed by a Gaussian of
// coherence_sigma (zero outside the image) gives C^2 = |(R^2 cos, R^2 sin)|^2 / (R^2)^2, in
// [0, 1]: 1 where the strong responses around a pixel agree in direction (a wire, straight or
// sagging), lower in textures whose ridges point every way. Weighting by R^2 lets a wire
// dominate the weaker texture around it. The line strength is F = R C^2, and
//
//   p = 1 / (1 + exp(-(F - midpoint) / softness))
//
// (defaults 6 and 1 grey levels: on flat grey, p = 0.5 at a contrast of about 16 for a 1 px
// line and 13 for 2 to 4 px, p > 0.99 at 35; over smooth noise of standard deviation 10 or
// bricks with steps up to 45, wires of contrast 50 are above 0.5 along 99% of their length on
// average (the gaps: crossings with stronger edges), the bare textures below 0.2 on 98% or more
// of their pixels). Float output, or uint8 with 255 = 1.0 (rounded).
//
// Everything runs in float lanes of A: one conversion pass, per scale (the guard included) one
// vertical and one horizontal smoothing pass and one response pass, then one coherence pass
// (three channels smoothed) that writes the output. Each pass runs as up to 16 bands of rows
// on an executor, with the same result for any executor. One allocation at construction (or
// caller memory): two smoothed images and the three tensor channels (float, rows padded by
// 32 on either side: about 5 x 4 x (width + 80) x height bytes) and four rows per band.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/executor.hpp"
#include "../core/workspace.hpp"
#include "gradients.hpp"
#include "ridge_filters.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct ridge_parameters {
  static constexpr int max_scales = 8;
  float scales[max_scales] = {0.7f, 1.0f, 1.5f, 2.0f,
                              3.0f, 0.0f, 0.0f, 0.0f};  // px, increasing, 0.5 ... 8
  int scale_count = 5;
  float guard_scale = 5.0f;  // px, 0 (no width guard) or above the last scale, at most 8
  ridge_polarity polarity = ridge_polarity::both;
  float coherence_sigma = 3.0f;  // px, 0 (no coherence term) or 0.5 ... 8
  float midpoint = 6.0f;         // line strength F at p = 0.5, grey levels
  float softness = 1.0f;         // logistic scale, grey levels, > 0
};

template <class A = simd::default_arch>
class ridge_detector {
 public:
  ridge_detector(int width, int height, const ridge_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_) state_ = detail::allocate_stage(*this, memory_, "ridge detector: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  ridge_detector(int width, int height, const ridge_parameters& parameters, std::byte* memory,
                 std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::place_stage(*this, memory, bytes,
                                   "ridge detector: memory smaller than required_bytes()");
  }
  ridge_detector(const ridge_detector&) = delete;
  ridge_detector& operator=(const ridge_detector&) = delete;

  static std::size_t required_bytes(int width, int height,
                                    const ridge_parameters& parameters = {}) noexcept {
    ridge_detector probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const ridge_parameters& parameters) noexcept {
    ridge_detector probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const ridge_parameters& parameters() const noexcept { return parameters_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // Wire probability in [0, 1] per pixel. Each pass runs as bands of rows on the executor
  // (see core/executor.hpp); the result is the same for every executor.
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> image, image_view<float> probability,
                 Executor&& executor = Executor{}) noexcept {
    if (status s = check(image, probability); !s) return s;
    run(image, executor);
    for_bands(executor, [&](int b, int y0, int y1) {
      for (int y = y0; y < y1; ++y) output_row(b, y, probability.row(y));
    });
    return {};
  }
  // Wire probability with 255 = 1.0 (rounded to nearest).
  template <class Executor = serial_executor>
  status compute(image_view<const std::uint8_t> image, image_view<std::uint8_t> probability,
                 Executor&& executor = Executor{}) noexcept {
    if (status s = check(image, probability); !s) return s;
    run(image, executor);
    for_bands(executor, [&](int b, int y0, int y1) {
      float* tmp = band_rows(b) + 3 * stride_;  // not one of the coherence rows
      for (int y = y0; y < y1; ++y) {
        output_row(b, y, tmp);
        // scalar: simd::store_as_u8 trips GCC 12's maybe-uninitialized on AVX-512 here, and
        // this pass is small next to the filtering
        std::uint8_t* out = probability.row(y);
        for (int x = 0; x < width_; ++x) out[x] = static_cast<std::uint8_t>(tmp[x] * 255.0f + 0.5f);
      }
    });
    return {};
  }

  // The line response R of the last compute() (after the width guard, before coherence and the
  // probability mapping), grey levels; for tuning and tests.
  image_view<const float> response() const noexcept {
    return {row_of(tensor(0), 0), width_, height_, stride_};
  }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const std::size_t image_floats =
        static_cast<std::size_t>(stride_) * static_cast<std::size_t>(height_);
    const std::size_t work_floats =
        (4 * static_cast<std::size_t>(bands_) + 1) * static_cast<std::size_t>(stride_);
    float* smoothed0 = ws.take<float>(image_floats);
    float* smoothed1 = ws.take<float>(image_floats);
    float* tensor = ws.take<float>(3 * image_floats);
    // per band 4 working rows and the row pointers; one zero row
    float* work_rows = ws.take<float>(work_floats);
    const float** pointers =
        ws.take<const float*>(static_cast<std::size_t>(bands_) * pointers_per_band);
    if (ws.sizing() || ws.overflowed()) return false;
    smoothed_[0] = smoothed0;
    smoothed_[1] = smoothed1;
    tensor_ = tensor;
    work_rows_ = work_rows;
    row_pointers_ = pointers;
    // zero: the padding of the tensor channels and the zero row stay so
    std::memset(smoothed0, 0, image_floats * sizeof(float));
    std::memset(smoothed1, 0, image_floats * sizeof(float));
    std::memset(tensor, 0, 3 * image_floats * sizeof(float));
    std::memset(work_rows, 0, work_floats * sizeof(float));
    return true;
  }

 private:
  using bf = simd::batch<float, A>;
  using kernel = detail::ridge_kernel;
  static constexpr int n = static_cast<int>(simd::lanes<float, A>());
  // Columns of replicated border on either side of every float row (the reach of the widest
  // smoothing kernel and of the two-sided samples).
  static constexpr int pad = 32;
  static constexpr int max_reach = 24;  // rows either side any pass reads
  static constexpr int pointers_per_band = 2 * max_reach + 1;
  static constexpr int max_bands = 16;  // independent row ranges, each with its own working rows
  static_assert(detail::ridge_max_radius <= max_reach && max_reach <= pad, "rows and columns");

  ridge_detector() noexcept = default;

  status configure(int width, int height, const ridge_parameters& p) noexcept {
    if (status s = check_parameters(width, height, p); !s) return s;
    width_ = width;
    height_ = height;
    parameters_ = p;
    bands_ = height < max_bands ? height : max_bands;
    rows_per_band_ = (height + bands_ - 1) / bands_;
    stride_ =
        static_cast<std::ptrdiff_t>(round_up(static_cast<std::size_t>(width) + 2 * pad + 16, 16));
    float previous = 0.0f;
    for (int i = 0; i <= p.scale_count; ++i) {
      // index scale_count is the guard
      const float s = i < p.scale_count ? p.scales[i] : p.guard_scale;
      if (s <= 0.0f) break;
      sigma_[i] = s;
      smoothing_steps_[i] = detail::ridge_gaussian(std::sqrt(s * s - previous * previous));
      previous = s;
      // the two-sided samples: D = max(2, 2 s) along an axis, D / sqrt 2 per axis on a diagonal
      const float d = 2.0f * s > 2.0f ? 2.0f * s : 2.0f;
      side_axis_[i] = static_cast<int>(std::lround(d));
      side_diagonal_[i] = static_cast<int>(std::lround(d / 1.41421356f));
      side_diagonal_[i] = side_diagonal_[i] < 1 ? 1 : side_diagonal_[i];
    }
    if (p.coherence_sigma > 0.0f) coherence_kernel_ = detail::ridge_gaussian(p.coherence_sigma);
    return {};
  }
  static status check_parameters(int width, int height, const ridge_parameters& p) noexcept {
    if (width <= 0 || height <= 0)
      return {errc::empty_image, "ridge detector: image size must be positive"};
    if (p.scale_count < 1 || p.scale_count > ridge_parameters::max_scales)
      return {errc::bad_parameter, "ridge detector: 1 to 8 scales"};
    for (int i = 0; i < p.scale_count; ++i) {
      const float s = p.scales[i];
      if (!(s >= 0.5f && s <= 8.0f))
        return {errc::bad_parameter, "ridge detector: scales must lie in [0.5, 8] px"};
      if (i > 0 && !(s > p.scales[i - 1]))
        return {errc::bad_parameter, "ridge detector: scales must increase"};
    }
    if (!(p.guard_scale == 0.0f ||
          (p.guard_scale > p.scales[p.scale_count - 1] && p.guard_scale <= 8.0f)))
      return {errc::bad_parameter,
              "ridge detector: guard scale must be 0 or above the last scale, at most 8 px"};
    if (!(p.coherence_sigma == 0.0f || (p.coherence_sigma >= 0.5f && p.coherence_sigma <= 8.0f)))
      return {errc::bad_parameter, "ridge detector: coherence sigma must be 0 or in [0.5, 8] px"};
    if (!std::isfinite(p.midpoint) || !(p.softness > 0.0f) || !std::isfinite(p.softness))
      return {errc::bad_parameter, "ridge detector: midpoint must be finite and softness positive"};
    return {};
  }

  template <class T>
  status check(image_view<const std::uint8_t> image, image_view<T> probability) const noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_view(image, "ridge detector: empty image",
                              "ridge detector: stride smaller than width");
        !s)
      return s;
    if (status s = check_view(probability, "ridge detector: empty output",
                              "ridge detector: output stride smaller than width");
        !s)
      return s;
    if (!image.same_size(width_, height_) || !probability.same_size(width_, height_))
      return {errc::size_mismatch, "ridge detector: images differ from the configured size"};
    return {};
  }

  // Row y (0 ... height-1) of a padded float image; column 0 is `pad` floats in.
  float* row_of(float* base, int y) const noexcept { return base + y * stride_ + pad; }
  const float* row_of(const float* base, int y) const noexcept { return base + y * stride_ + pad; }
  // Channel c of the tensor: 0 R, 1 R^2 cos 2t, 2 R^2 sin 2t.
  float* tensor(int c) const noexcept { return tensor_ + c * stride_ * height_; }
  int clamp_row(int y) const noexcept { return y < 0 ? 0 : (y >= height_ ? height_ - 1 : y); }

  float* band_rows(int b) const noexcept {
    return work_rows_ + 4 * static_cast<std::ptrdiff_t>(b) * stride_;
  }
  const float** band_pointers(int b) const noexcept {
    return row_pointers_ + b * pointers_per_band;
  }
  const float* zero_row() const noexcept {
    return work_rows_ + 4 * static_cast<std::ptrdiff_t>(bands_) * stride_ + pad;
  }

  // f(band, first row, end row) for every band, on the executor.
  template <class Executor, class F>
  void for_bands(Executor& executor, const F& f) const {
    executor.parallel_for(bands_, [&](int b) {
      const int y0 = b * rows_per_band_;
      const int y1 = y0 + rows_per_band_ < height_ ? y0 + rows_per_band_ : height_;
      if (y0 < y1) f(b, y0, y1);
    });
  }

  void replicate(float* row) const noexcept {
    const float first = row[0], last = row[width_ - 1];
    for (int k = 1; k <= pad; ++k) {
      row[-k] = first;
      row[width_ - 1 + k] = last;
    }
  }

  using pass = detail::ridge_pass;

  // The passes up to the tensor: the image as float, then per scale (the guard last) the
  // smoothing from the previous scale and the response.
  template <class Executor>
  void run(image_view<const std::uint8_t> image, Executor& executor) noexcept {
    for_bands(executor, [&](int, int y0, int y1) {
      for (int y = y0; y < y1; ++y) convert_row(image.row(y), row_of(smoothed_[0], y));
    });
    int current = 0;
    const int count = parameters_.scale_count;
    for (int i = 0; i <= count; ++i) {
      if (i == count && !(parameters_.guard_scale > 0.0f)) break;
      float* src = smoothed_[current];
      float* dst = smoothed_[1 - current];
      const pass mode = i == count ? pass::guard : (i == 0 ? pass::first : pass::better);
      for_bands(executor,
                [&](int b, int y0, int y1) { smooth(b, y0, y1, src, dst, smoothing_steps_[i]); });
      for_bands(executor, [&](int b, int y0, int y1) { respond(b, y0, y1, dst, i, mode); });
      current = 1 - current;
    }
  }

  // One row of the image as float, borders replicated.
  void convert_row(const std::uint8_t* src, float* dst) const noexcept {
    for (int x = 0; x < width_; x += n) {
      bf v;
      if (x + n <= width_) {
        v = simd::load_as_float<A>(src + x);
      } else {
        alignas(64) std::uint8_t tail[64] = {};
        std::memcpy(tail, src + x, static_cast<std::size_t>(width_ - x));
        v = simd::load_as_float<A>(tail);
      }
      simd::store(dst + x, v);
    }
    replicate(dst);
  }

  // dst = src smoothed by k, vertically then horizontally; rows clamped, columns replicated.
  void smooth(int band, int y0, int y1, const float* src, float* dst,
              const kernel& k) const noexcept {
    float* tmp = band_rows(band);
    const float** rows = band_pointers(band);
    const int r = k.radius;
    for (int y = y0; y < y1; ++y) {
      for (int j = -r; j <= r; ++j) rows[j + r] = row_of(src, clamp_row(y + j));
      // vertical, over the padded columns too (the horizontal pass reads them)
      for (int x = -pad; x < width_ + pad; x += n)
        simd::store(tmp + pad + x, detail::ridge_smooth_column<A>(rows, k, x));
      const float* t = tmp + pad;
      float* out = row_of(dst, y);
      for (int x = 0; x < width_; x += n)
        simd::store(out + x, detail::ridge_smooth_row<A>(t, k, x));
      replicate(out);
    }
  }

  // The response of scale i on the smoothed image L. first: sets the tensor; better: keeps
  // the best over the scales so far; guard: scales the best by the width guard.
  void respond(int band, int y0, int y1, float* L, int i, pass mode) const noexcept {
    const float s = sigma_[i];
    const int da = side_axis_[i], dd = side_diagonal_[i];
    const int reach = da > dd ? da : dd;
    const float** rows = band_pointers(band) + max_reach;  // rows[j]: row y + j, clamped
    const bf scale2(2.0f * (s * s + 0.25f));
    for (int y = y0; y < y1; ++y) {
      for (int j = -reach; j <= reach; ++j) rows[j] = row_of(L, clamp_row(y + j));
      float* best = row_of(tensor(0), y);
      float* cos2 = row_of(tensor(1), y);
      float* sin2 = row_of(tensor(2), y);
      for (int x = 0; x < width_; x += n) {
        const detail::ridge_vector<A> v =
            detail::ridge_response<A>(rows, x, da, dd, scale2, parameters_.polarity);
        detail::ridge_keep<A>(mode, v, best + x, cos2 + x, sin2 + x, width_ - x);
      }
    }
  }

  // Coherence and probability of row y into out (width floats, any alignment).
  void output_row(int band, int y, float* out) const noexcept {
    const float* r_row = row_of(tensor(0), y);
    const bf mid(parameters_.midpoint), inv_soft(1.0f / parameters_.softness), one(1.0f),
        tiny(1e-20f);
    if (parameters_.coherence_sigma <= 0.0f) {
      for (int x = 0; x < width_; x += n) {
        const bf f = simd::load<float, A>(r_row + x);
        detail::store_part<float, A>(out + x, detail::ridge_logistic<A>((f - mid) * inv_soft),
                                     width_ - x);
      }
      return;
    }
    float* const base_rows = band_rows(band);
    float* sums[3] = {base_rows + pad, base_rows + stride_ + pad, base_rows + 2 * stride_ + pad};
    smooth_tensor_columns(band, y, sums);
    const kernel& k = coherence_kernel_;
    for (int x = 0; x < width_; x += n) {
      bf s[3];
      for (int c = 0; c < 3; ++c) s[c] = detail::ridge_smooth_row<A>(sums[c], k, x);
      // C^2 = |(R^2 cos, R^2 sin)|^2 / (R^2)^2, no square root needed
      const bf coherence2 =
          simd::min_f32<A>(one, (s[1] * s[1] + s[2] * s[2]) / (s[0] * s[0] + tiny));
      const bf f = simd::load<float, A>(r_row + x) * coherence2;
      detail::store_part<float, A>(out + x, detail::ridge_logistic<A>((f - mid) * inv_soft),
                                   width_ - x);
    }
  }

  // The vertical pass of the coherence smoothing at row y into sums[c] (R^2 for channel 0,
  // the weight the other two carry), over the padded columns; zero outside the image.
  void smooth_tensor_columns(int band, int y, float* const* sums) const noexcept {
    const kernel& k = coherence_kernel_;
    const int r = k.radius;
    const float* zero = zero_row();
    const float** rows = band_pointers(band);
    for (int c = 0; c < 3; ++c) {
      float* base = tensor(c);
      // outside the image there is no response
      for (int j = -r; j <= r; ++j)
        rows[j + r] = (y + j < 0 || y + j >= height_) ? zero : row_of(base, y + j);
      for (int x = -pad; x < width_ + pad; x += n)
        simd::store(sums[c] + x, c == 0 ? detail::ridge_smooth_column_squares<A>(rows, k, x)
                                        : detail::ridge_smooth_column<A>(rows, k, x));
    }
  }

  status state_{errc::not_initialized, "ridge detector not constructed"};
  ridge_parameters parameters_{};
  int width_ = 0, height_ = 0;
  std::ptrdiff_t stride_ = 0;
  int bands_ = 1, rows_per_band_ = 1;
  // per scale, and at index scale_count the guard: its sigma, the Gaussian that smooths the
  // previous scale's image into its own, and the offsets of its two-sided samples
  float sigma_[ridge_parameters::max_scales + 1]{};
  kernel smoothing_steps_[ridge_parameters::max_scales + 1]{};
  int side_axis_[ridge_parameters::max_scales + 1]{};
  int side_diagonal_[ridge_parameters::max_scales + 1]{};
  kernel coherence_kernel_{};
  float* smoothed_[2] = {nullptr, nullptr};  // the image at the last two scales
  float* tensor_ = nullptr;                  // R, R^2 cos 2t, R^2 sin 2t
  float* work_rows_ = nullptr;               // per band 4 rows, then the zero row
  const float** row_pointers_ = nullptr;     // per band, the rows a pass reads
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
