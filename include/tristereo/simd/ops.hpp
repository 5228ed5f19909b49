// Operations xsimd 8.1 lacks, added the xsimd way: a public function forwarding to kernels
// overloaded on xsimd::kernel::requires_arch<X>, with a generic fallback that works for any
// arch. Overload resolution picks the most derived tag the arch inherits from. Note that
// avx/avx2 do not inherit from the SSE tags, so each family has its own overloads.
//
// The public functions are here; the kernels are in one file per ISA, each behind the
// XSIMD_WITH_* macro of its arch, included below in order, generic last (see generic.hpp):
//   sse.hpp      SSE4.1 / SSE4.2 (sse4_1 tags)
//   avx2.hpp     AVX2
//   avx512.hpp   AVX-512BW with the Ice Lake extensions (BITALG, VBMI), AVX-512F float kernels
//   neon.hpp     NEON on AArch64 (neon64)
//   generic.hpp  the fallbacks for any arch
// The public functions call kernel::f<A>(..., A{}) qualified, which binds only the overloads
// declared before them: every kernel file comes first.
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

#include "sse.hpp"
#include "avx2.hpp"
#include "avx512.hpp"
#include "neon.hpp"
#include "generic.hpp"

TRISTEREO_NAMESPACE_BEGIN
namespace simd {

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
  for (std::size_t b = 0; b < bytes; b += 64)
    __builtin_prefetch(static_cast<const char*>(p) + b, 0, 2);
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
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a,
                                               const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w) noexcept {
  return kernel::weighted_average<A>(a, b, w, A{});
}
// table[index] per byte (table: 256 bytes); a vector permute where the CPU has AVX-512 VBMI.
template <class A>
inline batch<std::uint8_t, A> lookup256(const std::uint8_t* table,
                                        const batch<std::uint8_t, A>& index) noexcept {
  return kernel::lookup256<A>(table, index, A{});
}
// (a + b + 1) / 2 per byte, without overflow.
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a,
                                      const batch<std::uint8_t, A>& b) noexcept {
  return kernel::average<A>(a, b, A{});
}
// [a0, b0, a1, b1, ...]: the low halves of a and b, interleaved.
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a,
                                             const batch<std::uint8_t, A>& b) noexcept {
  return kernel::interleave_low<A>(a, b, A{});
}
// [a0, b0, a1, b1, ...] in low (the low halves of a and b) and high (the high halves).
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b,
                       batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high) noexcept {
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
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo,
                                     const batch<std::uint16_t, A>& hi) noexcept {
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
inline batch<T, A> select(const batch_bool<T, A>& c, const batch<T, A>& a,
                          const batch<T, A>& b) noexcept {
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
