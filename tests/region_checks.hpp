// What the specular-region and plane-fill tests share: rectangles of a synthetic scene, and a
// specular_regions stage that must construct.
#pragma once

#include <catch2/catch.hpp>

#include <limits>

#include <tristereo/core/image.hpp>
#include <tristereo/polarization/specular_regions.hpp>

namespace region_checks {

using namespace tristereo;

inline constexpr float inf = std::numeric_limits<float>::infinity();

struct rect {
  int x0, y0, x1, y1;  // inclusive
  bool contains(int x, int y) const { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

inline void fill(image<float>& img, const rect& r, float v) {
  for (int y = r.y0; y <= r.y1; ++y)
    for (int x = r.x0; x <= r.x1; ++x) img(x, y) = v;
}

inline specular_regions configured(int w, int h, const specular_parameters& p) {
  specular_regions s(w, h, p);
  REQUIRE(s.state().ok());
  return s;
}

}  // namespace region_checks
