// The SSE overloads, on requires_arch<xsimd::sse4_1> (so sse4_2 and fma3<sse4_2> take them too):
// popcount (pshufb), the horizontal minimum (phminposuw), widening, lane shifts, averages,
// interleaving, narrowing and the float conversions. SSE2 and SSSE3 alone take the generic
// fallbacks. avx/avx2 do not inherit from these tags: avx2.hpp has its own overloads.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <cstring>

#include "compat.hpp"

#if XSIMD_WITH_SSE2
#include <immintrin.h>
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {
namespace kernel {
using xsimd::kernel::requires_arch;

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
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x,
                                        requires_arch<xsimd::sse4_1>) noexcept {
  return popcount8_128(x);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x,
                                requires_arch<xsimd::sse4_1>) noexcept {
  return static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(x)));
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value,
                      requires_arch<xsimd::sse4_1>) noexcept {
  const int m = _mm_movemask_epi8(_mm_cmpeq_epi16(x, _mm_set1_epi16(static_cast<short>(value))));
  return m == 0 ? -1 : __builtin_ctz(static_cast<unsigned>(m)) / 2;
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p,
                                          requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_cvtepu8_epi16(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p)));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev,
                                              const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(cur, prev, 14);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur,
                                             const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(next, cur, 2);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x,
                               requires_arch<xsimd::sse4_1>) noexcept {
  // the smaller byte of every 16-bit lane, then the 16-bit horizontal minimum
  const __m128i m = _mm_min_epu8(x, _mm_srli_epi16(x, 8));
  return static_cast<std::uint8_t>(
      _mm_cvtsi128_si32(_mm_minpos_epu16(_mm_and_si128(m, _mm_set1_epi16(0xff)))));
}
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_shuffle_epi8(_mm_minpos_epu16(x), _mm_set1_epi16(0x0100));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x,
                                            requires_arch<xsimd::sse4_1>) noexcept {
  const __m128i m = _mm_min_epu8(x, _mm_srli_epi16(x, 8));
  return _mm_shuffle_epi8(_mm_minpos_epu16(_mm_and_si128(m, _mm_set1_epi16(0xff))),
                          _mm_setzero_si128());
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev,
                                             const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(cur, prev, 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur,
                                            const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_alignr_epi8(next, cur, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x,
                                         requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_cvtepu8_epi16(x);
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x,
                                          requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_unpackhi_epi8(x, _mm_setzero_si128());
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a,
                                               const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w,
                                               requires_arch<xsimd::sse4_1>) noexcept {
  // (a, b) byte pairs times (w, 64 - w) pairs, summed into 16 bits by maddubs; unpack and pack
  // are both per 128-bit lane, so the order comes back as it was
  const __m128i v = _mm_sub_epi8(_mm_set1_epi8(64), w);
  const __m128i round = _mm_set1_epi16(32);
  const __m128i lo = _mm_maddubs_epi16(_mm_unpacklo_epi8(a, b), _mm_unpacklo_epi8(w, v));
  const __m128i hi = _mm_maddubs_epi16(_mm_unpackhi_epi8(a, b), _mm_unpackhi_epi8(w, v));
  return _mm_packus_epi16(_mm_srli_epi16(_mm_add_epi16(lo, round), 6),
                          _mm_srli_epi16(_mm_add_epi16(hi, round), 6));
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a,
                                      const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_avg_epu8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a,
                                             const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_unpacklo_epi8(a, b);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b,
                       batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high,
                       requires_arch<xsimd::sse4_1>) noexcept {
  low = _mm_unpacklo_epi16(a, b);
  high = _mm_unpackhi_epi16(a, b);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo,
                                     const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_packus_epi16(_mm_min_epu16(lo, _mm_set1_epi16(255)),
                          _mm_min_epu16(hi, _mm_set1_epi16(255)));
}
#endif

// ---------------------------------------------------------------- float conversion (polarization)
#if XSIMD_WITH_SSE4_1
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p,
                                     requires_arch<xsimd::sse4_1>) noexcept {
  return _mm_cvtepi32_ps(_mm_cvtepu16_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::sse4_1>) noexcept {
  std::int32_t four;
  std::memcpy(&four, p, sizeof four);
  return _mm_cvtepi32_ps(_mm_cvtepu8_epi32(_mm_cvtsi32_si128(four)));
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x,
                        requires_arch<xsimd::sse4_1>) noexcept {
  const __m128i i = _mm_cvttps_epi32(x);  // out of range and NaN: INT_MIN, saturated to 0 below
  const __m128i w = _mm_packs_epi32(i, i);
  const std::int32_t four = _mm_cvtsi128_si32(_mm_packus_epi16(w, w));
  std::memcpy(p, &four, sizeof four);
}
#endif
}  // namespace kernel
}  // namespace simd
TRISTEREO_NAMESPACE_END
