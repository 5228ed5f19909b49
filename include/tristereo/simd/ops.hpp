// Operations xsimd 8.1 lacks, added the xsimd way: a public function forwarding to kernels
// overloaded on xsimd::kernel::requires_arch<X>, with a generic fallback that works for any
// arch. Overload resolution picks the most derived tag the arch inherits from. Note that
// avx/avx2 do not inherit from the SSE tags, so each family has its own overloads.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "compat.hpp"

#if XSIMD_WITH_SSE2
#include <immintrin.h>
#endif
#if XSIMD_WITH_NEON
#include <arm_neon.h>
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {

namespace kernel {
using xsimd::kernel::requires_arch;
using xsimd::generic;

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
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x, requires_arch<generic>) noexcept {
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
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value, requires_arch<generic>) noexcept {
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
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev, const batch<std::uint16_t, A>& cur,
                                              requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint16_t, A>();
  alignas(64) std::uint16_t v[2 * n];
  prev.store_aligned(v);
  cur.store_aligned(v + n);
  return batch<std::uint16_t, A>::load_unaligned(v + n - 1);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur, const batch<std::uint16_t, A>& next,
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
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev, const batch<std::uint8_t, A>& cur,
                                             requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t v[2 * n];
  prev.store_aligned(v);
  cur.store_aligned(v + n);
  return batch<std::uint8_t, A>::load_unaligned(v + n - 1);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur, const batch<std::uint8_t, A>& next,
                                            requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t v[2 * n];
  cur.store_aligned(v);
  next.store_aligned(v + n);
  return batch<std::uint8_t, A>::load_unaligned(v + 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x, requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  x.store_aligned(v);
  return load_widen<A>(v, generic{});
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x, requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  x.store_aligned(v);
  return load_widen<A>(v + lanes<std::uint16_t, A>(), generic{});
}

template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w, requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t x[n], y[n], z[n];
  a.store_aligned(x);
  b.store_aligned(y);
  w.store_aligned(z);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<std::uint8_t>((z[i] * x[i] + (64 - z[i]) * y[i] + 32) >> 6);
  return batch<std::uint8_t, A>::load_aligned(x);
}

template <class A>
inline batch<std::uint8_t, A> lookup256(const std::uint8_t* table, const batch<std::uint8_t, A>& index,
                                        requires_arch<generic>) noexcept {
  alignas(64) std::uint8_t v[lanes<std::uint8_t, A>()];
  index.store_aligned(v);
  for (auto& e : v) e = table[e];
  return batch<std::uint8_t, A>::load_aligned(v);
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                      requires_arch<generic>) noexcept {
  constexpr std::size_t n = lanes<std::uint8_t, A>();
  alignas(64) std::uint8_t x[n], y[n];
  a.store_aligned(x);
  b.store_aligned(y);
  for (std::size_t i = 0; i < n; ++i) x[i] = static_cast<std::uint8_t>((x[i] + y[i] + 1) >> 1);
  return batch<std::uint8_t, A>::load_aligned(x);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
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
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b, batch<std::uint16_t, A>& low,
                       batch<std::uint16_t, A>& high, requires_arch<generic>) noexcept {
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
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo, const batch<std::uint16_t, A>& hi,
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
inline batch<float, A> min_f32(const batch<float, A>& a, const batch<float, A>& b, requires_arch<generic>) noexcept {
  return xsimd::min(a, b);
}
template <class A>
inline batch<float, A> max_f32(const batch<float, A>& a, const batch<float, A>& b, requires_arch<generic>) noexcept {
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
inline batch<T, A> sadd(const batch<T, A>& a, const batch<T, A>& b, requires_arch<generic>) noexcept {
  return xsimd::sadd(a, b);
}
template <class T, class A>
inline batch<T, A> ssub(const batch<T, A>& a, const batch<T, A>& b, requires_arch<generic>) noexcept {
  return xsimd::ssub(a, b);
}

// ---------------------------------------------------------------- SSE4.1 / SSE4.2
#if XSIMD_WITH_SSE4_1
inline __m128i popcount8_128(__m128i x) noexcept {
  const __m128i lut = _mm_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
  const __m128i low = _mm_set1_epi8(0x0f);
  const __m128i lo = _mm_shuffle_epi8(lut, _mm_and_si128(x, low));
  const __m128i hi = _mm_shuffle_epi8(lut, _mm_and_si128(_mm_srli_epi16(x, 4), low));
  return _mm_add_epi8(lo, hi);
}
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  return popcount8_128(x);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  return static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(x)));
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value, requires_arch<xsimd::sse4_1>) noexcept {
  const int m = _mm_movemask_epi8(_mm_cmpeq_epi16(x, _mm_set1_epi16(static_cast<short>(value))));
  return m == 0 ? -1 : __builtin_ctz(static_cast<unsigned>(m)) / 2;
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p, requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_cvtepu8_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev, const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(cur, prev, 14);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur, const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(next, cur, 2);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  // the smaller byte of every 16-bit lane, then the 16-bit horizontal minimum
  const __m128i m = _mm_min_epu8(x, _mm_srli_epi16(x, 8));
  return static_cast<std::uint8_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(_mm_and_si128(m, _mm_set1_epi16(0xff)))));
}
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_shuffle_epi8(_mm_minpos_epu16(x), _mm_set1_epi16(0x0100));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  const __m128i m = _mm_min_epu8(x, _mm_srli_epi16(x, 8));
  return _mm_shuffle_epi8(_mm_minpos_epu16(_mm_and_si128(m, _mm_set1_epi16(0xff))), _mm_setzero_si128());
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev, const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(cur, prev, 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur, const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(next, cur, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_cvtepu8_epi16(x);
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_unpackhi_epi8(x, _mm_setzero_si128());
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w, requires_arch<xsimd::sse4_1>) noexcept {
  // (a, b) byte pairs times (w, 64 - w) pairs, summed into 16 bits by maddubs; unpack and pack
  // are both per 128-bit lane, so the order comes back as it was
  const __m128i v = _mm_sub_epi8(_mm_set1_epi8(64), w);
  const __m128i round = _mm_set1_epi16(32);
  const __m128i lo = _mm_maddubs_epi16(_mm_unpacklo_epi8(a, b), _mm_unpacklo_epi8(w, v));
  const __m128i hi = _mm_maddubs_epi16(_mm_unpackhi_epi8(a, b), _mm_unpackhi_epi8(w, v));
  return _mm_packus_epi16(_mm_srli_epi16(_mm_add_epi16(lo, round), 6), _mm_srli_epi16(_mm_add_epi16(hi, round), 6));
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_avg_epu8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_unpacklo_epi8(a, b);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b, batch<std::uint16_t, A>& low,
                       batch<std::uint16_t, A>& high, requires_arch<xsimd::sse4_1>) noexcept {
  low = _mm_unpacklo_epi16(a, b);
  high = _mm_unpackhi_epi16(a, b);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo, const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_packus_epi16(_mm_min_epu16(lo, _mm_set1_epi16(255)), _mm_min_epu16(hi, _mm_set1_epi16(255)));
}
#endif

// ---------------------------------------------------------------- AVX2
#if XSIMD_WITH_AVX2
inline __m256i popcount8_256(__m256i x) noexcept {
  const __m256i lut = _mm256_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4,  //
                                       0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4);
  const __m256i low = _mm256_set1_epi8(0x0f);
  const __m256i lo = _mm256_shuffle_epi8(lut, _mm256_and_si256(x, low));
  const __m256i hi = _mm256_shuffle_epi8(lut, _mm256_and_si256(_mm256_srli_epi16(x, 4), low));
  return _mm256_add_epi8(lo, hi);
}
inline std::uint16_t reduce_min_256(__m256i x) noexcept {
  const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  return static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(m)));
}
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  return popcount8_256(x);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  return reduce_min_256(x);
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value, requires_arch<xsimd::avx2>) noexcept {
  const unsigned m = static_cast<unsigned>(
      _mm256_movemask_epi8(_mm256_cmpeq_epi16(x, _mm256_set1_epi16(static_cast<short>(value)))));
  return m == 0 ? -1 : __builtin_ctz(m) / 2;
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev, const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::avx2>) noexcept {
  // [prev.hi, cur.lo] then a per-128-bit-lane byte align gives [prev[15], cur[0..14]]
  return _mm256_alignr_epi8(cur, _mm256_permute2x128_si256(prev, cur, 0x21), 14);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur, const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::avx2>) noexcept {
  return _mm256_alignr_epi8(_mm256_permute2x128_si256(cur, next, 0x21), cur, 2);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  const __m128i m = _mm_min_epu8(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  const __m128i n = _mm_min_epu8(m, _mm_srli_epi16(m, 8));
  return static_cast<std::uint8_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(_mm_and_si128(n, _mm_set1_epi16(0xff)))));
}
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  return _mm256_broadcastw_epi16(_mm_minpos_epu16(m));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  const __m128i m = _mm_min_epu8(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  const __m128i n = _mm_min_epu8(m, _mm_srli_epi16(m, 8));
  return _mm256_broadcastb_epi8(_mm_minpos_epu16(_mm_and_si128(n, _mm_set1_epi16(0xff))));
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev, const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::avx2>) noexcept {
  return _mm256_alignr_epi8(cur, _mm256_permute2x128_si256(prev, cur, 0x21), 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur, const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::avx2>) noexcept {
  return _mm256_alignr_epi8(_mm256_permute2x128_si256(cur, next, 0x21), cur, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepu8_epi16(_mm256_castsi256_si128(x));
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepu8_epi16(_mm256_extracti128_si256(x, 1));
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w, requires_arch<xsimd::avx2>) noexcept {
  const __m256i v = _mm256_sub_epi8(_mm256_set1_epi8(64), w);
  const __m256i round = _mm256_set1_epi16(32);
  const __m256i lo = _mm256_maddubs_epi16(_mm256_unpacklo_epi8(a, b), _mm256_unpacklo_epi8(w, v));
  const __m256i hi = _mm256_maddubs_epi16(_mm256_unpackhi_epi8(a, b), _mm256_unpackhi_epi8(w, v));
  return _mm256_packus_epi16(_mm256_srli_epi16(_mm256_add_epi16(lo, round), 6),
                             _mm256_srli_epi16(_mm256_add_epi16(hi, round), 6));
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::avx2>) noexcept {
  return _mm256_avg_epu8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::avx2>) noexcept {
  // unpack works within 128-bit lanes: first bring qwords 0 and 1 to the bottom of each lane
  const __m256i x = _mm256_permute4x64_epi64(a, _MM_SHUFFLE(3, 1, 2, 0));
  const __m256i y = _mm256_permute4x64_epi64(b, _MM_SHUFFLE(3, 1, 2, 0));
  return _mm256_unpacklo_epi8(x, y);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b, batch<std::uint16_t, A>& low,
                       batch<std::uint16_t, A>& high, requires_arch<xsimd::avx2>) noexcept {
  const __m256i x = _mm256_permute4x64_epi64(a, _MM_SHUFFLE(3, 1, 2, 0));
  const __m256i y = _mm256_permute4x64_epi64(b, _MM_SHUFFLE(3, 1, 2, 0));
  low = _mm256_unpacklo_epi16(x, y);
  high = _mm256_unpackhi_epi16(x, y);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo, const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::avx2>) noexcept {
  const __m256i cap = _mm256_set1_epi16(255);
  const __m256i p = _mm256_packus_epi16(_mm256_min_epu16(lo, cap), _mm256_min_epu16(hi, cap));
  return _mm256_permute4x64_epi64(p, _MM_SHUFFLE(3, 1, 2, 0));  // packus interleaves the lanes
}
#endif

// ---------------------------------------------------------------- AVX-512BW
// (maskz forms where GCC 12 would warn that the plain intrinsic reads _mm512_undefined)
#if XSIMD_WITH_AVX512BW
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
#if defined(__AVX512BITALG__)
  return _mm512_popcnt_epi8(x);
#else
  const __m512i lut = _mm512_maskz_broadcast_i32x4(0xffff, _mm_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4));
  const __m512i low = _mm512_set1_epi8(0x0f);
  const __m512i lo = _mm512_shuffle_epi8(lut, _mm512_and_si512(x, low));
  const __m512i hi = _mm512_shuffle_epi8(lut, _mm512_and_si512(_mm512_srli_epi16(x, 4), low));
  return _mm512_add_epi8(lo, hi);
#endif
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
  // (the maskz forms: the plain cast and extract make GCC 12 warn about _mm256_undefined_si256)
  const __m256i m = _mm256_min_epu16(_mm512_maskz_extracti64x4_epi64(0xff, x, 0), _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  return static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(n)));
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value, requires_arch<xsimd::avx512bw>) noexcept {
  const __mmask32 m = _mm512_cmpeq_epi16_mask(x, _mm512_set1_epi16(static_cast<short>(value)));
  return m == 0 ? -1 : __builtin_ctz(static_cast<unsigned>(m));
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p, requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev, const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::avx512bw>) noexcept {
  // index 31 picks prev[31]; 32 + i picks cur[i]
  const __m512i idx = _mm512_set_epi16(62, 61, 60, 59, 58, 57, 56, 55, 54, 53, 52, 51, 50, 49, 48, 47,  //
                                       46, 45, 44, 43, 42, 41, 40, 39, 38, 37, 36, 35, 34, 33, 32, 31);
  return _mm512_permutex2var_epi16(prev, idx, cur);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur, const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i idx = _mm512_set_epi16(32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17,  //
                                       16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
  return _mm512_permutex2var_epi16(cur, idx, next);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
  const __m256i m = _mm256_min_epu8(_mm512_maskz_extracti64x4_epi64(0xff, x, 0), _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu8(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  const __m128i o = _mm_min_epu8(n, _mm_srli_epi16(n, 8));
  return static_cast<std::uint8_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(_mm_and_si128(o, _mm_set1_epi16(0xff)))));
}
// (the minimum stays in a vector register: no round trip through a general register)
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
  const __m256i m = _mm256_min_epu16(_mm512_maskz_extracti64x4_epi64(0xff, x, 0), _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  return _mm512_maskz_broadcastw_epi16(~__mmask32{0}, _mm_minpos_epu16(n));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
  const __m256i m = _mm256_min_epu8(_mm512_maskz_extracti64x4_epi64(0xff, x, 0), _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu8(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  const __m128i o = _mm_min_epu8(n, _mm_srli_epi16(n, 8));
  return _mm512_maskz_broadcastb_epi8(~__mmask64{0}, _mm_minpos_epu16(_mm_and_si128(o, _mm_set1_epi16(0xff))));
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev, const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  // [prev's last 128 bits, cur's first 384], then a byte align within each 128-bit lane
  return _mm512_alignr_epi8(cur, _mm512_maskz_alignr_epi64(0xff, cur, prev, 6), 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur, const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_alignr_epi8(_mm512_maskz_alignr_epi64(0xff, next, cur, 2), cur, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_cvtepu8_epi16(_mm512_maskz_extracti64x4_epi64(0xff, x, 0));
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x, requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_cvtepu8_epi16(_mm512_maskz_extracti64x4_epi64(0xff, x, 1));
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w, requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i v = _mm512_sub_epi8(_mm512_set1_epi8(64), w);
  const __m512i round = _mm512_set1_epi16(32);
  const __m512i lo = _mm512_maddubs_epi16(_mm512_unpacklo_epi8(a, b), _mm512_unpacklo_epi8(w, v));
  const __m512i hi = _mm512_maddubs_epi16(_mm512_unpackhi_epi8(a, b), _mm512_unpackhi_epi8(w, v));
  return _mm512_packus_epi16(_mm512_srli_epi16(_mm512_add_epi16(lo, round), 6),
                             _mm512_srli_epi16(_mm512_add_epi16(hi, round), 6));
}
#if defined(__AVX512VBMI__)
template <class A>
inline batch<std::uint8_t, A> lookup256(const std::uint8_t* table, const batch<std::uint8_t, A>& index,
                                        requires_arch<xsimd::avx512bw>) noexcept {
  // two 128-entry byte permutes; the index's top bit picks between them
  const auto part = [table](int k) { return _mm512_loadu_si512(table + 64 * k); };
  const __m512i low = _mm512_permutex2var_epi8(part(0), index, part(1));
  const __m512i high = _mm512_permutex2var_epi8(part(2), index, part(3));
  return _mm512_mask_blend_epi8(_mm512_movepi8_mask(index), low, high);
}
#endif
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_avg_epu8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i order = _mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0);  // qword i to the bottom of lane i
  return _mm512_unpacklo_epi8(_mm512_maskz_permutexvar_epi64(0xff, order, a), _mm512_maskz_permutexvar_epi64(0xff, order, b));
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b, batch<std::uint16_t, A>& low,
                       batch<std::uint16_t, A>& high, requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i order = _mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0);  // qwords i and i + 4 to lane i
  const __m512i x = _mm512_maskz_permutexvar_epi64(0xff, order, a), y = _mm512_maskz_permutexvar_epi64(0xff, order, b);
  low = _mm512_unpacklo_epi16(x, y);
  high = _mm512_unpackhi_epi16(x, y);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo, const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i cap = _mm512_set1_epi16(255);
  const __m512i p = _mm512_packus_epi16(_mm512_min_epu16(lo, cap), _mm512_min_epu16(hi, cap));
  return _mm512_maskz_permutexvar_epi64(0xff, _mm512_set_epi64(7, 5, 3, 1, 6, 4, 2, 0), p);
}
// (wires) the maskz forms of float min, max and sqrt (see the generic ones)
template <class A>
inline batch<float, A> min_f32(const batch<float, A>& a, const batch<float, A>& b, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_min_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> max_f32(const batch<float, A>& a, const batch<float, A>& b, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_max_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> sqrt_f32(const batch<float, A>& x, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_sqrt_ps(0xffff, x);
}
// The blend xsimd's select uses (the same vpblendmb / vpblendmw), given plain __m512i and
// __mmask operands: at -O0 GCC 12 defines these two intrinsics as macros whose C casts cannot
// convert an xsimd batch (the -O0 trap in compat.hpp). Wider lanes: xsimd's.
template <class T, class A>
inline batch<T, A> select(const batch_bool<T, A>& c, const batch<T, A>& a, const batch<T, A>& b,
                          requires_arch<xsimd::avx512bw>) noexcept {
  if constexpr (std::is_integral<T>::value && sizeof(T) == 1) {
    const __mmask64 m = c;
    const __m512i t = a, f = b;
    return _mm512_mask_blend_epi8(m, f, t);
  } else if constexpr (std::is_integral<T>::value && sizeof(T) == 2) {
    const __mmask32 m = c;
    const __m512i t = a, f = b;
    return _mm512_mask_blend_epi16(m, f, t);
  } else {
    return xsimd::select(c, a, b);
  }
}
// xsimd 8.1's avx512bw sadd / ssub pick the 8- and 16-bit instruction with a plain switch whose
// default branch (avx512f's, built on select) is instantiated for every T: the same
// vpadds / vpaddus / vpsubs / vpsubus here, without that branch.
template <class T, class A>
inline batch<T, A> sadd(const batch<T, A>& a, const batch<T, A>& b, requires_arch<xsimd::avx512bw>) noexcept {
  if constexpr (std::is_integral<T>::value && sizeof(T) == 1)
    return std::is_signed<T>::value ? _mm512_adds_epi8(a, b) : _mm512_adds_epu8(a, b);
  else if constexpr (std::is_integral<T>::value && sizeof(T) == 2)
    return std::is_signed<T>::value ? _mm512_adds_epi16(a, b) : _mm512_adds_epu16(a, b);
  else
    return xsimd::sadd(a, b);
}
template <class T, class A>
inline batch<T, A> ssub(const batch<T, A>& a, const batch<T, A>& b, requires_arch<xsimd::avx512bw>) noexcept {
  if constexpr (std::is_integral<T>::value && sizeof(T) == 1)
    return std::is_signed<T>::value ? _mm512_subs_epi8(a, b) : _mm512_subs_epu8(a, b);
  else if constexpr (std::is_integral<T>::value && sizeof(T) == 2)
    return std::is_signed<T>::value ? _mm512_subs_epi16(a, b) : _mm512_subs_epu16(a, b);
  else
    return xsimd::ssub(a, b);
}
#endif

// ---------------------------------------------------------------- NEON (AArch64)
#if XSIMD_WITH_NEON64
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x, requires_arch<xsimd::neon64>) noexcept {
  return vcntq_u8(x);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x, requires_arch<xsimd::neon64>) noexcept {
  return vminvq_u16(x);
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p, requires_arch<xsimd::neon64>) noexcept {
  return vmovl_u8(vld1_u8(p));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev, const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::neon64>) noexcept {
  return vextq_u16(prev, cur, 7);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur, const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::neon64>) noexcept {
  return vextq_u16(cur, next, 1);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x, requires_arch<xsimd::neon64>) noexcept {
  return vminvq_u8(x);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev, const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::neon64>) noexcept {
  return vextq_u8(prev, cur, 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur, const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::neon64>) noexcept {
  return vextq_u8(cur, next, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x, requires_arch<xsimd::neon64>) noexcept {
  return vmovl_u8(vget_low_u8(x));
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x, requires_arch<xsimd::neon64>) noexcept {
  return vmovl_high_u8(x);
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w, requires_arch<xsimd::neon64>) noexcept {
  const uint8x16_t v = vsubq_u8(vdupq_n_u8(64), w);
  const uint16x8_t lo = vmlal_u8(vmull_u8(vget_low_u8(a), vget_low_u8(w)), vget_low_u8(b), vget_low_u8(v));
  const uint16x8_t hi = vmlal_high_u8(vmull_high_u8(a, w), b, v);
  return vcombine_u8(vrshrn_n_u16(lo, 6), vrshrn_n_u16(hi, 6));
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::neon64>) noexcept {
  return vrhaddq_u8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::neon64>) noexcept {
  return vzip1q_u8(a, b);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b, batch<std::uint16_t, A>& low,
                       batch<std::uint16_t, A>& high, requires_arch<xsimd::neon64>) noexcept {
  low = vzip1q_u16(a, b);
  high = vzip2q_u16(a, b);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo, const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::neon64>) noexcept {
  return vcombine_u8(vqmovn_u16(lo), vqmovn_u16(hi));
}
#endif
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
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x, requires_arch<generic>) noexcept {
  alignas(64) float v[lanes<float, A>()];
  x.store_aligned(v);
  for (std::size_t i = 0; i < lanes<float, A>(); ++i)
    p[i] = !(v[i] >= 1.0f) ? 0 : (v[i] >= 255.0f ? 255 : static_cast<std::uint8_t>(v[i]));  // NaN: 0
}
#if XSIMD_WITH_SSE4_1
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p, requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_cvtepi32_ps(_mm_cvtepu16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::sse4_1>) noexcept {
  std::int32_t four;
  std::memcpy(&four, p, sizeof four);
  return _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(four)));
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x, requires_arch<xsimd::sse4_1>) noexcept {
  const __m128i i = _mm_cvttps_epi32(x);  // out of range and NaN: INT_MIN, saturated to 0 below
  const __m128i w = _mm_packs_epi32(i, i);
  const std::int32_t four = _mm_cvtsi128_si32(_mm_packus_epi16(w, w));
  std::memcpy(p, &four, sizeof four);
}
#endif
#if XSIMD_WITH_AVX2
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepi32_ps(_mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepi32_ps(_mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x, requires_arch<xsimd::avx2>) noexcept {
  const __m256i i = _mm256_cvttps_epi32(x);
  const __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(i), _mm256_extracti128_si256(i, 1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_packus_epi16(w, w));
}
#endif
#if XSIMD_WITH_AVX512F
// (maskz forms: the plain conversions pass _mm512_undefined_*, which GCC 12 flags)
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p, requires_arch<xsimd::avx512f>) noexcept {
  const __m512i i = _mm512_maskz_cvtepu16_epi32(0xffff, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
  return _mm512_maskz_cvtepi32_ps(0xffff, i);
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::avx512f>) noexcept {
  const __m512i i = _mm512_maskz_cvtepu8_epi32(0xffff, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  return _mm512_maskz_cvtepi32_ps(0xffff, i);
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x, requires_arch<xsimd::avx512f>) noexcept {
  const __m512i i = _mm512_maskz_max_epi32(0xffff, _mm512_maskz_cvttps_epi32(0xffff, x), _mm512_setzero_si512());
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm512_maskz_cvtusepi32_epi8(0xffff, i));
}
#endif
// sqrt, min, max and floor of float lanes: xsimd's own (sqrt: exact_sqrt), except on AVX-512, where
// xsimd's intrinsics pass _mm512_undefined_ps and GCC 12 warns (-Wmaybe-uninitialized): maskz forms there.
template <class A>
inline batch<float, A> sqrt_f(const batch<float, A>& x, requires_arch<generic>) noexcept {
  return exact_sqrt<A>(x);
}
template <class A>
inline batch<float, A> min_f(const batch<float, A>& a, const batch<float, A>& b, requires_arch<generic>) noexcept {
  return xsimd::min(a, b);
}
template <class A>
inline batch<float, A> max_f(const batch<float, A>& a, const batch<float, A>& b, requires_arch<generic>) noexcept {
  return xsimd::max(a, b);
}
template <class A>
inline batch<float, A> floor_f(const batch<float, A>& x, requires_arch<generic>) noexcept {
  return xsimd::floor(x);
}
#if XSIMD_WITH_AVX512F
template <class A>
inline batch<float, A> sqrt_f(const batch<float, A>& x, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_sqrt_ps(0xffff, x);
}
template <class A>
inline batch<float, A> min_f(const batch<float, A>& a, const batch<float, A>& b, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_min_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> max_f(const batch<float, A>& a, const batch<float, A>& b, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_max_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> floor_f(const batch<float, A>& x, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_roundscale_ps(0xffff, x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}
#endif
#if XSIMD_WITH_NEON64
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p, requires_arch<xsimd::neon64>) noexcept {
  return vcvtq_f32_u32(vmovl_u16(vld1_u16(p)));
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::neon64>) noexcept {
  std::uint32_t four;
  std::memcpy(&four, p, sizeof four);
  return vcvtq_f32_u32(vmovl_u16(vget_low_u16(vmovl_u8(vreinterpret_u8_u32(vdup_n_u32(four))))));
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x, requires_arch<xsimd::neon64>) noexcept {
  const uint16x4_t w = vqmovun_s32(vcvtq_s32_f32(x));  // NaN converts to 0
  const std::uint32_t four = vget_lane_u32(vreinterpret_u32_u8(vqmovn_u16(vcombine_u16(w, w))), 0);
  std::memcpy(p, &four, sizeof four);
}
#endif
// min_broadcast elsewhere: the scalar minimum, broadcast (after every arch's reduce_min)
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x, requires_arch<generic>) noexcept {
  return batch<std::uint16_t, A>(reduce_min<A>(x, A{}));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x, requires_arch<generic>) noexcept {
  return batch<std::uint8_t, A>(reduce_min<A>(x, A{}));
}
}  // namespace kernel

// ---------------------------------------------------------------- public API

// Stores a whole aligned vector past the caches (a result that will not be read again soon:
// it saves the read-for-ownership of every line). Call stream_fence() after the last one.
template <class T, class A>
inline void store_stream(T* p, const batch<T, A>& v) noexcept {
#if XSIMD_WITH_AVX512BW
  if constexpr (std::is_base_of<xsimd::avx512f, A>::value) {
    _mm512_stream_si512(reinterpret_cast<__m512i*>(p), v);
    return;
  }
#endif
#if XSIMD_WITH_AVX2
  if constexpr (std::is_base_of<xsimd::avx, A>::value) {
    _mm256_stream_si256(reinterpret_cast<__m256i*>(p), v);
    return;
  }
#endif
#if XSIMD_WITH_SSE2
  if constexpr (std::is_base_of<xsimd::sse2, A>::value) {
    _mm_stream_si128(reinterpret_cast<__m128i*>(p), v);
    return;
  }
#endif
  v.store_aligned(p);
}
inline void stream_fence() noexcept {
#if XSIMD_WITH_SSE2
  _mm_sfence();
#endif
}
// Asks for the cache lines of [p, p + bytes) in the second-level cache: data read again soon,
// but not before other work has gone through the first level.
inline void prefetch_l2(const void* p, std::size_t bytes) noexcept {
#if defined(__GNUC__) || defined(__clang__)
  for (std::size_t b = 0; b < bytes; b += 64) __builtin_prefetch(static_cast<const char*>(p) + b, 0, 2);
#else
  (void)p;
  (void)bytes;
#endif
}

// Per-byte population count.
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x) noexcept {
  return kernel::popcount8<A>(x, A{});
}
// Smallest lane (8- or 16-bit lanes).
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x) noexcept {
  return kernel::reduce_min<A>(x, A{});
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x) noexcept {
  return kernel::reduce_min<A>(x, A{});
}
// The smallest lane in every lane (8- or 16-bit lanes).
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x) noexcept {
  return kernel::min_broadcast<A>(x, A{});
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x) noexcept {
  return kernel::min_broadcast<A>(x, A{});
}
// The low and the high half of x, zero-extended to 16 bits.
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x) noexcept {
  return kernel::widen_low<A>(x, A{});
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x) noexcept {
  return kernel::widen_high<A>(x, A{});
}
// Index of the first lane equal to value, or -1.
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value) noexcept {
  return kernel::find_first<A>(x, value, A{});
}
// Loads lanes<uint16_t, A>() bytes and zero-extends them to 16 bits.
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p) noexcept {
  return kernel::load_widen<A>(p, A{});
}
// [prev[last], cur[0], ..., cur[n-2]]: lane i holds the element one position before it
// (8- or 16-bit lanes).
template <class T, class A>
inline batch<T, A> shift_in_first(const batch<T, A>& prev, const batch<T, A>& cur) noexcept {
  return kernel::shift_in_first<A>(prev, cur, A{});
}
// [cur[1], ..., cur[n-1], next[0]]: lane i holds the element one position after it.
template <class T, class A>
inline batch<T, A> shift_in_last(const batch<T, A>& cur, const batch<T, A>& next) noexcept {
  return kernel::shift_in_last<A>(cur, next, A{});
}
// (w a + (64 - w) b + 32) / 64 per byte, for weights w in [0, 64].
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w) noexcept {
  return kernel::weighted_average<A>(a, b, w, A{});
}
// table[index] per byte (table: 256 bytes); a vector permute where the CPU has AVX-512 VBMI.
template <class A>
inline batch<std::uint8_t, A> lookup256(const std::uint8_t* table, const batch<std::uint8_t, A>& index) noexcept {
  return kernel::lookup256<A>(table, index, A{});
}
// (a + b + 1) / 2 per byte, without overflow.
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b) noexcept {
  return kernel::average<A>(a, b, A{});
}
// [a0, b0, a1, b1, ...]: the low halves of a and b, interleaved.
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a, const batch<std::uint8_t, A>& b) noexcept {
  return kernel::interleave_low<A>(a, b, A{});
}
// [a0, b0, a1, b1, ...] in low (the low halves of a and b) and high (the high halves).
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b, batch<std::uint16_t, A>& low,
                       batch<std::uint16_t, A>& high) noexcept {
  kernel::interleave<A>(a, b, low, high, A{});
}
// The exact lane sums v[0] + ... + v[N-1] + (extra << Shift) of byte vectors, in 16 bits: the
// low half of the lanes in low, the high half in high (what widen_low / widen_high of each
// term, added, would give). The sums must stay below 65536. It adds the byte pairs as words
// instead of widening every term (shuffles, which Intel's cores run on one port): the odd
// lanes' sum H is the sum of the high bytes, and the even lanes' the word sum less H * 256
// (mod 2^16, which that sum fits); then one interleave.
template <int Shift, int N, class A>
inline void widening_sum(const batch<std::uint8_t, A> (&v)[N], const batch<std::uint8_t, A>& extra,
                         batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high) noexcept {
  using w = batch<std::uint16_t, A>;
  const w e = xsimd::bitwise_cast<w>(extra);
  w words = e << Shift, odd = (e >> 8) << Shift;
  for (int k = 0; k < N; ++k) {
    const w x = xsimd::bitwise_cast<w>(v[k]);
    words = words + x;
    odd = odd + (x >> 8);
  }
  interleave<A>(words - (odd << 8), odd, low, high);
}
// [lo..., hi...] narrowed to bytes, saturating at 255.
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo, const batch<std::uint16_t, A>& hi) noexcept {
  return kernel::narrow<A>(lo, hi, A{});
}
// Loads lanes<float, A>() samples (8- or 16-bit) and converts them to float, exactly.
template <class A, class T>
inline batch<float, A> load_as_float(const T* p) noexcept {
  static_assert(std::is_same<T, std::uint8_t>::value || std::is_same<T, std::uint16_t>::value,
                "load_as_float reads uint8 or uint16 samples");
  return kernel::load_as_float<A>(p, A{});
}
// Stores lanes<float, A>() bytes: each lane truncated to an integer and saturated to [0, 255]
// (lanes within the int32 range; NaN stores 0).
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x) noexcept {
  kernel::store_as_u8<A>(p, x, A{});
}
// Float min, max (for lanes that are not NaN) and square root, free of GCC 12's AVX-512
// maybe-uninitialized false positives.
template <class A>
inline batch<float, A> min_f32(const batch<float, A>& a, const batch<float, A>& b) noexcept {
  return kernel::min_f32<A>(a, b, A{});
}
template <class A>
inline batch<float, A> max_f32(const batch<float, A>& a, const batch<float, A>& b) noexcept {
  return kernel::max_f32<A>(a, b, A{});
}
template <class A>
inline batch<float, A> sqrt_f32(const batch<float, A>& x) noexcept {
  return kernel::sqrt_f32<A>(x, A{});
}
// Square root, minimum, maximum and floor of float lanes, as xsimd computes them (NaN lanes of
// min and max: whatever the arch's instruction gives); the square root correctly rounded.
template <class A>
inline batch<float, A> sqrt(const batch<float, A>& x) noexcept {
  return kernel::sqrt_f<A>(x, A{});
}
// a / b, correctly rounded on every arch (xsimd's operator/ is not on neon64: see exact_div).
template <class A>
inline batch<float, A> div(const batch<float, A>& a, const batch<float, A>& b) noexcept {
  return kernel::exact_div<A>(a, b);
}
template <class A>
inline batch<float, A> min(const batch<float, A>& a, const batch<float, A>& b) noexcept {
  return kernel::min_f<A>(a, b, A{});
}
template <class A>
inline batch<float, A> max(const batch<float, A>& a, const batch<float, A>& b) noexcept {
  return kernel::max_f<A>(a, b, A{});
}
template <class A>
inline batch<float, A> floor(const batch<float, A>& x) noexcept {
  return kernel::floor_f<A>(x, A{});
}
// Lane i: a[i] where c[i] is set, else b[i] (xsimd::select; stage code calls this one, which
// also compiles at -O0 on AVX-512BW, see compat.hpp).
template <class T, class A>
inline batch<T, A> select(const batch_bool<T, A>& c, const batch<T, A>& a, const batch<T, A>& b) noexcept {
  return kernel::select<T, A>(c, a, b, A{});
}
// Saturating a + b and a - b (xsimd::sadd / ssub, which stage code does not call directly:
// see compat.hpp).
template <class T, class A>
inline batch<T, A> sadd(const batch<T, A>& a, const batch<T, A>& b) noexcept {
  return kernel::sadd<T, A>(a, b, A{});
}
template <class T, class A>
inline batch<T, A> ssub(const batch<T, A>& a, const batch<T, A>& b) noexcept {
  return kernel::ssub<T, A>(a, b, A{});
}
// Lane i holds i.
template <class T, class A>
inline batch<T, A> iota() noexcept {
  static_assert(sizeof(T) <= 2, "iota is provided for 8- and 16-bit lanes");
  if constexpr (sizeof(T) == 1)
    return batch<T, A>::load_aligned(reinterpret_cast<const T*>(kernel::iota_u8));
  else
    return batch<T, A>::load_aligned(reinterpret_cast<const T*>(kernel::iota_u16));
}

}  // namespace simd
TRISTEREO_NAMESPACE_END
