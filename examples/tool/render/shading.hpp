// Light transport for one camera ray: Lambertian surfaces lit by sun (with shadows) and sky,
// glass panes as Fresnel mirrors traced one bounce over a dim room, and polarisation carried as
// Stokes vectors (S0, S1, S2; circular polarisation is negligible here and dropped).
#pragma once

#include <cstdint>

#include "world.hpp"

namespace tristereo {
namespace render {

// Linear polarisation relative to a reference axis perpendicular to the ray: with y = dir x axis
// (dir points from the eye into the scene), light polarised at angle a from `axis` towards y has
// S1 = p cos 2a, S2 = p sin 2a. For a camera ray with axis = image x, y is image y (down).
struct stokes {
  double s0 = 0, s1 = 0, s2 = 0;
  vec3 axis{1, 0, 0};
};

// The same light described relative to another axis perpendicular to dir.
stokes rotate_reference(const stokes& s, vec3 dir, vec3 new_axis);

// Fresnel intensity reflectances of one air-dielectric interface for s and p polarisation and
// the sign of r_s * r_p (which decides how S2 is reflected).
struct fresnel_terms {
  double rs = 0, rp = 0;
  double sign = -1;
};
fresnel_terms fresnel(double cos_incidence, double ior);
// A window of k interfaces summed incoherently without absorption (R' = k R / (1 + (k - 1) R)
// per polarisation: 2R / (1 + R) for a single pane), plus an unpolarised coating reflectance.
fresnel_terms pane_reflectance(double cos_incidence, const glass_parameters& g);
// Degree of polarisation of diffuse light leaving a dielectric at emission angle theta
// (Atkinson & Hancock 2006), polarised in the plane of emission.
double diffuse_dolp(double cos_emission, double ior);

struct trace_result {
  stokes light;   // relative to the camera axis given to trace_camera_ray
  int prim = -1;  // first primitive hit, -1 = sky
  std::uint64_t signature =
      0;  // what the sample saw (first and reflected primitive), for adaptive sampling
  bool wire = false, glass = false;
  vec3 point;  // first hit
  double t = infinity;
  bool touched_fine = false;  // passed a sub-pixel mesh before its hit
};

trace_result trace_camera_ray(const world& w, const ray& r, vec3 camera_axis);

}  // namespace render
}  // namespace tristereo
