// Remap: dst(u, v) = src at the map's position for (u, v), bilinear in 1/32 px, for 8- and
// 16-bit images. The maps are fixed point as OpenCV's CV_16SC2 + CV_16UC1 pair (made once per
// rig: geometry/rectification.hpp's rectification_map): xy holds the top-left sample's integer
// (x, y) as two int16 per pixel, fraction fx + 32 fy with fx, fy in [0, 32). With the weights
// (32 - fx)(32 - fy), fx (32 - fy), (32 - fx) fy and fx fy, which sum to 1024, the result is
// (sum of weight x sample + 512) >> 10: for 8-bit images OpenCV's remap (INTER_LINEAR,
// BORDER_CONSTANT) on the same maps, bit for bit. Border: samples outside src count as 0 (a
// constant border), so pixels that map off the image are 0 and their edges fade.
//
// The samples sit at positions the map chooses (a gather), so this stage is scalar code: per
// pixel four loads and four multiply-adds. No allocation.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <type_traits>

#include "../core/image.hpp"
#include "../core/status.hpp"

TRISTEREO_NAMESPACE_BEGIN

constexpr int remap_fraction_bits = 5;  // 1/32 px, OpenCV's INTER_BITS

template <class T>
status remap(image_view<const T> src, image_view<const std::int16_t> map_xy,
             image_view<const std::uint16_t> map_fraction, image_view<T> dst) noexcept {
  static_assert(std::is_same<T, std::uint8_t>::value || std::is_same<T, std::uint16_t>::value,
                "remap takes 8- and 16-bit images");
  if (src.empty() || dst.empty() || map_xy.empty() || map_fraction.empty())
    return {errc::empty_image, "empty image or map"};
  if (map_xy.width != 2 * dst.width || map_xy.height != dst.height || !map_fraction.same_size(dst))
    return {errc::size_mismatch, "the maps must be the output's size (xy: twice its width)"};
  if (src.stride < src.width || dst.stride < dst.width || map_xy.stride < map_xy.width ||
      map_fraction.stride < map_fraction.width)
    return {errc::bad_stride, "stride smaller than the width"};
  constexpr int one = 1 << remap_fraction_bits, mask = one - 1;
  constexpr std::uint32_t half = 1u << (2 * remap_fraction_bits - 1);
  const int w = src.width, h = src.height;
  for (int v = 0; v < dst.height; ++v) {
    const std::int16_t* m = map_xy.row(v);
    const std::uint16_t* a = map_fraction.row(v);
    T* out = dst.row(v);
    for (int u = 0; u < dst.width; ++u) {
      const int x = m[2 * u], y = m[2 * u + 1];
      const std::uint32_t fx = a[u] & mask, fy = (a[u] >> remap_fraction_bits) & mask;
      std::uint32_t p00, p01, p10, p11;
      // the interior, where all four samples exist (one unsigned compare per axis)
      if (static_cast<unsigned>(x) < static_cast<unsigned>(w - 1) &&
          static_cast<unsigned>(y) < static_cast<unsigned>(h - 1)) {
        const T* r0 = src.row(y) + x;
        const T* r1 = r0 + src.stride;
        p00 = r0[0];
        p01 = r0[1];
        p10 = r1[0];
        p11 = r1[1];
      } else {  // the border: samples off the image are 0
        const auto at = [&](int sx, int sy) -> std::uint32_t {
          return sx >= 0 && sy >= 0 && sx < w && sy < h ? src(sx, sy) : 0u;
        };
        p00 = at(x, y);
        p01 = at(x + 1, y);
        p10 = at(x, y + 1);
        p11 = at(x + 1, y + 1);
      }
      // interpolated along x in each row, then along y: the same sum as the four weights
      const std::uint32_t top = (one - fx) * p00 + fx * p01, bottom = (one - fx) * p10 + fx * p11;
      out[u] = static_cast<T>(((one - fy) * top + fy * bottom + half) >> (2 * remap_fraction_bits));
    }
  }
  return {};
}

TRISTEREO_NAMESPACE_END
