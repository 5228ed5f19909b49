// Small analytic stereo pairs with exact answers.
#pragma once

#include <cmath>
#include <cstdint>

#include <tristereo/core/image.hpp>

#include "random.hpp"

namespace reference {

// A smooth random texture: value noise on a 3 px lattice, bilinearly interpolated, plus a little
// per-pixel noise. texture(u, v) is defined for any real u (the world coordinate along x).
class texture {
 public:
  explicit texture(std::uint64_t seed) : seed_(seed) {}
  double operator()(double u, double v) const {
    const double fu = u / 3.0, fv = v / 3.0;
    const long iu = static_cast<long>(std::floor(fu)), iv = static_cast<long>(std::floor(fv));
    const double tu = fu - iu, tv = fv - iv;
    const double a = lattice(iu, iv), b = lattice(iu + 1, iv), c = lattice(iu, iv + 1),
                 d = lattice(iu + 1, iv + 1);
    return (a * (1 - tu) + b * tu) * (1 - tv) + (c * (1 - tu) + d * tu) * tv;
  }

 private:
  double lattice(long i, long j) const {
    rng r(seed_ ^ (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull) ^
          (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full));
    return 30.0 + static_cast<double>(r.next() % 196);
  }
  std::uint64_t seed_;
};

inline std::uint8_t to_pixel(double v) {
  return static_cast<std::uint8_t>(v < 0 ? 0 : (v > 255 ? 255 : std::lround(v)));
}

// A slanted plane d(x, y) = c + a x + b y (a < 1), at any real disparity: left(x) = T(x) and
// right(xr) = T(x) for the x with x - d(x, y) = xr, so base pixel (x, y) lies at exactly
// xr = x - d(x, y) in the right image. Both sample the same continuous texture, so that is the
// truth to a fraction of a pixel.
struct slanted_plane {
  double c, a, b;
  double at(double x, double y) const { return c + a * x + b * y; }
};

inline void slanted_pair(tristereo::image<std::uint8_t>& left,
                         tristereo::image<std::uint8_t>& right, int w, int h,
                         const slanted_plane& d, std::uint64_t seed) {
  texture t(seed);
  left.resize(w, h);
  right.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      left(x, y) = to_pixel(t(x, y));
      right(x, y) = to_pixel(t((x + d.c + d.b * y) / (1.0 - d.a), y));
    }
}

// Fronto-parallel plane at disparity d: left(x) = T(x), right(x) = T(x + d).
inline void plane_pair(tristereo::image<std::uint8_t>& left, tristereo::image<std::uint8_t>& right,
                       int w, int h, double d, std::uint64_t seed) {
  slanted_pair(left, right, w, h, {d, 0.0, 0.0}, seed);
}

// A foreground plane (disparity fg) over left-image columns [begin, end), in front of a
// background plane (disparity bg). The foreground hides background pixels
// [begin - (fg - bg), begin) of the left image from the right camera; its right edge at `end`
// has no half-occlusion in the left image.
inline void step_pair(tristereo::image<std::uint8_t>& left, tristereo::image<std::uint8_t>& right,
                      int w, int h, int begin, int end, int fg, int bg, std::uint64_t seed) {
  texture back(seed), front(seed + 99);
  left.resize(w, h);
  right.resize(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x)
      left(x, y) = to_pixel(x >= begin && x < end ? front(x, y) : back(x, y));
    for (int xr = 0; xr < w; ++xr)
      right(xr, y) =
          to_pixel(xr + fg >= begin && xr + fg < end ? front(xr + fg, y) : back(xr + bg, y));
  }
}

// A repeating pattern: sharp vertical stripes with a period of `period` pixels, shorter than
// the search range, plus a slow texture (24 px lattice) that varies too little across a census
// window to tell one period from the next, and independent sensor noise in each image. At full
// resolution the costs have a minimum every period; 2x2 box averaging washes the stripes and
// the noise out and keeps the slow texture, which is unambiguous. Plane at disparity d.
inline void periodic_pair(tristereo::image<std::uint8_t>& left,
                          tristereo::image<std::uint8_t>& right, int w, int h, double d, int period,
                          std::uint64_t seed) {
  texture slow(seed);
  rng noise(seed * 7 + 1);
  auto value = [&](double u, double v) {
    const double phase = u / period - std::floor(u / period);
    return 128.0 + (phase < 0.5 ? 60.0 : -60.0) + 0.25 * (slow(u / 8.0, v / 8.0) - 128.0) +
           noise.uniform(-4, 4);
  };
  left.resize(w, h);
  right.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      left(x, y) = to_pixel(value(x, y));
      right(x, y) = to_pixel(value(x + d, y));
    }
}

// Horizontal stripes (a random profile along y, nothing along x), a plane at disparity d, seen
// by a right camera (base(x, y) = right(x - d, y)) and a top camera (base(x, y) = top(x, y + d)).
// The horizontal pair has nothing to match; the vertical pair has everything.
inline void stripes_triple(tristereo::image<std::uint8_t>& base,
                           tristereo::image<std::uint8_t>& right,
                           tristereo::image<std::uint8_t>& top, int w, int h, int d,
                           std::uint64_t seed) {
  texture profile(seed);
  rng noise(seed + 5);
  auto value = [&](double v) { return profile(0.0, v * 1.5); };
  base.resize(w, h);
  right.resize(w, h);
  top.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      base(x, y) = to_pixel(value(y) + noise.uniform(-1, 1));
      right(x, y) = to_pixel(value(y) + noise.uniform(-1, 1));
      top(x, y) = to_pixel(value(y - d) + noise.uniform(-1, 1));
    }
}

// A dark wire (disparity fg) in front of a textured plane (disparity bg), seen by the base, right
// and top cameras. The wire is the band of `thickness` pixels around the line through (x0, y0)
// with direction angle `degrees` (0 = horizontal). wire(x, y) says whether a base pixel is on it.
struct wire_scene {
  tristereo::image<std::uint8_t> base, right, top;
  double x0, y0, nx, ny, half;  // line point, unit normal, half thickness
  bool wire(double x, double y) const { return std::fabs((x - x0) * nx + (y - y0) * ny) <= half; }
};

inline void wire_triple(wire_scene& s, int w, int h, double degrees, double thickness, double fg,
                        double bg, std::uint64_t seed) {
  texture back(seed);
  const double a = degrees * 3.14159265358979 / 180.0;
  s.x0 = w / 2.0;
  s.y0 = h / 2.0;
  s.nx = -std::sin(a);
  s.ny = std::cos(a);
  s.half = thickness / 2.0;
  s.base.resize(w, h);
  s.right.resize(w, h);
  s.top.resize(w, h);
  // a moderately textured background (a facade, foliage at a distance) and a dark wire
  const double dark = 30.0;
  auto background = [&](double u, double v) { return 140.0 + 0.35 * (back(u, v) - 128.0); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      s.base(x, y) = to_pixel(s.wire(x, y) ? dark : background(x, y));
      // right(xr) shows base(xr + d); top(yt) shows base(yt - d)
      s.right(x, y) = to_pixel(s.wire(x + fg, y) ? dark : background(x + bg, y));
      s.top(x, y) = to_pixel(s.wire(x, y - fg) ? dark : background(x, y - bg));
    }
}

// A wire of sub-pixel thickness, antialiased: each pixel mixes the wire into the background by
// the share of its area the band covers (8 x 8 samples), in all three cameras. texture scales
// the background's contrast (wire_triple's is 0.35). wire(x, y) marks the pixels the wire's
// centre line crosses, whose depth is the wire's.
inline void thin_wire_triple(wire_scene& s, int w, int h, double degrees, double thickness,
                             double fg, double bg, double texture_scale, std::uint64_t seed) {
  texture back(seed);
  const double a = degrees * 3.14159265358979 / 180.0;
  s.x0 = w / 2.0;
  s.y0 = h / 2.0 + 0.3;  // off the pixel grid
  s.nx = -std::sin(a);
  s.ny = std::cos(a);
  s.half = 0.5;
  s.base.resize(w, h);
  s.right.resize(w, h);
  s.top.resize(w, h);
  const double dark = 30.0;
  auto background = [&](double u, double v) {
    return 140.0 + texture_scale * (back(u, v) - 128.0);
  };
  // the share of the pixel at (x, y) that the band covers
  auto cover = [&](double x, double y) {
    int in = 0;
    for (int j = 0; j < 8; ++j)
      for (int i = 0; i < 8; ++i) {
        const double u = x - 0.4375 + 0.125 * i, v = y - 0.4375 + 0.125 * j;
        in += std::fabs((u - s.x0) * s.nx + (v - s.y0) * s.ny) <= thickness / 2;
      }
    return in / 64.0;
  };
  auto mix = [&](double c, double b) { return to_pixel(c * dark + (1 - c) * b); };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      s.base(x, y) = mix(cover(x, y), background(x, y));
      s.right(x, y) = mix(cover(x + fg, y), background(x + bg, y));
      s.top(x, y) = mix(cover(x, y - fg), background(x, y - bg));
    }
}

}  // namespace reference
