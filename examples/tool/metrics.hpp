// Accuracy metrics of DESIGN.md: bad-N (share of pixels with known ground truth whose estimate
// is invalid or off by more than N pixels), over all known pixels or inside a mask, and density.
#pragma once

#include <cmath>
#include <cstdint>

#include <tristereo/core/image.hpp>

namespace tristereo {
namespace tool {

struct accuracy {
  long pixels = 0;   // pixels with known ground truth (inside the mask)
  long invalid = 0;  // of those, without an estimate
  long bad[3] = {};  // of those, invalid or off by more than 1, 2, 4 px
  double bad_percent(int i) const { return pixels == 0 ? NAN : 100.0 * bad[i] / pixels; }
  double bad1() const { return bad_percent(0); }
  double bad2() const { return bad_percent(1); }
  double bad4() const { return bad_percent(2); }
};

inline constexpr float bad_thresholds[3] = {1.0f, 2.0f, 4.0f};

// mask: optional (empty view = all pixels); pixels with a non-zero mask value count.
inline accuracy evaluate(image_view<const float> estimate, image_view<const float> truth,
                         image_view<const std::uint8_t> mask = {}) {
  accuracy a;
  for (int y = 0; y < truth.height; ++y)
    for (int x = 0; x < truth.width; ++x) {
      const float g = truth(x, y);
      if (!std::isfinite(g)) continue;
      if (!mask.empty() && mask(x, y) == 0) continue;
      ++a.pixels;
      const float e = estimate(x, y);
      const bool valid = std::isfinite(e);
      if (!valid) ++a.invalid;
      for (int i = 0; i < 3; ++i)
        if (!valid || std::fabs(e - g) > bad_thresholds[i]) ++a.bad[i];
    }
  return a;
}

// Share of valid estimates over the whole image, in percent.
inline double density(image_view<const float> estimate) {
  long valid = 0;
  for (int y = 0; y < estimate.height; ++y)
    for (int x = 0; x < estimate.width; ++x) valid += std::isfinite(estimate(x, y)) ? 1 : 0;
  return 100.0 * valid / (static_cast<double>(estimate.width) * estimate.height);
}

}  // namespace tool
}  // namespace tristereo
