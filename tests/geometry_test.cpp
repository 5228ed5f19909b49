// Rigs and reprojection (include/tristereo/geometry): a rectified L rig and a fronto-parallel
// plane, against the pinhole model written out here (Z = f B / (d + doffs), X = (x - cx) Z / f);
// OpenCV's Q against the same; and every rig the library must refuse.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <tristereo/geometry/reprojection.hpp>
#include <tristereo/geometry/rig.hpp>

using namespace tristereo;

namespace {

// f = 500 px, principal point (319.5, 239.5); right 0.12 m to the right with its principal
// point 3 px further right (doffs = 3), top 0.09 m above.
camera_rig l_rig() {
  camera_rig rig;
  for (camera_model* c : {&rig.base, &rig.right, &rig.top}) {
    c->width = 640;
    c->height = 480;
    c->fx = c->fy = 500;
    c->cx = 319.5;
    c->cy = 239.5;
  }
  rig.right.cx = 322.5;
  rig.right.translation[0] = -0.12;
  rig.top.translation[1] = 0.09;
  rig.has_top = true;
  return rig;
}

// A rotation of angle degrees about the y axis.
void rotate_y(camera_model& c, double degrees) {
  const double a = degrees * 3.14159265358979323846 / 180, s = std::sin(a), co = std::cos(a);
  const double r[9] = {co, 0, s, 0, 1, 0, -s, 0, co};
  std::memcpy(c.rotation, r, sizeof r);
}

std::string refusal(const camera_rig& rig) {
  stereo_geometry g;
  const status s = rectified_geometry(rig, g);
  return s ? "accepted" : s.message();
}

}  // namespace

TEST_CASE("a rectified L rig: its geometry, depth and points of a plane", "[geometry]") {
  stereo_geometry g;
  REQUIRE(rectified_geometry(l_rig(), g).ok());
  CHECK(g.focal == 500);
  CHECK(g.baseline == Approx(0.12));
  CHECK(g.doffs == Approx(3.0));
  CHECK(g.vertical_ratio() == Approx(0.75));

  // a plane at Z = 4 m: every pixel's disparity is f B / Z - doffs = 12
  const int w = 64, h = 48;
  image<float> disparity(w, h), depth(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) disparity(x, y) = 500.0f * 0.12f / 4.0f - 3.0f;
  disparity(5, 7) = std::numeric_limits<float>::infinity();  // invalid
  disparity(6, 7) = -3.0f;                                   // d + doffs = 0: at infinity
  disparity(7, 7) = -4.0f;                                   // beyond infinity
  REQUIRE(depth_from_disparity(disparity.view(), g, depth.view()).ok());
  double q[16];
  reprojection_matrix(g, q);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = disparity(x, y);
      double p[3];
      if (y == 7 && x >= 5 && x <= 7) {
        CHECK(std::isinf(depth(x, y)));
        CHECK_FALSE(reproject(g, x, y, d, p));
        continue;
      }
      REQUIRE(depth(x, y) == Approx(4.0).epsilon(1e-6));
      REQUIRE(reproject(g, x, y, d, p));
      CHECK(p[0] == Approx((x - 319.5) * 4.0 / 500).epsilon(1e-9));
      CHECK(p[1] == Approx((y - 239.5) * 4.0 / 500).epsilon(1e-9));
      CHECK(p[2] == Approx(4.0).epsilon(1e-9));
      // OpenCV's reprojectImageTo3D: [X Y Z W] = Q [x y d 1], the point (X, Y, Z) / W
      const double v[4] = {double(x), double(y), double(d), 1};
      double out[4] = {0, 0, 0, 0};
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) out[i] += q[4 * i + j] * v[j];
      for (int i = 0; i < 3; ++i) CHECK(out[i] / out[3] == Approx(p[i]).epsilon(1e-12));
    }
}

TEST_CASE("rigs that are wrong, or not rectified, are refused with the reason", "[geometry]") {
  CHECK(validate(l_rig()).ok());
  camera_rig rig = l_rig();
  rig.right.fx = 0;
  CHECK(refusal(rig) == "the right camera's focal lengths must be positive");
  rig = l_rig();
  rig.base.fy = -500;
  CHECK(refusal(rig) == "the base camera's focal lengths must be positive");
  rig = l_rig();
  rig.top.cx = std::nan("");
  CHECK(refusal(rig) == "the top camera's focal lengths must be positive");
  rig = l_rig();
  rig.right.rotation[0] = 1.01;  // not orthonormal
  CHECK(refusal(rig) == "the right camera's rotation is not orthonormal");
  rig = l_rig();
  rig.top.rotation[8] = -1;  // a reflection: determinant -1
  CHECK(refusal(rig) == "the top camera's rotation is not orthonormal");
  rig = l_rig();
  rig.right.width = 320;
  CHECK(refusal(rig) == "the right camera's image size differs from the base camera's");
  rig = l_rig();
  rig.base.height = 0;
  CHECK(refusal(rig) == "the base camera's image size must be positive");
  rig = l_rig();
  rig.right.translation[0] = 0;
  CHECK(refusal(rig) == "the right camera sits on the base camera");
  rig = l_rig();
  rig.top.translation[0] = -0.1;  // 5.7 degrees from the horizontal baseline
  rig.top.translation[1] = 0.01;
  CHECK(refusal(rig).find("within 30 degrees") != std::string::npos);

  // valid rigs whose images are not rectified
  rig = l_rig();
  rotate_y(rig.right, 1.0);
  CHECK(validate(rig).ok());
  CHECK(refusal(rig) == "the rig is not rectified: a camera is rotated");
  rig = l_rig();
  rig.top.distortion[0] = -0.25;
  CHECK(refusal(rig) == "the rig is not rectified: a camera has lens distortion");
  rig = l_rig();
  rig.right.cy = 240.5;
  CHECK(refusal(rig).find("principal row") != std::string::npos);
  rig = l_rig();
  rig.right.translation[0] = 0.12;  // to the left
  CHECK(refusal(rig).find("to its right") != std::string::npos);
  rig = l_rig();
  rig.top.translation[1] = -0.09;  // below
  CHECK(refusal(rig).find("above it") != std::string::npos);
  rig = l_rig();
  rig.has_top = false;
  stereo_geometry g;
  REQUIRE(rectified_geometry(rig, g).ok());
  CHECK(g.vertical_baseline == 0);
}

TEST_CASE("depth_from_disparity refuses bad geometry and images", "[geometry]") {
  image<float> disparity(8, 4), depth(8, 4), small(7, 4);
  stereo_geometry g;
  g.focal = 100;
  g.baseline = 0.1;
  CHECK(depth_from_disparity(disparity.view(), g, depth.view()).ok());
  CHECK(depth_from_disparity(disparity.view(), g, small.view()).code() == errc::size_mismatch);
  CHECK(depth_from_disparity(image_view<const float>(), g, depth.view()).code() ==
        errc::empty_image);
  stereo_geometry bad = g;
  bad.focal = 0;
  CHECK(depth_from_disparity(disparity.view(), bad, depth.view()).code() == errc::bad_parameter);
  bad = g;
  bad.baseline = -0.1;
  CHECK(depth_from_disparity(disparity.view(), bad, depth.view()).code() == errc::bad_parameter);
}
