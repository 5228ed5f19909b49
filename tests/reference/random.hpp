// Deterministic test data (splitmix64), the same on every machine and arch.
#pragma once

#include <cstdint>
#include <vector>

#include <tristereo/core/image.hpp>

namespace reference {

class rng {
 public:
  explicit rng(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int uniform(int lo, int hi) {
    return lo + static_cast<int>(next() % static_cast<std::uint64_t>(hi - lo + 1));
  }

 private:
  std::uint64_t state_;
};

// A random image in a buffer with the given stride; returns the view. Values in [0, levels).
inline tristereo::image_view<std::uint8_t> random_image(std::vector<std::uint8_t>& storage, int w,
                                                        int h, std::ptrdiff_t stride,
                                                        std::uint64_t seed, int levels = 256) {
  rng r(seed);
  storage.assign(static_cast<std::size_t>(stride) * h + 64, 0xAB);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      storage[static_cast<std::size_t>(y) * stride + x] =
          static_cast<std::uint8_t>(r.uniform(0, levels - 1));
  return {storage.data(), w, h, stride};
}

}  // namespace reference
