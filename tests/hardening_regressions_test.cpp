// Regression tests for the bugs the hardening work (issue 9) found in the library, one test case
// each, besides the crashing inputs themselves (tests/fuzz/regressions/, replayed by the
// fuzz_replay_* tests).
#include <catch2/catch.hpp>

#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

using namespace tristereo;

TEST_CASE("a demosaic mode outside the enumeration is refused, not used to size the outputs", "[polarization][errors]") {
  // fuzz_polarized: polarized<> sized its images for full resolution (any mode but superpixel)
  // while demosaic() filled them as superpixel (any mode but bilinear), reading rows 2y and
  // 2y + 1 of the mosaic for every output row y: a heap overflow past the mosaic's last row.
  const auto unknown = static_cast<demosaic_mode>(2);
  CHECK(check_demosaic_mode(demosaic_mode::bilinear).ok());
  CHECK(check_demosaic_mode(demosaic_mode::superpixel).ok());
  CHECK(check_demosaic_mode(unknown).code() == errc::bad_parameter);

  const int w = 16, h = 8;
  std::vector<std::uint16_t> raw(static_cast<std::size_t>(w) * h, 100);
  image<float> s0(w, h);
  polarization_images out;
  out.s0 = s0.view();
  const status s = demosaic(image_view<const std::uint16_t>(raw.data(), w, h), mosaic_format{}, unknown, out);
  CHECK(s.code() == errc::bad_parameter);

  polarized_parameters p;
  p.matcher.disparities = 4;
  p.demosaic = unknown;
  polarized<binocular<>> m(w, h, p);
  CHECK(m.state().code() == errc::bad_parameter);
  image<std::uint8_t> right(w, h);
  image<float> disparity(w, h);
  CHECK(m.compute(image_view<const std::uint16_t>(raw.data(), w, h), right.view(), disparity.view()).code() ==
        errc::not_initialized);
}
