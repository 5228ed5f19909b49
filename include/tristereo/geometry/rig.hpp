// A calibrated camera rig: per camera the pinhole intrinsics, OpenCV's distortion model and the
// pose relative to the base camera; and, for a rig whose images are already rectified, the
// geometry that turns disparities into metres (reprojection.hpp).
//
// Conventions (OpenCV's stereoCalibrate): a point X in the base camera's frame (x right, y down,
// z forward, metres) is R X + t in a camera's own frame; the base camera has R = I, t = 0. A
// rectified right camera B metres to the base's right has t = (-B, 0, 0); a top camera B_v
// above the base has t = (0, B_v, 0).
#pragma once

#include "../core/config.hpp"

#include <cmath>

#include "../core/status.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct camera_model {
  int width = 0, height = 0;
  double fx = 0, fy = 0, cx = 0, cy = 0;             // pixels; (0, 0) is the first pixel's centre
  double distortion[5] = {0, 0, 0, 0, 0};            // k1, k2, p1, p2, k3 (OpenCV's order)
  double rotation[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // R, row-major
  double translation[3] = {0, 0, 0};                 // t, metres
};

// Two cameras (base, right) or the L-shaped three (base, right, top).
struct camera_rig {
  camera_model base, right, top;
  bool has_top = false;
};

// What matching a rectified rig needs to know of it: the base camera's pinhole, the baselines
// and the principal point offset between base and right (Middlebury's doffs: Z = f B / (d +
// doffs)).
struct stereo_geometry {
  double focal = 0;              // pixels (fx = fy)
  double cx = 0, cy = 0;         // the base camera's principal point
  double baseline = 0;           // metres, base to right
  double doffs = 0;              // pixels: right cx - base cx
  double vertical_baseline = 0;  // metres, base to top (0 without a top camera)
  // the top camera's offset along the rows over its vertical baseline (tan of its residual
  // angle, rectification.hpp): its partner of d sits (residual x ratio x d) px off the column
  double top_residual = 0;
  double vertical_ratio() const noexcept { return vertical_baseline / baseline; }
};

namespace detail {

// The checks of one camera; k: 0 base, 1 right, 2 top (the messages name it).
inline status check_camera(const camera_model& c, const camera_model& base, int k) noexcept {
  static constexpr const char* size[3] = {"the base camera's image size must be positive",
                                          "the right camera's image size must be positive",
                                          "the top camera's image size must be positive"};
  static constexpr const char* focal[3] = {"the base camera's focal lengths must be positive",
                                           "the right camera's focal lengths must be positive",
                                           "the top camera's focal lengths must be positive"};
  static constexpr const char* rotation[3] = {"the base camera's rotation is not orthonormal",
                                              "the right camera's rotation is not orthonormal",
                                              "the top camera's rotation is not orthonormal"};
  static constexpr const char* unequal[3] = {
      "", "the right camera's image size differs from the base camera's",
      "the top camera's image size differs from the base camera's"};
  static constexpr const char* on_base[3] = {"", "the right camera sits on the base camera",
                                             "the top camera sits on the base camera"};
  if (c.width <= 0 || c.height <= 0) return {errc::bad_parameter, size[k]};
  if (!(c.fx > 0) || !(c.fy > 0) || !std::isfinite(c.fx) || !std::isfinite(c.fy) ||
      !std::isfinite(c.cx) || !std::isfinite(c.cy))
    return {errc::bad_parameter, focal[k]};
  // orthonormal with determinant +1, to a millionth (calibration files carry 6-9 digits)
  const double* r = c.rotation;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const double dot =
          r[3 * i] * r[3 * j] + r[3 * i + 1] * r[3 * j + 1] + r[3 * i + 2] * r[3 * j + 2];
      if (!(std::fabs(dot - (i == j ? 1.0 : 0.0)) < 1e-6))
        return {errc::bad_parameter, rotation[k]};
    }
  const double det = r[0] * (r[4] * r[8] - r[5] * r[7]) - r[1] * (r[3] * r[8] - r[5] * r[6]) +
                     r[2] * (r[3] * r[7] - r[4] * r[6]);
  if (!(det > 0)) return {errc::bad_parameter, rotation[k]};
  for (double v : c.translation)
    if (!std::isfinite(v)) return {errc::bad_parameter, "a camera's translation is not finite"};
  for (double v : c.distortion)
    if (!std::isfinite(v)) return {errc::bad_parameter, "a camera's distortion is not finite"};
  if (k == 0) return {};
  if (c.width != base.width || c.height != base.height) return {errc::size_mismatch, unequal[k]};
  const double* t = c.translation;
  if (!(t[0] * t[0] + t[1] * t[1] + t[2] * t[2] > 0)) return {errc::bad_parameter, on_base[k]};
  return {};
}

inline double length(const double (&v)[3]) noexcept {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

}  // namespace detail

// R = Rz(c) Ry(b) Rx(a), the angles in degrees about the camera's x, y and z axes.
inline void rotation_from_angles(double a, double b, double c, double (&r)[9]) noexcept {
  const double k = 3.14159265358979323846 / 180;
  const double ca = std::cos(a * k), sa = std::sin(a * k), cb = std::cos(b * k),
               sb = std::sin(b * k), cc = std::cos(c * k), sc = std::sin(c * k);
  const double m[9] = {cc * cb,
                       cc * sb * sa - sc * ca,
                       cc * sb * ca + sc * sa,
                       sc * cb,
                       sc * sb * sa + cc * ca,
                       sc * sb * ca - cc * sa,
                       -sb,
                       cb * sa,
                       cb * ca};
  for (int i = 0; i < 9; ++i) r[i] = m[i];
}

// Puts a camera (its rotation set) with its centre at (x, y, z) in the base camera's frame:
// t = -R C.
inline void set_centre(camera_model& cam, double x, double y, double z) noexcept {
  const double* r = cam.rotation;
  for (int i = 0; i < 3; ++i)
    cam.translation[i] = -(r[3 * i] * x + r[3 * i + 1] * y + r[3 * i + 2] * z);
}

// The checks every rig passes before use: sizes, focal lengths, rotations, baselines.
inline status validate(const camera_rig& rig) noexcept {
  const camera_model* cams[3] = {&rig.base, &rig.right, &rig.top};
  for (int k = 0; k < (rig.has_top ? 3 : 2); ++k)
    if (status s = detail::check_camera(*cams[k], rig.base, k); !s) return s;
  if (!rig.has_top) return {};
  const double right_baseline = detail::length(rig.right.translation),
               top_baseline = detail::length(rig.top.translation);
  // the two baselines must span a plane: at least 30 degrees apart (sin 30 = 0.5)
  const double* a = rig.right.translation;
  const double* b = rig.top.translation;
  const double cross[3] = {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                           a[0] * b[1] - a[1] * b[0]};
  if (!(detail::length(cross) > 0.5 * right_baseline * top_baseline))
    return {errc::bad_parameter,
            "the top camera's baseline is within 30 degrees of the right camera's (an L rig "
            "needs them near perpendicular)"};
  return {};
}

// The geometry of a rig whose images are rectified: every camera unrotated and undistorted, one
// focal length and principal row, the right camera on the base's x axis and the top one on its
// y axis (above it, within max_residual_degrees), to a millionth of a pixel or metre. Other rigs
// are refused, with the reason: their images must be rectified first (rectification.hpp).
inline status rectified_geometry(const camera_rig& rig, stereo_geometry& g,
                                 double max_residual_degrees = 0.5) noexcept {
  if (status s = validate(rig); !s) return s;
  const auto unrotated = [](const camera_model& c) {
    for (int i = 0; i < 9; ++i)
      if (!(std::fabs(c.rotation[i] - (i % 4 == 0 ? 1.0 : 0.0)) < 1e-6)) return false;
    return true;
  };
  const auto undistorted = [](const camera_model& c) {
    for (double k : c.distortion)
      if (k != 0) return false;
    return true;
  };
  const double tol = 1e-6;
  const camera_model &b = rig.base, &r = rig.right;
  if (!unrotated(b) || !unrotated(r) || (rig.has_top && !unrotated(rig.top)))
    return {errc::bad_parameter, "the rig is not rectified: a camera is rotated"};
  if (!undistorted(b) || !undistorted(r) || (rig.has_top && !undistorted(rig.top)))
    return {errc::bad_parameter, "the rig is not rectified: a camera has lens distortion"};
  for (double t : b.translation)
    if (t != 0) return {errc::bad_parameter, "the base camera's translation must be zero"};
  if (std::fabs(b.fx - b.fy) > tol || std::fabs(r.fx - b.fx) > tol ||
      std::fabs(r.fy - b.fy) > tol || std::fabs(r.cy - b.cy) > tol)
    return {errc::bad_parameter,
            "the rig is not rectified: base and right differ in focal length or principal row"};
  if (!(r.translation[0] < 0) || std::fabs(r.translation[1]) > tol ||
      std::fabs(r.translation[2]) > tol)
    return {errc::bad_parameter,
            "the rig is not rectified: the right camera is not on the base camera's x axis, to "
            "its right"};
  g.focal = b.fx;
  g.cx = b.cx;
  g.cy = b.cy;
  g.baseline = -r.translation[0];
  g.doffs = r.cx - b.cx;
  g.vertical_baseline = 0;
  g.top_residual = 0;
  if (rig.has_top) {
    const camera_model& t = rig.top;
    if (std::fabs(t.fx - b.fx) > tol || std::fabs(t.fy - b.fy) > tol ||
        std::fabs(t.cx - b.cx) > tol || std::fabs(t.cy - b.cy) > tol)
      return {errc::bad_parameter,
              "the rig is not rectified: base and top differ in focal length or principal point"};
    const double slope = std::tan(max_residual_degrees * 3.14159265358979323846 / 180);
    if (!(t.translation[1] > 0) || std::fabs(t.translation[0]) > slope * t.translation[1] + tol ||
        std::fabs(t.translation[2]) > tol)
      return {errc::bad_parameter,
              "the rig is not rectified: the top camera is not on the base camera's y axis, above "
              "it"};
    g.vertical_baseline = t.translation[1];
    g.top_residual = -t.translation[0] / t.translation[1];
  }
  return {};
}

TRISTEREO_NAMESPACE_END
