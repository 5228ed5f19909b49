// The polarization-aware pipeline end to end on a rendered window scene, and its bad input.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <string>
#include <unistd.h>

#include <tristereo/tristereo.hpp>

#include "metrics.hpp"
#include "scene.hpp"
#include "scene_command.hpp"

using namespace tristereo;

namespace {

class temp_dir {
 public:
  temp_dir() {
    char pattern[] = "/tmp/tristereo_polarized_test_XXXXXX";
    const char* p = ::mkdtemp(pattern);
    path_ = p != nullptr ? p : "";
  }
  ~temp_dir() { std::system(("rm -rf '" + path_ + "'").c_str()); }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

tool::scene render(const temp_dir& dir, const std::string& preset, int seed) {
  const std::string folder = dir.path() + "/" + preset;
  REQUIRE(tool::cmd_scene({"--preset", preset, "--seed", std::to_string(seed), "--out", folder,
                           "--width", "320", "--height", "240"}) == 0);
  tool::scene s;
  std::string error;
  REQUIRE(tool::load_scene(folder, s, error));
  REQUIRE(!s.polar_raw.empty());
  REQUIRE(s.polar_bits > 0);
  return s;
}

const image<std::uint8_t>* mask(const tool::scene& s, const char* name) {
  for (const auto& m : s.masks)
    if (m.first == name) return &m.second;
  return nullptr;
}

}  // namespace

TEST_CASE("plane fill corrects the reflected depth on windows", "[polarized]") {
  temp_dir dir;
  const tool::scene s = render(dir, "facade_brick", 1);
  const image<std::uint8_t>* specular = mask(s, "specular");
  REQUIRE(specular != nullptr);
  polarized_parameters p;
  p.matcher.disparities = s.disparities;
  p.mosaic.bits = s.polar_bits;
  for (int i = 0; i < 4; ++i) p.mosaic.pattern.angles[i] = s.polar_pattern[i];
  image<float> filled(s.left.width(), s.left.height()), plain(s.left.width(), s.left.height());
  polarized<binocular<>> m(s.polar_raw.width(), s.polar_raw.height(), p);
  REQUIRE(m.state().ok());
  REQUIRE(m.compute(s.polar_raw.view(), s.right.view(), filled.view()).ok());
  p.fill_planes = false;
  polarized<binocular<>> unfilled(s.polar_raw.width(), s.polar_raw.height(), p);
  REQUIRE(unfilled.compute(s.polar_raw.view(), s.right.view(), plain.view()).ok());

  const tool::accuracy before = tool::evaluate(plain.view(), s.truth.view(), specular->view());
  const tool::accuracy after = tool::evaluate(filled.view(), s.truth.view(), specular->view());
  const tool::accuracy all_before = tool::evaluate(plain.view(), s.truth.view());
  const tool::accuracy all_after = tool::evaluate(filled.view(), s.truth.view());
  int filled_regions = 0;
  for (int i = 0; i < m.region_count(); ++i)
    filled_regions += m.fill_results()[i].outcome == fill_outcome::filled;
  INFO("specular bad-2 " << before.bad2() << " -> " << after.bad2() << " %, all "
                         << all_before.bad2() << " -> " << all_after.bad2() << " %, "
                         << filled_regions << " of " << m.region_count() << " regions filled");
  CHECK(specular->width() == s.left.width());
  CHECK(after.pixels > 1000);
  // Measured: specular bad-2 7.14 -> 0.50 %, all pixels 12.50 -> 11.21 %, 25 of 28 regions
  // filled. Bounds a point (the specular pixels) and 0.3 points (all, of which they are a
  // ninth) above; without the fill the same numbers must fail them.
  const double specular_bound = 1.5, all_bound = 11.5;
  CHECK(after.bad2() < specular_bound);
  CHECK(all_after.bad2() < all_bound);
  CHECK(filled_regions >= 24);
  CHECK_FALSE(before.bad2() < specular_bound);
  CHECK_FALSE(all_before.bad2() < all_bound);
  // only pixels of specular regions and those of the reflections step are filled, and only
  // there does the output change
  long outside = 0, changed_outside = 0, reflections = 0;
  for (int i = 0; i < m.region_count(); ++i) reflections += m.fill_results()[i].reflection_pixels;
  for (int y = 0; y < s.left.height(); ++y)
    for (int x = 0; x < s.left.width(); ++x) {
      const bool f = m.filled()(x, y) != 0;
      outside += f && m.labels()(x, y) == 0;
      changed_outside += !f && std::memcmp(&filled(x, y), &plain(x, y), sizeof(float)) != 0;
    }
  CHECK(outside == reflections);
  CHECK(changed_outside == 0);
}

TEST_CASE("the polarized pipeline rejects bad mosaics with clear errors", "[polarized][errors]") {
  polarized_parameters p;
  p.matcher.disparities = 16;
  CHECK(polarized<binocular<>>(63, 40, p).state().code() == errc::bad_format);  // odd width
  CHECK(polarized<binocular<>>(64, 41, p).state().code() == errc::bad_format);  // odd height
  CHECK(polarized<binocular<>>(0, 40, p).state().code() == errc::empty_image);
  p.mosaic.pattern.angles[3] = 90;  // not a permutation of 0/45/90/135
  CHECK(!polarized<binocular<>>(64, 40, p).state().ok());
  p.mosaic = mosaic_format{};
  p.mosaic.bits = 17;
  CHECK(!polarized<binocular<>>(64, 40, p).state().ok());
  p.mosaic.bits = 12;
  polarized<binocular<>> m(64, 40, p);
  REQUIRE(m.state().ok());
  image<std::uint16_t> raw(64, 40), small(62, 40);
  image<std::uint8_t> right(64, 40), narrow(63, 40);
  image<float> out(64, 40);
  CHECK(m.compute(raw.view(), right.view(), out.view()).ok());
  raw(5, 7) = 4096;  // beyond 12 bits
  CHECK(m.compute(raw.view(), right.view(), out.view()).code() == errc::bad_format);
  raw(5, 7) = 0;
  CHECK(m.compute(small.view(), right.view(), out.view()).code() == errc::size_mismatch);
  CHECK(m.compute(raw.view(), narrow.view(), out.view()).code() == errc::size_mismatch);
}
