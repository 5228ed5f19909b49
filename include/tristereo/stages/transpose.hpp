// Image transpose (the vertical pair is matched on transposed images, so that its disparity
// runs along rows). 8x8 blocks keep both sides' accesses within a few cache lines.
#pragma once

#include "../core/config.hpp"

#include <cstdint>

#include "../core/image.hpp"

TRISTEREO_NAMESPACE_BEGIN

// dst(y, x) = src(x, y); dst is src.height wide and src.width high.
template <class T>
inline status transpose(image_view<const T> src, image_view<T> dst) noexcept {
  if (status s = check_view(src, "transpose: empty image", "transpose: stride smaller than width");
      !s)
    return s;
  if (!dst.same_size(src.height, src.width))
    return {errc::size_mismatch, "transpose: destination must be height x width"};
  constexpr int block = 8;
  for (int y0 = 0; y0 < src.height; y0 += block)
    for (int x0 = 0; x0 < src.width; x0 += block) {
      const int y1 = y0 + block < src.height ? y0 + block : src.height;
      const int x1 = x0 + block < src.width ? x0 + block : src.width;
      for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) dst(y, x) = src(x, y);
    }
  return {};
}

TRISTEREO_NAMESPACE_END
