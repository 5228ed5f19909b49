// Scalar selection: winner-takes-all (lowest d on ties), the best cost at least two disparities
// away, uniqueness ((second - best) >= ratio * second), parabola sub-pixel fit, left-right check
// against the right disparity argmin_d S(xr + d, d).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace reference {

struct selected {
  int disparity;
  long best, second;  // second = -1 when there is none
  float refined;
};

inline selected select_pixel(const long* s, int n) {
  selected r{0, s[0], -1, 0.0f};
  for (int d = 1; d < n; ++d)
    if (s[d] < r.best) {
      r.best = s[d];
      r.disparity = d;
    }
  for (int d = 0; d < n; ++d)
    if ((d < r.disparity - 1 || d > r.disparity + 1) && (r.second < 0 || s[d] < r.second))
      r.second = s[d];
  const int d = r.disparity;
  r.refined = static_cast<float>(d);
  if (d > 0 && d + 1 < n) {
    const long cm = s[d - 1], c0 = s[d], cp = s[d + 1];
    r.refined = static_cast<float>(d) +
                static_cast<float>(cm - cp) / static_cast<float>(2 * (cm - 2 * c0 + cp));
  }
  return r;
}

// The whole disparity image (+inf where invalid) from S[(y*w+x)*n+k], where S holds
// disparity min_disparity + k at k (the result is that float sum).
inline std::vector<float> select(const std::vector<long>& sum, int w, int h, int n,
                                 float uniqueness, int lr_tolerance, bool subpixel,
                                 int min_disparity = 0) {
  std::vector<float> out(static_cast<std::size_t>(w) * h);
  std::vector<int> right(static_cast<std::size_t>(w));
  for (int y = 0; y < h; ++y) {
    const long* row = sum.data() + static_cast<std::size_t>(y) * w * n;
    for (int xr = 0; xr < w; ++xr) {
      long best = std::numeric_limits<long>::max();
      int bk = 0;
      for (int k = 0; k < n; ++k) {
        const int x = xr + min_disparity + k;  // the base pixel that sees xr at this k
        if (x >= 0 && x < w && row[x * n + k] < best) {
          best = row[x * n + k];
          bk = k;
        }
      }
      right[xr] = bk;
    }
    for (int x = 0; x < w; ++x) {
      const selected s = select_pixel(row + static_cast<std::size_t>(x) * n, n);
      bool valid =
          s.second < 0 || static_cast<double>(s.second - s.best) >=
                              static_cast<double>(uniqueness) * static_cast<double>(s.second);
      const int xr = x - min_disparity - s.disparity;
      if (lr_tolerance >= 0)
        valid = valid && xr >= 0 && xr < w && std::abs(s.disparity - right[xr]) <= lr_tolerance;
      const float k = subpixel ? s.refined : static_cast<float>(s.disparity);
      out[static_cast<std::size_t>(y) * w + x] =
          valid ? k + static_cast<float>(min_disparity) : std::numeric_limits<float>::infinity();
    }
  }
  return out;
}

}  // namespace reference

namespace reference {

// The base disparity (as select()), its confidence and the right image's disparity
// (tristereo's matcher_outputs, parameters.hpp), from S[(y*w+x)*n+k] at d = m + k.
struct selection_views {
  std::vector<float> disparity, confidence, right;
};
inline selection_views select_views(const std::vector<long>& sum, int w, int h, int n,
                                    float uniqueness, int lr_tolerance, bool subpixel, int m = 0) {
  selection_views v;
  v.disparity = select(sum, w, h, n, uniqueness, lr_tolerance, subpixel, m);
  v.confidence.assign(static_cast<std::size_t>(w) * h, 0.0f);
  v.right.assign(static_cast<std::size_t>(w) * h, std::numeric_limits<float>::infinity());
  const auto unique = [&](long best, long second) {
    return second < 0 || static_cast<double>(second - best) >=
                             static_cast<double>(uniqueness) * static_cast<double>(second);
  };
  std::vector<long> diagonal(static_cast<std::size_t>(n));
  for (int y = 0; y < h; ++y) {
    const long* row = sum.data() + static_cast<std::size_t>(y) * w * n;
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!std::isfinite(v.disparity[i])) continue;
      const selected s = select_pixel(row + static_cast<std::size_t>(x) * n, n);
      v.confidence[i] = s.second < 0 ? 1.0f
                        : s.second > s.best
                            ? static_cast<float>(s.second - s.best) / static_cast<float>(s.second)
                            : 0.0f;
    }
    // the right image: its pixel xr sees base pixel xr + m + k at k
    for (int xr = 0; xr < w; ++xr) {
      int first = -1, last = -1;
      for (int k = 0; k < n; ++k) {
        const int x = xr + m + k;
        if (x < 0 || x >= w) continue;
        if (first < 0) first = k;
        last = k;
        diagonal[static_cast<std::size_t>(k)] = row[x * n + k];
      }
      if (first < 0) continue;
      int b = first;
      for (int k = first; k <= last; ++k)
        if (diagonal[static_cast<std::size_t>(k)] < diagonal[static_cast<std::size_t>(b)]) b = k;
      const long best = diagonal[static_cast<std::size_t>(b)];
      long second = -1;
      for (int k = first; k <= last; ++k)
        if ((k < b - 1 || k > b + 1) &&
            (second < 0 || diagonal[static_cast<std::size_t>(k)] < second))
          second = diagonal[static_cast<std::size_t>(k)];
      bool valid = unique(best, second);
      if (lr_tolerance >= 0) {
        const int x = xr + m + b;
        const int kl = select_pixel(row + static_cast<std::size_t>(x) * n, n).disparity;
        valid = valid && std::abs(b - kl) <= lr_tolerance;
      }
      float k = static_cast<float>(b);
      if (subpixel && b > first && b < last) {
        const long cm = diagonal[static_cast<std::size_t>(b) - 1],
                   cp = diagonal[static_cast<std::size_t>(b) + 1];
        k += static_cast<float>(cm - cp) / static_cast<float>(2 * (cm - 2 * best + cp));
      }
      if (valid) v.right[static_cast<std::size_t>(y) * w + xr] = k + static_cast<float>(m);
    }
  }
  return v;
}

}  // namespace reference
