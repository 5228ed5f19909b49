// SGM path aggregation against the scalar recurrence, bit for bit, and at the worst case of
// 16-bit sums (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/sgm.hpp"
#include "stage_checks.hpp"

namespace {

template <int Paths>
void check_sgm(int w, int h, int n, int max_cost, const sgm_penalties& pen, std::uint64_t seed) {
  std::vector<int> flat;
  const auto costs = random_costs(w, h, n, max_cost, seed, flat);
  std::vector<std::uint8_t> gs;
  const auto guide = reference::random_image(gs, w, h, w, seed + 5);
  cost_volume<std::uint16_t> sum;
  path_aggregation<Paths, A> probe;
  REQUIRE(probe.configure(w, n, pen, max_cost).ok());
  REQUIRE(sum.resize(w, h, n, probe.sum_stride()).ok());
  aligned_buffer memory(aggregation_workspace_bytes<Paths, A>(w, n, pen, max_cost));
  workspace ws(memory.data(), memory.size());
  REQUIRE(aggregate_paths<Paths, A>(costs, guide, pen, max_cost, sum.view(), ws).ok());
  const auto expected =
      reference::sgm(flat, w, h, n, Paths, pen.p1, pen.p2, pen.adaptive_scale, guide);
  long mismatches = 0, padding = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int d = 0; d < n; ++d)
        mismatches +=
            sum.view().at(x, y)[d] != expected[(static_cast<std::size_t>(y) * w + x) * n + d];
      for (int d = n; d < sum.view().pixel_stride; ++d)
        padding += sum.view().at(x, y)[d] != no_cost;
    }
  INFO(Paths << " paths, " << w << "x" << h << ", N = " << n << ", P1 " << pen.p1 << ", P2 "
             << pen.p2 << ", adaptive " << pen.adaptive_scale);
  CHECK(mismatches == 0);
  CHECK(padding == 0);
}

}  // namespace

TEST_CASE("SGM path aggregation equals the scalar reference", "[sgm]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 1000;
  const sgm_penalties plain{10, 120, 0}, adaptive{8, 200, 20}, equal{30, 30, 0};
  for (int n : {1, 2, 3, 15, 16, 17, 33, 64}) {
    for (const auto& s : {size_case{1, 1, 1}, size_case{7, 3, 7}, size_case{70, 9, 70}}) {
      if (n > s.w && !(s.w == 1 && n == 1)) continue;
      check_sgm<8>(s.w, s.h, n, 62, plain, seed++);
      check_sgm<4>(s.w, s.h, n, 62, plain, seed++);
      check_sgm<8>(s.w, s.h, n, 62, adaptive, seed++);
    }
  }
  check_sgm<8>(41, 23, 17, 62, equal, seed++);
  // the edge of the byte path costs: max cost + P2 = 254 runs in bytes, 255 in uint16
  path_aggregation<8, A> probe;
  REQUIRE(probe.configure(50, 40, {10, 192, 0}, 62).ok());
  CHECK(probe.byte_paths());
  REQUIRE(probe.configure(50, 40, {10, 193, 0}, 62).ok());
  CHECK_FALSE(probe.byte_paths());
  check_sgm<8>(50, 7, 40, 62, {10, 192, 0}, seed++);
  check_sgm<8>(50, 7, 40, 62, {10, 193, 0}, seed++);
  check_sgm<8>(300, 4, 256, 62, plain, seed++);
  check_sgm<4>(257, 5, 128, 186, {20, 300, 0}, seed++);
  check_sgm<8>(631, 47, 64, 62, plain, seed++);
}

TEST_CASE("SGM at the worst case does not overflow 16 bits", "[sgm]") {
  TRISTEREO_REQUIRE_CPU();
  // Every cost is the largest a uint8 holds except one disparity that is free everywhere: after
  // P2 / max_cost steps each path sits at max_cost + P2 away from it, the bound of the recurrence,
  // and S reaches 8 (max_cost + P2) with the largest P2 that configure() accepts.
  const int w = 100, h = 90, n = 256, max_cost = 255, cheap = 77;
  const int p2 = 65534 / 8 - max_cost - 1;
  path_aggregation<8, A> probe;
  REQUIRE(probe.configure(w, n, {1, static_cast<std::uint16_t>(p2), 0}, max_cost).ok());
  REQUIRE_FALSE(probe.configure(w, n, {1, static_cast<std::uint16_t>(p2 + 2), 0}, max_cost).ok());
  std::vector<int> flat(static_cast<std::size_t>(w) * h * n, max_cost);
  cost_volume<std::uint8_t> costs;
  REQUIRE(costs.resize(w, h, n, padded_disparities<std::uint8_t, A>(n)).ok());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int d = 0; d < n; ++d) {
        const int c = d == cheap ? 0 : max_cost;
        costs.view().at(x, y)[d] = static_cast<std::uint8_t>(c);
        flat[(static_cast<std::size_t>(y) * w + x) * n + d] = c;
      }
  cost_volume<std::uint16_t> sum;
  REQUIRE(sum.resize(w, h, n, probe.sum_stride()).ok());
  const sgm_penalties pen{1, static_cast<std::uint16_t>(p2), 0};
  aligned_buffer memory(aggregation_workspace_bytes<8, A>(w, n, pen, max_cost));
  workspace ws(memory.data(), memory.size());
  REQUIRE(aggregate_paths<8, A>(costs, {}, pen, max_cost, sum.view(), ws).ok());
  const auto expected = reference::sgm(flat, w, h, n, 8, pen.p1, pen.p2);
  long largest = 0, mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int d = 0; d < n; ++d) {
        const long e = expected[(static_cast<std::size_t>(y) * w + x) * n + d];
        largest = e > largest ? e : largest;
        mismatches += sum.view().at(x, y)[d] != e;
      }
  CHECK(largest == 8 * (max_cost + p2));  // the bound is reached, and it is below 0xFFFF
  CHECK(largest < 0xFFFF);
  CHECK(mismatches == 0);
}
