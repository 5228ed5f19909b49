// Robust plane fit (DESIGN.md step 8, the fit of plane_fill): d = a x + b y + c through
// points (x, y, d) of which some are outliers.
//
//   RANSAC   over triples of points (splitmix64 from the given seed: the same sequence on every
//            machine), inliers within inlier_threshold px; the triple plane with the most
//            inliers wins (the first one found on a tie; all points inliers ends the search).
//   refit    least squares (Eigen, LDLT of the 3x3 normal equations in centred coordinates) on
//            the inliers of the best triple, and once more on the inliers of that fit. Refused
//            when the inliers lie (nearly) on a line: their spread across their thinnest
//            direction below min_spread px.
//   result   the plane, its inliers and their RMS residual.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

TRISTEREO_NAMESPACE_BEGIN

// d = a x + b y + c, x and y in pixels of the disparity image.
struct disparity_plane {
  double a = 0, b = 0, c = 0;
  double at(double x, double y) const noexcept { return a * x + b * y + c; }
};

struct ransac_parameters {
  int iterations = 200;           // triples tried; 1..1000000
  float inlier_threshold = 1.0f;  // px of disparity, > 0
  float min_spread = 1.0f;  // px: the inliers' standard deviation across their thinnest direction
  std::uint64_t seed = 0x5eed;
};

struct plane_fit {
  bool ok = false;  // false: fewer than 3 points, no usable triple, or inliers (nearly) on a line
  disparity_plane plane;
  int inliers = 0;   // points within the threshold of the final plane
  float rms = 0.0f;  // RMS residual of those inliers, px
};

namespace detail {

// splitmix64: small, fast, and the same sequence on every machine.
class plane_rng {
 public:
  explicit plane_rng(std::uint64_t seed) noexcept : state_(seed) {}
  std::uint64_t next() noexcept {
    std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  int below(int n) noexcept { return static_cast<int>(next() % static_cast<std::uint64_t>(n)); }

 private:
  std::uint64_t state_;
};

inline bool is_inlier(const disparity_plane& m, float x, float y, float d,
                      double threshold) noexcept {
  return std::fabs(m.at(x, y) - d) <= threshold;  // NaN is never an inlier
}

inline int count_inliers(const float* xs, const float* ys, const float* ds, int n,
                         const disparity_plane& m, double threshold) noexcept {
  int count = 0;
  for (int i = 0; i < n; ++i) count += is_inlier(m, xs[i], ys[i], ds[i], threshold);
  return count;
}

// Least squares plane through the inliers of `model`; false when they do not span a plane.
inline bool refit_plane(const float* xs, const float* ys, const float* ds, int n,
                        const disparity_plane& model, double threshold, double min_spread,
                        disparity_plane& out) noexcept {
  // centred coordinates keep the normal equations well conditioned
  double sx = 0, sy = 0;
  int k = 0;
  for (int i = 0; i < n; ++i)
    if (is_inlier(model, xs[i], ys[i], ds[i], threshold)) {
      sx += xs[i];
      sy += ys[i];
      ++k;
    }
  if (k < 3) return false;
  const double mx = sx / k, my = sy / k;
  // DontAlign: 3x3 systems gain nothing from packets, and Eigen's AVX-512 reductions trip
  // GCC 12's -Wmaybe-uninitialized when inlined here
  using matrix3 = Eigen::Matrix<double, 3, 3, Eigen::DontAlign>;
  using vector3 = Eigen::Matrix<double, 3, 1, Eigen::DontAlign>;
  matrix3 ata = matrix3::Zero();
  vector3 atb = vector3::Zero();
  for (int i = 0; i < n; ++i)
    if (is_inlier(model, xs[i], ys[i], ds[i], threshold)) {
      const vector3 r(xs[i] - mx, ys[i] - my, 1.0);
      ata.noalias() += r * r.transpose();
      atb.noalias() += r * static_cast<double>(ds[i]);
    }
  // smallest eigenvalue of the inliers' 2x2 position covariance: their spread across a line
  const double cxx = ata(0, 0) / k, cyy = ata(1, 1) / k, cxy = ata(0, 1) / k;
  const double half = 0.5 * (cxx - cyy);
  const double smallest = 0.5 * (cxx + cyy) - std::sqrt(half * half + cxy * cxy);
  if (!(smallest >= min_spread * min_spread)) return false;
  const Eigen::LDLT<matrix3> ldlt(ata);
  if (ldlt.info() != Eigen::Success) return false;
  const vector3 s = ldlt.solve(atb);
  if (!s.allFinite()) return false;
  out.a = s(0);
  out.b = s(1);
  out.c = s(2) - s(0) * mx - s(1) * my;
  return true;
}

}  // namespace detail

namespace detail {

// Three distinct indices below n (n >= 3), without rejection loops.
inline void random_triple(plane_rng& rng, int n, int& i, int& j, int& k) noexcept {
  i = rng.below(n);
  j = rng.below(n - 1);
  j += j >= i;
  k = rng.below(n - 2);
  const int lo = i < j ? i : j, hi = i < j ? j : i;
  k += k >= lo;
  k += k >= hi;
}

// The plane through points i, j, k; false when they are collinear in the image.
inline bool plane_through(const float* xs, const float* ys, const float* ds, int i, int j, int k,
                          disparity_plane& m) noexcept {
  const double x0 = xs[i], y0 = ys[i], d0 = ds[i];
  const double ux = xs[j] - x0, uy = ys[j] - y0, ud = ds[j] - d0;
  const double vx = xs[k] - x0, vy = ys[k] - y0, vd = ds[k] - d0;
  const double det = ux * vy - vx * uy;
  if (!(std::fabs(det) > 1e-9)) return false;  // collinear in the image: no plane
  m.a = (ud * vy - vd * uy) / det;
  m.b = (ux * vd - vx * ud) / det;
  m.c = d0 - m.a * x0 - m.b * y0;
  return true;
}

// RANSAC: the triple plane with the most inliers (the first of them on a tie); returns that
// count (0: no usable triple).
inline int ransac_best_plane(const float* xs, const float* ys, const float* ds, int n,
                             const ransac_parameters& p, disparity_plane& best) noexcept {
  const double threshold = p.inlier_threshold;
  plane_rng rng(p.seed);
  int best_count = 0;
  for (int it = 0; it < p.iterations; ++it) {
    int i, j, k;
    random_triple(rng, n, i, j, k);
    disparity_plane m;
    if (!plane_through(xs, ys, ds, i, j, k, m)) continue;
    const int count = count_inliers(xs, ys, ds, n, m, threshold);
    if (count > best_count) {
      best = m;
      best_count = count;
      if (count == n) break;
    }
  }
  return best_count;
}

}  // namespace detail

// Robust plane fit of d over (x, y): RANSAC, then least squares on the inliers (twice).
inline plane_fit fit_plane(const float* xs, const float* ys, const float* ds, int n,
                           const ransac_parameters& p) noexcept {
  plane_fit fit;
  if (n < 3 || p.iterations < 1 || !(p.inlier_threshold > 0.0f)) return fit;
  const double threshold = p.inlier_threshold;
  disparity_plane plane;
  if (detail::ransac_best_plane(xs, ys, ds, n, p, plane) < 3) return fit;
  for (int round = 0; round < 2; ++round)
    if (!detail::refit_plane(xs, ys, ds, n, plane, threshold, p.min_spread, plane)) return fit;
  double sum = 0;
  int inliers = 0;
  for (int i = 0; i < n; ++i)
    if (detail::is_inlier(plane, xs[i], ys[i], ds[i], threshold)) {
      const double r = plane.at(xs[i], ys[i]) - ds[i];
      sum += r * r;
      ++inliers;
    }
  if (inliers < 3) return fit;
  fit.ok = true;
  fit.plane = plane;
  fit.inliers = inliers;
  fit.rms = static_cast<float>(std::sqrt(sum / inliers));
  return fit;
}

TRISTEREO_NAMESPACE_END
