// Rigs and reprojection (include/tristereo/geometry): a rectified L rig and a fronto-parallel
// plane, against the pinhole model written out here (Z = f B / (d + doffs), X = (x - cx) Z / f);
// OpenCV's Q against the same; and every rig the library must refuse.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <string>

#include <tristereo/geometry/rectification.hpp>
#include <tristereo/geometry/reprojection.hpp>
#include <tristereo/geometry/rig.hpp>
#include <tristereo/stages/remap.hpp>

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

TEST_CASE("rotations from angles and cameras placed by their centres", "[geometry]") {
  // about each axis alone, against the written-out rotations; then the composition's order
  camera_model y;
  rotate_y(y, 2.5);
  double r[9];
  rotation_from_angles(0, 2.5, 0, r);
  for (int i = 0; i < 9; ++i) CHECK(r[i] == Approx(y.rotation[i]).margin(1e-15));
  rotation_from_angles(90, 0, 0, r);  // Rx: y -> z
  const double rx[9] = {1, 0, 0, 0, 0, -1, 0, 1, 0};
  for (int i = 0; i < 9; ++i) CHECK(r[i] == Approx(rx[i]).margin(1e-15));
  rotation_from_angles(0, 0, 90, r);  // Rz: x -> y
  const double rz[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  for (int i = 0; i < 9; ++i) CHECK(r[i] == Approx(rz[i]).margin(1e-15));
  rotation_from_angles(90, 0, 90, r);  // Rz Rx: x -> y, then z -> x after y -> z
  const double zx[9] = {0, 0, 1, 1, 0, 0, 0, 1, 0};
  for (int i = 0; i < 9; ++i) CHECK(r[i] == Approx(zx[i]).margin(1e-15));
  // t = -R C: the camera's centre maps to its own origin
  camera_model c;
  rotation_from_angles(1, -2, 3, c.rotation);
  set_centre(c, 0.3, -0.1, 0.05);
  const double centre[3] = {0.3, -0.1, 0.05};
  for (int i = 0; i < 3; ++i) {
    const double* row = &c.rotation[3 * i];
    CHECK(row[0] * centre[0] + row[1] * centre[1] + row[2] * centre[2] + c.translation[i] ==
          Approx(0).margin(1e-15));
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

// ---------------------------------------------------------------- rectification and remap

namespace {

// OpenCV's pinhole with distortion, written out: the raw pixel of point X (base frame).
bool project_raw(const camera_model& c, const double (&X)[3], double& u, double& v) {
  const double* r = c.rotation;
  const double* t = c.translation;
  const double x = r[0] * X[0] + r[1] * X[1] + r[2] * X[2] + t[0];
  const double y = r[3] * X[0] + r[4] * X[1] + r[5] * X[2] + t[1];
  const double z = r[6] * X[0] + r[7] * X[1] + r[8] * X[2] + t[2];
  if (z <= 0) return false;
  const double a = x / z, b = y / z, r2 = a * a + b * b;
  const double* k = c.distortion;
  const double radial = 1 + k[0] * r2 + k[1] * r2 * r2 + k[4] * r2 * r2 * r2;
  u = c.fx * (a * radial + 2 * k[2] * a * b + k[3] * (r2 + 2 * a * a)) + c.cx;
  v = c.fy * (b * radial + k[2] * (r2 + 2 * b * b) + 2 * k[3] * a * b) + c.cy;
  return true;
}

// An unrectified L rig: rotations up to 3 degrees, unequal focal lengths and principal points,
// k1 = -0.25; camera centres 0.12 m right and 0.09 m up (plus top_x to the right).
camera_rig raw_l_rig(double top_x = 0) {
  camera_rig rig;
  camera_model* cams[3] = {&rig.base, &rig.right, &rig.top};
  const double f[3][2] = {{520, 522}, {505, 508}, {530, 527}};
  const double c[3][2] = {{322, 241}, {316, 236.5}, {320.5, 244}};
  const double angles[3][3] = {{1.0, 2.0, -0.5}, {-2.0, 3.0, 1.5}, {2.5, -1.0, -3.0}};
  const double k[3][5] = {{-0.25, 0.06, 0.001, -0.0005, 0},
                          {-0.25, 0.08, -0.0008, 0.0004, -0.01},
                          {-0.25, 0.05, 0, 0.0006, 0}};
  for (int i = 0; i < 3; ++i) {
    camera_model& cam = *cams[i];
    cam.width = 640;
    cam.height = 480;
    cam.fx = f[i][0];
    cam.fy = f[i][1];
    cam.cx = c[i][0];
    cam.cy = c[i][1];
    std::memcpy(cam.distortion, k[i], sizeof k[i]);
    rotation_from_angles(angles[i][0], angles[i][1], angles[i][2], cam.rotation);
  }
  // the base camera's pose is the frame: rotations relative to it
  rotation_from_angles(0, 0, 0, rig.base.rotation);
  set_centre(rig.right, 0.12, 0, 0);
  set_centre(rig.top, top_x, -0.09, 0);
  rig.has_top = true;
  return rig;
}

}  // namespace

TEST_CASE("rectifying an L rig aligns rows and columns, and the maps find the raw pixels",
          "[geometry][rectification]") {
  const camera_rig raw = raw_l_rig();
  REQUIRE(validate(raw).ok());
  rectification r;
  REQUIRE(rectify(raw, rectification_parameters{}, r).ok());
  CHECK(r.residual_degrees < 1e-9);
  stereo_geometry g;
  REQUIRE(rectified_geometry(r.rectified, g).ok());
  CHECK(g.baseline == Approx(0.12));
  CHECK(g.vertical_ratio() == Approx(0.75));
  CHECK(g.doffs == 0);
  CHECK(std::fabs(g.top_residual) < 1e-9);
  const camera_model* raw_cams[3] = {&raw.base, &raw.right, &raw.top};
  const camera_model* rect_cams[3] = {&r.rectified.base, &r.rectified.right, &r.rectified.top};
  // points 3 to 20 m away: their rectified pixels share rows (base, right) and columns (base,
  // top), with the disparities f B / Z and ratio x that; the maps take each to its raw pixel
  int seen = 0;
  for (int i = 0; i < 400; ++i) {
    const double Z = 3 + 17 * ((i * 37) % 101) / 100.0;
    const double X[3] = {Z * (((i * 13) % 61) / 60.0 - 0.5) * 0.9,
                         Z * (((i * 7) % 53) / 52.0 - 0.5) * 0.7, Z};
    double uv[3][2];
    bool visible = true;
    for (int k = 0; k < 3; ++k) {
      // the rectified camera k: the rectified frame's point plus its translation, K
      double p[3];
      for (int a = 0; a < 3; ++a) {
        const double* row = &r.rotation[0][3 * a];  // base camera frame -> rectified
        p[a] = row[0] * X[0] + row[1] * X[1] + row[2] * X[2] + rect_cams[k]->translation[a];
      }
      uv[k][0] = g.focal * p[0] / p[2] + g.cx;
      uv[k][1] = g.focal * p[1] / p[2] + g.cy;
      double ru, rv;
      visible = visible && project_raw(*raw_cams[k], X, ru, rv) && ru >= 0 && rv >= 0 &&
                ru <= 639 && rv <= 479;
      double mx, my;
      REQUIRE(raw_position(*raw_cams[k], r.rotation[k], *rect_cams[k], uv[k][0], uv[k][1], mx, my));
      if (visible) {
        REQUIRE(mx == Approx(ru).margin(1e-6));
        REQUIRE(my == Approx(rv).margin(1e-6));
      }
    }
    if (!visible) continue;
    ++seen;
    CHECK(uv[1][1] == Approx(uv[0][1]).margin(1e-9));  // same row
    CHECK(uv[2][0] == Approx(uv[0][0]).margin(1e-9));  // same column
    const double depth = [&] {
      double z = 0;
      for (int a = 0; a < 3; ++a) z += r.rotation[0][6 + a] * X[a];
      return z;
    }();
    CHECK(uv[0][0] - uv[1][0] == Approx(g.focal * g.baseline / depth).epsilon(1e-9));
    CHECK(uv[2][1] - uv[0][1] == Approx(0.75 * g.focal * g.baseline / depth).epsilon(1e-9));
  }
  CHECK(seen > 100);

  // the fixed-point map holds the same positions in 1/32 px
  image<std::int16_t> xy(1280, 480);
  image<std::uint16_t> fraction(640, 480);
  REQUIRE(rectification_map(raw.right, r.rotation[1], r.rectified.right, xy.view(), fraction.view())
              .ok());
  for (int v = 0; v < 480; v += 37)
    for (int u = 0; u < 640; u += 41) {
      double mx, my;
      REQUIRE(raw_position(raw.right, r.rotation[1], r.rectified.right, u, v, mx, my));
      const long fx = std::lround(mx * 32), fy = std::lround(my * 32);
      CHECK(xy(2 * u, v) * 32 + (fraction(u, v) & 31) == fx);
      CHECK(xy(2 * u + 1, v) * 32 + (fraction(u, v) >> 5) == fy);
    }
}

TEST_CASE("rectification: alpha 0 keeps only pixels that see the scene; bad rigs are refused",
          "[geometry][rectification]") {
  const camera_rig raw = raw_l_rig();
  rectification tight, wide;
  rectification_parameters p;
  p.alpha = 0;
  REQUIRE(rectify(raw, p, tight).ok());
  p.alpha = 1;
  REQUIRE(rectify(raw, p, wide).ok());
  CHECK(wide.rectified.base.fx < tight.rectified.base.fx);
  const camera_model* raw_cams[3] = {&raw.base, &raw.right, &raw.top};
  const camera_model* cams[3] = {&tight.rectified.base, &tight.rectified.right,
                                 &tight.rectified.top};
  for (int k = 0; k < 3; ++k)
    for (int s = 0; s <= 64; ++s)
      for (int side = 0; side < 4; ++side) {  // the rectified border lies inside the raw image
        const double u = side == 0 ? 0 : side == 1 ? 639 : s * 639.0 / 64;
        const double v = side < 2 ? s * 479.0 / 64 : side == 2 ? 0 : 479;
        double x, y;
        REQUIRE(raw_position(*raw_cams[k], tight.rotation[k], *cams[k], u, v, x, y));
        CHECK(x >= -1.0);
        CHECK(y >= -1.0);
        CHECK(x <= 640.0);
        CHECK(y <= 480.0);
      }
  rectification r;
  CHECK(std::string(rectify(raw_l_rig(0.0045), rectification_parameters{}, r).message()) ==
        "the top camera's baseline is further from perpendicular to the right one's than "
        "max_residual_degrees");                                            // 2.9 degrees
  REQUIRE(rectify(raw_l_rig(0.0006), rectification_parameters{}, r).ok());  // 0.38 degrees
  CHECK(r.residual_degrees == Approx(std::atan2(0.0006, 0.09) * 180 / 3.14159265358979323846));
  stereo_geometry g;
  REQUIRE(rectified_geometry(r.rectified, g).ok());
  CHECK(g.top_residual == Approx(0.0006 / 0.09).epsilon(1e-6));
  camera_rig below = raw_l_rig();
  set_centre(below.top, 0, 0.09, 0);
  CHECK(std::string(rectify(below, rectification_parameters{}, r).message()).find("above") !=
        std::string::npos);
  camera_rig bad = raw_l_rig();
  bad.right.fx = -1;
  CHECK(rectify(bad, rectification_parameters{}, r).code() == errc::bad_parameter);
}

TEST_CASE("remap: bilinear in 1/32 px with a constant 0 border, 8 and 16 bits",
          "[geometry][remap]") {
  const int w = 23, h = 17;
  image<std::uint8_t> src8(w, h), dst8(w, h);
  image<std::uint16_t> src16(w, h), dst16(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      src8(x, y) = static_cast<std::uint8_t>((x * 37 + y * 91 + x * y) % 256);
      src16(x, y) = static_cast<std::uint16_t>((x * 3701 + y * 911 + x * y * 7) % 65536);
    }
  image<std::int16_t> xy(2 * w, h);
  image<std::uint16_t> fraction(w, h);
  // each pixel samples (u - 1 + (u + 8) / 32, v - 1.5 + 3 v / 32) px: every fraction, and the
  // borders
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const int X = 32 * u + 8 + u - 40, Y = 32 * v - 48 + 3 * v;  // in 1/32 px
      xy(2 * u, v) = static_cast<std::int16_t>(X >> 5);
      xy(2 * u + 1, v) = static_cast<std::int16_t>(Y >> 5);
      fraction(u, v) = static_cast<std::uint16_t>((Y & 31) * 32 + (X & 31));
    }
  REQUIRE(remap<std::uint8_t>(src8.view(), xy.view(), fraction.view(), dst8.view()).ok());
  REQUIRE(remap<std::uint16_t>(src16.view(), xy.view(), fraction.view(), dst16.view()).ok());
  int border = 0;
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      // bilinear interpolation written out, in doubles, samples off the image 0
      const double X = (32 * u + 8 + u - 40) / 32.0, Y = (32 * v - 48 + 3 * v) / 32.0;
      const int x0 = static_cast<int>(std::floor(X)), y0 = static_cast<int>(std::floor(Y));
      const double ax = X - x0, ay = Y - y0;
      double e8 = 0, e16 = 0;
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const int sx = x0 + dx, sy = y0 + dy;
          const double weight = (dx ? ax : 1 - ax) * (dy ? ay : 1 - ay);
          if (sx < 0 || sy < 0 || sx >= w || sy >= h) {
            ++border;
            continue;
          }
          e8 += weight * src8(sx, sy);
          e16 += weight * src16(sx, sy);
        }
      CHECK(dst8(u, v) == static_cast<int>(std::floor(e8 + 0.5)));
      CHECK(dst16(u, v) == static_cast<long>(std::floor(e16 + 0.5)));
    }
  CHECK(border > 0);
  // bad input
  image<std::uint8_t> small(w - 1, h);
  CHECK(remap<std::uint8_t>(src8.view(), xy.view(), fraction.view(), small.view()).code() ==
        errc::size_mismatch);
  CHECK(
      remap<std::uint8_t>(image_view<const std::uint8_t>(), xy.view(), fraction.view(), dst8.view())
          .code() == errc::empty_image);
}
