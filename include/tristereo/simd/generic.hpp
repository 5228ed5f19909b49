// The generic fallbacks: every kernel of ops.hpp for any arch (lanes-sized arrays and xsimd's
// own operations), and what all arches share: the iota tables and the correctly rounded
// exact_sqrt / exact_div (with their neon64 branch). ops.hpp includes this file after the ISA
// files, as xsimd does: the generic min_broadcast calls reduce_min<A>(x, A{}) unqualified, and
// ADL on xsimd's types does not look in simd::kernel, so every arch's reduce_min must be
// declared before it.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "compat.hpp"

#if XSIMD_WITH_NEON
#include <arm_neon.h>
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {
namespace kernel {
using xsimd::generic;
using xsimd::kernel::requires_arch;

// lane i holds i (at most 64 lanes: uint8 on AVX-512)
alignas(64) inline constexpr std::uint8_t iota_u8[64] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21,
    22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32, 33, 34, 35, 36, 37, 38, 39, 40, 41, 42, 43,
    44, 45, 46, 47, 48, 49, 50, 51, 52, 53, 54, 55, 56, 57, 58, 59, 60, 61, 62, 63};
alignas(64) inline constexpr std::uint16_t iota_u16[32] = {
    0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13, 14, 15,
    16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31};

// Float square root and division, correctly rounded (IEEE) on every arch: xsimd's own, except
// on neon64, where xsimd 8.1 uses ARMv7's reciprocal estimates refined by two Newton steps (an
// ulp off for about a third of the inputs; found under qemu by the polarization and wire tests)
// and AArch64 has the exact instructions. The generic fallbacks below use these too, so they
// are exact on every arch. (xsimd's kernels cannot be overloaded from outside: its operators
// bind them where they are defined.)
template <class A>
inline batch<float, A> exact_sqrt(const batch<float, A>& x) noexcept {
#if XSIMD_WITH_NEON64
  if constexpr (std::is_base_of<xsimd::neon64, A>::value) return vsqrtq_f32(x);
#endif
  return xsimd::sqrt(x);
}
template <class A>
inline batch<float, A> exact_div(const batch<float, A>& a, const batch<float, A>& b) noexcept {
#if XSIMD_WITH_NEON64
  if constexpr (std::is_base_of<xsimd::neon64, A>::value) return vdivq_f32(a, b);
#endif
  return a / b;
}

// ---------------------------------------------------------------- generic fallbacks
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x,
                                        requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  x.store_aligned(v);
  for (auto& b : v) b = static_cast<std::uint8_t>(__builtin_popcount(b));
  return batch<std::uint8_t, A>::load_aligned(v);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x, requires_arch<generic>) noexcept {
  alignas(64) std::uint16_t v[lanes<std::uint16_t, A>()];
  x.store_aligned(v);
  std::uint16_t m = v[0];
  for (auto e : v) m = e < m ? e : m;
  return m;
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value,
                      requires_arch<generic>) noexcept {
  alignas(64) std::uint16_t v[lanes<std::uint16_t, A>()];
  x.store_aligned(v);
  for (int i = 0; i < static_cast<int>(lanes<std::uint16_t, A>()); ++i)
    if (v[i] == value) return i;
  return -1;
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p, requires_arch<generic>) noexcept {
  alignas(64) std::uint16_t v[lanes<std::uint16_t, A>()];
  for (std::size_t i = 0; i < lanes<std::uint16_t, A>(); ++i) v[i] = p[i];
  return batch<std::uint16_t, A>::load_aligned(v);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev,
                                              const batch<std::uint16_t, A>& cur,
                                              requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint16_t, A>();
  alignas(64) std::uint16_t v[2 * n];
  prev.store_aligned(v);
  cur.store_aligned(v + n);
  return batch<std::uint16_t, A>::load_unaligned(v + n - 1);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur,
                                             const batch<std::uint16_t, A>& next,
                                             requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint16_t, A>();
  alignas(64) std::uint16_t v[2 * n];
  cur.store_aligned(v);
  next.store_aligned(v + n);
  return batch<std::uint16_t, A>::load_unaligned(v + 1);
}

template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x, requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  x.store_aligned(v);
  std::uint8_t m = v[0];
  for (auto e : v) m = e < m ? e : m;
  return m;
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev,
                                             const batch<std::uint8_t, A>& cur,
                                             requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t v[2 * n];
  prev.store_aligned(v);
  cur.store_aligned(v + n);
  return batch<std::uint8_t, A>::load_unaligned(v + n - 1);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur,
                                            const batch<std::uint8_t, A>& next,
                                            requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t v[2 * n];
  cur.store_aligned(v);
  next.store_aligned(v + n);
  return batch<std::uint8_t, A>::load_unaligned(v + 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x,
                                         requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  x.store_aligned(v);
  return load_widen<A>(v, generic{});
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x,
                                          requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  x.store_aligned(v);
  return load_widen<A>(v + lanes<std::uint16_t, A>(), generic{});
}

template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a,
                                               const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w,
                                               requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t x[n], y[n], z[n];
  a.store_aligned(x);
  b.store_aligned(y);
  w.store_aligned(z);
  for (std::size_t i = 0; i < n; ++i)
    x[i] = static_cast<std::uint8_t>((z[i] * x[i] + (64 - z[i]) * y[i] + 32) >> 6);
  return batch<std::uint8_t, A>::load_aligned(x);
}

template <class A>
inline batch<std::uint8_t, A> lookup256(const std::uint8_t* table,
                                        const batch<std::uint8_t, A>& index,
                                        requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  index.store_aligned(v);
  for (auto& e : v) e = table[e];
  return batch<std::uint8_t, A>::load_aligned(v);
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a,
                                      const batch<std::uint8_t, A>& b,
                                      requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t x[n], y[n];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<std::uint8_t>((x[i] + y[i] + 1) >> 1);
  return batch<std::uint8_t, A>::load_aligned(x);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a,
                                             const batch<std::uint8_t, A>& b,
                                             requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t x[n], y[n], z[n];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t i = 0; i < n / 2; ++i) {
    z[2 * i] = x[i];
    z[2 * i + 1] = y[i];
  }
  return batch<std::uint8_t, A>::load_aligned(z);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b,
                       batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high,
                       requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint16_t, A>();
  alignas(64) std::uint16_t x[n], y[n], z[2 * n];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t i = 0; i < n; ++i) {
    z[2 * i] = x[i];
    z[2 * i + 1] = y[i];
  }
  low = batch<std::uint16_t, A>::load_aligned(z);
  high = batch<std::uint16_t, A>::load_aligned(z + n);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo,
                                     const batch<std::uint16_t, A>& hi,
                                     requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint16_t, A>();
  alignas(64) std::uint16_t x[2 * n];
  alignas(64) std::uint8_t z[2 * n];
  lo.store_aligned(x);
  hi.store_aligned(x + n);
  for (std::size_t i = 0; i < 2 * n; ++i) z[i] = static_cast<std::uint8_t>(x[i] > 255 ? 255 : x[i]);
  return batch<std::uint8_t, A>::load_aligned(z);
}

// (wires) float min, max and sqrt: xsimd's own everywhere but AVX-512, where its plain
// _mm512_{min,max,sqrt}_ps pass _mm512_undefined_ps and GCC 12 flags maybe-uninitialized.
template <class A>
inline batch<float, A> min_f32(const batch<float, A>& a, const batch<float, A>& b,
                               requires_arch<generic>) noexcept {
  return xsimd::min(a, b);
}
template <class A>
inline batch<float, A> max_f32(const batch<float, A>& a, const batch<float, A>& b,
                               requires_arch<generic>) noexcept {
  return xsimd::max(a, b);
}
template <class A>
inline batch<float, A> sqrt_f32(const batch<float, A>& x, requires_arch<generic>) noexcept {
  return exact_sqrt<A>(x);
}

// select: xsimd's own everywhere but AVX-512BW's 8- and 16-bit lanes (see compat.hpp: at -O0
// GCC's _mm512_mask_blend_epi8/16 are macros that cast xsimd's batch straight to a vector type).
template <class T, class A>
inline batch<T, A> select(const batch_bool<T, A>& c, const batch<T, A>& a, const batch<T, A>& b,
                          requires_arch<generic>) noexcept {
  return xsimd::select(c, a, b);
}
// sadd, ssub: xsimd's own but on AVX-512BW, whose 8- and 16-bit ones have a dead branch that
// instantiates xsimd's select there (the same trap).
template <class T, class A>
inline batch<T, A> sadd(const batch<T, A>& a, const batch<T, A>& b,
                        requires_arch<generic>) noexcept {
  return xsimd::sadd(a, b);
}
template <class T, class A>
inline batch<T, A> ssub(const batch<T, A>& a, const batch<T, A>& b,
                        requires_arch<generic>) noexcept {
  return xsimd::ssub(a, b);
}

// ---------------------------------------------------------------- float conversion (polarization)
// load_as_float: lanes<float, A>() unsigned samples, zero-extended and converted to float (exact:
// every uint16 is a float). store_as_u8: truncates each float lane to an integer, saturates it to
// [0, 255] and stores lanes<float, A>() bytes. The lanes must lie in the int32 range (NaN gives 0).
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p, requires_arch<generic>) noexcept {
  alignas(64) float v[lanes<float, A>()];
  for (std::size_t i = 0; i < lanes<float, A>(); ++i) v[i] = static_cast<float>(p[i]);
  return batch<float, A>::load_aligned(v);
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<generic>) noexcept {
  alignas(64) float v[lanes<float, A>()];
  for (std::size_t i = 0; i < lanes<float, A>(); ++i) v[i] = static_cast<float>(p[i]);
  return batch<float, A>::load_aligned(v);
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x,
                        requires_arch<generic>) noexcept {
  alignas(64) float v[lanes<float, A>()];
  x.store_aligned(v);
  for (std::size_t i = 0; i < lanes<float, A>(); ++i)
    p[i] =
        !(v[i] >= 1.0f) ? 0 : (v[i] >= 255.0f ? 255 : static_cast<std::uint8_t>(v[i]));  // NaN: 0
}
// sqrt, min, max and floor of float lanes: xsimd's own (sqrt: exact_sqrt), except on AVX-512, where
// xsimd's intrinsics pass _mm512_undefined_ps and GCC 12 warns (-Wmaybe-uninitialized): maskz forms
// there.
template <class A>
inline batch<float, A> sqrt_f(const batch<float, A>& x, requires_arch<generic>) noexcept {
  return exact_sqrt<A>(x);
}
template <class A>
inline batch<float, A> min_f(const batch<float, A>& a, const batch<float, A>& b,
                             requires_arch<generic>) noexcept {
  return xsimd::min(a, b);
}
template <class A>
inline batch<float, A> max_f(const batch<float, A>& a, const batch<float, A>& b,
                             requires_arch<generic>) noexcept {
  return xsimd::max(a, b);
}
template <class A>
inline batch<float, A> floor_f(const batch<float, A>& x, requires_arch<generic>) noexcept {
  return xsimd::floor(x);
}
// min_broadcast elsewhere: the scalar minimum, broadcast (after every arch's reduce_min)
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x,
                                             requires_arch<generic>) noexcept {
  return batch<std::uint16_t, A>(reduce_min<A>(x, A{}));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x,
                                            requires_arch<generic>) noexcept {
  return batch<std::uint8_t, A>(reduce_min<A>(x, A{}));
}
}  // namespace kernel
}  // namespace simd
TRISTEREO_NAMESPACE_END
