// Scalar hierarchical costs (DESIGN.md step 3): 2x2 box pyramid, and the coarse-to-fine
// addition fine(x, y, d) += up(coarse)(x, y, d), written straight from the rules.
#pragma once

#include <cstdint>
#include <vector>

#include <tristereo/core/image.hpp>

namespace reference {

struct grey {
  int w = 0, h = 0;
  std::vector<std::uint8_t> px;
  std::uint8_t at(int x, int y) const { return px[static_cast<std::size_t>(y) * w + x]; }
  tristereo::image_view<const std::uint8_t> view() const { return {px.data(), w, h, w}; }
};

inline grey to_grey(tristereo::image_view<const std::uint8_t> v) {
  grey g{v.width, v.height,
         std::vector<std::uint8_t>(static_cast<std::size_t>(v.width) * v.height)};
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) g.px[static_cast<std::size_t>(y) * v.width + x] = v(x, y);
  return g;
}

// mean of the 2x2 block (an odd last row or column pairs with itself), rounded half up
inline grey downsample(const grey& g) {
  grey c{(g.w + 1) / 2, (g.h + 1) / 2, {}};
  c.px.resize(static_cast<std::size_t>(c.w) * c.h);
  for (int y = 0; y < c.h; ++y)
    for (int x = 0; x < c.w; ++x) {
      const int x1 = std::min(2 * x + 1, g.w - 1), y1 = std::min(2 * y + 1, g.h - 1);
      const int sum = g.at(2 * x, 2 * y) + g.at(x1, 2 * y) + g.at(2 * x, y1) + g.at(x1, y1);
      c.px[static_cast<std::size_t>(y) * c.w + x] = static_cast<std::uint8_t>((sum + 2) / 4);
    }
  return c;
}

// A cost volume as [(y * w + x) * n + d].
struct volume {
  int w = 0, h = 0, n = 0;
  std::vector<int> c;
  int at(int x, int y, int d) const { return c[(static_cast<std::size_t>(y) * w + x) * n + d]; }
  int& at(int x, int y, int d) { return c[(static_cast<std::size_t>(y) * w + x) * n + d]; }
};

inline int mean_up(int a, int b) {
  return (a + b + 1) / 2;
}

// fine += up(coarse); paper: every d reads the mean of d/2 and d/2 + 1; bilinear: blend the
// four coarse pixels (9, 3, 3, 1)/16, rounded, before the disparity interpolation.
inline void add_upsampled(const volume& coarse, volume& fine, bool paper, bool bilinear) {
  for (int y = 0; y < fine.h; ++y)
    for (int x = 0; x < fine.w; ++x) {
      const int cx = x / 2, cy = y / 2;
      const int nx = x % 2 == 0 ? std::max(cx - 1, 0) : std::min(cx + 1, coarse.w - 1);
      const int ny = y % 2 == 0 ? std::max(cy - 1, 0) : std::min(cy + 1, coarse.h - 1);
      auto c = [&](int i) {
        if (!bilinear) return coarse.at(cx, cy, i);
        return (9 * coarse.at(cx, cy, i) + 3 * coarse.at(nx, cy, i) + 3 * coarse.at(cx, ny, i) +
                coarse.at(nx, ny, i) + 8) /
               16;
      };
      for (int d = 0; d < fine.n; ++d) {
        int up;
        if (paper)
          up = mean_up(c(d / 2), c(d / 2 + 1));
        else
          up = d % 2 == 0 ? c(d / 2) : mean_up(c((d - 1) / 2), c((d + 1) / 2));
        fine.at(x, y, d) += up;
      }
    }
}

}  // namespace reference
