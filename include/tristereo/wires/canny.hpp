// Canny edges (DESIGN.md step 7): Sobel gradients (gradients.hpp), non-maximum suppression
// along the quantised gradient direction, hysteresis with 8-connectivity. Output: 255 = edge.
//
// Thresholds are on the L1 magnitude m = |H| + |V| (0 ... 2040; a clean step of contrast c
// gives m = 4c). A pixel survives suppression when its magnitude is a maximum along its
// direction: m > the neighbour behind and m >= the one ahead, so a two-pixel plateau (a step
// between two pixel columns) keeps exactly one pixel; outside the image the magnitude counts
// as 0. Survivors with m > high are edges; survivors with m > low are edges when 8-connected
// to one, through survivors with m > low.
//
// The suppression is vectorised (int16 lanes: at 640 x 480, 0.19 ms on AVX-512 and 0.40 ms on
// SSE4.2 for everything after Sobel, against 2.6 ms for the same rules as a branchy scalar
// loop, which mispredicts on texture); the hysteresis is a scalar flood fill from the strong
// pixels (a stack of pixel offsets, each pushed at most once), inherently serial and cheap.
//
// One allocation at construction (or caller memory): the Sobel gradients of the 8-bit entry
// point (kept, so a caller can reuse H and V), the magnitude with a zero border, the pixel
// states with a zero border, and the stack.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/workspace.hpp"
#include "gradients.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct canny_parameters {
  int low = 40;    // weak edges: magnitude > low
  int high = 100;  // strong edges: magnitude > high; 0 <= low <= high <= 2040
};

template <class A = simd::default_arch>
class canny {
 public:
  canny(int width, int height, const canny_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_) state_ = detail::allocate_stage(*this, memory_, "canny: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  canny(int width, int height, const canny_parameters& parameters, std::byte* memory,
        std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ =
          detail::place_stage(*this, memory, bytes, "canny: memory smaller than required_bytes()");
  }
  canny(const canny&) = delete;
  canny& operator=(const canny&) = delete;

  static std::size_t required_bytes(int width, int height,
                                    const canny_parameters& parameters = {}) noexcept {
    canny probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const canny_parameters& parameters) noexcept {
    canny probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const canny_parameters& parameters() const noexcept { return parameters_; }
  // New thresholds for the following calls (same checks as at construction).
  status set_thresholds(int low, int high) noexcept {
    if (status s = check_thresholds({low, high}); !s) return s;
    parameters_ = {low, high};
    return {};
  }

  // Edges of an 8-bit image. Its Sobel gradients stay in horizontal() and vertical().
  status compute(image_view<const std::uint8_t> image, image_view<std::uint8_t> edges) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_view(image, "canny: empty image", "canny: stride smaller than width"); !s)
      return s;
    if (!image.same_size(width_, height_))
      return {errc::size_mismatch, "canny: image differs from the configured size"};
    if (status s = sobel<A>(image, h_, v_, sobel_scratch_, sobel_scratch_bytes(width_)); !s)
      return s;
    return compute(image_view<const std::int16_t>(h_), image_view<const std::int16_t>(v_), edges);
  }
  // Edges from Sobel gradients the caller already has (as sobel() computes them: |H|, |V| <=
  // 1020, so the magnitude and the direction test stay in int16).
  status compute(image_view<const std::int16_t> h, image_view<const std::int16_t> v,
                 image_view<std::uint8_t> edges) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s =
            check_view(h, "canny: empty gradient", "canny: gradient stride smaller than width");
        !s)
      return s;
    if (status s =
            check_view(v, "canny: empty gradient", "canny: gradient stride smaller than width");
        !s)
      return s;
    if (status s =
            check_view(edges, "canny: empty edge image", "canny: edge stride smaller than width");
        !s)
      return s;
    if (!h.same_size(width_, height_) || !v.same_size(width_, height_) ||
        !edges.same_size(width_, height_))
      return {errc::size_mismatch, "canny: images differ from the configured size"};
    for (int y = 0; y < height_; ++y) magnitude_row(h.row(y), v.row(y), mag_row(y));
    std::int32_t* top = stack_;
    for (int y = 0; y < height_; ++y) top = suppress_row(h.row(y), v.row(y), y, top);
    hysteresis(top);
    for (int y = 0; y < height_; ++y) output_row(state_row(y), edges.row(y));
    return {};
  }

  image_view<const std::int16_t> horizontal() const noexcept { return h_; }
  image_view<const std::int16_t> vertical() const noexcept { return v_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const std::ptrdiff_t gstride = padded_stride<std::int16_t>(width_);
    const std::size_t cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    auto* h = ws.take<std::int16_t>(static_cast<std::size_t>(gstride) * height_);
    auto* v = ws.take<std::int16_t>(static_cast<std::size_t>(gstride) * height_);
    auto* mag = ws.take<std::int16_t>(static_cast<std::size_t>(mag_stride_) * (height_ + 2));
    auto* st = ws.take<std::uint8_t>(static_cast<std::size_t>(state_stride_) * (height_ + 2));
    auto* stack = ws.take<std::int32_t>(cells);
    auto* scratch = ws.take<std::byte>(sobel_scratch_bytes(width_));
    if (ws.sizing() || ws.overflowed()) return false;
    h_ = {h, width_, height_, gstride};
    v_ = {v, width_, height_, gstride};
    mag_ = mag;
    states_ = st;
    stack_ = stack;
    sobel_scratch_ = scratch;
    // the borders stay zero: rows and columns outside the image have magnitude 0 and no state
    std::memset(mag_, 0,
                static_cast<std::size_t>(mag_stride_) * (height_ + 2) * sizeof(std::int16_t));
    std::memset(states_, 0, static_cast<std::size_t>(state_stride_) * (height_ + 2));
    return true;
  }

 private:
  using b16 = simd::batch<std::int16_t, A>;
  using u16 = simd::batch<std::uint16_t, A>;
  using b8 = simd::batch<std::uint8_t, A>;
  static constexpr int n16 = static_cast<int>(simd::lanes<std::int16_t, A>());
  static constexpr int n8 = static_cast<int>(simd::lanes<std::uint8_t, A>());
  // Column 0 of the bordered buffers sits one cache line in, so row reads at x - 1 stay inside.
  static constexpr std::ptrdiff_t lead16 =
      static_cast<std::ptrdiff_t>(cache_line / sizeof(std::int16_t));
  static constexpr std::ptrdiff_t lead8 = static_cast<std::ptrdiff_t>(cache_line);
  static constexpr std::uint8_t weak = 1, strong = 2;

  canny() noexcept = default;

  static status check_thresholds(const canny_parameters& p) noexcept {
    if (p.low < 0 || p.high < p.low || p.high > max_gradient_magnitude)
      return {errc::bad_parameter, "canny: thresholds must satisfy 0 <= low <= high <= 2040"};
    return {};
  }
  status configure(int width, int height, const canny_parameters& p) noexcept {
    if (width <= 0 || height <= 0) return {errc::empty_image, "canny: image size must be positive"};
    if (status s = check_thresholds(p); !s) return s;
    // the stack holds offsets into the state buffer
    if (static_cast<double>(width + 2 * cache_line) * (height + 2) > 2.0e9)
      return {errc::bad_parameter, "canny: image too large"};
    width_ = width;
    height_ = height;
    parameters_ = p;
    mag_stride_ = static_cast<std::ptrdiff_t>(
        round_up(static_cast<std::size_t>(width) + 2 * lead16 + n16, lead16));
    state_stride_ = static_cast<std::ptrdiff_t>(
        round_up(static_cast<std::size_t>(width) + 2 * lead8 + n8, lead8));
    return {};
  }

  // Row y (-1 ... height) of the bordered buffers.
  std::int16_t* mag_row(int y) const noexcept { return mag_ + (y + 1) * mag_stride_ + lead16; }
  std::uint8_t* state_row(int y) const noexcept {
    return states_ + (y + 1) * state_stride_ + lead8;
  }

  void magnitude_row(const std::int16_t* h, const std::int16_t* v,
                     std::int16_t* out) const noexcept {
    for (int x = 0; x < width_; x += n16) {
      const int count = width_ - x;
      const b16 m = detail::abs16<A>(detail::load_part<std::int16_t, A>(h + x, count)) +
                    detail::abs16<A>(detail::load_part<std::int16_t, A>(v + x, count));
      detail::store_part<std::int16_t, A>(out + x, m, count);  // the border column stays 0
    }
  }

  // States (0, weak, strong) of one half vector of row y.
  u16 suppress(const std::int16_t* h, const std::int16_t* v, int y, int x,
               int count) const noexcept {
    const std::int16_t* up = mag_row(y - 1) + x;
    const std::int16_t* mid = mag_row(y) + x;
    const std::int16_t* down = mag_row(y + 1) + x;
    const b16 m = simd::load<std::int16_t, A>(mid);
    const auto d = detail::gradient_directions<A>(detail::load_part<std::int16_t, A>(h + x, count),
                                                  detail::load_part<std::int16_t, A>(v + x, count));
    // behind: strictly smaller; ahead: not larger (see the top of this file)
    const auto keep_h =
        (m > simd::load<std::int16_t, A>(mid - 1)) & (m >= simd::load<std::int16_t, A>(mid + 1));
    const auto keep_v =
        (m > simd::load<std::int16_t, A>(up)) & (m >= simd::load<std::int16_t, A>(down));
    const auto keep_d =
        (m > simd::load<std::int16_t, A>(up - 1)) & (m >= simd::load<std::int16_t, A>(down + 1));
    const auto keep_a =
        (m > simd::load<std::int16_t, A>(up + 1)) & (m >= simd::load<std::int16_t, A>(down - 1));
    const auto keep =
        (d.horizontal & keep_h) |
        (~d.horizontal & ((d.vertical & keep_v) |
                          (~d.vertical & ((d.same_sign & keep_d) | (~d.same_sign & keep_a)))));
    const b16 zero(std::int16_t{0});
    const b16 low(static_cast<std::int16_t>(parameters_.low)),
        high(static_cast<std::int16_t>(parameters_.high));
    const b16 s = simd::select(
        keep & (m > low),
        simd::select(m > high, b16(std::int16_t{strong}), b16(std::int16_t{weak})), zero);
    return xsimd::bitwise_cast<u16>(s);
  }

  // Suppression and thresholds of row y; pushes the row's strong pixels.
  std::int32_t* suppress_row(const std::int16_t* h, const std::int16_t* v, int y,
                             std::int32_t* top) const noexcept {
    std::uint8_t* out = state_row(y);
    const b8 strong_v(strong);
    for (int x = 0; x < width_; x += n8) {
      const int count = width_ - x;
      const b8 s = simd::narrow<A>(
          suppress(h, v, y, x, count),
          count > n16 ? suppress(h, v, y, x + n16, count - n16) : u16(std::uint16_t{0}));
      detail::store_part<std::uint8_t, A>(out + x, s,
                                          count);  // lanes past the row end would hold garbage
      if (xsimd::any(s == strong_v)) {
        const int end = count < n8 ? count : n8;
        for (int i = 0; i < end; ++i)
          if (out[x + i] == strong) *top++ = static_cast<std::int32_t>(out + x + i - states_);
      }
    }
    return top;
  }

  void hysteresis(std::int32_t* top) noexcept {
    const std::ptrdiff_t s = state_stride_;
    const std::ptrdiff_t around[8] = {-s - 1, -s, -s + 1, -1, 1, s - 1, s, s + 1};
    while (top > stack_) {
      std::uint8_t* p = states_ + *--top;
      for (std::ptrdiff_t o : around)
        if (p[o] == weak) {
          p[o] = strong;
          *top++ = static_cast<std::int32_t>(p + o - states_);
        }
    }
  }

  void output_row(const std::uint8_t* st, std::uint8_t* out) const noexcept {
    const b8 strong_v(strong), on(std::uint8_t{255}), off(std::uint8_t{0});
    for (int x = 0; x < width_; x += n8)
      detail::store_part<std::uint8_t, A>(
          out + x, simd::select(simd::load<std::uint8_t, A>(st + x) == strong_v, on, off),
          width_ - x);
  }

  status state_{errc::not_initialized, "canny not constructed"};
  canny_parameters parameters_{};
  int width_ = 0, height_ = 0;
  std::ptrdiff_t mag_stride_ = 0, state_stride_ = 0;
  image_view<std::int16_t> h_{}, v_{};
  std::int16_t* mag_ = nullptr;
  std::uint8_t* states_ = nullptr;
  std::int32_t* stack_ = nullptr;
  std::byte* sobel_scratch_ = nullptr;
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
