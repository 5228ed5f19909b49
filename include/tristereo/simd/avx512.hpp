// The AVX-512 overloads: avx512bw kernels (with the Ice Lake extensions where the compiler targets
// them: BITALG's per-byte popcount, VBMI's 256-entry byte lookup), the -O0-safe select / sadd /
// ssub (see compat.hpp), and on requires_arch<xsimd::avx512f> the float min / max / sqrt / floor
// and conversions in maskz forms (the plain intrinsics pass _mm512_undefined_*, which GCC 12
// flags as maybe-uninitialized).
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <type_traits>

#include "compat.hpp"

#if XSIMD_WITH_AVX512F
#include <immintrin.h>
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {
namespace kernel {
using xsimd::kernel::requires_arch;

// ---------------------------------------------------------------- AVX-512BW
// (maskz forms where GCC 12 would warn that the plain intrinsic reads _mm512_undefined)
#if XSIMD_WITH_AVX512BW
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x,
                                        requires_arch<xsimd::avx512bw>) noexcept {
#if defined(__AVX512BITALG__)
  return _mm512_popcnt_epi8(x);
#else
  const __m512i lut = _mm512_maskz_broadcast_i32x4(
      0xffff, _mm_setr_epi8(0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4));
  const __m512i low = _mm512_set1_epi8(0x0f);
  const __m512i lo = _mm512_shuffle_epi8(lut, _mm512_and_si512(x, low));
  const __m512i hi = _mm512_shuffle_epi8(lut, _mm512_and_si512(_mm512_srli_epi16(x, 4), low));
  return _mm512_add_epi8(lo, hi);
#endif
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x,
                                requires_arch<xsimd::avx512bw>) noexcept {
  // (the maskz forms: the plain cast and extract make GCC 12 warn about _mm256_undefined_si256)
  const __m256i m = _mm256_min_epu16(_mm512_maskz_extracti64x4_epi64(0xff, x, 0),
                                     _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  return static_cast<std::uint16_t>(_mm_cvtsi128_si32(_mm_minpos_epu16(n)));
}
template <class A>
inline int find_first(const batch<std::uint16_t, A>& x, std::uint16_t value,
                      requires_arch<xsimd::avx512bw>) noexcept {
  const __mmask32 m = _mm512_cmpeq_epi16_mask(x, _mm512_set1_epi16(static_cast<short>(value)));
  return m == 0 ? -1 : __builtin_ctz(static_cast<unsigned>(m));
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p,
                                          requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_cvtepu8_epi16(_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev,
                                              const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::avx512bw>) noexcept {
  // index 31 picks prev[31]; 32 + i picks cur[i]
  const __m512i idx =
      _mm512_set_epi16(62, 61, 60, 59, 58, 57, 56, 55, 54, 53, 52, 51, 50, 49, 48, 47,  //
                       46, 45, 44, 43, 42, 41, 40, 39, 38, 37, 36, 35, 34, 33, 32, 31);
  return _mm512_permutex2var_epi16(prev, idx, cur);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur,
                                             const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i idx =
      _mm512_set_epi16(32, 31, 30, 29, 28, 27, 26, 25, 24, 23, 22, 21, 20, 19, 18, 17,  //
                       16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1);
  return _mm512_permutex2var_epi16(cur, idx, next);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x,
                               requires_arch<xsimd::avx512bw>) noexcept {
  const __m256i m = _mm256_min_epu8(_mm512_maskz_extracti64x4_epi64(0xff, x, 0),
                                    _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu8(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  const __m128i o = _mm_min_epu8(n, _mm_srli_epi16(n, 8));
  return static_cast<std::uint8_t>(
      _mm_cvtsi128_si32(_mm_minpos_epu16(_mm_and_si128(o, _mm_set1_epi16(0xff)))));
}
// (the minimum stays in a vector register: no round trip through a general register)
template <class A>
inline batch<std::uint16_t, A> min_broadcast(const batch<std::uint16_t, A>& x,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  const __m256i m = _mm256_min_epu16(_mm512_maskz_extracti64x4_epi64(0xff, x, 0),
                                     _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu16(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  return _mm512_maskz_broadcastw_epi16(~__mmask32{0}, _mm_minpos_epu16(n));
}
template <class A>
inline batch<std::uint8_t, A> min_broadcast(const batch<std::uint8_t, A>& x,
                                            requires_arch<xsimd::avx512bw>) noexcept {
  const __m256i m = _mm256_min_epu8(_mm512_maskz_extracti64x4_epi64(0xff, x, 0),
                                    _mm512_maskz_extracti64x4_epi64(0xff, x, 1));
  const __m128i n = _mm_min_epu8(_mm256_castsi256_si128(m), _mm256_extracti128_si256(m, 1));
  const __m128i o = _mm_min_epu8(n, _mm_srli_epi16(n, 8));
  return _mm512_maskz_broadcastb_epi8(~__mmask64{0},
                                      _mm_minpos_epu16(_mm_and_si128(o, _mm_set1_epi16(0xff))));
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev,
                                             const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  // [prev's last 128 bits, cur's first 384], then a byte align within each 128-bit lane
  return _mm512_alignr_epi8(cur, _mm512_maskz_alignr_epi64(0xff, cur, prev, 6), 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur,
                                            const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_alignr_epi8(_mm512_maskz_alignr_epi64(0xff, next, cur, 2), cur, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x,
                                         requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_cvtepu8_epi16(_mm512_maskz_extracti64x4_epi64(0xff, x, 0));
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x,
                                          requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_cvtepu8_epi16(_mm512_maskz_extracti64x4_epi64(0xff, x, 1));
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a,
                                               const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w,
                                               requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i v = _mm512_sub_epi8(_mm512_set1_epi8(64), w);
  const __m512i round = _mm512_set1_epi16(32);
  const __m512i lo = _mm512_maddubs_epi16(_mm512_unpacklo_epi8(a, b), _mm512_unpacklo_epi8(w, v));
  const __m512i hi = _mm512_maddubs_epi16(_mm512_unpackhi_epi8(a, b), _mm512_unpackhi_epi8(w, v));
  return _mm512_packus_epi16(_mm512_srli_epi16(_mm512_add_epi16(lo, round), 6),
                             _mm512_srli_epi16(_mm512_add_epi16(hi, round), 6));
}
#if defined(__AVX512VBMI__)
template <class A>
inline batch<std::uint8_t, A> lookup256(const std::uint8_t* table,
                                        const batch<std::uint8_t, A>& index,
                                        requires_arch<xsimd::avx512bw>) noexcept {
  // two 128-entry byte permutes; the index's top bit picks between them
  const auto part = [table](int k) { return _mm512_loadu_si512(table + 64 * k); };
  const __m512i low = _mm512_permutex2var_epi8(part(0), index, part(1));
  const __m512i high = _mm512_permutex2var_epi8(part(2), index, part(3));
  return _mm512_mask_blend_epi8(_mm512_movepi8_mask(index), low, high);
}
#endif
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a,
                                      const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::avx512bw>) noexcept {
  return _mm512_avg_epu8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a,
                                             const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i order =
      _mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0);  // qword i to the bottom of lane i
  return _mm512_unpacklo_epi8(_mm512_maskz_permutexvar_epi64(0xff, order, a),
                              _mm512_maskz_permutexvar_epi64(0xff, order, b));
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b,
                       batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high,
                       requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i order = _mm512_set_epi64(7, 3, 6, 2, 5, 1, 4, 0);  // qwords i and i + 4 to lane i
  const __m512i x = _mm512_maskz_permutexvar_epi64(0xff, order, a),
                y = _mm512_maskz_permutexvar_epi64(0xff, order, b);
  low = _mm512_unpacklo_epi16(x, y);
  high = _mm512_unpackhi_epi16(x, y);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo,
                                     const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::avx512bw>) noexcept {
  const __m512i cap = _mm512_set1_epi16(255);
  const __m512i p = _mm512_packus_epi16(_mm512_min_epu16(lo, cap), _mm512_min_epu16(hi, cap));
  return _mm512_maskz_permutexvar_epi64(0xff, _mm512_set_epi64(7, 5, 3, 1, 6, 4, 2, 0), p);
}
// (wires) the maskz forms of float min, max and sqrt (see the generic ones)
template <class A>
inline batch<float, A> min_f32(const batch<float, A>& a, const batch<float, A>& b,
                               requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_min_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> max_f32(const batch<float, A>& a, const batch<float, A>& b,
                               requires_arch<xsimd::avx512f>) noexcept {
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
inline batch<T, A> sadd(const batch<T, A>& a, const batch<T, A>& b,
                        requires_arch<xsimd::avx512bw>) noexcept {
  if constexpr (std::is_integral<T>::value && sizeof(T) == 1)
    return std::is_signed<T>::value ? _mm512_adds_epi8(a, b) : _mm512_adds_epu8(a, b);
  else if constexpr (std::is_integral<T>::value && sizeof(T) == 2)
    return std::is_signed<T>::value ? _mm512_adds_epi16(a, b) : _mm512_adds_epu16(a, b);
  else
    return xsimd::sadd(a, b);
}
template <class T, class A>
inline batch<T, A> ssub(const batch<T, A>& a, const batch<T, A>& b,
                        requires_arch<xsimd::avx512bw>) noexcept {
  if constexpr (std::is_integral<T>::value && sizeof(T) == 1)
    return std::is_signed<T>::value ? _mm512_subs_epi8(a, b) : _mm512_subs_epu8(a, b);
  else if constexpr (std::is_integral<T>::value && sizeof(T) == 2)
    return std::is_signed<T>::value ? _mm512_subs_epi16(a, b) : _mm512_subs_epu16(a, b);
  else
    return xsimd::ssub(a, b);
}
#endif

// ---------------------------------------------------------------- float conversion (polarization)
#if XSIMD_WITH_AVX512F
// (maskz forms: the plain conversions pass _mm512_undefined_*, which GCC 12 flags)
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p,
                                     requires_arch<xsimd::avx512f>) noexcept {
  const __m512i i =
      _mm512_maskz_cvtepu16_epi32(0xffff, _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)));
  return _mm512_maskz_cvtepi32_ps(0xffff, i);
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p,
                                     requires_arch<xsimd::avx512f>) noexcept {
  const __m512i i =
      _mm512_maskz_cvtepu8_epi32(0xffff, _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)));
  return _mm512_maskz_cvtepi32_ps(0xffff, i);
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x,
                        requires_arch<xsimd::avx512f>) noexcept {
  const __m512i i =
      _mm512_maskz_max_epi32(0xffff, _mm512_maskz_cvttps_epi32(0xffff, x), _mm512_setzero_si512());
  _mm_storeu_si128(reinterpret_cast<__m128i*>(p), _mm512_maskz_cvtusepi32_epi8(0xffff, i));
}
#endif
// ---------------------------------------------------------------- float sqrt, min, max, floor
#if XSIMD_WITH_AVX512F
template <class A>
inline batch<float, A> sqrt_f(const batch<float, A>& x, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_sqrt_ps(0xffff, x);
}
template <class A>
inline batch<float, A> min_f(const batch<float, A>& a, const batch<float, A>& b,
                             requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_min_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> max_f(const batch<float, A>& a, const batch<float, A>& b,
                             requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_max_ps(0xffff, a, b);
}
template <class A>
inline batch<float, A> floor_f(const batch<float, A>& x, requires_arch<xsimd::avx512f>) noexcept {
  return _mm512_maskz_roundscale_ps(0xffff, x, _MM_FROUND_TO_NEG_INF | _MM_FROUND_NO_EXC);
}
#endif
}  // namespace kernel
}  // namespace simd
TRISTEREO_NAMESPACE_END
