// Winner-takes-all selection over an aggregated cost row, with what the later checks need:
// the best disparity (the lowest one on ties), its cost, the best cost at least two disparities
// away (for the uniqueness test), and the costs on either side (for the sub-pixel fit).
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

#include "../simd/ops.hpp"

TRISTEREO_NAMESPACE_BEGIN

inline constexpr std::uint16_t no_cost = 0xFFFF;  // "there is no such disparity"

struct disparity_candidate {
  std::uint16_t disparity = 0;
  std::uint16_t cost = no_cost;
  std::uint16_t second = no_cost;  // best cost with |d - disparity| > 1
  std::uint16_t minus = no_cost;   // cost at disparity - 1
  std::uint16_t plus = no_cost;    // cost at disparity + 1
};

// Uniqueness test: the match is ambiguous when the best non-adjacent cost is within `ratio`
// of the best one, i.e. when second - best < ratio * second. ratio = 0 accepts every match.
inline bool is_unique(const disparity_candidate& c, float ratio) noexcept {
  if (c.second == no_cost) return true;
  return static_cast<double>(c.second - c.cost) >=
         static_cast<double>(ratio) * static_cast<double>(c.second);
}

// Selects every pixel of a row of S (pixel p's costs start at sum + p * stride; padded lanes
// must hold no_cost, as path_aggregation leaves them). second = false leaves
// disparity_candidate::second at no_cost (what a uniqueness ratio of 0 needs) and skips a pass.
template <class A = simd::default_arch>
inline void winner_takes_all_row(const std::uint16_t* sum, int width, int disparities,
                                 std::ptrdiff_t stride, disparity_candidate* out,
                                 bool second = true) noexcept {
  using b16 = simd::batch<std::uint16_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint16_t, A>());
  const int vectors = (disparities + n - 1) / n;
  const b16 iota = simd::iota<std::uint16_t, A>();
  const b16 none(no_cost);
  const b16 step(static_cast<std::uint16_t>(n));
  for (int x = 0; x < width; ++x) {
    const std::uint16_t* s = sum + x * stride;
    // one pass: per lane the smallest cost and the first disparity that has it; then the
    // smallest over lanes, and the lowest disparity among the lanes that hold it (no branch on
    // where the minimum lies)
    b16 m = simd::load_aligned<std::uint16_t, A>(s), at = iota, lane = iota;
    for (int k = 1; k < vectors; ++k) {
      const b16 v = simd::load_aligned<std::uint16_t, A>(s + k * n);
      lane = lane + step;
      at = simd::select(v < m, lane, at);
      m = xsimd::min(m, v);
    }
    const std::uint16_t best = simd::reduce_min<A>(m);
    const int d = simd::reduce_min<A>(simd::select(m == b16(best), at, none));
    disparity_candidate& c = out[x];
    c.disparity = static_cast<std::uint16_t>(d);
    c.cost = best;
    c.second = no_cost;
    if (second) {
      // best of the disparities outside [d-1, d+1]: mask those three lanes out
      b16 rest = none;
      for (int k = 0; k < vectors; ++k) {
        b16 v = simd::load_aligned<std::uint16_t, A>(s + k * n);
        if (k * n <= d + 1 && d - 1 < (k + 1) * n) {
          // lane index minus (d - 1), wrapped: below 3 exactly for d-1, d, d+1
          const b16 rel = iota + b16(static_cast<std::uint16_t>(k * n - d + 1));
          v = simd::select(rel < b16(std::uint16_t{3}), none, v);
        }
        rest = xsimd::min(rest, v);
      }
      c.second = simd::reduce_min<A>(rest);
    }
    c.minus = d > 0 ? s[d - 1] : no_cost;
    c.plus = d + 1 < disparities ? s[d + 1] : no_cost;
  }
}

TRISTEREO_NAMESPACE_END
