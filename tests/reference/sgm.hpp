// Scalar SGM (Hirschmüller 2008) in 32-bit arithmetic, one path direction at a time over the
// whole image: L_r(p,d) = C(p,d) + min(L_r(p-r,d), L_r(p-r,d±1) + P1, min_k L_r(p-r,k) + P2)
// - min_k L_r(p-r,k), L_r = C where p - r lies outside the image. Adaptive P2 (when scale > 0):
// max(P1, P2 * scale / (scale + |I(p) - I(p-r)|)) in integer arithmetic.
#pragma once

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

#include <tristereo/core/image.hpp>

namespace reference {

struct direction {
  int dx, dy;  // the predecessor of p is p - (dx, dy)
};

inline std::vector<direction> sgm_directions(int paths) {
  if (paths == 4) return {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  return {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {-1, 1}, {1, -1}, {-1, -1}};
}

// cost[(y*w+x)*n+d]; returns S in the same layout. compact: path_aggregation's compact storage
// (every L saturates at 255, and the forward paths enter S as k times their average rounded up
// at each halving, k = 4 or 2), spelled out here in plain integers.
inline std::vector<long> sgm(const std::vector<int>& cost, int w, int h, int n, int paths, int p1,
                             int p2, int adaptive_scale = 0,
                             tristereo::image_view<const std::uint8_t> guide = {},
                             bool compact = false) {
  const std::vector<direction> directions = sgm_directions(paths);
  const long top = compact ? 255 : std::numeric_limits<long>::max();
  auto is_forward = [](direction r) { return r.dy > 0 || (r.dy == 0 && r.dx > 0); };
  // S adds each path as it is done; compact keeps the forward paths for their averages
  std::vector<long> sum(cost.size(), 0), l(cost.size());
  std::vector<std::pair<direction, std::vector<long>>> forward_paths;
  for (const direction r : directions) {
    const int y0 = r.dy >= 0 ? 0 : h - 1, y1 = r.dy >= 0 ? h : -1, sy = r.dy >= 0 ? 1 : -1;
    const int x0 = r.dx >= 0 ? 0 : w - 1, x1 = r.dx >= 0 ? w : -1, sx = r.dx >= 0 ? 1 : -1;
    for (int y = y0; y != y1; y += sy)
      for (int x = x0; x != x1; x += sx) {
        const std::size_t p = (static_cast<std::size_t>(y) * w + x) * n;
        const int px = x - r.dx, py = y - r.dy;
        if (px < 0 || px >= w || py < 0 || py >= h) {
          for (int d = 0; d < n; ++d) l[p + d] = cost[p + d];
          continue;
        }
        const std::size_t q = (static_cast<std::size_t>(py) * w + px) * n;
        long pmin = l[q];
        for (int d = 1; d < n; ++d) pmin = std::min(pmin, l[q + d]);
        int penalty2 = p2;
        if (adaptive_scale > 0) {
          const int di = std::abs(int(guide(x, y)) - int(guide(px, py)));
          penalty2 = std::max(p1, p2 * adaptive_scale / (adaptive_scale + di));
        }
        for (int d = 0; d < n; ++d) {
          long best = l[q + d];
          if (d > 0) best = std::min(best, std::min(top, l[q + d - 1] + p1));
          if (d + 1 < n) best = std::min(best, std::min(top, l[q + d + 1] + p1));
          best = std::min(best, std::min(top, pmin + penalty2));
          l[p + d] = std::min(top, cost[p + d] + best - pmin);
        }
      }
    if (compact && is_forward(r))
      forward_paths.emplace_back(r, l);
    else
      for (std::size_t c = 0; c < sum.size(); ++c) sum[c] += l[c];
  }
  if (compact) {
    auto find = [&](int dx, int dy) -> const std::vector<long>& {
      for (const auto& f : forward_paths)
        if (f.first.dx == dx && f.first.dy == dy) return f.second;
      return forward_paths.front().second;
    };
    // the forward sweep's paths in its order: from the left, then the row above at x-1, x, x+1
    auto up = [](long a, long b) { return (a + b + 1) / 2; };
    const auto& left = find(1, 0);
    const auto& above = find(0, 1);
    const auto& above_left = paths == 8 ? find(1, 1) : left;
    const auto& above_right = paths == 8 ? find(-1, 1) : left;
    for (std::size_t c = 0; c < sum.size(); ++c)
      sum[c] += paths == 4 ? 2 * up(left[c], above[c])
                           : 4 * up(up(left[c], above_left[c]), up(above[c], above_right[c]));
  }
  return sum;
}

}  // namespace reference
