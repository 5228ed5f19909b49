// Scalar plane fill (polarization/plane_fill.hpp) from its rules, over the labelling of
// polarization.hpp: ring, fit, check, fill and the reflections step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <tristereo/polarization/plane_fill.hpp>  // its parameters and outcomes only

#include "polarization.hpp"

namespace reference {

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
