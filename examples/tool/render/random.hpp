// Deterministic randomness for the renderer: a seeded xoshiro256** generator for building scenes
// and stateless hashes (splitmix64's finaliser) for everything evaluated per pixel or per texel,
// so that results never depend on evaluation order or thread count. No std::random_device.
#pragma once

#include <cmath>
#include <cstdint>

namespace tristereo {
namespace render {

// splitmix64's output function: a good 64-bit mixer.
inline std::uint64_t mix64(std::uint64_t z) {
  z += 0x9e3779b97f4a7c15ull;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}
inline std::uint64_t hash(std::uint64_t a, std::uint64_t b) {
  return mix64(a ^ mix64(b));
}
inline std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c) {
  return hash(hash(a, b), c);
}
inline std::uint64_t hash(std::uint64_t a, std::uint64_t b, std::uint64_t c, std::uint64_t d) {
  return hash(hash(a, b, c), d);
}
// Integer lattice point (for noise): one mix per coordinate.
inline std::uint64_t hash_lattice(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  return mix64(seed ^ mix64(static_cast<std::uint64_t>(i) * 0x9e3779b97f4a7c15ull ^
                            static_cast<std::uint64_t>(j) * 0xc2b2ae3d27d4eb4full));
}
// Uniform in [0, 1) from the top 53 bits.
inline double to_unit(std::uint64_t h) {
  return static_cast<double>(h >> 11) * 0x1.0p-53;
}
// Standard normal from one hash (Box-Muller on its two 32-bit halves).
inline double to_gaussian(std::uint64_t h) {
  const double u1 = (static_cast<double>(h >> 32) + 0.5) * 0x1.0p-32;
  const double u2 = static_cast<double>(h & 0xffffffffull) * 0x1.0p-32;
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// xoshiro256** (Blackman & Vigna), seeded through splitmix64.
class rng {
 public:
  explicit rng(std::uint64_t seed) {
    std::uint64_t z = seed;
    for (auto& s : s_) {
      z += 0x9e3779b97f4a7c15ull;
      s = mix64(z);
    }
  }
  std::uint64_t next() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  double uniform() { return to_unit(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  int below(int n) { return static_cast<int>(uniform() * n); }  // in [0, n)
  bool chance(double p) { return uniform() < p; }
  double normal() { return to_gaussian(next()); }
  // A fresh 64-bit seed for a sub-object (texture, window ...).
  std::uint64_t seed() { return next(); }

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  std::uint64_t s_[4];
};

}  // namespace render
}  // namespace tristereo
