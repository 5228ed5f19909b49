// Census transform: one bit per window position, set when the neighbour is darker than the
// centre. Census compares only orderings, so it tolerates the gain and offset differences
// between an ordinary camera and a polarization camera.
//
// Codes are stored as byte planes: plane j holds bits 8j..8j+7 of every pixel's code, so the
// transform and the Hamming cost both run on uint8 lanes with no transposition. Bit b is window
// position b in row-major order, the centre skipped. Borders replicate the edge pixels.
// A mirrored census stores pixel x at column width-1-x, which turns the matching partner's
// descending run right(x-d), d = 0, 1, ... into an ascending run of memory.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../simd/ops.hpp"

TRISTEREO_NAMESPACE_BEGIN

template <int Width, int Height>
struct census_window {
  static_assert(Width % 2 == 1 && Height % 2 == 1, "census window sides must be odd");
  static_assert(Width >= 3 && Height >= 3 && Width * Height - 1 <= 64,
                "census code must fit 64 bits");
  static constexpr int width = Width;
  static constexpr int height = Height;
  static constexpr int radius_x = Width / 2;
  static constexpr int radius_y = Height / 2;
  static constexpr int bits = Width * Height - 1;
  static constexpr int planes = (bits + 7) / 8;
  // The largest Hamming distance between two codes.
  static constexpr int max_cost = bits;
  using code_type = std::conditional_t<(bits <= 32), std::uint32_t, std::uint64_t>;
  // The same window on a transposed image (the vertical pair matches along columns).
  using transposed = census_window<Height, Width>;

  // Offset of the neighbour that bit b compares with the centre.
  static constexpr int dx(int b) noexcept { return position(b) % Width - radius_x; }
  static constexpr int dy(int b) noexcept { return position(b) / Width - radius_y; }

 private:
  static constexpr int position(int b) noexcept { return b < bits / 2 ? b : b + 1; }
};

// Window's positions taken in the bit order of Window::transposed (column by column): on an
// image, the codes Window::transposed gives on the transposed image, in the image's own
// layout. The vertical pair's base codes use it, so that a cost row reads them along memory.
template <class Window>
struct column_major_window {
  static constexpr int width = Window::width;
  static constexpr int height = Window::height;
  static constexpr int radius_x = Window::radius_x;
  static constexpr int radius_y = Window::radius_y;
  static constexpr int bits = Window::bits;
  static constexpr int planes = Window::planes;
  static constexpr int max_cost = Window::max_cost;
  using code_type = typename Window::code_type;
  static constexpr int dx(int b) noexcept { return Window::transposed::dy(b); }
  static constexpr int dy(int b) noexcept { return Window::transposed::dx(b); }
};

using census_5x5 = census_window<5, 5>;
using census_7x7 = census_window<7, 7>;
using census_9x7 = census_window<9, 7>;

// Census codes of one image as byte planes. Row y of plane j starts at
// data + j * plane_stride + y * stride.
struct census_view {
  std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int planes = 0;
  std::ptrdiff_t stride = 0;
  std::ptrdiff_t plane_stride = 0;
  bool mirrored = false;

  std::uint8_t* row(int plane, int y) const noexcept {
    return data + plane * plane_stride + y * stride;
  }
  // The code of pixel (x, y) in the image's own coordinates.
  std::uint64_t code(int x, int y) const noexcept {
    const int column = mirrored ? width - 1 - x : x;
    std::uint64_t c = 0;
    for (int j = 0; j < planes; ++j) c |= std::uint64_t{row(j, y)[column]} << (8 * j);
    return c;
  }
};

// Row stride of a census buffer for images `width` wide that is also read `overread` bytes past
// the last pixel (the cost kernel reads a whole disparity run past a mirrored row's end).
inline std::ptrdiff_t census_stride(int width, int overread = 0) noexcept {
  return static_cast<std::ptrdiff_t>(
      round_up(static_cast<std::size_t>(width + overread), cache_line) + cache_line);
}
// Bytes readable before a census buffer's first row: the cost kernels' vectors may start up to
// a vector before a row (the rows before the first are the previous rows' padding).
inline constexpr std::size_t census_front = cache_line;

// Scratch of the census transform: the image with replicated borders, one row per image row.
template <class Window>
inline std::ptrdiff_t census_scratch_stride(int width) noexcept {
  return static_cast<std::ptrdiff_t>(
      round_up(static_cast<std::size_t>(width + 2 * Window::radius_x), cache_line) + cache_line);
}

// An owning census buffer, for stage-level use (pipelines carve theirs from a workspace).
class census_image {
 public:
  // overread: bytes past a row's end that readers may touch (the disparity run of a mirrored
  // matching partner, see horizontal_cost).
  template <class Window>
  status resize(int width, int height, int overread = 0, bool mirrored = false) noexcept {
    if (width <= 0 || height <= 0)
      return {errc::empty_image, "census: image size must be positive"};
    view_ = census_view{};
    view_.width = width;
    view_.height = height;
    view_.planes = Window::planes;
    view_.stride = census_stride(width, overread);
    view_.plane_stride = view_.stride * height;
    view_.mirrored = mirrored;
    if (!memory_.reset(census_front +
                       static_cast<std::size_t>(view_.plane_stride) * Window::planes))
      return {errc::out_of_memory, "census: cannot allocate"};
    view_.data = reinterpret_cast<std::uint8_t*>(memory_.data()) + census_front;
    return {};
  }
  const census_view& view() const noexcept { return view_; }

 private:
  aligned_buffer memory_;
  census_view view_;
};

namespace detail {

// Copies row y of src, mirrored or not, with radius_x replicated pixels on either side.
template <class Window>
inline void census_pad_row(const image_view<const std::uint8_t>& src, std::uint8_t* dst, int y,
                           bool mirror) noexcept {
  const int w = src.width;
  const std::uint8_t* s = src.row(y);
  std::uint8_t* d = dst + Window::radius_x;
  if (mirror) {
    for (int x = 0; x < w; ++x) d[x] = s[w - 1 - x];
  } else {
    std::memcpy(d, s, static_cast<std::size_t>(w));
  }
  for (int i = 1; i <= Window::radius_x; ++i) {
    d[-i] = d[0];
    d[w - 1 + i] = d[w - 1];
  }
}

template <class Window, class A, int Sign>
inline void census_row(const image_view<std::uint8_t>& padded, const census_view& dst,
                       int y) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  const std::uint8_t* rows[Window::height];
  for (int i = 0; i < Window::height; ++i) {
    int yy = y + i - Window::radius_y;
    yy = yy < 0 ? 0 : (yy >= padded.height ? padded.height - 1 : yy);
    rows[i] = padded.row(yy) + Window::radius_x;
  }
  const std::uint8_t* centre = rows[Window::radius_y];
  const b8 zero(std::uint8_t{0});
  for (int x = 0; x < dst.width; x += n) {
    const b8 c = simd::load<std::uint8_t, A>(centre + x);
    for (int j = 0; j < Window::planes; ++j) {
      b8 acc = zero;
      for (int k = 0; k < 8; ++k) {
        const int b = 8 * j + k;
        if (b >= Window::bits) break;
        const std::uint8_t* p = rows[Window::dy(b) + Window::radius_y] + Sign * Window::dx(b) + x;
        acc = acc | simd::select(simd::load<std::uint8_t, A>(p) < c,
                                 b8(static_cast<std::uint8_t>(1u << k)), zero);
      }
      simd::store(dst.row(j, y) + x, acc);
    }
  }
}

}  // namespace detail

// Checks a census buffer against the image it will hold.
template <class Window>
inline status check_census_view(const census_view& dst, int width, int height) noexcept {
  if (dst.data == nullptr || dst.width != width || dst.height != height)
    return {errc::size_mismatch, "census buffer does not match the image size"};
  if (dst.planes != Window::planes)
    return {errc::bad_parameter, "census buffer has the wrong number of planes"};
  if (dst.stride <
      static_cast<std::ptrdiff_t>(round_up(static_cast<std::size_t>(width), cache_line)))
    return {errc::bad_stride, "census buffer stride must cover whole vectors"};
  return {};
}

// The census transform of src into dst (dst.mirrored chooses the layout). scratch must be at
// least census_scratch_stride<Window>(width) wide and src.height high.
template <class Window, class A = simd::default_arch, class Executor = serial_executor>
inline status census_transform(image_view<const std::uint8_t> src, const census_view& dst,
                               image_view<std::uint8_t> scratch,
                               Executor&& executor = Executor{}) noexcept {
  if (status s = check_view(src, "census: empty image", "census: stride smaller than width"); !s)
    return s;
  if (status s = check_census_view<Window>(dst, src.width, src.height); !s) return s;
  if (scratch.data == nullptr || scratch.height < src.height ||
      scratch.stride < census_scratch_stride<Window>(src.width))
    return {errc::size_mismatch, "census: scratch too small"};
  constexpr int rows_per_task = 16;
  const int tasks = (src.height + rows_per_task - 1) / rows_per_task;
  const image_view<std::uint8_t> padded(scratch.data, src.width + 2 * Window::radius_x, src.height,
                                        scratch.stride);
  executor.parallel_for(tasks, [&](int t) {
    const int end = (t + 1) * rows_per_task < src.height ? (t + 1) * rows_per_task : src.height;
    for (int y = t * rows_per_task; y < end; ++y)
      detail::census_pad_row<Window>(src, padded.row(y), y, dst.mirrored);
  });
  executor.parallel_for(tasks, [&](int t) {
    const int end = (t + 1) * rows_per_task < src.height ? (t + 1) * rows_per_task : src.height;
    for (int y = t * rows_per_task; y < end; ++y) {
      if (dst.mirrored)
        detail::census_row<Window, A, -1>(padded, dst, y);
      else
        detail::census_row<Window, A, 1>(padded, dst, y);
    }
  });
  return {};
}

TRISTEREO_NAMESPACE_END
