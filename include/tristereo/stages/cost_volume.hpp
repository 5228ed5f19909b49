// Matching cost: the Hamming distance between census codes, one value per (pixel, disparity),
// disparity innermost. For the horizontal pair, base(x, y) matches partner(x - d, y); where
// x - d is outside the image there is no partner pixel and the cost is the largest possible
// (every bit differs). The disparities searched are d = min_disparity + k, k in [0, N): the
// volume holds them at k (min_disparity may be negative: converging cameras).
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "../core/image.hpp"
#include "../simd/ops.hpp"
#include "census_transform.hpp"

TRISTEREO_NAMESPACE_BEGIN

// A cost volume: the costs of pixel (x, y) start at data + y * row_stride + x * pixel_stride;
// disparities [0, disparities) hold costs, the rest of each pixel's run is padding.
template <class T>
struct cost_volume_view {
  T* data = nullptr;
  int width = 0;
  int height = 0;
  int disparities = 0;
  std::ptrdiff_t pixel_stride = 0;
  std::ptrdiff_t row_stride = 0;

  constexpr cost_volume_view() noexcept = default;
  constexpr cost_volume_view(T* data_, int width_, int height_, int disparities_,
                             std::ptrdiff_t pixel_stride_, std::ptrdiff_t row_stride_) noexcept
      : data(data_),
        width(width_),
        height(height_),
        disparities(disparities_),
        pixel_stride(pixel_stride_),
        row_stride(row_stride_) {}
  // A view of T converts to a view of const T.
  template <class U, class = std::enable_if_t<std::is_same<const U, T>::value>>
  constexpr cost_volume_view(const cost_volume_view<U>& o) noexcept
      : cost_volume_view(o.data, o.width, o.height, o.disparities, o.pixel_stride, o.row_stride) {}

  T* at(int x, int y) const noexcept { return data + y * row_stride + x * pixel_stride; }
  T* row(int y) const noexcept { return data + y * row_stride; }
};

// v clamped to [lo, hi].
constexpr int clamp_to(int v, int lo, int hi) noexcept {
  return v < lo ? lo : (v > hi ? hi : v);
}

// Disparities padded to whole vectors of T on arch A.
template <class T, class A>
constexpr int padded_disparities(int disparities) noexcept {
  return static_cast<int>(round_up(static_cast<std::size_t>(disparities), simd::lanes<T, A>()));
}

// An owning cost volume with pixel runs of `pixel_stride` elements (at least the disparities).
template <class T>
class cost_volume {
 public:
  status resize(int width, int height, int disparities, std::ptrdiff_t pixel_stride) noexcept {
    if (width <= 0 || height <= 0) return {errc::empty_image, "cost volume: size must be positive"};
    if (disparities < 1 || pixel_stride < disparities)
      return {errc::bad_disparity_range, "cost volume: bad disparity run"};
    const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(
        round_up(static_cast<std::size_t>(width * pixel_stride) * sizeof(T), cache_line) /
        sizeof(T));
    // one spare vector past the last run: readers may load a whole vector from any run
    if (!memory_.reset(static_cast<std::size_t>(row) * height * sizeof(T) + cache_line))
      return {errc::out_of_memory, "cost volume: cannot allocate"};
    view_ = {reinterpret_cast<T*>(memory_.data()), width, height, disparities, pixel_stride, row};
    return {};
  }
  const cost_volume_view<T>& view() const noexcept { return view_; }
  operator cost_volume_view<const T>() const noexcept { return view_; }

 private:
  aligned_buffer memory_;
  cost_volume_view<T> view_;
};

// Costs of row y of `base` against a mirrored census of the partner, for d = min_disparity + k,
// k in [0, disparities), at k. Writes whole vectors: pixel_stride must be a multiple of
// lanes<uint8_t, A>(), and the partner's rows must be readable round_up(disparities, lanes)
// bytes past their end and a vector before their start (census_stride, census_front).
// x0, x1: the pixels to do ([0, width) by default); pixel x goes to out + (x - x0) * pixel_stride.
template <class Window, class A>
inline void horizontal_cost_row(const census_view& base, const census_view& partner, int y,
                                int disparities, std::uint8_t* out, std::ptrdiff_t pixel_stride,
                                int x0 = 0, int x1 = -1, int min_disparity = 0) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  const int w = base.width;
  const std::uint8_t* brow[Window::planes];
  const std::uint8_t* prow[Window::planes];
  for (int j = 0; j < Window::planes; ++j) {
    brow[j] = base.row(j, y);
    // prow[j][k - x] is partner(x - d), d = min_disparity + k
    prow[j] = partner.row(j, y) + (w - 1) + min_disparity;
  }
  const b8 worst(static_cast<std::uint8_t>(Window::max_cost));
  const b8 iota = simd::iota<std::uint8_t, A>();
  if (x1 < 0) x1 = w;
  // one pixel's run; Checked: some lanes may lack a partner (near the image's ends)
  auto pixel = [&](int x, auto checked) {
    constexpr bool check = decltype(checked)::value;
    std::uint8_t* o = out + (x - x0) * pixel_stride;
    // the k with a partner pixel, 0 <= x - min_disparity - k < w: [first, last]
    const int last = x - min_disparity, first = last - (w - 1);
    b8 code[Window::planes];  // broadcast once per pixel (a byte broadcast costs a shuffle)
    TRISTEREO_UNROLL for (int j = 0; j < Window::planes; ++j) code[j] = b8(brow[j][x]);
    for (int k0 = 0; k0 < disparities; k0 += n) {
      if (check && (k0 > last || k0 + n - 1 < first)) {  // no lane has one: nothing to load
        simd::store(o + k0, worst);
        continue;
      }
      b8 acc(std::uint8_t{0});
      TRISTEREO_UNROLL for (int j = 0; j < Window::planes; ++j) acc =
          acc + simd::popcount8<A>(code[j] ^ simd::load<std::uint8_t, A>(prow[j] + (k0 - x)));
      if (check && k0 + n - 1 > last)
        acc = simd::select(iota > b8(static_cast<std::uint8_t>(last - k0)), worst, acc);
      if (check && k0 < first)  // only with min_disparity < 0
        acc = simd::select(iota < b8(static_cast<std::uint8_t>(first - k0)), worst, acc);
      simd::store(o + k0, acc);
    }
  };
  // every lane of every vector has a partner for x in [min_disparity + end - 1, min_disparity + w)
  const int end = padded_disparities<std::uint8_t, A>(disparities);
  const int a = clamp_to(min_disparity + end - 1, x0, x1), b = clamp_to(min_disparity + w, a, x1);
  for (int x = x0; x < a; ++x) pixel(x, std::true_type{});
  for (int x = a; x < b; ++x) pixel(x, std::false_type{});
  for (int x = b; x < x1; ++x) pixel(x, std::true_type{});
}

// Vertical pair: base(x, y) matches partner(x, y + d), d = min_disparity + k at k; the largest
// cost where y + d is outside the image. The partner's census is of the *transposed* image
// (pixel (x, y) at row x, column y, computed with Window::transposed), which makes the run
// partner(x, y + d), d = 0, 1, ... ascending in memory; the base codes are in the image's own
// layout, in the same bit order (census_transform with column_major_window<Window>), so that a
// row of them is read along memory too. The partner's rows must be readable
// round_up(disparities, lanes) bytes past their end and a vector before their start.
//
// Rows y0 .. y0 + rows - 1 for pixels [x0, x1): pixel x of row y0 + r at
// out + r * row_stride + (x - x0) * pixel_stride. The pixels are the outer loop: the partner
// runs of neighbouring rows overlap, so a block of rows fetches each run once (a run per pixel
// and plane is more than the caches keep from one row to the next at VGA size).
template <class Window, class A>
inline void vertical_cost_rows(const census_view& base, const census_view& partner_t, int y0,
                               int rows, int disparities, std::uint8_t* out,
                               std::ptrdiff_t row_stride, std::ptrdiff_t pixel_stride, int x0 = 0,
                               int x1 = -1, int min_disparity = 0) noexcept {
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  const int w = base.width, h = base.height;
  const b8 worst(static_cast<std::uint8_t>(Window::max_cost));
  const b8 iota = simd::iota<std::uint8_t, A>();
  if (x1 < 0) x1 = w;
  // every lane has a partner row for y in [-min_disparity, h - min_disparity - end]
  const int end = padded_disparities<std::uint8_t, A>(disparities);
  const int ra = clamp_to(-min_disparity - y0, 0, rows),
            rb = clamp_to(h - min_disparity - end + 1 - y0, ra, rows);
  for (int x = x0; x < x1; ++x) {
    const std::uint8_t* prow[Window::planes];
    for (int j = 0; j < Window::planes; ++j) prow[j] = partner_t.row(j, x);
    // one row's run of pixel x; Checked: some lanes may lack a partner row
    auto run = [&](int r, auto checked) {
      constexpr bool check = decltype(checked)::value;
      const int y = y0 + r;
      // the k with a partner row, 0 <= y + min_disparity + k < h: [first, last]
      const int first = -y - min_disparity, last = h - 1 + first;
      std::uint8_t* o = out + r * row_stride + (x - x0) * pixel_stride;
      b8 code[Window::planes];
      for (int j = 0; j < Window::planes; ++j) code[j] = b8(base.row(j, y)[x]);
      for (int k0 = 0; k0 < disparities; k0 += n) {
        if (check && (k0 > last || k0 + n - 1 < first)) {
          simd::store(o + k0, worst);
          continue;
        }
        b8 acc(std::uint8_t{0});
        for (int j = 0; j < Window::planes; ++j)
          acc = acc + simd::popcount8<A>(code[j] ^ simd::load<std::uint8_t, A>(
                                                       prow[j] + (y + min_disparity + k0)));
        if (check && k0 + n - 1 > last)
          acc = simd::select(iota > b8(static_cast<std::uint8_t>(last - k0)), worst, acc);
        if (check && k0 < first)
          acc = simd::select(iota < b8(static_cast<std::uint8_t>(first - k0)), worst, acc);
        simd::store(o + k0, acc);
      }
    };
    for (int r = 0; r < ra; ++r) run(r, std::true_type{});
    for (int r = ra; r < rb; ++r) run(r, std::false_type{});
    for (int r = rb; r < rows; ++r) run(r, std::true_type{});
  }
}

namespace detail {
// The checks both volume functions share: the disparity run of the volume and the partner's
// readable row length (the census is `matched_width` pixels along the matching direction).
template <class A>
inline status check_cost_volume(const census_view& partner, int matched_width,
                                const cost_volume_view<std::uint8_t>& out) noexcept {
  if (out.disparities < 1)
    return {errc::bad_disparity_range, "cost volume: disparities must be at least 1"};
  if (out.pixel_stride < padded_disparities<std::uint8_t, A>(out.disparities) ||
      out.pixel_stride % static_cast<std::ptrdiff_t>(simd::lanes<std::uint8_t, A>()) != 0)
    return {errc::bad_stride,
            "cost volume: pixel stride must be whole vectors covering the disparities"};
  if (partner.stride <
      census_stride(matched_width, padded_disparities<std::uint8_t, A>(out.disparities)) -
          static_cast<std::ptrdiff_t>(cache_line))
    return {errc::bad_stride, "cost volume: partner census rows too short for the disparity range"};
  return {};
}
}  // namespace detail

// The whole volume, row by row.
template <class Window, class A = simd::default_arch>
inline status horizontal_cost(const census_view& base, const census_view& partner,
                              const cost_volume_view<std::uint8_t>& out,
                              int min_disparity = 0) noexcept {
  if (base.width != partner.width || base.height != partner.height || out.width != base.width ||
      out.height != base.height)
    return {errc::size_mismatch, "cost volume: census images and volume differ in size"};
  if (!partner.mirrored || base.mirrored)
    return {errc::bad_parameter, "cost volume: partner census must be mirrored"};
  if (status s = detail::check_cost_volume<A>(partner, base.width, out); !s) return s;
  for (int y = 0; y < base.height; ++y)
    horizontal_cost_row<Window, A>(base, partner, y, out.disparities, out.row(y), out.pixel_stride,
                                   0, -1, min_disparity);
  return {};
}

// The whole vertical volume (base and out in the base image's layout, partner_t transposed).
template <class Window, class A = simd::default_arch>
inline status vertical_cost(const census_view& base, const census_view& partner_t,
                            const cost_volume_view<std::uint8_t>& out,
                            int min_disparity = 0) noexcept {
  if (base.width != partner_t.height || base.height != partner_t.width || out.width != base.width ||
      out.height != base.height)
    return {errc::size_mismatch,
            "cost volume: census images (the partner's transposed) and volume differ in size"};
  if (base.mirrored || partner_t.mirrored)
    return {errc::bad_parameter, "cost volume: vertical pair is not mirrored"};
  if (status s = detail::check_cost_volume<A>(partner_t, base.height, out); !s) return s;
  vertical_cost_rows<Window, A>(base, partner_t, 0, out.height, out.disparities, out.data,
                                out.row_stride, out.pixel_stride, 0, -1, min_disparity);
  return {};
}

TRISTEREO_NAMESPACE_END
