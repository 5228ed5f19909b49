// Sobel, gradient magnitude and direction bit for bit against the scalar reference at awkward
// sizes, and their argument checks (ctest: wires.<arch>).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/wires.hpp"
#include "wire_checks.hpp"

namespace {

// A binary image of 0 and 255: the largest gradients.
image_view<std::uint8_t> binary_image(std::vector<std::uint8_t>& storage, int w, int h,
                                      std::ptrdiff_t stride, std::uint64_t seed) {
  auto img = reference::random_image(storage, w, h, stride, seed, 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img(x, y) = img(x, y) ? 255 : 0;
  return img;
}

void check_sobel(image_view<const std::uint8_t> img) {
  const int w = img.width, h = img.height;
  guarded16 gh(w, h, w + 3), gv(w, h, w + 1);
  std::vector<std::byte> scratch(sobel_scratch_bytes(w));
  REQUIRE(sobel<A>(img, gh.view(), gv.view(), scratch.data(), scratch.size()).ok());
  const auto ref = rw::sobel(img);
  image<std::uint16_t> mag(w, h);
  image<std::uint8_t> dir(w, h);
  REQUIRE(gradient_magnitude<A>(gh.view(), gv.view(), mag.view()).ok());
  REQUIRE(gradient_direction<A>(gh.view(), gv.view(), dir.view()).ok());
  long mismatches = 0, mag_mismatches = 0, dir_mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      mismatches += gh.view()(x, y) != ref.H(x, y) || gv.view()(x, y) != ref.V(x, y);
      mag_mismatches += mag(x, y) != std::abs(ref.H(x, y)) + std::abs(ref.V(x, y));
      dir_mismatches += dir(x, y) != rw::direction(ref.H(x, y), ref.V(x, y));
    }
  INFO(w << "x" << h << " stride " << img.stride);
  CHECK(mismatches == 0);
  CHECK(mag_mismatches == 0);
  CHECK(dir_mismatches == 0);
  CHECK(gh.padding_intact());
  CHECK(gv.padding_intact());
}

}  // namespace

TEST_CASE("Sobel, magnitude and direction equal the scalar reference at awkward sizes", "[sobel]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 21;
  for (const auto& s : wire_sizes) {
    std::vector<std::uint8_t> storage;
    check_sobel(reference::random_image(storage, s.w, s.h, s.stride, seed++));
    check_sobel(binary_image(storage, s.w, s.h, s.stride, seed++));  // |H|, |V| up to 1020
  }
  // smooth content: every direction bin, gradients near the 22.5 degree borders
  const auto smooth = rw::smooth_noise(131, 67, 5, 2.0, 50, 128).image();
  check_sobel(smooth.view());
}

TEST_CASE("Sobel reports bad arguments", "[sobel]") {
  image<std::uint8_t> img(10, 8);
  image<std::int16_t> h(10, 8), v(10, 8), small(9, 8);
  std::vector<std::byte> scratch(sobel_scratch_bytes(10));
  CHECK(sobel<A>(img.view(), h.view(), small.view(), scratch.data(), scratch.size()).code() ==
        errc::size_mismatch);
  CHECK(sobel<A>(img.view(), h.view(), v.view(), scratch.data(), scratch.size() - 1).code() ==
        errc::bad_parameter);
  CHECK(
      sobel<A>(image_view<const std::uint8_t>{}, h.view(), v.view(), scratch.data(), scratch.size())
          .code() == errc::empty_image);
}
