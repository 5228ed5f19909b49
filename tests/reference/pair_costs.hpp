// One camera pair's whole matching cost by the references (DESIGN.md steps 2-3): each level's
// census costs (horizontal pair: partner at x - d; vertical pair: at y + d), times the level's
// weight, added coarse to fine.
#pragma once

#include <cstddef>
#include <utility>
#include <vector>

#include <tristereo/pipelines/parameters.hpp>

#include "census.hpp"
#include "hierarchy.hpp"
#include "trinocular.hpp"

namespace reference {

// m: the pair's smallest disparity (p.min_disparity for the horizontal pair), level l's m / 2^l.
inline volume pair_costs(const grey& base, const grey& partner, bool vertical, int window_w,
                         int window_h, int bits, int n, int levels,
                         const tristereo::matcher_parameters& p, int m = 0) {
  std::vector<volume> v;
  grey b = base, q = partner;
  for (int level = 0; level < levels; ++level) {
    if (level > 0) {
      b = downsample(b);
      q = downsample(q);
      n = (n + 1) / 2 + 1;  // every fine d keeps its coarse partners (DESIGN.md step 3)
    }
    const auto cb = census(b.view(), window_w, window_h), cq = census(q.view(), window_w, window_h);
    const int ml = m / (1 << level);
    volume c = vertical ? vertical_cost(cb, cq, b.w, b.h, n, bits, ml)
                        : volume{b.w, b.h, n, horizontal_cost(cb, cq, b.w, b.h, n, bits, ml)};
    for (int& e : c.c) e *= p.level_weights[level];
    v.push_back(std::move(c));
  }
  for (int level = levels - 2; level >= 0; --level)
    add_upsampled(v[static_cast<std::size_t>(level) + 1], v[static_cast<std::size_t>(level)],
                  p.upsample.disparity == tristereo::disparity_interpolation::paper,
                  p.upsample.spatial == tristereo::spatial_interpolation::bilinear);
  return v[0];
}

}  // namespace reference
