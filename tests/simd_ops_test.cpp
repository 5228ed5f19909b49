// The SIMD operations of simd/ops.hpp against their scalar definitions and xsimd's generic
// fallback, on the arch this program is compiled for (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cstdint>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "stage_checks.hpp"

TEST_CASE("simd operations equal their scalar definitions and the generic fallback", "[simd]") {
  TRISTEREO_REQUIRE_CPU();
  using b8 = simd::batch<std::uint8_t, A>;
  using b16 = simd::batch<std::uint16_t, A>;
  constexpr int n8 = static_cast<int>(simd::lanes<std::uint8_t, A>());
  constexpr int n16 = static_cast<int>(simd::lanes<std::uint16_t, A>());
  reference::rng r(7);
  for (int trial = 0; trial < 200; ++trial) {
    alignas(64) std::uint8_t bytes[128];
    alignas(64) std::uint16_t a[64], b[64], out[64], gen[64];
    for (auto& v : bytes) v = static_cast<std::uint8_t>(r.next());
    // small ranges make ties and repeated minima common
    const int range = trial % 2 ? 0xFFFF : 8;
    for (int i = 0; i < 64; ++i) {
      a[i] = static_cast<std::uint16_t>(r.uniform(0, range));
      b[i] = static_cast<std::uint16_t>(r.uniform(0, range));
    }
    // popcount8
    const b8 x = b8::load_aligned(bytes);
    simd::popcount8<A>(x).store_aligned(bytes + 64);
    for (int i = 0; i < n8; ++i) REQUIRE(bytes[64 + i] == __builtin_popcount(bytes[i]));
    simd::kernel::popcount8<A>(x, xsimd::generic{}).store_aligned(bytes + 64);
    for (int i = 0; i < n8; ++i) REQUIRE(bytes[64 + i] == __builtin_popcount(bytes[i]));
    // reduce_min and find_first
    const b16 va = b16::load_aligned(a), vb = b16::load_aligned(b);
    std::uint16_t m = a[0];
    for (int i = 0; i < n16; ++i) m = a[i] < m ? a[i] : m;
    REQUIRE(simd::reduce_min<A>(va) == m);
    REQUIRE(simd::kernel::reduce_min<A>(va, xsimd::generic{}) == m);
    // min_broadcast: the minimum in every lane (the SGM kernel's horizontal path)
    simd::min_broadcast<A>(va).store_aligned(out);
    simd::kernel::min_broadcast<A>(va, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      REQUIRE(out[i] == m);
      REQUIRE(gen[i] == m);
    }
    {
      alignas(64) std::uint8_t small[64], got8[64];
      for (auto& v : small)
        v = static_cast<std::uint8_t>(trial % 2 ? r.next() : 200 + r.uniform(0, 8));
      const b8 vs = b8::load_aligned(small);
      std::uint8_t m8 = small[0];
      for (int i = 0; i < n8; ++i) m8 = small[i] < m8 ? small[i] : m8;
      REQUIRE(simd::reduce_min<A>(vs) == m8);
      simd::min_broadcast<A>(vs).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == m8);
      simd::kernel::min_broadcast<A>(vs, xsimd::generic{}).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == m8);
      // lookup256 (the SGM's P2 table; every index, both halves of the table)
      std::uint8_t table[256];
      for (auto& v : table) v = static_cast<std::uint8_t>(r.next());
      simd::lookup256<A>(table, x).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == table[bytes[i]]);
      simd::kernel::lookup256<A>(table, x, xsimd::generic{}).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == table[bytes[i]]);
    }
    {
      // interleave (uint16): [a0, b0, a1, b1, ...] across the whole vector
      alignas(64) std::uint16_t low[64], high[64];
      b16 lo, hi;
      for (int generic = 0; generic < 2; ++generic) {
        if (generic)
          simd::kernel::interleave<A>(va, vb, lo, hi, xsimd::generic{});
        else
          simd::interleave<A>(va, vb, lo, hi);
        lo.store_aligned(low);
        hi.store_aligned(high);
        for (int i = 0; i < n16; ++i) {
          const int j = 2 * i % n16;  // lanes 2i and 2i + 1 of [low, high]
          REQUIRE((i < n16 / 2 ? low : high)[j] == a[i]);
          REQUIRE((i < n16 / 2 ? low : high)[j + 1] == b[i]);
        }
      }
      // widening_sum: the SGM's backward sums (four byte paths plus the compact S_f times 4),
      // near the top of the range too, where the word sums wrap
      alignas(64) std::uint8_t terms[5][64];
      for (auto& t : terms)
        for (auto& v : t)
          v = static_cast<std::uint8_t>(trial % 3 == 0 ? 255 - r.uniform(0, 3) : r.next());
      const b8 paths[4] = {b8::load_aligned(terms[0]), b8::load_aligned(terms[1]),
                           b8::load_aligned(terms[2]), b8::load_aligned(terms[3])};
      simd::widening_sum<2>(paths, b8::load_aligned(terms[4]), lo, hi);
      lo.store_aligned(low);
      hi.store_aligned(high);
      for (int i = 0; i < n8; ++i) {
        const int sum = terms[0][i] + terms[1][i] + terms[2][i] + terms[3][i] + 4 * terms[4][i];
        REQUIRE((i < n16 ? low[i] : high[i - n16]) == sum);
      }
      const b8 two[2] = {paths[0], paths[1]};
      simd::widening_sum<0>(two, b8(std::uint8_t{0}), lo, hi);
      lo.store_aligned(low);
      hi.store_aligned(high);
      for (int i = 0; i < n8; ++i)
        REQUIRE((i < n16 ? low[i] : high[i - n16]) == terms[0][i] + terms[1][i]);
    }
    int first = -1;
    for (int i = 0; i < n16 && first < 0; ++i)
      if (a[i] == b[0]) first = i;
    REQUIRE(simd::find_first<A>(va, b[0]) == first);
    REQUIRE(simd::kernel::find_first<A>(va, b[0], xsimd::generic{}) == first);
    // load_widen
    simd::load_widen<A>(bytes).store_aligned(out);
    simd::kernel::load_widen<A>(bytes, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      REQUIRE(out[i] == bytes[i]);
      REQUIRE(gen[i] == bytes[i]);
    }
    // average, interleave_low and narrow
    const b8 x2 = b8::load_aligned(bytes + 64);
    alignas(64) std::uint8_t got[64], gen8[64];
    simd::average<A>(x, x2).store_aligned(got);
    simd::kernel::average<A>(x, x2, xsimd::generic{}).store_aligned(gen8);
    for (int i = 0; i < n8; ++i) {
      const int want = (bytes[i] + bytes[64 + i] + 1) >> 1;
      REQUIRE(got[i] == want);
      REQUIRE(gen8[i] == want);
    }
    simd::interleave_low<A>(x, x2).store_aligned(got);
    simd::kernel::interleave_low<A>(x, x2, xsimd::generic{}).store_aligned(gen8);
    for (int i = 0; i < n8; ++i) {
      const int want = i % 2 == 0 ? bytes[i / 2] : bytes[64 + i / 2];
      REQUIRE(got[i] == want);
      REQUIRE(gen8[i] == want);
    }
    {
      alignas(64) std::uint16_t wide[64];
      for (int i = 0; i < 64; ++i)
        wide[i] = static_cast<std::uint16_t>(r.uniform(0, trial % 3 == 0 ? 300 : 255));
      const b16 lo = b16::load_aligned(wide), hi = b16::load_aligned(wide + n16);
      simd::narrow<A>(lo, hi).store_aligned(got);
      simd::kernel::narrow<A>(lo, hi, xsimd::generic{}).store_aligned(gen8);
      for (int i = 0; i < 2 * n16; ++i) {
        const int want = wide[i] > 255 ? 255 : wide[i];
        REQUIRE(got[i] == want);
        REQUIRE(gen8[i] == want);
      }
    }
    // shifts across two vectors
    simd::shift_in_first(va, vb).store_aligned(out);
    simd::kernel::shift_in_first<A>(va, vb, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      const std::uint16_t want = i == 0 ? a[n16 - 1] : b[i - 1];
      REQUIRE(out[i] == want);
      REQUIRE(gen[i] == want);
    }
    simd::shift_in_last(va, vb).store_aligned(out);
    simd::kernel::shift_in_last<A>(va, vb, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      const std::uint16_t want = i + 1 < n16 ? a[i + 1] : b[0];
      REQUIRE(out[i] == want);
      REQUIRE(gen[i] == want);
    }
  }
}
