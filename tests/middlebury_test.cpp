// Accuracy regression on the four Middlebury scenes of tests/data: bad-2 over all pixels with
// known ground truth and over non-occluded ones, with the library's defaults. The bounds sit
// just above what was measured (README, "Accuracy"), so any regression fails the build.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdlib>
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

namespace {

// Keys' cubic (a = -0.5) weight of a sample t px away.
double cubic(double t) {
  t = std::fabs(t);
  return t < 1 ? (1.5 * t - 2.5) * t * t + 1 : t < 2 ? ((-0.5 * t + 2.5) * t - 4) * t + 2 : 0;
}

// Camera k's raw image of a scene whose rectified images (by r) are `rectified`: each raw
// pixel's ray, undistorted and turned into the rectified frame, samples it (bicubic, so that
// the rectification's own bilinear resampling is the one that counts; 0 off the image).
image<std::uint8_t> raw_image(const camera_model& cam, const rectification& r, int k,
                              const camera_model& rect, image_view<const std::uint8_t> rectified) {
  image<std::uint8_t> raw(cam.width, cam.height);
  const double* m = r.rotation[k];
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      double nx, ny;
      detail::undistort(cam, x, y, nx, ny);
      const double rx = m[0] * nx + m[1] * ny + m[2], ry = m[3] * nx + m[4] * ny + m[5],
                   rz = m[6] * nx + m[7] * ny + m[8];
      const double u = rect.fx * rx / rz + rect.cx, v = rect.fy * ry / rz + rect.cy;
      const int u0 = static_cast<int>(std::floor(u)), v0 = static_cast<int>(std::floor(v));
      double value = 0;
      for (int dv = -1; dv <= 2; ++dv)
        for (int du = -1; du <= 2; ++du) {
          const int su = u0 + du, sv = v0 + dv;
          if (su >= 0 && sv >= 0 && su < rectified.width && sv < rectified.height)
            value += cubic(u - su) * cubic(v - sv) * rectified(su, sv);
        }
      raw(x, y) = static_cast<std::uint8_t>(std::lround(std::min(255.0, std::max(0.0, value))));
    }
  return raw;
}

}  // namespace

TEST_CASE("cones through an unrectified pair: rectified and matched, it scores as the scene",
          "[middlebury][rectification]") {
  // The cones images taken as the rectified images of a raw pair (rotations up to 3 degrees,
  // unequal focal lengths and principal points, k1 = -0.25): their raw images, rectified again,
  // must match as well as cones itself, to 1 point of bad-2.
  tool::scene s;
  std::string error;
  REQUIRE(tool::load_scene(std::string(TRISTEREO_TEST_DATA) + "/middlebury/cones", s, error));
  const int w = s.left.width(), h = s.left.height();
  camera_rig rig;
  rig.base.width = rig.right.width = w;
  rig.base.height = rig.right.height = h;
  rig.base.fx = 430;
  rig.base.fy = 432;
  rig.base.cx = 227;
  rig.base.cy = 186;
  rig.right.fx = 425;
  rig.right.fy = 428;
  rig.right.cx = 221;
  rig.right.cy = 190.5;
  const double k_base[5] = {-0.25, 0.05, 0.0005, -0.0004, 0};
  const double k_right[5] = {-0.25, 0.07, -0.0006, 0.0003, 0};
  for (int i = 0; i < 5; ++i) {
    rig.base.distortion[i] = k_base[i];
    rig.right.distortion[i] = k_right[i];
  }
  rotation_from_angles(-1.5, 3.0, 1.0, rig.right.rotation);
  set_centre(rig.right, 0.1, 0.002, -0.003);
  rectification r;
  REQUIRE(rectify(rig, rectification_parameters{}, r).ok());
  REQUIRE(r.rectified.base.width == w);
  const image<std::uint8_t> raw_left = raw_image(rig.base, r, 0, r.rectified.base, s.left.view());
  const image<std::uint8_t> raw_right =
      raw_image(rig.right, r, 1, r.rectified.right, s.right.view());

  // rectify them again through the fixed-point maps and the remap stage
  image<std::uint8_t> again[2];
  image<std::uint8_t> seen(w, h);  // base pixels that see the raw images (both of them)
  const image<std::uint8_t>* raws[2] = {&raw_left, &raw_right};
  const camera_model* cams[2] = {&rig.base, &rig.right};
  const camera_model* rects[2] = {&r.rectified.base, &r.rectified.right};
  for (int k = 0; k < 2; ++k) {
    image<std::int16_t> xy(2 * w, h);
    image<std::uint16_t> fraction(w, h);
    again[k] = image<std::uint8_t>(w, h);
    REQUIRE(rectification_map(*cams[k], r.rotation[k], *rects[k], xy.view(), fraction.view()).ok());
    REQUIRE(remap<std::uint8_t>(raws[k]->view(), xy.view(), fraction.view(), again[k].view()).ok());
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int sx = xy(2 * x, y), sy = xy(2 * x + 1, y);
        const bool inside = sx >= 0 && sy >= 0 && sx + 1 < w && sy + 1 < h;
        seen(x, y) = k == 0 ? 255 * inside : seen(x, y) * inside;
      }
  }
  // the round trip blurs by two bilinear resamplings, no more
  double difference = 0;
  long count = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (seen(x, y)) {
        difference += std::abs(again[0](x, y) - s.left(x, y));
        ++count;
      }
  difference /= static_cast<double>(count);
  INFO(count << " of " << w * h << " pixels see both raw images");
  CHECK(count > w * h * 8 / 10);
  INFO("mean |rectified - cones| " << difference << " grey levels");
  CHECK(difference < 4);

  matcher_parameters mp;
  mp.disparities = s.disparities;
  binocular<census_9x7, sgm<8>, levels<1>> m(w, h, mp);
  REQUIRE(m.state().ok());
  image<float> direct(w, h), chain(w, h);
  REQUIRE(m.compute(s.left.view(), s.right.view(), direct.view()).ok());
  REQUIRE(m.compute(again[0].view(), again[1].view(), chain.view()).ok());
  const double bad_direct = tool::evaluate(direct.view(), s.truth.view(), seen.view()).bad2();
  const double bad_chain = tool::evaluate(chain.view(), s.truth.view(), seen.view()).bad2();
  INFO("bad-2: cones " << bad_direct << " %, through the raw rig " << bad_chain << " %");
  CHECK(bad_chain <= bad_direct + 1.0);
}
