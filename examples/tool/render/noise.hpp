// Procedural noise: value and gradient (Perlin) lattice noise, band-limited fractal sums and
// cellular (Worley) noise. Octaves finer than the pixel footprint are faded out, which is what a
// real lens and pixel do to texture too: it keeps the images of the three cameras consistent
// (no aliasing that differs per view) and saves work.
#pragma once

#include <cmath>
#include <cstdint>

#include "random.hpp"
#include "vec.hpp"

namespace tristereo {
namespace render {

inline double quintic(double t) {
  return t * t * t * (t * (t * 6.0 - 15.0) + 10.0);
}

// Value noise in [0, 1).
inline double value_noise(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double tx = quintic(x - fx), ty = quintic(y - fy);
  const double a = to_unit(hash_lattice(seed, ix, iy)), b = to_unit(hash_lattice(seed, ix + 1, iy));
  const double c = to_unit(hash_lattice(seed, ix, iy + 1)),
               d = to_unit(hash_lattice(seed, ix + 1, iy + 1));
  return lerp(lerp(a, b, tx), lerp(c, d, tx), ty);
}

// Gradient noise, roughly in [-1, 1]. Gradients come from a table of 16 directions (as in
// improved Perlin noise) rather than from sin/cos of a hashed angle, which cost a third of
// the render time.
inline double gradient_noise(double x, double y, std::uint64_t seed) {
  static constexpr double gx[16] = {1.0,      0.92388,  0.70711, 0.38268,  0.0,      -0.38268,
                                    -0.70711, -0.92388, -1.0,    -0.92388, -0.70711, -0.38268,
                                    0.0,      0.38268,  0.70711, 0.92388};
  static constexpr double gy[16] = {0.0,     0.38268,  0.70711,  0.92388,  1.0,      0.92388,
                                    0.70711, 0.38268,  0.0,      -0.38268, -0.70711, -0.92388,
                                    -1.0,    -0.92388, -0.70711, -0.38268};
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  const double rx = x - fx, ry = y - fy;
  auto corner = [&](std::int64_t i, std::int64_t j, double dx, double dy) {
    const unsigned k = static_cast<unsigned>(hash_lattice(seed, ix + i, iy + j) >> 60);
    return gx[k] * dx + gy[k] * dy;
  };
  const double tx = quintic(rx), ty = quintic(ry);
  const double a = corner(0, 0, rx, ry), b = corner(1, 0, rx - 1, ry);
  const double c = corner(0, 1, rx, ry - 1), d = corner(1, 1, rx - 1, ry - 1);
  return 1.41421356 * lerp(lerp(a, b, tx), lerp(c, d, tx), ty);
}

// Weight of an octave of the given wavelength for a pixel footprint (both in texture units):
// 1 above four footprints, 0 at or below two (the Nyquist limit).
inline double octave_weight(double wavelength, double footprint) {
  return footprint <= 0 ? 1.0 : smoothstep(2.0, 4.0, wavelength / footprint);
}

// Fractal sum of gradient noise with the coarsest wavelength `scale`, in about [-1, 1].
inline double fbm(double x, double y, double scale, int octaves, double footprint,
                  std::uint64_t seed, double gain = 0.5) {
  double sum = 0, norm = 0, amplitude = 1, wavelength = scale;
  for (int o = 0; o < octaves; ++o) {
    const double w = octave_weight(wavelength, footprint);
    norm += amplitude;
    if (w <= 0) break;
    sum +=
        w * amplitude *
        gradient_noise(x / wavelength, y / wavelength, seed + static_cast<std::uint64_t>(o) * 7919);
    amplitude *= gain;
    wavelength *= 0.5;
  }
  return norm > 0 ? sum / norm * 1.6 : 0.0;
}

// Cellular noise: distance to the nearest jittered feature point (in cell units) and that
// cell's hash, e.g. for leaves and stones.
struct cell_sample {
  double distance = 0;
  double second = 0;  // distance to the second nearest point
  std::uint64_t id = 0;
};
inline cell_sample cellular(double x, double y, std::uint64_t seed) {
  const double fx = std::floor(x), fy = std::floor(y);
  const auto ix = static_cast<std::int64_t>(fx), iy = static_cast<std::int64_t>(fy);
  cell_sample best{1e9, 1e9, 0};
  for (int j = -1; j <= 1; ++j)
    for (int i = -1; i <= 1; ++i) {
      const std::uint64_t h = hash_lattice(seed, ix + i, iy + j);
      const double px = static_cast<double>(i) + to_unit(h) - (x - fx);
      const double py = static_cast<double>(j) + to_unit(mix64(h)) - (y - fy);
      const double d = std::sqrt(px * px + py * py);
      if (d < best.distance) {
        best.second = best.distance;
        best.distance = d;
        best.id = h;
      } else if (d < best.second) {
        best.second = d;
      }
    }
  return best;
}

}  // namespace render
}  // namespace tristereo
