// Binary morphology of 0/1 byte images with a square, clipped at the image border: the cleanup
// of specular_regions (opening and closing) and the ring of plane_fill (a dilation).
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"

TRISTEREO_NAMESPACE_BEGIN

namespace detail {

// Erosion (AND) or dilation (OR) of 0/1 bytes over the window [x - r, x + r] of a row, clipped
// at the ends: outside counts as set for an erosion and as unset for a dilation, so it never
// decides. pad: n + 2r bytes of scratch. Whole-row AND/OR loops, which the compiler vectorises.
inline void binary_morph_row(const std::uint8_t* src, std::uint8_t* dst, int n, int r, bool erode,
                             std::uint8_t* pad) noexcept {
  const std::size_t rs = static_cast<std::size_t>(r), ns = static_cast<std::size_t>(n);
  std::memset(pad, erode ? 1 : 0, rs);
  std::memcpy(pad + rs, src, ns);
  std::memset(pad + rs + ns, erode ? 1 : 0, rs);
  std::memcpy(dst, pad, ns);
  for (int k = 1; k <= 2 * r; ++k) {
    const std::uint8_t* p = pad + k;
    if (erode)
      for (int x = 0; x < n; ++x) dst[x] = static_cast<std::uint8_t>(dst[x] & p[x]);
    else
      for (int x = 0; x < n; ++x) dst[x] = static_cast<std::uint8_t>(dst[x] | p[x]);
  }
}

// The same along columns: row y of dst combines rows y - r .. y + r of src (clipped).
inline void binary_morph_columns(image_view<const std::uint8_t> src, image_view<std::uint8_t> dst,
                                 int r, bool erode) noexcept {
  const int w = src.width, h = src.height;
  for (int y = 0; y < h; ++y) {
    const int lo = y - r < 0 ? 0 : y - r, hi = y + r >= h ? h - 1 : y + r;
    std::uint8_t* d = dst.row(y);
    std::memcpy(d, src.row(lo), static_cast<std::size_t>(w));
    for (int yy = lo + 1; yy <= hi; ++yy) {
      const std::uint8_t* a = src.row(yy);
      if (erode)
        for (int x = 0; x < w; ++x) d[x] = static_cast<std::uint8_t>(d[x] & a[x]);
      else
        for (int x = 0; x < w; ++x) d[x] = static_cast<std::uint8_t>(d[x] | a[x]);
    }
  }
}

// Square (2r+1)^2 erosion or dilation of a 0/1 image, clipped at the border; tmp: same size,
// pad: width + 2r bytes. src and dst may be the same image.
inline void binary_morph_square(image_view<const std::uint8_t> src, image_view<std::uint8_t> dst,
                                image_view<std::uint8_t> tmp, int r, bool erode,
                                std::uint8_t* pad) noexcept {
  for (int y = 0; y < src.height; ++y)
    binary_morph_row(src.row(y), tmp.row(y), src.width, r, erode, pad);
  binary_morph_columns(tmp, dst, r, erode);
}

}  // namespace detail

TRISTEREO_NAMESPACE_END
