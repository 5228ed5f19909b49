// Polarization (DESIGN.md step 8): a micropolarizer mosaic demosaiced into the four polarizer
// intensities, then the Stokes parameters, degree and angle of linear polarization, and S0 as the
// 8-bit intensity that the census matcher reads.
//
// Mosaic. 2x2 superpixels of linear polarizers; pixel (x, y) sits behind the polarizer at
// pattern.angles[(y % 2) * 2 + x % 2] degrees (0, 45, 90 and 135, each once). The default,
// {90, 45, 135, 0}, is the row-major 90,45 / 135,0 of the common Sony sensors and of the scene
// renderer. Samples are uint16 with `bits` significant bits (8..16), or uint8 with bits = 8; a
// sample at or above 2^bits is an error (errc::bad_format), as are odd sizes.
//
// Bilinear demosaicing (full resolution). Each pixel keeps its own sample; an angle that sits
// beside it in its row is the mean of the left and right samples, one above and below it the mean
// of those two, and the diagonal one the mean of the four diagonal samples. Border rule: the
// mosaic is mirrored about its edge pixels (x = -1 reads x = 1, x = width reads width - 2, the same
// for y), which keeps the filter pattern, so at an edge the missing neighbours repeat the ones on
// the inside. The interpolated intensities are sums of at most four samples times 1/2 or 1/4, exact
// in float, so they, S0, S1, S2 and the 8-bit intensity are identical on every arch and equal
// to a scalar computation; DoLP uses IEEE sqrt and division (a fused multiply-add in S1^2 + S2^2
// may move it by an ulp) and AoP xsimd's atan2.
//
// Superpixel demosaicing (half resolution). Output pixel (X, Y) takes the four samples of the
// superpixel at (2X, 2Y) as they are: no interpolation, half the width and height.
//
// Stokes. S0 = (I0 + I45 + I90 + I135) / 2, S1 = I0 - I90, S2 = I45 - I135;
// DoLP = sqrt(S1^2 + S2^2) / S0, 0 where S0 <= 0, clamped to [0, 1] (interpolated intensities can
// be inconsistent at edges and give more than 1); AoP = atan2(S2, S1) / 2 in radians, in
// (-pi/2, pi/2], measured like the pattern's angles (from image +x towards image +y), 0 where
// S1 = S2 = 0.
// Intensity for matching: S0 / 2 is the mean of the four intensities, in sample units; it is
// scaled from `bits` to 8 bits by 2^(8 - bits) (exact), rounded half up and saturated:
// intensity = min(255, floor(S0 * 2^(7 - bits) + 1/2)). It depends only on the bit depth, so
// both frames of a sequence, and both modes, map alike; census only needs the ordering.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <type_traits>
#include <utility>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/status.hpp"
#include "../simd/ops.hpp"
#include "mosaic.hpp"

TRISTEREO_NAMESPACE_BEGIN

// The products of a demosaicing; every view left empty (data == nullptr) is skipped, the others
// must have the output size (see demosaiced_width/height). Angle i is 45 i degrees.
struct polarization_images {
  image_view<float> s0, s1, s2;
  image_view<float> dolp;              // [0, 1]
  image_view<float> aop;               // radians, (-pi/2, pi/2]
  image_view<std::uint8_t> intensity;  // S0 scaled to 8 bits (see the top of this file)
  image_view<float> angle[4];          // I0, I45, I90, I135
};

// The four intensities of a scene, e.g. from another demosaicer (for stokes()).
struct angle_images {
  image_view<const float> angle[4];  // I0, I45, I90, I135
};

namespace detail {

// Where each output of polarization_images goes, and the constants of one run.
struct polarization_plan {
  polarization_images out;
  bool any_angle = false;
  float intensity_scale = 1.0f;  // 2^(7 - bits)
};

inline bool check_polar_output(const image_view<float>& v, int w, int h) noexcept {
  return v.data == nullptr || (v.same_size(w, h) && v.stride >= v.width);
}
inline bool check_polar_output(const image_view<std::uint8_t>& v, int w, int h) noexcept {
  return v.data == nullptr || (v.same_size(w, h) && v.stride >= v.width);
}

inline status make_polarization_plan(const polarization_images& out, int w, int h, int bits,
                                     polarization_plan& plan) noexcept {
  bool any = out.s0.data || out.s1.data || out.s2.data || out.dolp.data || out.aop.data ||
             out.intensity.data;
  bool ok = check_polar_output(out.s0, w, h) && check_polar_output(out.s1, w, h) &&
            check_polar_output(out.s2, w, h) && check_polar_output(out.dolp, w, h) &&
            check_polar_output(out.aop, w, h) && check_polar_output(out.intensity, w, h);
  plan.any_angle = false;
  for (const auto& a : out.angle) {
    ok = ok && check_polar_output(a, w, h);
    plan.any_angle = plan.any_angle || a.data != nullptr;
  }
  if (!any && !plan.any_angle) return {errc::bad_parameter, "polarization: no output requested"};
  if (!ok)
    return {errc::size_mismatch,
            "polarization: an output differs from the demosaiced size or has a short stride"};
  plan.out = out;
  plan.intensity_scale = std::ldexp(1.0f, 7 - bits);
  return {};
}

// Stores count (<= lanes) lanes of v at p: a whole vector, or through a buffer at a row's end.
template <class A, class T>
TRISTEREO_ALWAYS_INLINE void polar_put(T* p, const simd::batch<T, A>& v, int count) noexcept {
  constexpr int n = static_cast<int>(simd::lanes<T, A>());
  if (count == n) {
    v.store_unaligned(p);
  } else {
    alignas(64) T t[n];
    v.store_aligned(t);
    std::memcpy(p, t, sizeof(T) * static_cast<std::size_t>(count));
  }
}

// S0, S1, S2 of `count` pixels from (x, y) on: everything else follows from them.
template <class A>
TRISTEREO_ALWAYS_INLINE void polar_put_stokes(const polarization_plan& plan, int x, int y,
                                              int count, const simd::batch<float, A>& s0,
                                              const simd::batch<float, A>& s1,
                                              const simd::batch<float, A>& s2) noexcept {
  using bf = simd::batch<float, A>;
  const polarization_images& o = plan.out;
  if (o.s0.data) polar_put<A>(o.s0.row(y) + x, s0, count);
  if (o.s1.data) polar_put<A>(o.s1.row(y) + x, s1, count);
  if (o.s2.data) polar_put<A>(o.s2.row(y) + x, s2, count);
  if (o.dolp.data) {
    const bf zero(0.0f), one(1.0f);
    const bf ratio =
        simd::div<A>(simd::sqrt<A>(s1 * s1 + s2 * s2), s0);  // 0/0 lanes are selected away
    polar_put<A>(o.dolp.row(y) + x, simd::select(s0 > zero, simd::min<A>(ratio, one), zero), count);
  }
  if (o.aop.data) {
    const bf zero(0.0f);
    const bf angle = xsimd::atan2(s2, s1) * bf(0.5f);  // xsimd's atan2(y, x), like std::atan2
    polar_put<A>(o.aop.row(y) + x, simd::select((s1 != zero) | (s2 != zero), angle, zero), count);
  }
  if (o.intensity.data) {
    // S0 * 2^(7 - bits) is exact, so a fused multiply-add cannot change the rounding
    const bf q = simd::floor<A>(s0 * bf(plan.intensity_scale) + bf(0.5f));
    const bf v = simd::min<A>(simd::max<A>(q, bf(0.0f)), bf(255.0f));
    std::uint8_t* p = o.intensity.row(y) + x;
    constexpr int n = static_cast<int>(simd::lanes<float, A>());
    if (count == n) {
      simd::store_as_u8<A>(p, v);
    } else {
      std::uint8_t t[n];
      simd::store_as_u8<A>(t, v);
      std::memcpy(p, t, static_cast<std::size_t>(count));
    }
  }
}

// Lane i holds i % 2 (lanes of float: at most 16).
alignas(64) inline constexpr float polar_lane_parity[16] = {0, 1, 0, 1, 0, 1, 0, 1,
                                                            0, 1, 0, 1, 0, 1, 0, 1};

// For one row parity: the angles of the four slots (own row x even, own row x odd, other row
// x even, other row x odd), as per-lane weights of the interpolation terms C (own sample),
// H (row neighbours), V (column neighbours) and D (diagonal neighbours).
template <class A>
struct row_weights {
  using bf = simd::batch<float, A>;
  bf s1[4], s2[4];  // S1 = C s1[0] + H s1[1] + V s1[2] + D s1[3]; S2 likewise
  int slot_angle[4];
};

template <class A>
inline row_weights<A> make_row_weights(const mosaic_pattern& pattern, int row_parity) noexcept {
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  row_weights<A> w;
  for (int j = 0; j < 4; ++j) {
    const int py = j < 2 ? row_parity : 1 - row_parity;
    w.slot_angle[j] = pattern.angles[py * 2 + j % 2] / 45;
  }
  // weight of angle k in S1 and S2
  const float in_s1[4] = {1, 0, -1, 0}, in_s2[4] = {0, 1, 0, -1};
  // term t (C, H, V, D) of a lane with parity p holds slot: C -> p, H -> 1 - p, V -> 2 + p, D -> 3
  // - p
  for (int t = 0; t < 4; ++t) {
    alignas(64) float a1[16], a2[16];
    for (int i = 0; i < n; ++i) {
      const int p = i % 2;
      const int slot = t == 0 ? p : (t == 1 ? 1 - p : (t == 2 ? 2 + p : 3 - p));
      a1[i] = in_s1[w.slot_angle[slot]];
      a2[i] = in_s2[w.slot_angle[slot]];
    }
    w.s1[t] = bf::load_aligned(a1);
    w.s2[t] = bf::load_aligned(a2);
  }
  return w;
}

// One vector of bilinear output at (x, y): u, c, d point at column x - 1 of the rows above,
// at and below (mirrored rows already chosen), readable for lanes + 2 samples.
template <class A, class T>
TRISTEREO_ALWAYS_INLINE void bilinear_block(const T* u, const T* c, const T* d, int x, int y,
                                            int count, const row_weights<A>& w,
                                            const polarization_plan& plan) noexcept {
  using bf = simd::batch<float, A>;
  const bf half(0.5f), quarter(0.25f);
  const bf C = simd::load_as_float<A>(c + 1);
  const bf H = (simd::load_as_float<A>(c) + simd::load_as_float<A>(c + 2)) * half;
  const bf V = (simd::load_as_float<A>(u + 1) + simd::load_as_float<A>(d + 1)) * half;
  const bf D = ((simd::load_as_float<A>(u) + simd::load_as_float<A>(d)) +
                (simd::load_as_float<A>(u + 2) + simd::load_as_float<A>(d + 2))) *
               quarter;
  // every product below is exact (weights are 0 or +-1), so the sums are too
  const bf s0 = ((C + H) + (V + D)) * half;
  const bf s1 = C * w.s1[0] + H * w.s1[1] + V * w.s1[2] + D * w.s1[3];
  const bf s2 = C * w.s2[0] + H * w.s2[1] + V * w.s2[2] + D * w.s2[3];
  polar_put_stokes<A>(plan, x, y, count, s0, s1, s2);
  if (plan.any_angle) {
    const auto odd = bf::load_aligned(polar_lane_parity) != bf(0.0f);
    const bf slot[4] = {simd::select(odd, H, C), simd::select(odd, C, H), simd::select(odd, D, V),
                        simd::select(odd, V, D)};
    for (int j = 0; j < 4; ++j) {
      const image_view<float>& a = plan.out.angle[w.slot_angle[j]];
      if (a.data) polar_put<A>(a.row(y) + x, slot[j], count);
    }
  }
}

inline int mosaic_mirror(int i, int n) noexcept {
  // period-2 mirror about the edge pixels: -1 -> 1, n -> n - 2 (n >= 2 even); lanes past the
  // row's end, whose results are dropped, read the last pixel
  if (i < 0) return -i;
  if (i == n) return n - 2;
  return i < n ? i : n - 1;
}

template <class A, class T>
inline void bilinear_row(image_view<const T> raw, int y, const row_weights<A>& w,
                         const polarization_plan& plan) noexcept {
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  const int width = raw.width;
  const T* up = raw.row(mosaic_mirror(y - 1, raw.height));
  const T* cur = raw.row(y);
  const T* down = raw.row(mosaic_mirror(y + 1, raw.height));
  for (int x = 0; x < width; x += n) {
    const int count = width - x < n ? width - x : n;
    if (x >= 1 && x + n + 1 <= width) {
      bilinear_block<A, T>(up + x - 1, cur + x - 1, down + x - 1, x, y, count, w, plan);
    } else {
      // the first and the last vectors: the mirrored neighbourhood, gathered
      T bu[n + 2], bc[n + 2], bd[n + 2];
      for (int i = 0; i < n + 2; ++i) {
        const int xx = mosaic_mirror(x - 1 + i, width);
        bu[i] = up[xx];
        bc[i] = cur[xx];
        bd[i] = down[xx];
      }
      bilinear_block<A, T>(bu, bc, bd, x, y, count, w, plan);
    }
  }
}

template <class A, class T>
inline void superpixel_row(image_view<const T> raw, int y, const mosaic_pattern& pattern,
                           const polarization_plan& plan) noexcept {
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  const int width = raw.width / 2;
  int position[4];  // position (py * 2 + px) in the superpixel of angle k
  for (int p = 0; p < 4; ++p) position[pattern.angles[p] / 45] = p;
  for (int x = 0; x < width; x += n) {
    const int count = width - x < n ? width - x : n;
    T q[4][n];
    for (int p = 0; p < 4; ++p) {
      const T* r = raw.row(2 * y + p / 2) + p % 2;
      for (int i = 0; i < count; ++i) q[p][i] = r[2 * (x + i)];
      for (int i = count; i < n; ++i) q[p][i] = 0;
    }
    bf in[4];
    for (int k = 0; k < 4; ++k) in[k] = simd::load_as_float<A>(q[position[k]]);
    const bf s0 = ((in[0] + in[1]) + (in[2] + in[3])) * bf(0.5f);
    polar_put_stokes<A>(plan, x, y, count, s0, in[0] - in[2], in[1] - in[3]);
    for (int k = 0; k < 4; ++k)
      if (plan.out.angle[k].data) polar_put<A>(plan.out.angle[k].row(y) + x, in[k], count);
  }
}

inline constexpr int polarization_rows_per_task = 16;

}  // namespace detail

// Demosaics a raw mosaic (uint8 or uint16 samples) and writes the requested products. Nothing is
// written when the status is not ok. Rows are spread over the executor in bands of 16; no memory
// is taken.
template <class A = simd::default_arch, class T, class Executor = serial_executor>
inline status demosaic(image_view<const T> raw, const mosaic_format& format, demosaic_mode mode,
                       const polarization_images& out, Executor&& executor = Executor{}) noexcept {
  if (status s = check_demosaic_mode(mode); !s) return s;
  if (status s = check_mosaic(raw, format); !s) return s;
  const int w = demosaiced_width(raw.width, mode), h = demosaiced_height(raw.height, mode);
  detail::polarization_plan plan;
  if (status s = detail::make_polarization_plan(out, w, h, format.bits, plan); !s) return s;
  const int tasks =
      (h + detail::polarization_rows_per_task - 1) / detail::polarization_rows_per_task;
  if (mode == demosaic_mode::bilinear) {
    const detail::row_weights<A> weights[2] = {detail::make_row_weights<A>(format.pattern, 0),
                                               detail::make_row_weights<A>(format.pattern, 1)};
    executor.parallel_for(tasks, [&](int t) {
      const int end = (t + 1) * detail::polarization_rows_per_task < h
                          ? (t + 1) * detail::polarization_rows_per_task
                          : h;
      for (int y = t * detail::polarization_rows_per_task; y < end; ++y)
        detail::bilinear_row<A, T>(raw, y, weights[y % 2], plan);
    });
  } else {
    executor.parallel_for(tasks, [&](int t) {
      const int end = (t + 1) * detail::polarization_rows_per_task < h
                          ? (t + 1) * detail::polarization_rows_per_task
                          : h;
      for (int y = t * detail::polarization_rows_per_task; y < end; ++y)
        detail::superpixel_row<A, T>(raw, y, format.pattern, plan);
    });
  }
  return {};
}
template <class A = simd::default_arch, class T, class Executor = serial_executor,
          class = std::enable_if_t<!std::is_const<T>::value>>
inline status demosaic(image_view<T> raw, const mosaic_format& format, demosaic_mode mode,
                       const polarization_images& out, Executor&& executor = Executor{}) noexcept {
  return demosaic<A>(image_view<const T>(raw), format, mode, out, std::forward<Executor>(executor));
}

// The Stokes products of four intensity images of one size (any source). bits: the sample
// depth for the 8-bit intensity, 8..16. The angle outputs of `out` must be empty.
template <class A = simd::default_arch>
inline status stokes(const angle_images& in, int bits, const polarization_images& out) noexcept {
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  for (const auto& a : in.angle) {
    if (status s =
            check_view(a, "stokes: empty intensity image", "stokes: stride smaller than width");
        !s)
      return s;
    if (!a.same_size(in.angle[0]))
      return {errc::size_mismatch, "stokes: intensity images differ in size"};
  }
  if (bits < 8 || bits > 16)
    return {errc::bad_parameter, "stokes: significant bits must be 8 to 16"};
  for (const auto& a : out.angle)
    if (a.data) return {errc::bad_parameter, "stokes: angle outputs are the inputs"};
  const int w = in.angle[0].width, h = in.angle[0].height;
  detail::polarization_plan plan;
  if (status s = detail::make_polarization_plan(out, w, h, bits, plan); !s) return s;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; x += n) {
      const int count = w - x < n ? w - x : n;
      bf v[4];
      for (int k = 0; k < 4; ++k) {
        const float* p = in.angle[k].row(y) + x;
        if (count == n) {
          v[k] = bf::load_unaligned(p);
        } else {
          alignas(64) float t[n] = {};
          std::memcpy(t, p, sizeof(float) * static_cast<std::size_t>(count));
          v[k] = bf::load_aligned(t);
        }
      }
      detail::polar_put_stokes<A>(plan, x, y, count, ((v[0] + v[1]) + (v[2] + v[3])) * bf(0.5f),
                                  v[0] - v[2], v[1] - v[3]);
    }
  return {};
}

TRISTEREO_NAMESPACE_END
