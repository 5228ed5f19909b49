// Sobel gradients of an 8-bit image (DESIGN.md step 7: the H and V of the wire costs, and the
// first stage of Canny).
//
//     H = [-1 0 1; -2 0 2; -1 0 1]   d/dx, positive where the image gets brighter to the right
//     V = H transposed               d/dy, positive where it gets brighter downwards
//
// in int16 (|H|, |V| <= 4 x 255 = 1020), borders replicated. The magnitude is the L1 norm
// |H| + |V| (<= 2040): exact in integers, so every arch gives the same bits, and what Canny
// thresholds (OpenCV's default norm too). The direction is the gradient's orientation
// quantised to the four neighbour pairs non-maximum suppression compares:
//
//     gradient_horizontal   |V| < |H| tan 22.5      compare (x-1, y) and (x+1, y)
//     gradient_vertical     |H| < |V| tan 22.5      compare (x, y-1) and (x, y+1)
//     gradient_diagonal     H, V of the same sign   compare (x-1, y-1) and (x+1, y+1)
//     gradient_antidiagonal H, V of opposite signs  compare (x+1, y-1) and (x-1, y+1)
//
// tried in this order (a zero gradient is diagonal). tan 22.5 = 0.41421 is taken as 12/29 =
// 0.41379 so that the test stays in int16 (29 x 1020 fits): the bin borders move by 0.03
// degrees.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../simd/ops.hpp"

TRISTEREO_NAMESPACE_BEGIN

inline constexpr std::uint8_t gradient_horizontal = 0;
inline constexpr std::uint8_t gradient_diagonal = 1;
inline constexpr std::uint8_t gradient_vertical = 2;
inline constexpr std::uint8_t gradient_antidiagonal = 3;

// The largest |H| + |V|.
inline constexpr int max_gradient_magnitude = 2040;

namespace detail {

// The first count elements at p into a vector, zeros after them (count <= 0: all zeros). A row's
// last vector is read this way wherever the row belongs to the caller and may end the buffer.
template <class T, class A>
inline simd::batch<T, A> load_part(const T* p, int count) noexcept {
  constexpr int n = static_cast<int>(simd::lanes<T, A>());
  if (count >= n) return simd::load<T, A>(p);
  alignas(64) T v[n] = {};
  if (count > 0) std::memcpy(v, p, static_cast<std::size_t>(count) * sizeof(T));
  return simd::batch<T, A>::load_aligned(v);
}
// Stores the first count lanes of x (all of them when count >= lanes).
template <class T, class A>
inline void store_part(T* p, const simd::batch<T, A>& x, int count) noexcept {
  constexpr int n = static_cast<int>(simd::lanes<T, A>());
  if (count >= n) {
    simd::store(p, x);
    return;
  }
  alignas(64) T v[n];
  x.store_aligned(v);
  if (count > 0) std::memcpy(p, v, static_cast<std::size_t>(count) * sizeof(T));
}

// |x| in int16 without xsimd's emulated max: (x ^ s) - s with s the sign mask.
template <class A>
TRISTEREO_ALWAYS_INLINE simd::batch<std::int16_t, A> abs16(
    const simd::batch<std::int16_t, A>& x) noexcept {
  const auto s = x >> 15;
  return (x ^ s) - s;
}

// The four direction masks of gradient (h, v), as the table at the top of this file.
template <class A>
struct direction_masks {
  simd::batch_bool<std::int16_t, A> horizontal, vertical, same_sign;
};
template <class A>
TRISTEREO_ALWAYS_INLINE direction_masks<A> gradient_directions(
    const simd::batch<std::int16_t, A>& h, const simd::batch<std::int16_t, A>& v) noexcept {
  using b16 = simd::batch<std::int16_t, A>;
  const b16 ax = abs16<A>(h), ay = abs16<A>(v);
  const b16 k29(std::int16_t{29}), k12(std::int16_t{12});
  return {ay * k29 < ax * k12, ax * k29 < ay * k12, (h ^ v) >= b16(std::int16_t{0})};
}

// A copy of an 8-bit row with one replicated pixel on either side and a vector of slack after.
struct padded_u8_row {
  static constexpr std::ptrdiff_t lead =
      static_cast<std::ptrdiff_t>(cache_line);  // pixel 0 sits here
  static std::size_t bytes(int width) noexcept {
    return round_up(static_cast<std::size_t>(width) + 2 * cache_line + 2, cache_line);
  }
  static void fill(std::uint8_t* row, const std::uint8_t* src, int width) noexcept {
    std::uint8_t* p = row + lead;
    std::memcpy(p, src, static_cast<std::size_t>(width));
    p[-1] = p[0];
    p[width] = p[width - 1];
  }
};

// Sobel of one row from three padded rows (up, centre, down).
template <class A>
inline void sobel_row(const std::uint8_t* r0, const std::uint8_t* r1, const std::uint8_t* r2,
                      std::int16_t* h, std::int16_t* v, int width) noexcept {
  using b16 = simd::batch<std::int16_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::int16_t, A>());
  auto ld = [](const std::uint8_t* p) { return xsimd::bitwise_cast<b16>(simd::load_widen<A>(p)); };
  for (int x = 0; x < width; x += n) {
    const b16 a0l = ld(r0 + x - 1), a0c = ld(r0 + x), a0r = ld(r0 + x + 1);
    const b16 a1l = ld(r1 + x - 1), a1r = ld(r1 + x + 1);
    const b16 a2l = ld(r2 + x - 1), a2c = ld(r2 + x), a2r = ld(r2 + x + 1);
    const b16 gh = (a0r - a0l) + ((a1r - a1l) << 1) + (a2r - a2l);
    const b16 gv = (a2l - a0l) + ((a2c - a0c) << 1) + (a2r - a0r);
    store_part<std::int16_t, A>(h + x, gh, width - x);
    store_part<std::int16_t, A>(v + x, gv, width - x);
  }
}

}  // namespace detail

// Bytes of scratch sobel() needs for images `width` wide (three padded rows).
inline std::size_t sobel_scratch_bytes(int width) noexcept {
  return width <= 0 ? 0 : 3 * detail::padded_u8_row::bytes(width);
}

// H and V of src (see the top of this file). h and v: the size of src, any stride; scratch:
// sobel_scratch_bytes(src.width) bytes, any alignment.
template <class A = simd::default_arch>
inline status sobel(image_view<const std::uint8_t> src, image_view<std::int16_t> h,
                    image_view<std::int16_t> v, std::byte* scratch,
                    std::size_t scratch_bytes) noexcept {
  if (status s = check_view(src, "sobel: empty image", "sobel: stride smaller than width"); !s)
    return s;
  if (!h.same_size(src) || !v.same_size(src) || h.data == nullptr || v.data == nullptr)
    return {errc::size_mismatch, "sobel: gradient images differ in size from the image"};
  if (h.stride < h.width || v.stride < v.width)
    return {errc::bad_stride, "sobel: gradient stride smaller than width"};
  if (scratch == nullptr || scratch_bytes < sobel_scratch_bytes(src.width))
    return {errc::bad_parameter, "sobel: scratch smaller than sobel_scratch_bytes()"};
  const int w = src.width, height = src.height;
  const std::size_t row_bytes = detail::padded_u8_row::bytes(w);
  auto* slots = reinterpret_cast<std::uint8_t*>(scratch);
  std::memset(slots, 0,
              3 * row_bytes);  // the slack past each row feeds lanes that are never stored
  auto slot = [&](int y) { return slots + static_cast<std::size_t>(y % 3) * row_bytes; };
  auto row = [&](int y) {
    return slot(y < 0 ? 0 : (y >= height ? height - 1 : y)) + detail::padded_u8_row::lead;
  };
  detail::padded_u8_row::fill(slot(0), src.row(0), w);
  if (height > 1) detail::padded_u8_row::fill(slot(1), src.row(1), w);
  for (int y = 0; y < height; ++y) {
    // slot (y + 1) % 3 held row y - 2, which no row from here on reads
    if (y + 1 < height && y + 1 >= 2) detail::padded_u8_row::fill(slot(y + 1), src.row(y + 1), w);
    detail::sobel_row<A>(row(y - 1), row(y), row(y + 1), h.row(y), v.row(y), w);
  }
  return {};
}

// |H| + |V| per pixel.
template <class A = simd::default_arch>
inline status gradient_magnitude(image_view<const std::int16_t> h, image_view<const std::int16_t> v,
                                 image_view<std::uint16_t> magnitude) noexcept {
  if (status s = check_view(h, "gradient magnitude: empty gradient",
                            "gradient magnitude: stride smaller than width");
      !s)
    return s;
  if (!v.same_size(h) || !magnitude.same_size(h) || v.data == nullptr || magnitude.data == nullptr)
    return {errc::size_mismatch, "gradient magnitude: images differ in size"};
  if (v.stride < v.width || magnitude.stride < magnitude.width)
    return {errc::bad_stride, "gradient magnitude: stride smaller than width"};
  using b16 = simd::batch<std::int16_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::int16_t, A>());
  for (int y = 0; y < h.height; ++y) {
    const std::int16_t* hr = h.row(y);
    const std::int16_t* vr = v.row(y);
    std::uint16_t* out = magnitude.row(y);
    for (int x = 0; x < h.width; x += n) {
      const int count = h.width - x;
      const b16 m = detail::abs16<A>(detail::load_part<std::int16_t, A>(hr + x, count)) +
                    detail::abs16<A>(detail::load_part<std::int16_t, A>(vr + x, count));
      detail::store_part<std::uint16_t, A>(
          out + x, xsimd::bitwise_cast<simd::batch<std::uint16_t, A>>(m), count);
    }
  }
  return {};
}

// The quantised direction (gradient_horizontal ... gradient_antidiagonal) per pixel.
template <class A = simd::default_arch>
inline status gradient_direction(image_view<const std::int16_t> h, image_view<const std::int16_t> v,
                                 image_view<std::uint8_t> direction) noexcept {
  if (status s = check_view(h, "gradient direction: empty gradient",
                            "gradient direction: stride smaller than width");
      !s)
    return s;
  if (!v.same_size(h) || !direction.same_size(h) || v.data == nullptr || direction.data == nullptr)
    return {errc::size_mismatch, "gradient direction: images differ in size"};
  if (v.stride < v.width || direction.stride < direction.width)
    return {errc::bad_stride, "gradient direction: stride smaller than width"};
  using b16 = simd::batch<std::int16_t, A>;
  using u16 = simd::batch<std::uint16_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::int16_t, A>());
  const b16 diag(std::int16_t{gradient_diagonal}), anti(std::int16_t{gradient_antidiagonal});
  const b16 hor(std::int16_t{gradient_horizontal}), ver(std::int16_t{gradient_vertical});
  auto bins = [&](const std::int16_t* hp, const std::int16_t* vp, int count) {
    const b16 gh = detail::load_part<std::int16_t, A>(hp, count),
              gv = detail::load_part<std::int16_t, A>(vp, count);
    const auto d = detail::gradient_directions<A>(gh, gv);
    const b16 b = simd::select(
        d.horizontal, hor, simd::select(d.vertical, ver, simd::select(d.same_sign, diag, anti)));
    return xsimd::bitwise_cast<u16>(b);
  };
  for (int y = 0; y < h.height; ++y) {
    const std::int16_t* hr = h.row(y);
    const std::int16_t* vr = v.row(y);
    std::uint8_t* out = direction.row(y);
    // two int16 vectors narrow into one byte vector
    for (int x = 0; x < h.width; x += 2 * n) {
      const int count = h.width - x;
      const auto bytes =
          simd::narrow<A>(bins(hr + x, vr + x, count), bins(hr + x + n, vr + x + n, count - n));
      detail::store_part<std::uint8_t, A>(out + x, bytes, count);
    }
  }
  return {};
}

TRISTEREO_NAMESPACE_END
