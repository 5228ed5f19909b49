// The Hamming cost volume against its scalar reference, bit for bit, at awkward sizes and
// disparity counts (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/census.hpp"
#include "reference/random.hpp"
#include "stage_checks.hpp"

namespace {

template <class Window>
void check_cost(const size_case& s, int n, std::uint64_t seed) {
  std::vector<std::uint8_t> ls, rs;
  const auto left = reference::random_image(ls, s.w, s.h, s.stride, seed);
  const auto right = reference::random_image(rs, s.w, s.h, s.stride, seed + 1);
  const int n8 = padded_disparities<std::uint8_t, A>(n);
  const census_image base = census_of<Window>(left, false);
  const census_image partner = census_of<Window>(right, true, n8);
  cost_volume<std::uint8_t> volume;
  REQUIRE(volume.resize(s.w, s.h, n, n8).ok());
  REQUIRE(horizontal_cost<Window, A>(base.view(), partner.view(), volume.view()).ok());
  const auto expected = reference::horizontal_cost(
      reference::census(left, Window::width, Window::height),
      reference::census(right, Window::width, Window::height), s.w, s.h, n, Window::bits);
  long mismatches = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x)
      for (int d = 0; d < n; ++d)
        mismatches +=
            volume.view().at(x, y)[d] != expected[(static_cast<std::size_t>(y) * s.w + x) * n + d];
  INFO(Window::width << "x" << Window::height << " on " << s.w << "x" << s.h << ", N = " << n);
  CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("Hamming cost volume equals the scalar reference", "[cost]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 101;
  for (const auto& s : sizes) {
    for (int n : {1, 15, 16, 17, 64, 128, 256}) {
      if (n > s.w) continue;
      if (s.w * s.h > 100000 && n != 64 && n != 17) continue;  // the big image: two ranges suffice
      check_cost<census_9x7>(s, n, seed++);
    }
    check_cost<census_5x5>(s, 1, seed++);
    if (s.w >= 17) check_cost<census_7x7>(s, 17, seed++);
  }
  check_cost<census_9x7>({300, 6, 300}, 256, seed++);
  check_cost<census_5x5>({300, 6, 305}, 256, seed++);
}
