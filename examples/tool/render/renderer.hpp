// The trinocular + polarisation rig of DESIGN.md, rendered by ray casting with exact ground truth.
//
//   base  : the polarisation camera (intensity = S0, plus a 2x2 micropolariser mosaic)
//   right : displaced by baseline b along the base camera's +x; base(x, y) matches right(x - d, y)
//   top   : displaced by ratio * b above the base (towards -y); base(x, y) matches top(x, y + ratio
//   d)
//
// with d = f b / Z (Z = depth along the optical axis). Pixel centres are at integer coordinates,
// the principal point at ((W - 1) / 2, (H - 1) / 2), all three cameras share intrinsics and
// orientation (a rectified rig). An unrectified rig (rig::unrectified) gives each camera its own
// intrinsics, lens distortion and rotation (the camera centres stay put); its ground truth and
// masks are then those of the rectified base camera (geometry/rectification.hpp's rectify of the
// rig), the images and the mosaic the raw cameras'.
#pragma once

#include <cstdint>
#include <string>

#include <tristereo/core/image.hpp>
#include <tristereo/geometry/rig.hpp>

#include "world.hpp"

namespace tristereo {
namespace render {

struct rig {
  vec3 position{0, 1.6, 0};  // base camera centre
  double yaw = 0;            // heading of the optical axis (0 = +z, positive turns towards +x)
  double pitch = 0;          // positive looks up
  double focal = 560;        // pixels
  double baseline = 0.3;     // metres, base to right
  double ratio = 1.0;        // vertical baseline / horizontal baseline
  int width = 640, height = 480;
  // per camera (base, right, top): fx, fy, cx, cy, distortion and rotation against the base
  // camera (geometry/rig.hpp's conventions; sizes and translations are the rig's)
  bool unrectified = false;
  camera_model raw[3];
};

enum class view : std::uint8_t { base, right, top };

struct camera {
  vec3 center, right, down, forward;
  double focal = 1, fy = 1, cx = 0, cy = 0;  // focal: fx
  double distortion[5] = {0, 0, 0, 0, 0};    // OpenCV's k1, k2, p1, p2, k3
  int width = 0, height = 0;
  // The ray through pixel (px, py), through the lens's distortion.
  vec3 direction(double px, double py) const;
  double depth(vec3 p) const { return dot(p - center, forward); }
  // Pixel coordinates of p; false when p is behind the camera.
  bool project(vec3 p, double& px, double& py) const;
};
// The rig's camera v (raw where the rig is unrectified).
camera make_camera(const rig& r, view v);
// The rig as geometry/rig.hpp describes it: the raw cameras of an unrectified rig, else the
// rectified pinholes.
camera_rig calibration(const rig& r);
// Camera v with the pinhole of m (no distortion) and the orientation rotation (base camera frame
// -> camera frame, row-major): a rectified camera of rectification.hpp.
camera make_camera(const rig& r, view v, const camera_model& m, const double (&rotation)[9]);

// An ordinary camera's digital response: value = gain * v + offset + N(0, noise^2), v being the
// ideal 8-bit grey level (gamma-encoded radiance times exposure), rounded and clipped to 0..255.
struct radiometry {
  double gain = 1.0, offset = 0.0, noise = 1.0;
};

// The base camera's micropolariser sensor. Pixel (x, y) sits behind a linear polariser at
// angles[(y % 2) * 2 + x % 2] degrees (measured from image +x towards image +y) and records
// I = (S0 + S1 cos 2phi + S2 sin 2phi) / 2, linear, as gain * full_scale * exposure * I digital
// numbers, with shot noise (electrons_per_dn) and read noise, black level 0, `bits` bits.
struct polar_sensor {
  int angles[4] = {90, 45, 135, 0};
  int bits = 12;
  double gain = 1.0;
  double full_scale = 6000.0;  // unpolarised white (exposure * S0 = 1) reads 3000 DN
  double electrons_per_dn = 2.5;
  double read_noise = 2.0;  // DN
};

// Everything a preset decides.
struct scene_setup {
  std::string preset;
  std::string description;
  std::uint64_t seed = 1;
  world scene;
  rig cameras;
  double exposure = 0.9;  // radiance 1 / exposure maps to white
  double gamma = 2.2;     // of the 8-bit images
  radiometry base, right, top;
  polar_sensor polar;
};

struct render_options {
  int threads = 1;
};

struct render_output {
  int width = 0, height = 0;
  image<std::uint8_t> left, right, top;  // left = base camera intensity (S0)
  image<std::uint16_t> polar_raw;
  image<float> truth;       // disparity of the first surface in the base camera, +inf unknown (sky)
  image<float> s0, s1, s2;  // base camera Stokes vectors, noise-free, linear, times exposure
  image<float> dolp, aop;   // from them (aop in radians, image x towards image y)
  image<std::uint8_t> nonocc, wire, specular, occluded, occluded_top;  // 255 = inside
  image<std::uint8_t>
      samples;  // sub-samples traced per base-camera pixel (1 or 16), for inspection
  int num_disparities = 0;
  double max_disparity = 0;
  long rays = 0;
  int primitives = 0;
  double milliseconds = 0;
  status rectify_status;  // an unrectified rig's rectification (render_scene stops if it fails)
  double truth_focal = 0, truth_cx = 0, truth_cy = 0;  // the pinhole of the ground truth's camera
};

// Renders the three cameras, the mosaic, the ground truth and the masks.
void render_scene(const scene_setup& setup, const render_options& options, render_output& out);

}  // namespace render
}  // namespace tristereo
