// Scalar trinocular references: vertical-pair costs, the structure-tensor weights by brute-force
// window sums, the weighted combination and the resampling along the disparity axis.
#pragma once

#include <cstdint>
#include <vector>

#include <tristereo/core/image.hpp>

#include "hierarchy.hpp"

namespace reference {

// base(x, y) against top(x, y + d), d = m + k at k; the largest cost outside the image
inline volume vertical_cost(const std::vector<std::uint64_t>& base,
                            const std::vector<std::uint64_t>& top, int w, int h, int n, int bits,
                            int m = 0) {
  volume v{w, h, n, std::vector<int>(static_cast<std::size_t>(w) * h * n)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < n; ++k) {
        const int yt = y + m + k;
        v.at(x, y, k) = yt < 0 || yt >= h
                            ? bits
                            : __builtin_popcountll(base[static_cast<std::size_t>(y) * w + x] ^
                                                   top[static_cast<std::size_t>(yt) * w + x]);
      }
  return v;
}

// w_h in 64ths: (Sxx + e) / (Sxx + Syy + 2e) over the window, e = reg x window area, rounded
inline std::vector<int> weights(const grey& g, int ww, int wh, int reg) {
  auto at = [&](int x, int y) {
    x = std::min(std::max(x, 0), g.w - 1);
    y = std::min(std::max(y, 0), g.h - 1);
    return static_cast<long>(g.at(x, y));
  };
  std::vector<int> out(static_cast<std::size_t>(g.w) * g.h);
  const long e = static_cast<long>(reg) * ww * wh;
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      long sx = 0, sy = 0;
      for (int dy = -wh / 2; dy <= wh / 2; ++dy)
        for (int dx = -ww / 2; dx <= ww / 2; ++dx) {
          const int px = std::min(std::max(x + dx, 0), g.w - 1),
                    py = std::min(std::max(y + dy, 0), g.h - 1);
          const long gx = at(px + 1, py) - at(px - 1, py), gy = at(px, py + 1) - at(px, py - 1);
          sx += gx * gx;
          sy += gy * gy;
        }
      const long num = 64 * (sx + e), den = sx + sy + 2 * e;
      out[static_cast<std::size_t>(y) * g.w + x] = static_cast<int>((2 * num + den) / (2 * den));
    }
  return out;
}

// top costs at ratio x d (ratio64 in 64ths), d = m + k, linear between the nearest two; the
// raw costs hold the top camera's disparities from mv on
inline volume resample(const volume& raw, int n, int ratio64, int m = 0, int mv = 0) {
  volume v{raw.w, raw.h, n, std::vector<int>(static_cast<std::size_t>(raw.w) * raw.h * n)};
  for (int y = 0; y < raw.h; ++y)
    for (int x = 0; x < raw.w; ++x)
      for (int k = 0; k < n; ++k) {
        const int pos = ratio64 * (m + k) - 64 * mv, i = pos / 64, f = pos % 64;
        v.at(x, y, k) = ((64 - f) * raw.at(x, y, i) + f * raw.at(x, y, i + 1) + 32) / 64;
      }
  return v;
}

// (w Ch + (64 - w) Cv + 32) / 64 at d = m + k, one pair alone where the other has no partner
// pixel: the horizontal one where x - d is outside the image, the vertical one where
// y + ratio x d is
inline volume combine(const volume& ch, const volume& cv, const std::vector<int>& wh, int ratio64,
                      int m = 0) {
  volume v{ch.w, ch.h, ch.n, std::vector<int>(ch.c.size())};
  for (int y = 0; y < ch.h; ++y)
    for (int x = 0; x < ch.w; ++x)
      for (int k = 0; k < ch.n; ++k) {
        const int d = m + k;
        const bool h_ok = x - d >= 0 && x - d < ch.w;
        const long top = 64L * y + static_cast<long>(ratio64) * d;  // in 64ths of a row
        const bool v_ok = top >= 0 && top <= 64L * (ch.h - 1);
        const int w0 = wh[static_cast<std::size_t>(y) * ch.w + x];
        const int w = h_ok ? (v_ok ? w0 : 64) : (v_ok ? 0 : w0);
        v.at(x, y, k) = (w * ch.at(x, y, k) + (64 - w) * cv.at(x, y, k) + 32) / 64;
      }
  return v;
}

}  // namespace reference
