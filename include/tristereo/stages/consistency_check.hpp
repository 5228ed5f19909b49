// Left-right consistency check. The right image's disparity comes from the same aggregated
// volume read along its diagonal, D_R(xr) = argmin_d S(xr + d, d) (lowest d on ties), so no
// second matching run is needed. A base pixel keeps its disparity d when
// |d - D_R(x - d)| <= tolerance. The volume holds d = min_disparity + k at k, and so do these.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

#include "winner_takes_all.hpp"  // disparity_candidate

TRISTEREO_NAMESPACE_BEGIN

// right[xr]: the k of D_R(xr) (0 where no base pixel sees xr).
inline void right_disparity_row(const std::uint16_t* sum, int width, int disparities,
                                std::ptrdiff_t stride, std::uint16_t* right,
                                int min_disparity = 0) noexcept {
  for (int xr = 0; xr < width; ++xr) {
    // the k whose base pixel xr + min_disparity + k is in the image
    const int first = -xr - min_disparity > 0 ? -xr - min_disparity : 0;
    const int end =
        width - xr - min_disparity < disparities ? width - xr - min_disparity : disparities;
    std::uint16_t best = 0xFFFF;
    int bk = 0;
    for (int k = first; k < end; ++k) {
      const std::uint16_t s = sum[(xr + min_disparity + k) * stride + k];
      if (s < best) {
        best = s;
        bk = k;
      }
    }
    right[xr] = static_cast<std::uint16_t>(bk);
  }
}

// The right image's own selection, for its disparity image: per right pixel xr, over the k
// whose base pixel xr + min_disparity + k is in the image, the best S along the diagonal
// (lowest k on ties), the best non-adjacent one (for the uniqueness test) and the diagonal
// neighbours (for the sub-pixel fit), as winner_takes_all_row gives them for the base image.
// disparity == no_cost where no base pixel sees xr.
inline void right_candidates_row(const std::uint16_t* sum, int width, int disparities,
                                 std::ptrdiff_t stride, disparity_candidate* out,
                                 int min_disparity = 0) noexcept {
  for (int xr = 0; xr < width; ++xr) {
    const int first = -xr - min_disparity > 0 ? -xr - min_disparity : 0;
    const int end =
        width - xr - min_disparity < disparities ? width - xr - min_disparity : disparities;
    auto at = [&](int k) { return sum[(xr + min_disparity + k) * stride + k]; };
    disparity_candidate c;
    if (first >= end) {
      c.disparity = no_cost;
      out[xr] = c;
      continue;
    }
    c.disparity = static_cast<std::uint16_t>(first);
    for (int k = first; k < end; ++k)
      if (at(k) < c.cost) {
        c.cost = at(k);
        c.disparity = static_cast<std::uint16_t>(k);
      }
    const int b = c.disparity;
    for (int k = first; k < end; ++k)
      if ((k < b - 1 || k > b + 1) && at(k) < c.second) c.second = at(k);
    if (b - 1 >= first) c.minus = at(b - 1);
    if (b + 1 < end) c.plus = at(b + 1);
    out[xr] = c;
  }
}

// k: the base pixel x's disparity, min_disparity + k.
inline bool is_consistent(int x, int k, const std::uint16_t* right, int tolerance, int width,
                          int min_disparity = 0) noexcept {
  const int xr = x - min_disparity - k;
  if (xr < 0 || xr >= width) return false;
  const int diff = k - right[xr];
  return (diff < 0 ? -diff : diff) <= tolerance;
}

TRISTEREO_NAMESPACE_END
