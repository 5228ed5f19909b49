// Scalar references for the wire stages, written from the comments at the top of
// gradients.hpp, canny.hpp, ridge_detector.hpp and wire_regions.hpp (not from their code), and
// the synthetic images their tests use.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <tristereo/core/image.hpp>
#include <tristereo/wires/ridge_detector.hpp>  // ridge_parameters only

#include "random.hpp"

namespace reference {
namespace wires {

inline int clampi(int v, int lo, int hi) {
  return v < lo ? lo : (v > hi ? hi : v);
}

// ---------------------------------------------------------------- Sobel, direction, Canny

struct sobel_result {
  int w = 0, h = 0;
  std::vector<int> gh, gv;
  int H(int x, int y) const { return gh[static_cast<std::size_t>(y) * w + x]; }
  int V(int x, int y) const { return gv[static_cast<std::size_t>(y) * w + x]; }
};

inline sobel_result sobel(tristereo::image_view<const std::uint8_t> img) {
  const int w = img.width, h = img.height;
  sobel_result r{w, h, std::vector<int>(static_cast<std::size_t>(w) * h),
                 std::vector<int>(static_cast<std::size_t>(w) * h)};
  auto at = [&](int x, int y) {
    return static_cast<int>(img(clampi(x, 0, w - 1), clampi(y, 0, h - 1)));
  };
  const int kx[3][3] = {{-1, 0, 1}, {-2, 0, 2}, {-1, 0, 1}};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int sh = 0, sv = 0;
      for (int j = -1; j <= 1; ++j)
        for (int i = -1; i <= 1; ++i) {
          sh += kx[j + 1][i + 1] * at(x + i, y + j);
          sv += kx[i + 1][j + 1] * at(x + i, y + j);  // the transpose
        }
      r.gh[static_cast<std::size_t>(y) * w + x] = sh;
      r.gv[static_cast<std::size_t>(y) * w + x] = sv;
    }
  return r;
}

// 0 horizontal, 1 diagonal, 2 vertical, 3 antidiagonal (tan 22.5 taken as 12/29).
inline int direction(int gh, int gv) {
  const int ax = std::abs(gh), ay = std::abs(gv);
  if (29 * ay < 12 * ax) return 0;
  if (29 * ax < 12 * ay) return 2;
  return gh * gv >= 0 ? 1 : 3;
}

// Canny of the Sobel gradients: 255 = edge.
inline std::vector<std::uint8_t> canny(const sobel_result& g, int low, int high) {
  const int w = g.w, h = g.h;
  auto mag = [&](int x, int y) {
    if (x < 0 || y < 0 || x >= w || y >= h) return 0;
    return std::abs(g.H(x, y)) + std::abs(g.V(x, y));
  };
  // the neighbour behind and ahead along each direction
  const int behind[4][2] = {{-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  std::vector<int> state(static_cast<std::size_t>(w) * h, 0);  // 0 none, 1 weak, 2 strong
  std::vector<int> todo;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int m = mag(x, y), d = direction(g.H(x, y), g.V(x, y));
      const int bx = behind[d][0], by = behind[d][1];
      const bool maximum = m > mag(x + bx, y + by) && m >= mag(x - bx, y - by);
      if (!maximum || m <= low) continue;
      state[static_cast<std::size_t>(y) * w + x] = m > high ? 2 : 1;
      if (m > high) todo.push_back(y * w + x);
    }
  while (!todo.empty()) {
    const int p = todo.back();
    todo.pop_back();
    const int x = p % w, y = p / w;
    for (int j = -1; j <= 1; ++j)
      for (int i = -1; i <= 1; ++i) {
        const int xx = x + i, yy = y + j;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        int& s = state[static_cast<std::size_t>(yy) * w + xx];
        if (s == 1) {
          s = 2;
          todo.push_back(yy * w + xx);
        }
      }
  }
  std::vector<std::uint8_t> out(state.size());
  for (std::size_t i = 0; i < state.size(); ++i) out[i] = state[i] == 2 ? 255 : 0;
  return out;
}

// ---------------------------------------------------------------- ridge detector

struct ridge_result {
  int w = 0, h = 0;
  std::vector<double> response, probability;
};

// The documented Gaussian: taps exp(-k^2 / 2 s^2) for |k| <= ceil(3 s) (1 ... 24), normalised.
inline std::vector<double> gaussian_taps(double s) {
  const int r = clampi(static_cast<int>(std::ceil(3.0 * s)), 1, 24);
  std::vector<double> t(static_cast<std::size_t>(2 * r + 1));
  double sum = 0;
  for (int k = -r; k <= r; ++k)
    sum += t[static_cast<std::size_t>(k + r)] = std::exp(-0.5 * k * k / (s * s));
  for (double& v : t) v /= sum;
  return t;
}

// Separable smoothing; outside the image: replicated (zero_outside false) or 0.
inline std::vector<double> smooth(const std::vector<double>& in, int w, int h,
                                  const std::vector<double>& taps, bool zero_outside) {
  const int r = static_cast<int>(taps.size() / 2);
  std::vector<double> tmp(in.size()), out(in.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int k = -r; k <= r; ++k) {
        const int yy = y + k;
        if (zero_outside && (yy < 0 || yy >= h)) continue;
        s += taps[static_cast<std::size_t>(k + r)] *
             in[static_cast<std::size_t>(clampi(yy, 0, h - 1)) * w + x];
      }
      tmp[static_cast<std::size_t>(y) * w + x] = s;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int k = -r; k <= r; ++k) {
        const int xx = x + k;
        if (zero_outside && (xx < 0 || xx >= w)) continue;
        s += taps[static_cast<std::size_t>(k + r)] *
             tmp[static_cast<std::size_t>(y) * w + clampi(xx, 0, w - 1)];
      }
      out[static_cast<std::size_t>(y) * w + x] = s;
    }
  return out;
}

// The line response of one scale s on the smoothed image L (see the top of ridge_detector.hpp),
// with the normal's doubled angle.
struct scale_response {
  std::vector<double> r, c2, s2;
};
inline scale_response respond(const std::vector<double>& L, int w, int h, double s,
                              tristereo::ridge_polarity polarity) {
  const std::size_t n = static_cast<std::size_t>(w) * h;
  scale_response out{std::vector<double>(n), std::vector<double>(n), std::vector<double>(n)};
  auto at = [&](int x, int y) {
    return L[static_cast<std::size_t>(clampi(y, 0, h - 1)) * w + clampi(x, 0, w - 1)];
  };
  const double d = std::max(2.0, 2.0 * s);
  const int da = static_cast<int>(std::lround(d));
  const int dd = std::max(1, static_cast<int>(std::lround(d / std::sqrt(2.0))));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double c = at(x, y);
      const double lxx = at(x - 1, y) + at(x + 1, y) - 2 * c;
      const double lyy = at(x, y - 1) + at(x, y + 1) - 2 * c;
      const double lxy =
          (at(x + 1, y + 1) + at(x - 1, y - 1) - at(x + 1, y - 1) - at(x - 1, y + 1)) / 4;
      const double m = (lxx + lyy) / 2, q = (lxx - lyy) / 2, r = std::sqrt(q * q + lxy * lxy);
      // eigenvalues m +- r; the larger in magnitude across the line
      const double l1 = m >= 0 ? m + r : m - r, l2 = m >= 0 ? m - r : m + r;
      const double hessian = (s * s + 0.25) * (std::abs(l1) - std::abs(l2));
      const bool bright = m < 0;
      const double sign = bright ? -1.0 : 1.0;
      const double c2 = sign * q / (r + 1e-20), s2 = sign * lxy / (r + 1e-20);
      double a, b;
      if (c2 >= std::abs(s2)) {
        a = at(x - da, y), b = at(x + da, y);
      } else if (-c2 >= std::abs(s2)) {
        a = at(x, y - da), b = at(x, y + da);
      } else if (s2 > 0) {
        a = at(x - dd, y - dd), b = at(x + dd, y + dd);
      } else {
        a = at(x + dd, y - dd), b = at(x - dd, y + dd);
      }
      const double bar = bright ? std::min(c - a, c - b) : std::min(a - c, b - c);
      double resp = std::max(0.0, std::min(hessian, 2 * bar));
      if (polarity == tristereo::ridge_polarity::bright && !bright) resp = 0;
      if (polarity == tristereo::ridge_polarity::dark && bright) resp = 0;
      const std::size_t k = static_cast<std::size_t>(y) * w + x;
      out.r[k] = resp;
      out.c2[k] = c2;
      out.s2[k] = s2;
    }
  return out;
}

inline ridge_result ridge(tristereo::image_view<const std::uint8_t> img,
                          const tristereo::ridge_parameters& p) {
  const int w = img.width, h = img.height;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::vector<double> L(n), best(n, 0.0), bc(n, 0.0), bs(n, 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) L[static_cast<std::size_t>(y) * w + x] = img(x, y);
  double previous = 0;
  for (int i = 0; i <= p.scale_count; ++i) {
    const bool guard = i == p.scale_count;
    const double s = guard ? p.guard_scale : p.scales[i];
    if (s <= 0) break;
    L = smooth(L, w, h, gaussian_taps(std::sqrt(s * s - previous * previous)), false);
    previous = s;
    const scale_response r = respond(L, w, h, s, p.polarity);
    for (std::size_t k = 0; k < n; ++k) {
      if (guard) {
        // the width guard: a wider scale that answers better means a structure wider than a wire
        const double f = std::min(1.0, std::max(0.0, 4 * (1 - r.r[k] / (best[k] + 1e-20))));
        best[k] *= f;
      } else if (i == 0 || r.r[k] > best[k]) {
        best[k] = r.r[k];
        bc[k] = r.c2[k];
        bs[k] = r.s2[k];
      }
    }
  }
  ridge_result out{w, h, best, std::vector<double>(n)};
  std::vector<double> weight(n), wc(n), ws(n);
  for (std::size_t k = 0; k < n; ++k) {
    weight[k] = best[k] * best[k];
    wc[k] = weight[k] * bc[k];
    ws[k] = weight[k] * bs[k];
  }
  if (p.coherence_sigma > 0) {
    const auto taps = gaussian_taps(p.coherence_sigma);
    weight = smooth(weight, w, h, taps, true);
    wc = smooth(wc, w, h, taps, true);
    ws = smooth(ws, w, h, taps, true);
  }
  for (std::size_t k = 0; k < n; ++k) {
    double f = best[k];
    if (p.coherence_sigma > 0)
      f *= std::min(1.0, (wc[k] * wc[k] + ws[k] * ws[k]) / (weight[k] * weight[k] + 1e-20));
    out.probability[k] = 1.0 / (1.0 + std::exp(-(f - p.midpoint) / p.softness));
  }
  return out;
}

// ---------------------------------------------------------------- wire regions

// 255 where a seed lies within Euclidean distance r, by brute force.
inline std::vector<std::uint8_t> dilate_disc(const std::vector<std::uint8_t>& seed, int w, int h,
                                             int r) {
  std::vector<std::uint8_t> out(seed.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int dy = -r; dy <= r && !out[static_cast<std::size_t>(y) * w + x]; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h || dx * dx + dy * dy > r * r) continue;
          if (seed[static_cast<std::size_t>(yy) * w + xx]) {
            out[static_cast<std::size_t>(y) * w + x] = 255;
            break;
          }
        }
  return out;
}

// ---------------------------------------------------------------- synthetic images

struct canvas {
  int w = 0, h = 0;
  std::vector<double> v;
  canvas(int w_, int h_, double value)
      : w(w_), h(h_), v(static_cast<std::size_t>(w_) * h_, value) {}
  double& at(int x, int y) { return v[static_cast<std::size_t>(y) * w + x]; }
  double at(int x, int y) const { return v[static_cast<std::size_t>(y) * w + x]; }
  tristereo::image<std::uint8_t> image() const {
    tristereo::image<std::uint8_t> img(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const double c = std::round(at(x, y));
        img(x, y) = static_cast<std::uint8_t>(c < 0 ? 0 : (c > 255 ? 255 : c));
      }
    return img;
  }
};

// White noise blurred by a Gaussian of `sigma` px, scaled to standard deviation `amplitude`
// around `mean`: a texture full of soft ridges and valleys.
inline canvas smooth_noise(int w, int h, std::uint64_t seed, double sigma, double amplitude,
                           double mean) {
  rng r(seed);
  std::vector<double> white(static_cast<std::size_t>(w) * h);
  for (double& v : white) v = static_cast<double>(r.next() % 20001) / 10000.0 - 1.0;
  const auto blurred = smooth(white, w, h, gaussian_taps(sigma), false);
  double sum = 0, sum2 = 0;
  for (double v : blurred) sum += v, sum2 += v * v;
  const double mu = sum / blurred.size(),
               sd = std::sqrt(std::max(1e-12, sum2 / blurred.size() - mu * mu));
  canvas c(w, h, 0);
  for (std::size_t i = 0; i < blurred.size(); ++i)
    c.v[i] = mean + amplitude * (blurred[i] - mu) / sd;
  return c;
}

// Bricks of random brightness in [low, high], bw x bh px, every other course shifted by half a
// brick, with a little per-pixel noise: step edges and corners but no thin lines.
inline canvas bricks(int w, int h, std::uint64_t seed, int bw = 36, int bh = 14, double low = 90,
                     double high = 170) {
  canvas c(w, h, 0);
  rng r(seed);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int course = y / bh;
      const int shifted = x + (course % 2) * (bw / 2);
      const int brick = shifted / bw;
      rng b(seed * 7919 + static_cast<std::uint64_t>(course) * 1000003 +
            static_cast<std::uint64_t>(brick));
      const double level = low + (high - low) * static_cast<double>(b.next() % 1001) / 1000.0;
      c.at(x, y) = level + static_cast<double>(r.uniform(-3, 3));
    }
  return c;
}

// Adds contrast x coverage of a band `width` px wide around a curve, coverage from 4 x 4
// subsamples; distance(px, py) gives a subsample's distance to the curve's centre line.
template <class Distance>
inline void draw_band(canvas& c, double width, double contrast, Distance&& distance) {
  for (int y = 0; y < c.h; ++y)
    for (int x = 0; x < c.w; ++x) {
      int inside = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
          inside += distance(x - 0.375 + 0.25 * i, y - 0.375 + 0.25 * j) <= width / 2;
      if (inside) c.at(x, y) += contrast * inside / 16.0;
    }
}

// A straight segment from (x0, y0) to (x1, y1).
inline void draw_line(canvas& c, double x0, double y0, double x1, double y1, double width,
                      double contrast) {
  const double dx = x1 - x0, dy = y1 - y0, len2 = dx * dx + dy * dy;
  draw_band(c, width, contrast, [&](double px, double py) {
    double t = ((px - x0) * dx + (py - y0) * dy) / len2;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double ex = px - (x0 + t * dx), ey = py - (y0 + t * dy);
    return std::sqrt(ex * ex + ey * ey);
  });
}

// A wire hanging between (x0, y) and (x1, y), `sag` px lower in the middle (a parabola, the
// shallow catenary).
inline double sag_y(double x, double x0, double x1, double y, double sag) {
  const double t = (x - x0) / (x1 - x0);
  return y + 4 * sag * t * (1 - t);
}
inline void draw_sag(canvas& c, double x0, double x1, double y, double sag, double width,
                     double contrast) {
  draw_band(c, width, contrast, [&](double px, double py) {
    if (px < x0 || px > x1) return 1e9;
    const double t = (px - x0) / (x1 - x0);
    const double slope = 4 * sag * (1 - 2 * t) / (x1 - x0);
    return std::abs(py - sag_y(px, x0, x1, y, sag)) / std::sqrt(1 + slope * slope);
  });
}

}  // namespace wires
}  // namespace reference
