// The AVX2 overloads, on requires_arch<xsimd::avx2> (fma3<avx2>, the -march=native default on
// AVX2 machines, derives from it): the 256-bit forms of sse.hpp's kernels, with the cross-lane
// permutes that AVX2's per-128-bit-lane unpack, pack and alignr need, and the float conversions.
#pragma once

#include "../core/config.hpp"

#include <cstdint>

#include "compat.hpp"

#if XSIMD_WITH_AVX2
#include <immintrin.h>
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {
namespace kernel {
using xsimd::kernel::requires_arch;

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
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x,
                                        requires_arch<xsimd::avx2>) noexcept {
  return popcount8_256(x);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x,
                                requires_arch<xsimd::avx2>) noexcept {
  return reduce_min_256(x);
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value,
                      requires_arch<xsimd::avx2>) noexcept {
  const unsigned m = static_cast<unsigned>(
      _mm256_movemask_epi8(_mm256_cmpeq_epi16(x, _mm256_set1_epi16(static_cast<short>(value)))));
  return m == 0 ? -1 : __builtin_ctz(m) / 2;
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p,
                                          requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepu8_epi16(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev,
                                              const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::avx2>) noexcept {
  // [prev.hi, cur.lo] then a per-128-bit-lane byte align gives [prev[15], cur[0..14]]
  return _mm256_alignr_epi8(cur, _mm256_permute2x128_si256(prev, cur, 0x21), 14);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur,
                                             const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::avx2>) noexcept {
  return _mm256_alignr_epi8(_mm256_permute2x128_si256(cur, next, 0x21), cur, 2);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x,
                               requires_arch<xsimd::avx2>) noexcept {
  const __m128i m = _mm_min_epu8(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  const __m128i n = _mm_min_epu8(m, _mm_srli_epi16(m, 8));
  return static_cast<std::uint8_t>(
      _mm_cvtsi128_si32(_mm_minpos_epu16(_mm_and_si128(n, _mm_set1_epi16(0xff)))));
}
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x,
                                             requires_arch<xsimd::avx2>) noexcept {
  const __m128i m = _mm_min_epu16(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  return _mm256_broadcastw_epi16(_mm_minpos_epu16(m));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x,
                                            requires_arch<xsimd::avx2>) noexcept {
  const __m128i m = _mm_min_epu8(_mm256_castsi256_si128(x), _mm256_extracti128_si256(x, 1));
  const __m128i n = _mm_min_epu8(m, _mm_srli_epi16(m, 8));
  return _mm256_broadcastb_epi8(_mm_minpos_epu16(_mm_and_si128(n, _mm_set1_epi16(0xff))));
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev,
                                             const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::avx2>) noexcept {
  return _mm256_alignr_epi8(cur, _mm256_permute2x128_si256(prev, cur, 0x21), 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur,
                                            const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::avx2>) noexcept {
  return _mm256_alignr_epi8(_mm256_permute2x128_si256(cur, next, 0x21), cur, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x,
                                         requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepu8_epi16(_mm256_castsi256_si128(x));
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x,
                                          requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepu8_epi16(_mm256_extracti128_si256(x, 1));
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a,
                                               const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w,
                                               requires_arch<xsimd::avx2>) noexcept {
  const __m256i v = _mm256_sub_epi8(_mm256_set1_epi8(64), w);
  const __m256i round = _mm256_set1_epi16(32);
  const __m256i lo = _mm256_maddubs_epi16(_mm256_unpacklo_epi8(a, b), _mm256_unpacklo_epi8(w, v));
  const __m256i hi = _mm256_maddubs_epi16(_mm256_unpackhi_epi8(a, b), _mm256_unpackhi_epi8(w, v));
  return _mm256_packus_epi16(_mm256_srli_epi16(_mm256_add_epi16(lo, round), 6),
                             _mm256_srli_epi16(_mm256_add_epi16(hi, round), 6));
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a,
                                      const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::avx2>) noexcept {
  return _mm256_avg_epu8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a,
                                             const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::avx2>) noexcept {
  // unpack works within 128-bit lanes: first bring qwords 0 and 1 to the bottom of each lane
  const __m256i x = _mm256_permute4x64_epi64(a, _MM_SHUFFLE(3, 1, 2, 0));
  const __m256i y = _mm256_permute4x64_epi64(b, _MM_SHUFFLE(3, 1, 2, 0));
  return _mm256_unpacklo_epi8(x, y);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b,
                       batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high,
                       requires_arch<xsimd::avx2>) noexcept {
  const __m256i x = _mm256_permute4x64_epi64(a, _MM_SHUFFLE(3, 1, 2, 0));
  const __m256i y = _mm256_permute4x64_epi64(b, _MM_SHUFFLE(3, 1, 2, 0));
  low = _mm256_unpacklo_epi16(x, y);
  high = _mm256_unpackhi_epi16(x, y);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo,
                                     const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::avx2>) noexcept {
  const __m256i cap = _mm256_set1_epi16(255);
  const __m256i p = _mm256_packus_epi16(_mm256_min_epu16(lo, cap), _mm256_min_epu16(hi, cap));
  return _mm256_permute4x64_epi64(p, _MM_SHUFFLE(3, 1, 2, 0));  // packus interleaves the lanes
}
#endif

// ---------------------------------------------------------------- float conversion (polarization)
#if XSIMD_WITH_AVX2
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepi32_ps(
      _mm256_cvtepu16_epi32(_mm_loadu_si128(reinterpret_cast<const __m128i*>(p))));
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::avx2>) noexcept {
  return _mm256_cvtepi32_ps(
      _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(p))));
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x,
                        requires_arch<xsimd::avx2>) noexcept {
  const __m256i i = _mm256_cvttps_epi32(x);
  const __m128i w = _mm_packs_epi32(_mm256_castsi256_si128(i), _mm256_extracti128_si256(i, 1));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(p), _mm_packus_epi16(w, w));
}
#endif
}  // namespace kernel
}  // namespace simd
TRISTEREO_NAMESPACE_END
