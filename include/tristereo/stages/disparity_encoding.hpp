// The two encodings of a disparity image that the pipelines write and post-processing reads
// (DESIGN.md, "Rig and conventions"): float, +inf where invalid (Middlebury PFM's unknown);
// int16 with 4 fractional bits, invalid_fixed_disparity where invalid.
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

TRISTEREO_NAMESPACE_END
