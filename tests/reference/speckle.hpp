// Scalar speckle-filter reference, from the rule of stages/speckle_filter.hpp and written apart
// from it: a breadth-first flood fill from each valid pixel not yet in a region, over the
// 4-neighbours that join (both valid, |a - b| in 1/16 px at most floor(16 r)); a region of at
// most max_size pixels becomes invalid. (The stage labels in two raster passes with
// union-find: the two must find the same regions.)
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <utility>
#include <vector>

namespace reference {

// A disparity image as plain values, row-major, without padding.
template <class T>
struct disparity_grid {
  int w = 0, h = 0;
  std::vector<T> px;
  T& at(int x, int y) { return px[static_cast<std::size_t>(y) * w + x]; }
  T at(int x, int y) const { return px[static_cast<std::size_t>(y) * w + x]; }
};

inline bool speckle_valid(float d, int) {
  return std::isfinite(d);
}
inline bool speckle_valid(std::int16_t d, int invalid) {
  return d != invalid;
}
// 1/16 px, rounded half away from zero as the pipelines' fixed-point output (std::lround)
inline long long speckle_units(float d) {
  return std::llround(static_cast<double>(d) * 16.0);
}
inline long long speckle_units(std::int16_t d) {
  return d;
}
inline float speckle_invalid(float, int) {
  return std::numeric_limits<float>::infinity();
}
inline std::int16_t speckle_invalid(std::int16_t, int invalid) {
  return static_cast<std::int16_t>(invalid);
}

// Filters g in place; returns the pixels made invalid. invalid: the fixed-point invalid value.
template <class T>
long long speckle_filter(disparity_grid<T>& g, int max_size, double max_difference,
                         int invalid = -16) {
  const double limit = std::floor(16.0 * max_difference);
  std::vector<char> seen(g.px.size(), 0);
  std::vector<std::pair<int, int>> region;
  long long removed = 0;
  for (int y0 = 0; y0 < g.h; ++y0)
    for (int x0 = 0; x0 < g.w; ++x0) {
      if (seen[static_cast<std::size_t>(y0) * g.w + x0] || !speckle_valid(g.at(x0, y0), invalid))
        continue;
      // breadth first: region holds the pixels found so far, next the first one not expanded
      region.assign(1, {x0, y0});
      seen[static_cast<std::size_t>(y0) * g.w + x0] = 1;
      for (std::size_t next = 0; next < region.size(); ++next) {
        const int x = region[next].first, y = region[next].second;
        const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
        for (int k = 0; k < 4; ++k) {
          const int nx = x + dx[k], ny = y + dy[k];
          if (nx < 0 || ny < 0 || nx >= g.w || ny >= g.h) continue;
          char& s = seen[static_cast<std::size_t>(ny) * g.w + nx];
          const T n = g.at(nx, ny);
          if (s || !speckle_valid(n, invalid)) continue;
          if (static_cast<double>(std::llabs(speckle_units(n) - speckle_units(g.at(x, y)))) > limit)
            continue;
          s = 1;
          region.push_back({nx, ny});
        }
      }
      if (static_cast<long long>(region.size()) > max_size) continue;
      for (const auto& q : region) g.at(q.first, q.second) = speckle_invalid(T{}, invalid);
      removed += static_cast<long long>(region.size());
    }
  return removed;
}

}  // namespace reference
