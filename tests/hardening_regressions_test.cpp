// Regression tests for the bugs the hardening work (issue 9) found in the library, one test case
// each, besides the crashing inputs themselves (tests/fuzz/regressions/, replayed by the
// fuzz_replay_* tests).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

using namespace tristereo;

TEST_CASE("a demosaic mode outside the enumeration is refused, not used to size the outputs",
          "[polarization][errors]") {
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
  const status s =
      demosaic(image_view<const std::uint16_t>(raw.data(), w, h), mosaic_format{}, unknown, out);
  CHECK(s.code() == errc::bad_parameter);

  polarized_parameters p;
  p.matcher.disparities = 4;
  p.demosaic = unknown;
  polarized<binocular<>> m(w, h, p);
  CHECK(m.state().code() == errc::bad_parameter);
  image<std::uint8_t> right(w, h);
  image<float> disparity(w, h);
  CHECK(m.compute(image_view<const std::uint16_t>(raw.data(), w, h), right.view(), disparity.view())
            .code() == errc::not_initialized);
}

TEST_CASE("float division and square root are correctly rounded on the default arch", "[simd]") {
  // under qemu (make check-aarch64): xsimd 8.1 divides and takes square roots of float lanes on
  // neon64 by Newton-refined estimates, an ulp off for about a third of the inputs, so DoLP
  // differed from x86; simd::div and simd::sqrt use the exact instructions
  using A = simd::default_arch;
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  long wrong_div = 0, wrong_sqrt = 0, wrong_sqrt32 = 0;
  alignas(64) float a[16], b[16], q[16], r[16], t[16];
  for (int trial = 0; trial < 4000; ++trial) {
    for (int i = 0; i < n; ++i) {
      a[i] = static_cast<float>((trial * 7919 + i * 104729) % 1000003) * 0.37f + 1.0f;
      b[i] = static_cast<float>((trial * 31 + i * 17) % 9973) * 0.011f + 3.0f;
    }
    simd::div<A>(bf::load_aligned(a), bf::load_aligned(b)).store_aligned(q);
    simd::sqrt<A>(bf::load_aligned(a)).store_aligned(r);
    simd::sqrt_f32<A>(bf::load_aligned(a)).store_aligned(t);
    for (int i = 0; i < n; ++i) {
      wrong_div += q[i] != a[i] / b[i];
      wrong_sqrt += r[i] != std::sqrt(a[i]);
      wrong_sqrt32 += t[i] != std::sqrt(a[i]);
    }
  }
  INFO(A::name());
  CHECK(wrong_div == 0);
  CHECK(wrong_sqrt == 0);
  CHECK(wrong_sqrt32 == 0);
}
