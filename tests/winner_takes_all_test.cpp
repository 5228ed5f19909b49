// Selection: winner-takes-all, uniqueness, sub-pixel and the left-right check against the
// scalar reference, bit for bit (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/selection.hpp"
#include "stage_checks.hpp"

TEST_CASE("winner-takes-all, uniqueness, sub-pixel and left-right check equal the reference",
          "[selection]") {
  TRISTEREO_REQUIRE_CPU();
  reference::rng r(77);
  for (int n : {1, 2, 3, 4, 15, 16, 17, 31, 64, 100, 256}) {
    const int w = n + 13, h = 3;
    const int stride = padded_disparities<std::uint16_t, A>(n);
    std::vector<std::uint16_t, std::allocator<std::uint16_t>> raw(
        static_cast<std::size_t>(w) * stride * h + 64);
    auto* base = reinterpret_cast<std::uint16_t*>(
        (reinterpret_cast<std::uintptr_t>(raw.data()) + 63) & ~std::uintptr_t{63});
    std::vector<long> flat(static_cast<std::size_t>(w) * h * n);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int d = 0; d < stride; ++d) {
          // small values: ties are frequent, and the lowest disparity must win them
          const std::uint16_t v =
              d < n ? static_cast<std::uint16_t>(r.uniform(0, y == 0 ? 5 : 4000)) : no_cost;
          base[(static_cast<std::size_t>(y) * w + x) * stride + d] = v;
          if (d < n) flat[(static_cast<std::size_t>(y) * w + x) * n + d] = v;
        }
    for (float uniqueness : {0.0f, 0.05f, 0.3f})
      for (int lr : {-1, 0, 1})
        for (bool sub : {true, false}) {
          const auto expected = reference::select(flat, w, h, n, uniqueness, lr, sub);
          std::vector<disparity_candidate> cand(static_cast<std::size_t>(w));
          std::vector<std::uint16_t> right(static_cast<std::size_t>(w));
          for (int y = 0; y < h; ++y) {
            const std::uint16_t* row = base + static_cast<std::size_t>(y) * w * stride;
            winner_takes_all_row<A>(row, w, n, stride, cand.data(), uniqueness > 0.0f);
            right_disparity_row(row, w, n, stride, right.data());
            for (int x = 0; x < w; ++x) {
              const auto& c = cand[static_cast<std::size_t>(x)];
              const bool valid = is_unique(c, uniqueness) &&
                                 (lr < 0 || is_consistent(x, c.disparity, right.data(), lr, w));
              const float got =
                  valid ? (sub ? subpixel_disparity(c) : float(c.disparity)) : invalid_disparity;
              const float want = expected[static_cast<std::size_t>(y) * w + x];
              INFO("N = " << n << " x = " << x << " y = " << y << " uniqueness " << uniqueness
                          << " lr " << lr);
              REQUIRE(std::memcmp(&got, &want, sizeof got) == 0);
            }
          }
        }
  }
}
