// Accuracy regression on the four Middlebury scenes of tests/data: bad-2 over all pixels with
// known ground truth and over non-occluded ones, with the library's defaults. The bounds sit
// just above what was measured (README, "Accuracy"), so any regression fails the build.
#include <catch2/catch.hpp>

#include <string>

#include <tristereo/tristereo.hpp>

#include "metrics.hpp"
#include "scene.hpp"

using namespace tristereo;

namespace {

struct bound {
  const char* scene;
  double all, nonocc;  // bad-2 in percent, measured + margin
};

tool::accuracy run_scene(const std::string& name, tool::accuracy& nonocc) {
  tool::scene s;
  std::string error;
  REQUIRE(tool::load_scene(std::string(TRISTEREO_TEST_DATA) + "/middlebury/" + name, s, error));
  REQUIRE(s.disparities > 0);
  matcher_parameters p;
  p.disparities = s.disparities;
  binocular<> m(s.left.width(), s.left.height(), p);
  REQUIRE(m.state().ok());
  image<float> d(s.left.width(), s.left.height());
  REQUIRE(m.compute(s.left.view(), s.right.view(), d.view()).ok());
  REQUIRE(!s.masks.empty());
  REQUIRE(s.masks.front().first == "nonocc");
  nonocc = tool::evaluate(d.view(), s.truth.view(), s.masks.front().second.view());
  return tool::evaluate(d.view(), s.truth.view());
}

}  // namespace

TEST_CASE("Middlebury bad-2 stays at or below the measured figures", "[middlebury]") {
  // measured: tsukuba 4.36 / 2.81, venus 3.64 / 0.63, cones 12.96 / 3.17, teddy 13.60 / 4.35
  const bound bounds[] = {{"tsukuba", 4.50, 2.95}, {"venus", 3.80, 0.75}, {"cones", 13.10, 3.30}, {"teddy", 13.75, 4.50}};
  for (const bound& b : bounds) {
    tool::accuracy nonocc;
    const tool::accuracy all = run_scene(b.scene, nonocc);
    INFO(b.scene << ": bad-2 " << all.bad2() << " % (all), " << nonocc.bad2() << " % (non-occluded)");
    CHECK(all.pixels > 50000);
    CHECK(all.bad2() <= b.all);
    CHECK(nonocc.bad2() <= b.nonocc);
  }
}
