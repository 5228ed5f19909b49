// The one place that knows which xsimd version is underneath (Debian 12 ships 8.1.0).
//
// Stage code uses only what is declared here and in ops.hpp. Kept away from on purpose
// (they differ between xsimd versions or do not compile in 8.1): the free load_unaligned<A>,
// zip_lo/zip_hi, hadd/reduce_*, batch_bool::mask(), slide_*, variadic batch constructors and
// xsimd::aligned_allocator.
//
// The -O0 trap (a Debug build with AVX-512BW, e.g. -march=native on an AVX-512 machine): without
// __OPTIMIZE__, GCC (12) defines some intrinsics as macros instead of functions, among them
// _mm512_mask_blend_epi8 / _epi16, whose C casts such as (__v64qi)(x) cannot convert an xsimd
// batch (it converts only to its register type, __m512i). xsimd 8.1 passes batches to them in
// its avx512bw select for 8- and 16-bit lanes, and its avx512bw sadd / ssub instantiate that
// select through a dead switch branch, so those do not compile at -O0; -O1 and up, and -O0 on
// SSE or AVX2, do. Stage code therefore calls simd::select, simd::sadd and simd::ssub (ops.hpp),
// never xsimd's: on AVX-512BW they hand the same intrinsics (the same vpblendm / vpadds /
// vpsubs instructions) plain __m512i and __mmask values, elsewhere they forward to xsimd. Any
// intrinsic written in simd/ (ops.hpp and its per-ISA kernel files) gets its operands as
// __m512i / __m256i / __m128i for the same reason. tests/CMakeLists.txt's consumer_debug.*
// entries build the consumer at -O0 per arch.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

#include <xsimd/xsimd.hpp>

// Kernels whose state must stay in registers: GCC does not always inline a large kernel into
// its sweep loop, and then spills the per-path vectors through memory.
// (TRISTEREO_INLINE_LAMBDA: the same for a lambda, after its parameter list.)
#if defined(__GNUC__) || defined(__clang__)
#define TRISTEREO_ALWAYS_INLINE inline __attribute__((always_inline))
#define TRISTEREO_INLINE_LAMBDA __attribute__((always_inline))
#elif defined(_MSC_VER)
#define TRISTEREO_ALWAYS_INLINE __forceinline
#define TRISTEREO_INLINE_LAMBDA
#else
#define TRISTEREO_ALWAYS_INLINE inline
#define TRISTEREO_INLINE_LAMBDA
#endif

// Loops over a kernel's paths (a compile-time count) unrolled before GCC decides which arrays
// of vectors live in registers: without it the per-path minima of a sweep go through the stack.
// Only for short compile-time counts (Clang warns when it cannot unroll a loop whole, and a
// count known only at run time would be unrolled in part, a large kernel 16 times over).
#if defined(__clang__)
#define TRISTEREO_UNROLL _Pragma("unroll")
#elif defined(__GNUC__)
#define TRISTEREO_UNROLL _Pragma("GCC unroll 16")
#else
#define TRISTEREO_UNROLL
#endif

TRISTEREO_NAMESPACE_BEGIN
namespace simd {

template <class T, class A>
using batch = xsimd::batch<T, A>;
template <class T, class A>
using batch_bool = xsimd::batch_bool<T, A>;

// The widest arch this translation unit was compiled for.
using default_arch = xsimd::default_arch;

template <class T, class A>
inline batch<T, A> load(const T* p) noexcept {
  return batch<T, A>::load_unaligned(p);
}
template <class T, class A>
inline batch<T, A> load_aligned(const T* p) noexcept {
  return batch<T, A>::load_aligned(p);
}
template <class T, class A>
inline void store(T* p, const batch<T, A>& v) noexcept {
  v.store_unaligned(p);
}
template <class T, class A>
inline void store_aligned(T* p, const batch<T, A>& v) noexcept {
  v.store_aligned(p);
}

// Lanes of T per vector of A.
template <class T, class A>
constexpr std::size_t lanes() noexcept {
  return batch<T, A>::size;
}

// Whether the CPU running this code can execute A (A::available() is always true in 8.1,
// it only says the arch was compiled in).
template <class A>
inline bool cpu_supports() noexcept {
  return A::version() <= xsimd::available_architectures().best;
}

}  // namespace simd
TRISTEREO_NAMESPACE_END
