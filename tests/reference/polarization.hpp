// Scalar polarization references, straight from the rules of polarization/stokes.hpp and
// specular_regions.hpp, in double precision and with no SIMD: bilinear and superpixel
// demosaicing, the Stokes products, and brute-force morphology and flood-fill labelling.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <tristereo/core/image.hpp>
#include <tristereo/polarization/plane_fill.hpp>  // its parameters and outcomes only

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

// ------------------------------------------------------------------ plane fill

// The plane fill of plane_fill.hpp from its rules, with a different fit: instead of RANSAC, least
// squares on every ring pixel, then again on those within the inlier threshold of the last plane
// until that set stays the same. Where the ring's outliers lie well away from its plane, both end
// on the same inliers and so on the same least-squares plane (to rounding). Images are row-major
// vectors of the labelling's size; disparities +inf where invalid.
struct fill_result {
  tristereo::fill_outcome outcome = tristereo::fill_outcome::sparse_ring;
  int perimeter = 0, ring_pixels = 0, inliers = 0, filled_pixels = 0, reflection_pixels = 0;
  bool converged = true;  // the inlier set settled
  double a = 0, b = 0, c = 0, rms = 0;
  double at(double x, double y) const { return a * x + b * y + c; }
};

struct fill_point {
  double x, y, d;
};

// Least squares d = a x + b y + c in centred coordinates (the 2 x 2 system by Cramer's rule);
// false when the points' spread across their thinnest direction is below min_spread.
inline bool least_squares(const std::vector<fill_point>& pts, double min_spread, fill_result& r) {
  const double k = static_cast<double>(pts.size());
  if (pts.size() < 3) return false;
  double mx = 0, my = 0, md = 0;
  for (const fill_point& p : pts) {
    mx += p.x;
    my += p.y;
    md += p.d;
  }
  mx /= k;
  my /= k;
  md /= k;
  double sxx = 0, syy = 0, sxy = 0, sxd = 0, syd = 0;
  for (const fill_point& p : pts) {
    const double x = p.x - mx, y = p.y - my, d = p.d - md;
    sxx += x * x;
    syy += y * y;
    sxy += x * y;
    sxd += x * d;
    syd += y * d;
  }
  const double cxx = sxx / k, cyy = syy / k, cxy = sxy / k;
  const double smallest = (cxx + cyy) / 2 - std::sqrt((cxx - cyy) * (cxx - cyy) / 4 + cxy * cxy);
  if (!(smallest >= min_spread * min_spread)) return false;
  const double det = sxx * syy - sxy * sxy;
  r.a = (sxd * syy - syd * sxy) / det;
  r.b = (syd * sxx - sxd * sxy) / det;
  r.c = md - r.a * mx - r.b * my;
  return true;
}

inline std::vector<fill_result> plane_fill(std::vector<float>& disparity,
                                           const std::vector<float>& dolp, const labelling& l,
                                           const tristereo::plane_fill_parameters& p,
                                           std::vector<std::uint8_t>& filled) {
  using tristereo::fill_outcome;
  const int w = l.w, h = l.h;
  auto at = [w](int x, int y) { return static_cast<std::size_t>(y) * w + x; };
  filled.assign(disparity.size(), 0);
  std::vector<fill_result> out(static_cast<std::size_t>(l.count));
  struct box {
    int x0, y0, x1, y1;
  };
  std::vector<box> boxes(out.size(), box{w, h, -1, -1});
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (const int id = l.label[at(x, y)]) {
        box& b = boxes[static_cast<std::size_t>(id - 1)];
        b = {std::min(b.x0, x), std::min(b.y0, y), std::max(b.x1, x), std::max(b.y1, y)};
      }
  for (int id = 1; id <= l.count; ++id) {
    fill_result& r = out[static_cast<std::size_t>(id - 1)];
    auto in = [&](int x, int y) {
      return x >= 0 && y >= 0 && x < w && y < h && l.label[at(x, y)] == id;
    };
    // ring: within ring_width (a square) of the region, in no region, matte, with a disparity
    std::vector<fill_point> ring;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (in(x, y) && (!in(x - 1, y) && x > 0 || !in(x + 1, y) && x + 1 < w ||
                         !in(x, y - 1) && y > 0 || !in(x, y + 1) && y + 1 < h))
          ++r.perimeter;
        bool near = false;
        for (int dy = -p.ring_width; dy <= p.ring_width && !near; ++dy)
          for (int dx = -p.ring_width; dx <= p.ring_width && !near; ++dx) near = in(x + dx, y + dy);
        const float d = disparity[at(x, y)];
        if (near && l.label[at(x, y)] == 0 && dolp[at(x, y)] < p.ring_max_dolp && std::isfinite(d))
          ring.push_back({static_cast<double>(x), static_cast<double>(y), d});
      }
    r.ring_pixels = static_cast<int>(ring.size());
    if (r.ring_pixels < p.min_ring_pixels ||
        r.ring_pixels < static_cast<double>(p.min_ring_per_perimeter) * r.perimeter)
      continue;
    if (r.ring_pixels > p.max_ring_points) {  // thinned: every step-th in raster order
      const int step = (r.ring_pixels + p.max_ring_points - 1) / p.max_ring_points;
      std::vector<fill_point> kept;
      for (std::size_t i = 0; i < ring.size(); i += static_cast<std::size_t>(step))
        kept.push_back(ring[i]);
      ring = kept;
    }
    // the fit: least squares, then on the inliers of the last plane until they stay the same
    r.outcome = fill_outcome::poor_fit;
    std::vector<fill_point> inliers = ring, next;
    bool ok = false;
    for (int round = 0; round < 100; ++round) {
      ok = least_squares(inliers, p.ransac.min_spread, r);
      if (!ok) break;
      next.clear();
      for (const fill_point& q : ring)
        if (std::fabs(r.at(q.x, q.y) - q.d) <= p.ransac.inlier_threshold) next.push_back(q);
      const bool same =
          next.size() == inliers.size() && std::equal(next.begin(), next.end(), inliers.begin(),
                                                      [](const fill_point& u, const fill_point& v) {
                                                        return u.x == v.x && u.y == v.y;
                                                      });
      inliers = next;
      r.converged = same;
      if (same) break;
    }
    if (!ok || inliers.size() < 3) continue;
    double sum = 0;
    for (const fill_point& q : inliers) sum += (r.at(q.x, q.y) - q.d) * (r.at(q.x, q.y) - q.d);
    r.inliers = static_cast<int>(inliers.size());
    r.rms = std::sqrt(sum / r.inliers);
    if (static_cast<double>(r.inliers) / static_cast<double>(ring.size()) < p.min_inlier_share ||
        r.rms > p.max_rms)
      continue;
    bool negative = false;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) negative = negative || (in(x, y) && r.at(x, y) < 0);
    if (negative) {
      r.outcome = fill_outcome::negative_disparity;
      continue;
    }
    // fill, but for what lies more than keep_in_front in front of the plane
    r.outcome = fill_outcome::filled;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (!in(x, y)) continue;
        const float plane = static_cast<float>(r.at(x, y));
        float& d = disparity[at(x, y)];
        if (p.keep_in_front >= 0 && std::isfinite(d) && d > plane + p.keep_in_front) continue;
        d = plane;
        filled[at(x, y)] = 255;
        ++r.filled_pixels;
      }
  }
  if (p.reflection_reach <= 0) return out;
  // reflections: around each filled region in turn, the 4-connected components of unlabelled
  // pixels within reach of its box that lie more than the margin behind its plane (where the
  // plane is not negative) get the plane when enough of their border (each step out of the
  // component into the image) frames them: the region, or a pixel on the plane within reach
  std::vector<std::uint8_t> given(disparity.size(), 0);
  for (int id = 1; id <= l.count; ++id) {
    fill_result& r = out[static_cast<std::size_t>(id - 1)];
    if (r.outcome != fill_outcome::filled) continue;
    const box& b = boxes[static_cast<std::size_t>(id - 1)];
    const int x0 = std::max(b.x0 - p.reflection_reach, 0),
              y0 = std::max(b.y0 - p.reflection_reach, 0),
              x1 = std::min(b.x1 + p.reflection_reach, w - 1),
              y1 = std::min(b.y1 + p.reflection_reach, h - 1);
    auto reach = [&](int x, int y) { return x >= x0 && x <= x1 && y >= y0 && y <= y1; };
    auto behind = [&](int x, int y) {
      const float plane = static_cast<float>(r.at(x, y));
      return reach(x, y) && l.label[at(x, y)] == 0 && !given[at(x, y)] && plane >= 0 &&
             disparity[at(x, y)] < plane - p.reflection_margin;
    };
    std::vector<std::uint8_t> seen(disparity.size(), 0);
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        if (seen[at(x, y)] || !behind(x, y)) continue;
        std::vector<std::pair<int, int>> comp{{x, y}};
        seen[at(x, y)] = 1;
        long support = 0, other = 0;
        for (std::size_t i = 0; i < comp.size(); ++i) {
          const int cx = comp[i].first, cy = comp[i].second;
          const int nx[4] = {cx - 1, cx + 1, cx, cx}, ny[4] = {cy, cy, cy - 1, cy + 1};
          for (int k = 0; k < 4; ++k) {
            const int u = nx[k], v = ny[k];
            if (u < 0 || v < 0 || u >= w || v >= h) continue;
            if (behind(u, v)) {
              if (!seen[at(u, v)]) {
                seen[at(u, v)] = 1;
                comp.push_back({u, v});
              }
            } else if (reach(u, v) &&
                       (l.label[at(u, v)] == id ||
                        std::fabs(disparity[at(u, v)] - static_cast<float>(r.at(u, v))) <=
                            p.reflection_margin)) {
              ++support;
            } else {
              ++other;
            }
          }
        }
        if (support + other == 0 || support < p.reflection_support * (support + other)) continue;
        for (const auto& q : comp) {
          disparity[at(q.first, q.second)] = static_cast<float>(r.at(q.first, q.second));
          given[at(q.first, q.second)] = 1;
          filled[at(q.first, q.second)] = 255;
        }
        r.reflection_pixels += static_cast<int>(comp.size());
      }
  }
  return out;
}

}  // namespace reference
