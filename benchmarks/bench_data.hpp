// Benchmark input: the Middlebury cones pair resampled (bilinear) to the size under test, so
// that the kernels see real image content at any resolution.
#pragma once

#include <string>

#include <tristereo/core/image.hpp>

namespace bench {

struct stereo_pair {
  tristereo::image<std::uint8_t> left, right;
};

// Cached per size; aborts with a message when the data folder is missing.
const stereo_pair& pair_of_size(int width, int height);

}  // namespace bench
