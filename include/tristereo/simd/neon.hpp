// The NEON overloads, on requires_arch<xsimd::neon64> (AArch64 only: vminv, vzip1/2, the
// *_high forms): popcount (cnt), the horizontal minimum, widening, lane shifts (ext), the
// weighted average, interleaving, narrowing and the float conversions. 32-bit ARM NEON takes
// the generic fallbacks.
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <cstring>

#include "compat.hpp"

#if XSIMD_WITH_NEON
#include <arm_neon.h>
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {
namespace kernel {
using xsimd::kernel::requires_arch;

// ---------------------------------------------------------------- NEON (AArch64)
#if XSIMD_WITH_NEON64
template <class A>
inline batch<std::uint8_t, A> popcount8(const batch<std::uint8_t, A>& x,
                                        requires_arch<xsimd::neon64>) noexcept {
  return vcntq_u8(x);
}
template <class A>
inline std::uint16_t reduce_min(const batch<std::uint16_t, A>& x,
                                requires_arch<xsimd::neon64>) noexcept {
  return vminvq_u16(x);
}
template <class A>
inline batch<std::uint16_t, A> load_widen(const std::uint8_t* p,
                                          requires_arch<xsimd::neon64>) noexcept {
  return vmovl_u8(vld1_u8(p));
}
template <class A>
inline batch<std::uint16_t, A> shift_in_first(const batch<std::uint16_t, A>& prev,
                                              const batch<std::uint16_t, A>& cur,
                                              requires_arch<xsimd::neon64>) noexcept {
  return vextq_u16(prev, cur, 7);
}
template <class A>
inline batch<std::uint16_t, A> shift_in_last(const batch<std::uint16_t, A>& cur,
                                             const batch<std::uint16_t, A>& next,
                                             requires_arch<xsimd::neon64>) noexcept {
  return vextq_u16(cur, next, 1);
}
template <class A>
inline std::uint8_t reduce_min(const batch<std::uint8_t, A>& x,
                               requires_arch<xsimd::neon64>) noexcept {
  return vminvq_u8(x);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_first(const batch<std::uint8_t, A>& prev,
                                             const batch<std::uint8_t, A>& cur,
                                             requires_arch<xsimd::neon64>) noexcept {
  return vextq_u8(prev, cur, 15);
}
template <class A>
inline batch<std::uint8_t, A> shift_in_last(const batch<std::uint8_t, A>& cur,
                                            const batch<std::uint8_t, A>& next,
                                            requires_arch<xsimd::neon64>) noexcept {
  return vextq_u8(cur, next, 1);
}
template <class A>
inline batch<std::uint16_t, A> widen_low(const batch<std::uint8_t, A>& x,
                                         requires_arch<xsimd::neon64>) noexcept {
  return vmovl_u8(vget_low_u8(x));
}
template <class A>
inline batch<std::uint16_t, A> widen_high(const batch<std::uint8_t, A>& x,
                                          requires_arch<xsimd::neon64>) noexcept {
  return vmovl_high_u8(x);
}
template <class A>
inline batch<std::uint8_t, A> weighted_average(const batch<std::uint8_t, A>& a,
                                               const batch<std::uint8_t, A>& b,
                                               const batch<std::uint8_t, A>& w,
                                               requires_arch<xsimd::neon64>) noexcept {
  const uint8x16_t v = vsubq_u8(vdupq_n_u8(64), w);
  const uint16x8_t lo =
      vmlal_u8(vmull_u8(vget_low_u8(a), vget_low_u8(w)), vget_low_u8(b), vget_low_u8(v));
  const uint16x8_t hi = vmlal_high_u8(vmull_high_u8(a, w), b, v);
  return vcombine_u8(vrshrn_n_u16(lo, 6), vrshrn_n_u16(hi, 6));
}
template <class A>
inline batch<std::uint8_t, A> average(const batch<std::uint8_t, A>& a,
                                      const batch<std::uint8_t, A>& b,
                                      requires_arch<xsimd::neon64>) noexcept {
  return vrhaddq_u8(a, b);
}
template <class A>
inline batch<std::uint8_t, A> interleave_low(const batch<std::uint8_t, A>& a,
                                             const batch<std::uint8_t, A>& b,
                                             requires_arch<xsimd::neon64>) noexcept {
  return vzip1q_u8(a, b);
}
template <class A>
inline void interleave(const batch<std::uint16_t, A>& a, const batch<std::uint16_t, A>& b,
                       batch<std::uint16_t, A>& low, batch<std::uint16_t, A>& high,
                       requires_arch<xsimd::neon64>) noexcept {
  low = vzip1q_u16(a, b);
  high = vzip2q_u16(a, b);
}
template <class A>
inline batch<std::uint8_t, A> narrow(const batch<std::uint16_t, A>& lo,
                                     const batch<std::uint16_t, A>& hi,
                                     requires_arch<xsimd::neon64>) noexcept {
  return vcombine_u8(vqmovn_u16(lo), vqmovn_u16(hi));
}
#endif

// ---------------------------------------------------------------- float conversion (polarization)
#if XSIMD_WITH_NEON64
template <class A>
inline batch<float, A> load_as_float(const std::uint16_t* p,
                                     requires_arch<xsimd::neon64>) noexcept {
  return vcvtq_f32_u32(vmovl_u16(vld1_u16(p)));
}
template <class A>
inline batch<float, A> load_as_float(const std::uint8_t* p, requires_arch<xsimd::neon64>) noexcept {
  std::uint32_t four;
  std::memcpy(&four, p, sizeof four);
  return vcvtq_f32_u32(vmovl_u16(vget_low_u16(vmovl_u8(vreinterpret_u8_u32(vdup_n_u32(four))))));
}
template <class A>
inline void store_as_u8(std::uint8_t* p, const batch<float, A>& x,
                        requires_arch<xsimd::neon64>) noexcept {
  const uint16x4_t w = vqmovun_s32(vcvtq_s32_f32(x));  // NaN converts to 0
  const std::uint32_t four = vget_lane_u32(vreinterpret_u32_u8(vqmovn_u16(vcombine_u16(w, w))), 0);
  std::memcpy(p, &four, sizeof four);
}
#endif
}  // namespace kernel
}  // namespace simd
TRISTEREO_NAMESPACE_END
