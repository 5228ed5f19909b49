// Left-right consistency check. The right image's disparity comes from the same aggregated
// volume read along its diagonal, D_R(xr) = argmin_d S(xr + d, d) (lowest d on ties), so no
// second matching run is needed. A base pixel keeps its disparity d when
// |d - D_R(x - d)| <= tolerance.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

TRISTEREO_NAMESPACE_BEGIN

inline void right_disparity_row(const std::uint16_t* sum, int width, int disparities,
                                std::ptrdiff_t stride, std::uint16_t* right) noexcept {
  for (int xr = 0; xr < width; ++xr) {
    const int last = disparities < width - xr ? disparities : width - xr;
    const std::uint16_t* s = sum + xr * stride;
    std::uint16_t best = 0xFFFF;
    int bd = 0;
    for (int d = 0; d < last; ++d, s += stride + 1) {
      if (*s < best) {
        best = *s;
        bd = d;
      }
    }
    right[xr] = static_cast<std::uint16_t>(bd);
  }
}

inline bool is_consistent(int x, int disparity, const std::uint16_t* right,
                          int tolerance) noexcept {
  const int xr = x - disparity;
  if (xr < 0) return false;
  const int diff = disparity - right[xr];
  return (diff < 0 ? -diff : diff) <= tolerance;
}

TRISTEREO_NAMESPACE_END
