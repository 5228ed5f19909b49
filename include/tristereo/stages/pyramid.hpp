// Image pyramid for the hierarchical costs: 2x2 box downsampling. A level is half the size of
// the one below, rounded up; an odd last row or column is paired with itself.
#pragma once

#include "../core/config.hpp"

#include <cstdint>

#include "../core/image.hpp"

TRISTEREO_NAMESPACE_BEGIN

constexpr int coarser_size(int size) noexcept {
  return (size + 1) / 2;
}

// dst(x, y) = round(mean of src(2x..2x+1, 2y..2y+1)). A quarter of a pixel pass over the
// image: scalar code, not worth vectors.
inline status downsample_box(image_view<const std::uint8_t> src,
                             image_view<std::uint8_t> dst) noexcept {
  if (status s = check_view(src, "pyramid: empty image", "pyramid: stride smaller than width"); !s)
    return s;
  if (!dst.same_size(coarser_size(src.width), coarser_size(src.height)))
    return {errc::size_mismatch, "pyramid: coarse image must be half the size, rounded up"};
  for (int y = 0; y < dst.height; ++y) {
    const std::uint8_t* a = src.row(2 * y);
    const std::uint8_t* b = src.row(2 * y + 1 < src.height ? 2 * y + 1 : 2 * y);
    std::uint8_t* o = dst.row(y);
    for (int x = 0; x < dst.width; ++x) {
      const int x0 = 2 * x, x1 = 2 * x + 1 < src.width ? 2 * x + 1 : 2 * x;
      o[x] = static_cast<std::uint8_t>((a[x0] + a[x1] + b[x0] + b[x1] + 2) >> 2);
    }
  }
  return {};
}

TRISTEREO_NAMESPACE_END
