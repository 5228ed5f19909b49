// Scalar speckle-filter reference, from the rule of stages/speckle_filter.hpp and written apart
// from it: union-find over the 4-neighbour edges that join (both pixels valid, |a - b| in 1/16 px
// at most floor(16 r)), then every component of at most max_size pixels becomes invalid. No
// flood fill and no scan order: the stage must give the same regions.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <limits>
#include <numeric>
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

inline bool speckle_valid(float d) {
  return std::isfinite(d);
}
inline bool speckle_valid(std::int16_t d) {
  return d != -16;
}
// 1/16 px, rounded half away from zero as the pipelines' fixed-point output (std::lround)
inline long long speckle_units(float d) {
  return std::llround(static_cast<double>(d) * 16.0);
}
inline long long speckle_units(std::int16_t d) {
  return d;
}
inline float speckle_invalid(float) {
  return std::numeric_limits<float>::infinity();
}
inline std::int16_t speckle_invalid(std::int16_t) {
  return -16;
}

inline int speckle_root(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

// Filters g in place; returns the pixels made invalid.
template <class T>
long long speckle_filter(disparity_grid<T>& g, int max_size, double max_difference) {
  const int n = g.w * g.h;
  const double limit = std::floor(16.0 * max_difference);
  std::vector<int> parent(static_cast<std::size_t>(n));
  std::iota(parent.begin(), parent.end(), 0);
  auto joins = [&](int a, int b) {
    const T da = g.px[static_cast<std::size_t>(a)], db = g.px[static_cast<std::size_t>(b)];
    if (!speckle_valid(da) || !speckle_valid(db)) return false;
    return static_cast<double>(std::llabs(speckle_units(da) - speckle_units(db))) <= limit;
  };
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) {
      const int i = y * g.w + x;
      for (const int j : {x + 1 < g.w ? i + 1 : -1, y + 1 < g.h ? i + g.w : -1})
        if (j >= 0 && joins(i, j)) parent[speckle_root(parent, i)] = speckle_root(parent, j);
    }
  std::vector<int> size(static_cast<std::size_t>(n), 0);
  for (int i = 0; i < n; ++i) ++size[static_cast<std::size_t>(speckle_root(parent, i))];
  long long removed = 0;
  for (int i = 0; i < n; ++i) {
    T& d = g.px[static_cast<std::size_t>(i)];
    if (speckle_valid(d) && size[static_cast<std::size_t>(speckle_root(parent, i))] <= max_size) {
      d = speckle_invalid(d);
      ++removed;
    }
  }
  return removed;
}

}  // namespace reference
