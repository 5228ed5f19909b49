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

template <int Levels>
tool::accuracy run_scene(const std::string& name, tool::accuracy& nonocc) {
  tool::scene s;
  std::string error;
  REQUIRE(tool::load_scene(std::string(TRISTEREO_TEST_DATA) + "/middlebury/" + name, s, error));
  REQUIRE(s.disparities > 0);
  matcher_parameters p;
  p.disparities = s.disparities;
  binocular<census_9x7, sgm<8>, levels<Levels>> m(s.left.width(), s.left.height(), p);
  REQUIRE(m.state().ok());
  image<float> d(s.left.width(), s.left.height());
  REQUIRE(m.compute(s.left.view(), s.right.view(), d.view()).ok());
  REQUIRE(!s.masks.empty());
  REQUIRE(s.masks.front().first == "nonocc");
  nonocc = tool::evaluate(d.view(), s.truth.view(), s.masks.front().second.view());
  return tool::evaluate(d.view(), s.truth.view());
}

}  // namespace

void check(const bound* bounds, int count,
           tool::accuracy (*run)(const std::string&, tool::accuracy&)) {
  for (int i = 0; i < count; ++i) {
    const bound& b = bounds[i];
    tool::accuracy nonocc;
    const tool::accuracy all = run(b.scene, nonocc);
    INFO(b.scene << ": bad-2 " << all.bad2() << " % (all), " << nonocc.bad2()
                 << " % (non-occluded)");
    CHECK(all.pixels > 50000);
    CHECK(all.bad2() <= b.all);
    CHECK(nonocc.bad2() <= b.nonocc);
  }
}

TEST_CASE("Middlebury bad-2 with one level stays at or below the measured figures",
          "[middlebury]") {
  // measured: tsukuba 4.36 / 2.81, venus 3.64 / 0.63, cones 12.96 / 3.17, teddy 13.60 / 4.35
  const bound bounds[] = {{"tsukuba", 4.50, 2.95},
                          {"venus", 3.80, 0.75},
                          {"cones", 13.10, 3.30},
                          {"teddy", 13.75, 4.50}};
  check(bounds, 4, run_scene<1>);
}

TEST_CASE("Middlebury bad-2 with three levels stays at or below the measured figures",
          "[middlebury][hierarchy]") {
  // measured with the same penalties: tsukuba 5.09 / 3.35, venus 4.44 / 1.29, cones 14.58 / 4.34,
  // teddy 15.19 / 5.67
  const bound bounds[] = {{"tsukuba", 5.25, 3.50},
                          {"venus", 4.60, 1.45},
                          {"cones", 14.75, 4.50},
                          {"teddy", 15.35, 5.85}};
  check(bounds, 4, run_scene<3>);
}
