// Sub-pixel refinement: the vertex of the parabola through the costs at d-1, d, d+1,
//   d + (C(d-1) - C(d+1)) / (2 (C(d-1) - 2 C(d) + C(d+1))).
// d is the lowest minimum, so C(d-1) > C(d) <= C(d+1): the denominator is positive and the
// offset lies in [-0.5, 0.5]. At the ends of the range the integer disparity is kept.
#pragma once

#include "../core/config.hpp"

#include "winner_takes_all.hpp"

TRISTEREO_NAMESPACE_BEGIN

inline float subpixel_disparity(const disparity_candidate& c) noexcept {
  if (c.minus == no_cost || c.plus == no_cost) return static_cast<float>(c.disparity);
  const int cm = c.minus, c0 = c.cost, cp = c.plus;
  const int denominator = 2 * (cm - 2 * c0 + cp);
  if (denominator <= 0) return static_cast<float>(c.disparity);
  return static_cast<float>(c.disparity) +
         static_cast<float>(cm - cp) / static_cast<float>(denominator);
}

TRISTEREO_NAMESPACE_END
