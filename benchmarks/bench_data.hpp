// Benchmark input: the Middlebury cones pair resampled (bilinear) to the size under test, so
// that the kernels see real image content at any resolution.
#pragma once

#include <cstddef>
#include <cstdint>

// Plain types only: the per-arch benchmark translation units have tristereo types of their own
// (see include/tristereo/core/config.hpp).
namespace bench {

struct grey {
  const std::uint8_t* data;
  int width, height;
  std::ptrdiff_t stride;
  const std::uint8_t* row(int y) const { return data + y * stride; }
};
struct stereo_pair {
  grey left, right;
};

// Cached per size; aborts with a message when the data folder is missing.
const stereo_pair& pair_of_size(int width, int height);

}  // namespace bench
