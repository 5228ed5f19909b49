// The filters of the ridge detector (ridge_detector.hpp, which documents the method): Gaussian
// kernels and their separable passes, the Hessian line response with its two-sided check, and
// the logistic. Float lanes of A; everything here is detail.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstdint>

#include "../simd/ops.hpp"
#include "gradients.hpp"  // store_part

TRISTEREO_NAMESPACE_BEGIN

enum class ridge_polarity : std::uint8_t { both, bright, dark };

namespace detail {

inline constexpr int ridge_max_radius = 24;  // ceil(3 x 8)

// A normalised symmetric Gaussian: taps[0] at the centre, taps[j] at +-j.
struct ridge_kernel {
  int radius = 0;
  float taps[ridge_max_radius + 1] = {};
};
inline ridge_kernel ridge_gaussian(float sigma) noexcept {
  ridge_kernel k;
  k.radius = static_cast<int>(std::ceil(3.0f * sigma));
  k.radius = k.radius < 1 ? 1 : (k.radius > ridge_max_radius ? ridge_max_radius : k.radius);
  double sum = 0;
  double t[ridge_max_radius + 1];
  for (int i = 0; i <= k.radius; ++i) {
    t[i] = std::exp(-0.5 * i * i / (static_cast<double>(sigma) * sigma));
    sum += i == 0 ? t[i] : 2 * t[i];
  }
  for (int i = 0; i <= k.radius; ++i) k.taps[i] = static_cast<float>(t[i] / sum);
  return k;
}

// 1 / (1 + exp(-z)). exp(u) for u = -z clamped to [-16, 16] (p within 1.2e-7 of 0 or 1 beyond)
// as exp(u / 32)^32, a degree-7 Taylor polynomial squared five times: relative error below
// 1e-5, arithmetic only (xsimd's exp trips GCC 12's maybe-uninitialized on AVX-512).
template <class A>
TRISTEREO_ALWAYS_INLINE simd::batch<float, A> ridge_logistic(
    const simd::batch<float, A>& z) noexcept {
  using bf = simd::batch<float, A>;
  const bf v = simd::min_f32<A>(bf(16.0f), simd::max_f32<A>(bf(-16.0f), -z)) * bf(1.0f / 32.0f);
  bf e = bf(1.0f / 5040.0f);
  e = xsimd::fma(e, v, bf(1.0f / 720.0f));
  e = xsimd::fma(e, v, bf(1.0f / 120.0f));
  e = xsimd::fma(e, v, bf(1.0f / 24.0f));
  e = xsimd::fma(e, v, bf(1.0f / 6.0f));
  e = xsimd::fma(e, v, bf(0.5f));
  e = xsimd::fma(e, v, bf(1.0f));
  e = xsimd::fma(e, v, bf(1.0f));
  for (int i = 0; i < 5; ++i) e = e * e;
  return bf(1.0f) / (bf(1.0f) + e);
}

// The vertical pass at column x: rows[0 .. 2r] are the rows y - r .. y + r.
template <class A>
TRISTEREO_ALWAYS_INLINE simd::batch<float, A> ridge_smooth_column(const float* const* rows,
                                                                  const ridge_kernel& k,
                                                                  int x) noexcept {
  using bf = simd::batch<float, A>;
  const int r = k.radius;
  bf acc = bf(k.taps[0]) * simd::load<float, A>(rows[r] + x);
  for (int j = 1; j <= r; ++j)
    acc = xsimd::fma(bf(k.taps[j]),
                     simd::load<float, A>(rows[r - j] + x) + simd::load<float, A>(rows[r + j] + x),
                     acc);
  return acc;
}
// The same over the squares of the samples (the R^2 weight of the coherence tensor).
template <class A>
TRISTEREO_ALWAYS_INLINE simd::batch<float, A> ridge_smooth_column_squares(const float* const* rows,
                                                                          const ridge_kernel& k,
                                                                          int x) noexcept {
  using bf = simd::batch<float, A>;
  const int r = k.radius;
  const bf v0 = simd::load<float, A>(rows[r] + x);
  bf acc = bf(k.taps[0]) * v0 * v0;
  for (int j = 1; j <= r; ++j) {
    const bf a = simd::load<float, A>(rows[r - j] + x), b = simd::load<float, A>(rows[r + j] + x);
    acc = xsimd::fma(bf(k.taps[j]), xsimd::fma(a, a, b * b), acc);
  }
  return acc;
}
// The horizontal pass at column x of row t (readable r columns either side).
template <class A>
TRISTEREO_ALWAYS_INLINE simd::batch<float, A> ridge_smooth_row(const float* t,
                                                               const ridge_kernel& k,
                                                               int x) noexcept {
  using bf = simd::batch<float, A>;
  bf acc = bf(k.taps[0]) * simd::load<float, A>(t + x);
  for (int j = 1; j <= k.radius; ++j)
    acc = xsimd::fma(bf(k.taps[j]),
                     simd::load<float, A>(t + x - j) + simd::load<float, A>(t + x + j), acc);
  return acc;
}

// The line response of one vector at column x of a smoothed image, with the normal's doubled
// angle (sq, sl) scaled by r (see ridge_detector.hpp: sq / r = cos 2t, sl / r = sin 2t).
template <class A>
struct ridge_vector {
  simd::batch<float, A> response, sq, sl, r;
};

// rows[j], j in [-reach, reach]: row y + j (clamped). axis, diagonal: the offsets of the
// two-sided samples along an axis and per axis on a diagonal. scale2: 2 (s^2 + s0^2).
template <class A>
TRISTEREO_ALWAYS_INLINE ridge_vector<A> ridge_response(const float* const* rows, int x, int axis,
                                                       int diagonal,
                                                       const simd::batch<float, A>& scale2,
                                                       ridge_polarity polarity) noexcept {
  using bf = simd::batch<float, A>;
  const bf half(0.5f), quarter(0.25f), zero(0.0f), one(1.0f), two(2.0f);
  const int da = axis, dd = diagonal;
  const float* up = rows[-1];
  const float* mid = rows[0];
  const float* down = rows[1];
  const bf c = simd::load<float, A>(mid + x);
  const bf lxx = simd::load<float, A>(mid + x - 1) + simd::load<float, A>(mid + x + 1) - two * c;
  const bf lyy = simd::load<float, A>(up + x) + simd::load<float, A>(down + x) - two * c;
  const bf lxy = quarter * (simd::load<float, A>(down + x + 1) + simd::load<float, A>(up + x - 1) -
                            simd::load<float, A>(up + x + 1) - simd::load<float, A>(down + x - 1));
  const bf m = half * (lxx + lyy);
  const bf q = half * (lxx - lyy);
  const bf r = simd::sqrt_f32<A>(q * q + lxy * lxy);
  const bf hessian = scale2 * simd::min_f32<A>(xsimd::abs(m), r);
  const auto bright = m < zero;
  // the normal's doubled angle (c2, s2) = sign (q, lxy) / r: (q, lxy) / r is that of the
  // eigenvalue m + r. Its bins need no division (r > 0 scales both), the stores do.
  const bf sign = simd::select(bright, -one, one);
  const bf sq = sign * q, sl = sign * lxy;
  // the samples on either side along the quantised normal
  const auto along_x = sq >= xsimd::abs(sl);
  const auto along_y = -sq >= xsimd::abs(sl);
  const auto down_right = sl > zero;  // normal (1, 1), else (1, -1)
  const bf a =
      simd::select(along_x, simd::load<float, A>(mid + x - da),
                   simd::select(along_y, simd::load<float, A>(rows[-da] + x),
                                simd::select(down_right, simd::load<float, A>(rows[-dd] + x - dd),
                                             simd::load<float, A>(rows[-dd] + x + dd))));
  const bf b =
      simd::select(along_x, simd::load<float, A>(mid + x + da),
                   simd::select(along_y, simd::load<float, A>(rows[da] + x),
                                simd::select(down_right, simd::load<float, A>(rows[dd] + x + dd),
                                             simd::load<float, A>(rows[dd] + x - dd))));
  // bright: min(c - a, c - b); dark: min(a - c, b - c)
  const bf bar = sign * (simd::select(bright, simd::max_f32<A>(a, b), simd::min_f32<A>(a, b)) - c);
  bf response = simd::max_f32<A>(zero, simd::min_f32<A>(hessian, two * bar));
  if (polarity == ridge_polarity::bright) response = simd::select(bright, response, zero);
  if (polarity == ridge_polarity::dark) response = simd::select(bright, zero, response);
  return {response, sq, sl, r};
}

// How a scale's response enters the tensor (R, R^2 cos 2t, R^2 sin 2t): the first scale sets
// it, a better one replaces it where its R is larger, the guard scales it by the width guard.
enum class ridge_pass : std::uint8_t { first, better, guard };

// One vector of a response into the tensor rows best, cos2, sin2 (count lanes of it).
template <class A>
TRISTEREO_ALWAYS_INLINE void ridge_keep(ridge_pass mode, const ridge_vector<A>& v, float* best,
                                        float* cos2, float* sin2, int count) noexcept {
  using bf = simd::batch<float, A>;
  const bf zero(0.0f), one(1.0f), tiny(1e-20f);
  // the tensor weights are R^2
  const bf weight = v.response * v.response;
  auto weighted = [&](const bf& u) { return weight * u / (v.r + tiny); };
  if (mode == ridge_pass::first) {
    store_part<float, A>(best, v.response, count);
    store_part<float, A>(cos2, weighted(v.sq), count);
    store_part<float, A>(sin2, weighted(v.sl), count);
  } else if (mode == ridge_pass::better) {
    const bf so_far = simd::load<float, A>(best);
    const auto better = v.response > so_far;
    if (xsimd::any(better)) {
      store_part<float, A>(best, simd::select(better, v.response, so_far), count);
      store_part<float, A>(cos2, simd::select(better, weighted(v.sq), simd::load<float, A>(cos2)),
                           count);
      store_part<float, A>(sin2, simd::select(better, weighted(v.sl), simd::load<float, A>(sin2)),
                           count);
    }
  } else {
    const bf so_far = simd::load<float, A>(best);
    const bf f = simd::min_f32<A>(
        one, simd::max_f32<A>(zero, bf(4.0f) * (one - v.response / (so_far + tiny))));
    const bf f2 = f * f;
    store_part<float, A>(best, so_far * f, count);
    store_part<float, A>(cos2, simd::load<float, A>(cos2) * f2, count);
    store_part<float, A>(sin2, simd::load<float, A>(sin2) * f2, count);
  }
}

}  // namespace detail

TRISTEREO_NAMESPACE_END
