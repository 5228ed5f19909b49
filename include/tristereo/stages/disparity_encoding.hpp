// The two encodings of a disparity image that the pipelines write and post-processing reads
// (DESIGN.md, "Rig and conventions"): float, +inf where invalid (Middlebury PFM's unknown);
// int16 with 4 fractional bits, invalid_fixed_disparity where invalid (with a negative
// min_disparity, invalid_fixed_disparity_for it).
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <limits>

TRISTEREO_NAMESPACE_BEGIN

// Fixed-point disparities: int16 with 4 fractional bits; invalid pixels hold this sentinel
// (-1.0, the value OpenCV's StereoSGBM uses with minDisparity = 0).
inline constexpr int disparity_fraction_bits = 4;
inline constexpr std::int16_t invalid_fixed_disparity = -16;
inline constexpr float invalid_disparity = std::numeric_limits<float>::infinity();

// The fixed-point invalid value of a matcher that searches from min_disparity on: -1.0 where
// that lies below the range (min_disparity >= 0), else one below it, (min_disparity - 1) x 16,
// OpenCV's rule. The pipelines accept ranges whose ends fit int16 with 4 fractional bits.
constexpr std::int16_t invalid_fixed_disparity_for(int min_disparity) noexcept {
  return static_cast<std::int16_t>((min_disparity < 0 ? min_disparity - 1 : -1) *
                                   (1 << disparity_fraction_bits));
}

TRISTEREO_NAMESPACE_END
