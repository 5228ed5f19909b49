// The float SIMD operations the wire stages add (min, max, sqrt) against their scalar
// definitions and the generic fallback, on the arch this program is compiled for (ctest:
// wires.<arch>).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "wire_checks.hpp"

TEST_CASE("float min, max and sqrt equal their scalar definitions and the generic fallback",
          "[simd]") {
  TRISTEREO_REQUIRE_CPU();
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  // the generic fallback is xsimd's own operation, the very one that trips GCC 12 on AVX-512:
  // it is checked on the other arches
  constexpr bool check_generic = !std::is_base_of<xsimd::avx512f, A>::value;
  reference::rng r(3);
  for (int trial = 0; trial < 100; ++trial) {
    alignas(64) float a[16], b[16], got[16];
    for (int i = 0; i < n; ++i) {
      a[i] = static_cast<float>(r.uniform(-100000, 100000)) / 100.0f;
      b[i] =
          i % 3 == 0 ? a[i] : static_cast<float>(r.uniform(-100000, 100000)) / 100.0f;  // ties too
    }
    const bf va = bf::load_aligned(a), vb = bf::load_aligned(b), va2 = xsimd::abs(va);
    simd::min_f32<A>(va, vb).store_aligned(got);
    for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::min(a[i], b[i]));
    simd::max_f32<A>(va, vb).store_aligned(got);
    for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::max(a[i], b[i]));
    simd::sqrt_f32<A>(va2).store_aligned(got);
    for (int i = 0; i < n; ++i)
      REQUIRE(got[i] == std::sqrt(std::abs(a[i])));  // IEEE square roots are exact
    if constexpr (check_generic) {
      simd::kernel::min_f32<A>(va, vb, xsimd::generic{}).store_aligned(got);
      for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::min(a[i], b[i]));
      simd::kernel::max_f32<A>(va, vb, xsimd::generic{}).store_aligned(got);
      for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::max(a[i], b[i]));
      simd::kernel::sqrt_f32<A>(va2, xsimd::generic{}).store_aligned(got);
      for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::sqrt(std::abs(a[i])));
    }
  }
}
