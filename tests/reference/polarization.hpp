// Scalar polarization references, straight from the rules of polarization/stokes.hpp and
// specular_regions.hpp, in double precision and with no SIMD: bilinear and superpixel
// demosaicing, the Stokes products, and brute-force morphology and flood-fill labelling.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <tristereo/core/image.hpp>

namespace reference {

// A mosaic as plain ints, row-major, with its pattern (degrees at (x%2, y%2) = (0,0), (1,0),
// (0,1), (1,1)) and bit depth.
struct mosaic {
  int w = 0, h = 0;
  int angles[4] = {90, 45, 135, 0};
  int bits = 12;
  std::vector<int> px;
  int at(int x, int y) const { return px[static_cast<std::size_t>(y) * w + x]; }
};

struct polar_planes {
  int w = 0, h = 0;
  std::vector<double> angle[4];  // I0, I45, I90, I135
  std::vector<double> s0, s1, s2, dolp, aop;
  std::vector<int> intensity;
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * w + x; }
};

// Mirror about the edge pixel, which keeps the mosaic's period: -1 -> 1, n -> n - 2.
inline int mirror_index(int i, int n) {
  return i < 0 ? -i : (i >= n ? 2 * n - 2 - i : i);
}

inline void stokes_of(polar_planes& p) {
  const std::size_t n = static_cast<std::size_t>(p.w) * p.h;
  p.s0.assign(n, 0);
  p.s1.assign(n, 0);
  p.s2.assign(n, 0);
  p.dolp.assign(n, 0);
  p.aop.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const double i0 = p.angle[0][i], i45 = p.angle[1][i], i90 = p.angle[2][i], i135 = p.angle[3][i];
    const double s0 = (i0 + i45 + i90 + i135) / 2, s1 = i0 - i90, s2 = i45 - i135;
    p.s0[i] = s0;
    p.s1[i] = s1;
    p.s2[i] = s2;
    p.dolp[i] = s0 > 0 ? std::min(1.0, std::sqrt(s1 * s1 + s2 * s2) / s0) : 0.0;
    p.aop[i] = s1 == 0 && s2 == 0 ? 0.0 : std::atan2(s2, s1) / 2;
  }
}

inline void intensity_of(polar_planes& p, int bits) {
  p.intensity.assign(p.s0.size(), 0);
  for (std::size_t i = 0; i < p.s0.size(); ++i) {
    // the mean intensity S0 / 2, from `bits` to 8 bits, rounded half up, saturated
    const double v = std::floor(p.s0[i] / 2 / std::pow(2.0, bits - 8) + 0.5);
    p.intensity[i] = static_cast<int>(std::min(255.0, std::max(0.0, v)));
  }
}

// Every pixel: its own sample for its own angle; for another angle, the mean of that angle's
// nearest samples: the two beside it in its row, the two above and below, or the four diagonal.
inline polar_planes demosaic_bilinear(const mosaic& m) {
  polar_planes p;
  p.w = m.w;
  p.h = m.h;
  for (auto& a : p.angle) a.assign(static_cast<std::size_t>(m.w) * m.h, 0);
  auto sample = [&](int x, int y) {
    return static_cast<double>(m.at(mirror_index(x, m.w), mirror_index(y, m.h)));
  };
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x)
      for (int pos = 0; pos < 4; ++pos) {
        const int k = m.angles[pos] / 45, px = pos % 2, py = pos / 2;
        const bool same_column = x % 2 == px, same_row = y % 2 == py;
        double v;
        if (same_column && same_row)
          v = sample(x, y);
        else if (same_row)
          v = (sample(x - 1, y) + sample(x + 1, y)) / 2;
        else if (same_column)
          v = (sample(x, y - 1) + sample(x, y + 1)) / 2;
        else
          v = (sample(x - 1, y - 1) + sample(x + 1, y - 1) + sample(x - 1, y + 1) +
               sample(x + 1, y + 1)) /
              4;
        p.angle[k][p.index(x, y)] = v;
      }
  stokes_of(p);
  intensity_of(p, m.bits);
  return p;
}

// Output pixel (X, Y): the four samples of the superpixel at (2X, 2Y).
inline polar_planes demosaic_superpixel(const mosaic& m) {
  polar_planes p;
  p.w = m.w / 2;
  p.h = m.h / 2;
  for (auto& a : p.angle) a.assign(static_cast<std::size_t>(p.w) * p.h, 0);
  for (int y = 0; y < p.h; ++y)
    for (int x = 0; x < p.w; ++x)
      for (int pos = 0; pos < 4; ++pos)
        p.angle[m.angles[pos] / 45][p.index(x, y)] = m.at(2 * x + pos % 2, 2 * y + pos / 2);
  stokes_of(p);
  intensity_of(p, m.bits);
  return p;
}

// ------------------------------------------------------------------ specular regions

// Brute force: threshold, opening then closing with a (2r+1)^2 square clipped at the border,
// components by flood fill, those below min_area dropped, labels in raster order of first pixel.
struct labelling {
  int w = 0, h = 0, count = 0;
  std::vector<int> label;
  std::vector<int> area;  // per label - 1
};

inline std::vector<std::uint8_t> morph(const std::vector<std::uint8_t>& m, int w, int h, int r,
                                       bool erode) {
  std::vector<std::uint8_t> out(m.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      bool all = true, any = false;
      for (int dy = -r; dy <= r; ++dy)
        for (int dx = -r; dx <= r; ++dx) {
          const int xx = x + dx, yy = y + dy;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          const bool v = m[static_cast<std::size_t>(yy) * w + xx] != 0;
          all = all && v;
          any = any || v;
        }
      out[static_cast<std::size_t>(y) * w + x] = erode ? all : any;
    }
  return out;
}

// The components of a mask by flood fill, those below min_area dropped.
inline labelling components(const std::vector<std::uint8_t>& m, int w, int h, int min_area,
                            bool eight) {
  labelling out;
  out.w = w;
  out.h = h;
  out.label.assign(m.size(), 0);
  std::vector<int> comp(m.size(), -1);
  std::vector<std::vector<int>> members;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!m[i] || comp[i] >= 0) continue;
      const int c = static_cast<int>(members.size());
      members.emplace_back();
      std::vector<int> stack{static_cast<int>(i)};
      comp[i] = c;
      while (!stack.empty()) {
        const int j = stack.back();
        stack.pop_back();
        members[c].push_back(j);
        const int jx = j % w, jy = j / w;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            if ((dx == 0 && dy == 0) || (!eight && dx != 0 && dy != 0)) continue;
            const int xx = jx + dx, yy = jy + dy;
            if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
            const std::size_t k = static_cast<std::size_t>(yy) * w + xx;
            if (m[k] && comp[k] < 0) {
              comp[k] = c;
              stack.push_back(static_cast<int>(k));
            }
          }
      }
    }
  for (const auto& c : members) {
    if (static_cast<int>(c.size()) < min_area) continue;
    ++out.count;
    out.area.push_back(static_cast<int>(c.size()));
    for (int j : c) out.label[static_cast<std::size_t>(j)] = out.count;
  }
  return out;
}

// fill_spans: along every row, then along every column, a run of at most max_gap unlabelled
// pixels between two pixels of one region, all with DoLP >= min_dolp, joins that region.
inline void fill_spans(labelling& l, tristereo::image_view<const float> dolp, int max_gap,
                       float min_dolp) {
  std::vector<std::uint8_t> polarized(l.label.size());
  for (int y = 0; y < l.h; ++y)
    for (int x = 0; x < l.w; ++x)
      polarized[static_cast<std::size_t>(y) * l.w + x] = dolp(x, y) >= min_dolp;
  auto pass = [&](int lines, int length, auto index) {
    for (int a = 0; a < lines; ++a)
      for (int i = 0; i < length; ++i) {
        const int left = l.label[index(a, i)];
        if (left == 0) continue;
        int j = i + 1;  // the run of unlabelled pixels after i: [i + 1, j)
        while (j < length && l.label[index(a, j)] == 0) ++j;
        if (j == i + 1 || j == length || j - i - 1 > max_gap || l.label[index(a, j)] != left)
          continue;
        bool all = true;
        for (int k = i + 1; k < j; ++k) all = all && polarized[index(a, k)];
        if (all)
          for (int k = i + 1; k < j; ++k) l.label[index(a, k)] = left;
      }
  };
  const int w = l.w;
  pass(l.h, l.w, [w](int y, int x) { return static_cast<std::size_t>(y) * w + x; });
  pass(l.w, l.h, [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; });
}

// specular_regions: threshold, cleanup, components; with spans (max_gap > 0) the components
// filled across their gaps and found again.
inline labelling specular_labels(tristereo::image_view<const float> dolp, float threshold, int r,
                                 int min_area, bool eight, int max_gap = 0, float min_dolp = 0) {
  const int w = dolp.width, h = dolp.height;
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m[static_cast<std::size_t>(y) * w + x] = dolp(x, y) >= threshold;
  if (r > 0)
    m = morph(morph(morph(morph(m, w, h, r, true), w, h, r, false), w, h, r, false), w, h, r, true);
  labelling out = components(m, w, h, min_area, eight);
  if (max_gap <= 0 || out.count == 0) return out;
  fill_spans(out, dolp, max_gap, min_dolp);
  for (std::size_t i = 0; i < m.size(); ++i) m[i] = out.label[i] != 0;
  return components(m, w, h, min_area, eight);
}

}  // namespace reference
