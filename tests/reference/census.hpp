// Scalar census transform, straight from DESIGN.md: bit = neighbour < centre, window positions in
// row-major order with the centre skipped, coordinates clamped at the borders.
#pragma once

#include <cstdint>
#include <vector>

#include <tristereo/core/image.hpp>

namespace reference {

inline std::vector<std::uint64_t> census(tristereo::image_view<const std::uint8_t> img,
                                         int window_w, int window_h) {
  const int w = img.width, h = img.height, rx = window_w / 2, ry = window_h / 2;
  std::vector<std::uint64_t> out(static_cast<std::size_t>(w) * h);
  auto at = [&](int x, int y) {
    x = x < 0 ? 0 : (x >= w ? w - 1 : x);
    y = y < 0 ? 0 : (y >= h ? h - 1 : y);
    return img(x, y);
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint64_t code = 0;
      int bit = 0;
      for (int dy = -ry; dy <= ry; ++dy)
        for (int dx = -rx; dx <= rx; ++dx) {
          if (dx == 0 && dy == 0) continue;
          if (at(x + dx, y + dy) < at(x, y)) code |= std::uint64_t{1} << bit;
          ++bit;
        }
      out[static_cast<std::size_t>(y) * w + x] = code;
    }
  return out;
}

// Hamming cost of the horizontal pair at d = m + k (m: the smallest disparity); the largest
// cost (window bits) where x - d is outside the image. Returned as cost[(y * w + x) * n + k].
inline std::vector<int> horizontal_cost(const std::vector<std::uint64_t>& base,
                                        const std::vector<std::uint64_t>& right, int w, int h,
                                        int n, int bits, int m = 0) {
  std::vector<int> c(static_cast<std::size_t>(w) * h * n);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < n; ++k) {
        const std::size_t i = (static_cast<std::size_t>(y) * w + x) * n + k;
        const int xr = x - m - k;
        c[i] = xr < 0 || xr >= w
                   ? bits
                   : __builtin_popcountll(base[static_cast<std::size_t>(y) * w + x] ^
                                          right[static_cast<std::size_t>(y) * w + xr]);
      }
  return c;
}

}  // namespace reference
