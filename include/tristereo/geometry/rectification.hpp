// Rectification of a calibrated rig (rig.hpp): one orientation and one pinhole for every camera,
// so that base and right rows align and base and top columns align, and the maps from rectified
// to raw pixels that the remap stage (stages/remap.hpp) samples.
//
// Two cameras are rectified as OpenCV's stereoRectify does (Bouguet's method: each camera
// turns half their relative rotation, then both the least rotation that puts the baseline on
// x; flags CALIB_ZERO_DISPARITY, one principal point). For the L rig the rectified x axis runs
// along the base-right baseline and y along the top baseline's part perpendicular to it, from
// the top camera down to the base; the top baseline's angle from y (its residual, zero for a
// perpendicular rig) leaves the top partner of disparity d (residual slope x ratio x d) px off
// the column, and rigs above max_residual_degrees are refused. The focal length is OpenCV's (the
// mean fy), the principal point centres the mean of each camera's four rectified corners
// (averaged over the cameras), and alpha (OpenCV's) then zooms between 0 (only pixels that see
// the scene) and 1 (every raw pixel kept).
#pragma once

#include "../core/config.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

#include "../core/image.hpp"
#include "../core/status.hpp"
#include "reprojection.hpp"
#include "rig.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct rectification_parameters {
  double alpha = -1;  // < 0: no zoom; in [0, 1]: OpenCV's alpha
  double max_residual_degrees =
      0.5;  // L rig: the largest angle of the top baseline from the columns
};

struct rectification {
  camera_rig rectified;           // the rectified cameras: R = I, no distortion, one K (rig.hpp)
  double rotation[3][9] = {};     // per camera (base, right, top): raw camera frame -> rectified
  double projection[3][12] = {};  // OpenCV's P1, P2 (, P3): K [I | t] in the rectified frame
  double reprojection[16] = {};   // OpenCV's Q
  double residual_degrees = 0;    // L rig: the top baseline's angle from the rectified columns
};

namespace detail {

// 3-vectors and 3x3 matrices, the few operations rectification needs (plain doubles: Eigen's
// fixed-size code trips GCC 12's -Wuninitialized at -Og with AVX-512).
struct vec3 {
  double v[3] = {0, 0, 0};
  vec3() = default;
  vec3(double a, double b, double c) : v{a, b, c} {}
  double x() const { return v[0]; }
  double y() const { return v[1]; }
  double z() const { return v[2]; }
  double operator[](int i) const { return v[i]; }
  vec3 operator+(const vec3& o) const { return {v[0] + o.v[0], v[1] + o.v[1], v[2] + o.v[2]}; }
  vec3 operator-(const vec3& o) const { return {v[0] - o.v[0], v[1] - o.v[1], v[2] - o.v[2]}; }
  vec3 operator-() const { return {-v[0], -v[1], -v[2]}; }
  vec3 operator*(double s) const { return {v[0] * s, v[1] * s, v[2] * s}; }
  vec3& operator+=(const vec3& o) { return *this = *this + o; }
  double dot(const vec3& o) const { return v[0] * o.v[0] + v[1] * o.v[1] + v[2] * o.v[2]; }
  vec3 cross(const vec3& o) const {
    return {v[1] * o.v[2] - v[2] * o.v[1], v[2] * o.v[0] - v[0] * o.v[2],
            v[0] * o.v[1] - v[1] * o.v[0]};
  }
  double norm() const { return std::sqrt(dot(*this)); }
  vec3 normalized() const { return *this * (1 / norm()); }
};

struct mat3 {
  double m[3][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  double operator()(int i, int j) const { return m[i][j]; }
  vec3 row(int i) const { return {m[i][0], m[i][1], m[i][2]}; }
  vec3 col(int j) const { return {m[0][j], m[1][j], m[2][j]}; }
  void set_row(int i, const vec3& r) {
    for (int j = 0; j < 3; ++j) m[i][j] = r[j];
  }
  mat3 transpose() const {
    mat3 t;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) t.m[i][j] = m[j][i];
    return t;
  }
  vec3 operator*(const vec3& x) const { return {row(0).dot(x), row(1).dot(x), row(2).dot(x)}; }
  mat3 operator*(const mat3& o) const {
    mat3 p;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) p.m[i][j] = row(i).dot(o.col(j));
    return p;
  }
};

// The rotation by angle (radians) about the unit axis (Rodrigues' formula).
inline mat3 rotation_about(const vec3& axis, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), t = 1 - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  mat3 r;
  const double m[3][3] = {{t * x * x + c, t * x * y - s * z, t * x * z + s * y},
                          {t * x * y + s * z, t * y * y + c, t * y * z - s * x},
                          {t * x * z - s * y, t * y * z + s * x, t * z * z + c}};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = m[i][j];
  return r;
}

// A rotation's angle (radians, below pi) and unit axis; any axis for no rotation.
inline void angle_axis(const mat3& r, double& angle, vec3& axis) {
  const double cosine = std::max(-1.0, std::min(1.0, 0.5 * (r(0, 0) + r(1, 1) + r(2, 2) - 1)));
  angle = std::acos(cosine);
  const vec3 w(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  axis = w.norm() > 0 ? w.normalized() : vec3(1, 0, 0);
}

inline mat3 rotation_of(const camera_model& c) {
  mat3 r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r.m[i][j] = c.rotation[3 * i + j];
  return r;
}

// The camera's centre in the base camera's frame: R C + t = 0.
inline vec3 centre_of(const camera_model& c) {
  return -(rotation_of(c).transpose() * vec3(c.translation[0], c.translation[1], c.translation[2]));
}

// A normalized ray (x, y, 1) of the camera to its raw pixel, through OpenCV's distortion model.
inline void distort(const camera_model& c, double x, double y, double& u, double& v) noexcept {
  const double* k = c.distortion;  // k1, k2, p1, p2, k3
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  const double xd = x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
  const double yd = y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
  u = c.fx * xd + c.cx;
  v = c.fy * yd + c.cy;
}

// The inverse: a raw pixel to its normalized ray, by OpenCV's fixed-point iteration.
inline void undistort(const camera_model& c, double u, double v, double& x, double& y) noexcept {
  const double* k = c.distortion;
  const double x0 = (u - c.cx) / c.fx, y0 = (v - c.cy) / c.fy;
  x = x0;
  y = y0;
  for (int i = 0; i < 20; ++i) {
    const double r2 = x * x + y * y;
    const double inverse = 1 / (1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4])));
    const double dx = 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x);
    const double dy = k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y;
    x = (x0 - dx) * inverse;
    y = (y0 - dy) * inverse;
  }
}

}  // namespace detail

// The raw pixel (x, y) that a camera's rectified pixel (u, v) sees: raw is the camera's raw
// model, rotation its raw -> rectified rotation (rectification::rotation[k]), rectified its
// rectified pinhole; false where the ray points behind the raw camera.
inline bool raw_position(const camera_model& raw, const double (&rotation)[9],
                         const camera_model& rectified, double u, double v, double& x,
                         double& y) noexcept {
  const double rx = (u - rectified.cx) / rectified.fx, ry = (v - rectified.cy) / rectified.fy;
  // the raw camera's ray: rotation^T (rx, ry, 1)
  const double* r = rotation;
  const double cx = r[0] * rx + r[3] * ry + r[6], cy = r[1] * rx + r[4] * ry + r[7],
               cz = r[2] * rx + r[5] * ry + r[8];
  if (!(cz > 1e-9)) return false;
  detail::distort(raw, cx / cz, cy / cz, x, y);
  return true;
}

inline status rectify(const camera_rig& raw, const rectification_parameters& p,
                      rectification& out) noexcept {
  using detail::mat3;
  using detail::vec3;
  if (status s = validate(raw); !s) return s;
  if (!(p.alpha <= 1) || !(p.max_residual_degrees >= 0))
    return {errc::bad_parameter, "alpha must be at most 1 and max_residual_degrees non-negative"};
  const camera_model* cams[3] = {&raw.base, &raw.right, &raw.top};
  const int n = raw.has_top ? 3 : 2;
  vec3 forward;  // the cameras' mean viewing direction, in the base frame
  for (int i = 0; i < n; ++i) forward += detail::rotation_of(*cams[i]).transpose().col(2);
  mat3 rect;  // base frame -> rectified frame
  out.residual_degrees = 0;
  if (!raw.has_top) {
    // Bouguet's (OpenCV's stereoRectify): each camera turns half the relative rotation, then
    // both the least rotation that puts the baseline on x
    double angle = 0;
    vec3 axis;
    detail::angle_axis(detail::rotation_of(raw.right), angle, axis);
    if (!(angle < 60 * 3.14159265358979323846 / 180))
      return {errc::bad_parameter, "the cameras look more than 60 degrees apart"};
    const mat3 half = detail::rotation_about(axis, -0.5 * angle);
    const vec3 t =
        half * vec3(raw.right.translation[0], raw.right.translation[1], raw.right.translation[2]);
    const vec3 target(t.x() > 0 ? 1 : -1, 0, 0);
    const vec3 turn = t.cross(target);
    mat3 align;
    if (turn.norm() > 0)
      align = detail::rotation_about(turn.normalized(),
                                     std::acos(std::min(1.0, std::fabs(t.x()) / t.norm())));
    rect = align * half.transpose();
  } else {
    // x along the base-right baseline, y the top baseline's part perpendicular to it
    const vec3 e1 = detail::centre_of(raw.right).normalized();
    const vec3 down = -detail::centre_of(raw.top);  // from the top camera to the base
    const vec3 e2 = (down - e1 * down.dot(e1)).normalized();
    const vec3 e3 = e1.cross(e2);
    if (!(e3.dot(forward) > 0))
      return {errc::bad_parameter,
              "the top camera must sit above the base camera (and the right one to its right)"};
    out.residual_degrees =
        std::atan2(std::fabs(down.dot(e1)), down.dot(e2)) * 180 / 3.14159265358979323846;
    if (!(out.residual_degrees <= p.max_residual_degrees))
      return {errc::bad_parameter,
              "the top camera's baseline is further from perpendicular to the right one's than "
              "max_residual_degrees"};
    rect.set_row(0, e1);
    rect.set_row(1, e2);
    rect.set_row(2, e3);
  }
  if (!(rect.row(2).dot(forward) > 0) || !((rect * detail::centre_of(raw.right)).x() > 0))
    return {errc::bad_parameter, "the right camera must sit to the base camera's right"};
  mat3 to_rect[3];
  for (int i = 0; i < n; ++i) to_rect[i] = rect * detail::rotation_of(*cams[i]).transpose();

  // OpenCV's pinhole (4.x): the mean fy, and the principal point that centres the mean of each
  // camera's four rectified corners, averaged over the cameras
  const int w = raw.base.width, h = raw.base.height;
  double f = 0;
  for (int i = 0; i < n; ++i) f += cams[i]->fy / n;
  double cx = 0, cy = 0;
  for (int i = 0; i < n; ++i) {
    double mean_u = 0, mean_v = 0;
    for (int corner = 0; corner < 4; ++corner) {
      double x, y;
      detail::undistort(*cams[i], (corner % 2) * (w - 1.0), (corner / 2) * (h - 1.0), x, y);
      const vec3 ray = to_rect[i] * vec3(x, y, 1);
      mean_u += 0.25 * f * ray.x() / ray.z();
      mean_v += 0.25 * f * ray.y() / ray.z();
    }
    cx += (0.5 * (w - 1) - mean_u) / n;
    cy += (0.5 * (h - 1) - mean_v) / n;
  }
  if (p.alpha >= 0) {
    // the raw borders in rectified pixels: outer box of all, inner box inside every camera's
    double outer[4] = {1e300, 1e300, -1e300, -1e300}, inner[4] = {-1e300, -1e300, 1e300, 1e300};
    const int steps = 16;
    for (int i = 0; i < n; ++i)
      for (int side = 0; side < 4; ++side)
        for (int s = 0; s <= steps; ++s) {
          const double t = static_cast<double>(s) / steps;
          const double u = side == 0 ? 0 : side == 1 ? w - 1 : t * (w - 1);
          const double v = side < 2 ? t * (h - 1) : side == 2 ? 0 : h - 1;
          double x, y;
          detail::undistort(*cams[i], u, v, x, y);
          const vec3 ray = to_rect[i] * vec3(x, y, 1);
          if (!(ray.z() > 0))
            return {errc::bad_parameter, "a camera sees behind the rectified frame"};
          const double ru = f * ray.x() / ray.z() + cx, rv = f * ray.y() / ray.z() + cy;
          outer[0] = std::min(outer[0], ru);
          outer[1] = std::min(outer[1], rv);
          outer[2] = std::max(outer[2], ru);
          outer[3] = std::max(outer[3], rv);
          if (side == 0) inner[0] = std::max(inner[0], ru);
          if (side == 1) inner[2] = std::min(inner[2], ru);
          if (side == 2) inner[1] = std::max(inner[1], rv);
          if (side == 3) inner[3] = std::min(inner[3], rv);
        }
    if (!(inner[2] > inner[0] && inner[3] > inner[1]))
      return {errc::bad_parameter, "the cameras share no view: no rectified image fits them"};
    // alpha 0: the inner box fills the image; 1: the outer box fits in it
    const double s0 = std::max((w - 1) / (inner[2] - inner[0]), (h - 1) / (inner[3] - inner[1]));
    const double s1 = std::min((w - 1) / (outer[2] - outer[0]), (h - 1) / (outer[3] - outer[1]));
    const double s = s0 * (1 - p.alpha) + s1 * p.alpha;
    const double mx =
        0.5 * ((1 - p.alpha) * (inner[0] + inner[2]) + p.alpha * (outer[0] + outer[2]));
    const double my =
        0.5 * ((1 - p.alpha) * (inner[1] + inner[3]) + p.alpha * (outer[1] + outer[3]));
    cx = s * (cx - mx) + 0.5 * (w - 1);
    cy = s * (cy - my) + 0.5 * (h - 1);
    f *= s;
  }

  out.rectified = camera_rig{};
  out.rectified.has_top = raw.has_top;
  camera_model* rect_cams[3] = {&out.rectified.base, &out.rectified.right, &out.rectified.top};
  for (int i = 0; i < 3; ++i) {
    for (double& v : out.rotation[i]) v = 0;
    for (double& v : out.projection[i]) v = 0;
  }
  for (int i = 0; i < n; ++i) {
    camera_model& c = *rect_cams[i];
    c.width = w;
    c.height = h;
    c.fx = c.fy = f;
    c.cx = cx;
    c.cy = cy;
    const vec3 t = -(rect * detail::centre_of(*cams[i]));
    for (int k = 0; k < 3; ++k) c.translation[k] = i == 0 ? 0.0 : t[k];
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k) out.rotation[i][3 * r + k] = to_rect[i](r, k);
    const double kmat[9] = {f, 0, cx, 0, f, cy, 0, 0, 1};
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) out.projection[i][4 * r + k] = kmat[3 * r + k];
      out.projection[i][4 * r + 3] = kmat[3 * r] * c.translation[0] +
                                     kmat[3 * r + 1] * c.translation[1] +
                                     kmat[3 * r + 2] * c.translation[2];
    }
  }
  stereo_geometry g;  // Q of the base-right pair (the top camera's residual stays in its t)
  g.focal = f;
  g.cx = cx;
  g.cy = cy;
  g.baseline = -out.rectified.right.translation[0];
  g.doffs = 0;
  reprojection_matrix(g, out.reprojection);
  return {};
}

// Camera index's map from rectified to raw pixels, in the remap stage's fixed point: per pixel
// the integer raw position (x, y) of the top-left sample as two int16 in xy (2 x width per row)
// and the fractions in 1/32 px as fx + 32 fy in fraction (OpenCV's CV_16SC2 + CV_16UC1 maps).
// Rays behind the camera, and positions beyond int16, point outside the image.
inline status rectification_map(const camera_model& raw, const double (&rotation)[9],
                                const camera_model& rectified, image_view<std::int16_t> xy,
                                image_view<std::uint16_t> fraction) noexcept {
  if (xy.empty() || fraction.empty()) return {errc::empty_image, "empty map"};
  if (fraction.width != rectified.width || fraction.height != rectified.height ||
      xy.width != 2 * rectified.width || xy.height != rectified.height)
    return {errc::size_mismatch, "the maps must be the rectified size (xy: twice its width)"};
  if (xy.stride < xy.width || fraction.stride < fraction.width)
    return {errc::bad_stride, "stride smaller than the width"};
  for (int v = 0; v < rectified.height; ++v) {
    std::int16_t* m = xy.row(v);
    std::uint16_t* a = fraction.row(v);
    for (int u = 0; u < rectified.width; ++u) {
      double x = -1e6, y = -1e6;
      raw_position(raw, rotation, rectified, u, v, x, y);
      const double fx = std::round(x * 32), fy = std::round(y * 32);
      const double limit = 32767.0 * 32;
      if (!(std::fabs(fx) < limit && std::fabs(fy) < limit)) {
        m[2 * u] = m[2 * u + 1] = std::numeric_limits<std::int16_t>::min();
        a[u] = 0;
        continue;
      }
      const long ix = static_cast<long>(fx), iy = static_cast<long>(fy);
      m[2 * u] = static_cast<std::int16_t>(ix >> 5);  // floor: arithmetic shift
      m[2 * u + 1] = static_cast<std::int16_t>(iy >> 5);
      a[u] = static_cast<std::uint16_t>((iy & 31) * 32 + (ix & 31));
    }
  }
  return {};
}

TRISTEREO_NAMESPACE_END
