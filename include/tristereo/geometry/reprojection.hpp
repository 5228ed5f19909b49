// Disparity to metres for a rectified rig (rig.hpp): depth Z = f B / (d + doffs) and points in
// the base camera's frame, X = (x - cx) Z / f, Y = (y - cy) Z / f, as OpenCV's
// reprojectImageTo3D computes them through Q (reprojection_matrix gives it). A pixel whose
// disparity is invalid (not finite) or puts the point at or beyond infinity (d + doffs <= 0) has
// no depth: +inf.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <limits>

#include "../core/image.hpp"
#include "../core/status.hpp"
#include "rig.hpp"

TRISTEREO_NAMESPACE_BEGIN

inline status check_geometry(const stereo_geometry& g) noexcept {
  if (!(g.focal > 0) || !std::isfinite(g.focal))
    return {errc::bad_parameter, "the focal length must be positive"};
  if (!(g.baseline > 0) || !std::isfinite(g.baseline))
    return {errc::bad_parameter, "the baseline must be positive"};
  if (!std::isfinite(g.cx) || !std::isfinite(g.cy) || !std::isfinite(g.doffs))
    return {errc::bad_parameter, "the principal point and doffs must be finite"};
  return {};
}

// OpenCV's Q (row-major): [X Y Z W]^T = Q [x y d 1]^T, the point (X/W, Y/W, Z/W).
inline void reprojection_matrix(const stereo_geometry& g, double (&q)[16]) noexcept {
  const double m[16] = {1, 0, 0, -g.cx,  //
                        0, 1, 0, -g.cy,  //
                        0, 0, 0, g.focal, 0, 0, 1 / g.baseline, g.doffs / g.baseline};
  for (int i = 0; i < 16; ++i) q[i] = m[i];
}

// The point of base pixel (x, y) with disparity d, in metres; false where it has none.
inline bool reproject(const stereo_geometry& g, double x, double y, double d,
                      double (&p)[3]) noexcept {
  const double w = (d + g.doffs) / g.baseline;  // Q's fourth row
  if (!std::isfinite(d) || !(w > 0)) return false;
  p[0] = (x - g.cx) / w;
  p[1] = (y - g.cy) / w;
  p[2] = g.focal / w;
  return true;
}

// Depth (Z, metres) of every pixel of disparity into depth (the same size), +inf where none.
inline status depth_from_disparity(image_view<const float> disparity, const stereo_geometry& g,
                                   image_view<float> depth) noexcept {
  if (status s = check_geometry(g); !s) return s;
  if (disparity.empty() || depth.empty())
    return {errc::empty_image, "empty disparity or depth image"};
  if (!depth.same_size(disparity))
    return {errc::size_mismatch, "the depth image differs in size from the disparity"};
  if (disparity.stride < disparity.width || depth.stride < depth.width)
    return {errc::bad_stride, "stride smaller than the width"};
  const double fb = g.focal * g.baseline;
  for (int y = 0; y < disparity.height; ++y) {
    const float* d = disparity.row(y);
    float* z = depth.row(y);
    for (int x = 0; x < disparity.width; ++x) {
      const double shifted = static_cast<double>(d[x]) + g.doffs;
      z[x] = std::isfinite(d[x]) && shifted > 0 ? static_cast<float>(fb / shifted)
                                                : std::numeric_limits<float>::infinity();
    }
  }
  return {};
}

TRISTEREO_NAMESPACE_END
