// The census transform against its scalar reference, bit for bit, at awkward sizes
// (ctest: stages.<arch>).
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
void check_census(const size_case& s, std::uint64_t seed) {
  std::vector<std::uint8_t> storage;
  const auto img = reference::random_image(storage, s.w, s.h, s.stride, seed);
  const auto expected = reference::census(img, Window::width, Window::height);
  for (bool mirrored : {false, true}) {
    const census_image c = census_of<Window>(img, mirrored);
    long mismatches = 0;
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x)
        mismatches += c.view().code(x, y) != expected[static_cast<std::size_t>(y) * s.w + x];
    INFO(Window::width << "x" << Window::height << " on " << s.w << "x" << s.h
                       << (mirrored ? " mirrored" : ""));
    CHECK(mismatches == 0);
  }
}

}  // namespace

TEST_CASE("census transform equals the scalar reference", "[census]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 11;
  for (const auto& s : sizes) {
    check_census<census_5x5>(s, seed++);
    check_census<census_7x7>(s, seed++);
    check_census<census_9x7>(s, seed++);
  }
  // constant and two-level images: comparisons of equal values must give 0 bits
  std::vector<std::uint8_t> storage;
  const auto flat = reference::random_image(storage, 45, 13, 45, 3, 2);
  const auto expected = reference::census(flat, 9, 7);
  const census_image c = census_of<census_9x7>(flat, false);
  for (int y = 0; y < 13; ++y)
    for (int x = 0; x < 45; ++x)
      REQUIRE(c.view().code(x, y) == expected[static_cast<std::size_t>(y) * 45 + x]);
}
