// The scene a renderer traces: primitives (textured rectangles and capsules), their materials,
// the sky and sun, and a bounding-volume hierarchy over the primitives.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "texture.hpp"
#include "vec.hpp"

namespace tristereo {
namespace render {

inline constexpr double infinity = std::numeric_limits<double>::infinity();

enum class surface : std::uint8_t { diffuse, glass };

// A window: 2 or 4 air-glass interfaces (Fresnel, n = ior), an optional reflective coating,
// and a room behind it that is traced analytically ("interior mapping") at its own depth.
struct glass_parameters {
  double ior = 1.5;
  int interfaces = 4;    // air-glass interfaces: 2 = single pane, 4 = double glazing
  double coating = 0.0;  // extra unpolarised reflectance of a metal-oxide coating (office glass)
  double transmission = 0.85;    // body absorption / tint of the pane
  double dirt = 0.015;           // albedo of the film of dust on the pane (its own, weak texture)
  double interior_light = 0.05;  // irradiance inside the room relative to the sun
  double room_depth = 4.0;       // metres behind the pane (varies per window)
  double sill = 0.9;             // floor below the bottom of the opening, metres
  double lintel = 0.4;           // ceiling above the top of the opening, metres
  double blinds = 0.25, curtains = 0.2;  // share of windows with blinds / curtains
  bool spandrel = false;  // opaque back (no room): dark insulated panel behind the glass
};

struct material {
  surface type = surface::diffuse;
  texture tex;
  double depolarization =
      0.5;                    // share of the ideal diffuse (Fresnel transmission) polarisation kept
  double translucency = 0.0;  // share of sunlight passing through from the back (leaves)
  glass_parameters glass;
};

enum primitive_flags : std::uint8_t {
  flag_wire = 1,  // a wire conductor: mask_wire, its own disparity in gt
  flag_fine = 2,  // sub-pixel detail (cutout meshes): pixels touching it are supersampled fully
  flag_no_shadow = 4,  // lets sunlight through (glass)
};

// A rectangle (corner origin, unit edges eu and ev, sizes su x sv, normal eu x ev), the right
// triangle that is its half at the origin (gables), or a capsule (segment a-b with radius;
// wires, poles, rails).
struct primitive {
  enum class shape : std::uint8_t { rect, triangle, capsule };
  shape type = shape::rect;
  std::uint8_t flags = 0;
  int material = 0;
  int object = 0;                      // primitives of one object (a wire, a window) share it
  int holes_begin = 0, holes_end = 0;  // rectangular openings cut into a rect, in its (u, v)
  vec3 origin, eu, ev, normal;
  double su = 0, sv = 0;
  vec3 a, b;
  double radius = 0;
};

struct hole {
  double u0, v0, u1, v1;
};

struct sky {
  vec3 sun{0.4, 0.7, -0.6};             // unit vector towards the sun
  double sun_irradiance = 0.85;         // radiance of a white surface facing the sun (plus ambient)
  double sky_ambient = 0.32;            // from the upper hemisphere
  double ground_ambient = 0.12;         // from the lower hemisphere
  double horizon = 0.95, zenith = 0.5;  // sky radiance
  double clouds = 0.3;                  // cloud contrast
  double treeline = 0.035;  // elevation (radians) of a far tree line on the horizon, 0 = none
  double treeline_albedo = 0.12;
  double ground = 0.16;  // radiance below the horizon where no geometry is
  std::uint64_t seed = 1;
};

struct ray {
  vec3 origin, dir;
  double tmin = 1e-4, tmax = infinity;
  double spread = 0;  // pixel footprint growth, metres per metre travelled (1 / focal length)
  double path = 0;    // distance already travelled before this segment (reflections)
  bool skip_wires = false;
};

struct hit {
  double t = infinity;
  int prim = -1;
  vec3 point, normal;  // normal faces the ray
  bool front = true;   // the ray hit the side the geometric normal points to
  double u = 0, v = 0;
  double fine_t = infinity;  // nearest flag_fine primitive the ray passed, hit or not
};

class world {
 public:
  std::vector<primitive> primitives;
  std::vector<material> materials;
  std::vector<hole> holes;
  sky environment;

  int add_material(const material& m) {
    materials.push_back(m);
    return static_cast<int>(materials.size()) - 1;
  }
  int next_object() { return ++objects_; }

  // Builds the hierarchy; call once after the last primitive was added.
  void build();
  // Closest opaque surface along the ray (cutouts and holes are passed through).
  bool intersect(const ray& r, hit& h) const;
  // Whether anything that casts shadows lies on the ray before r.tmax.
  bool occluded(const ray& r) const;
  // Unpolarised radiance of the sky, sun-lit clouds, far tree line and ground in direction d.
  double sky_radiance(vec3 d) const;

 private:
  // A binary SAH tree is built first, then collapsed into a 4-wide tree whose node holds its
  // children's boxes in float (structure of arrays), so one step tests four boxes at once.
  // child >= 0: an inner node; child < 0: a leaf of count primitives from order_[~child].
  struct binary_node {
    vec3 lo, hi;
    int left = -1, right = -1;  // -1: leaf
    int first = 0, count = 0;
  };
  struct node {
    alignas(16) float lo_x[4], lo_y[4], lo_z[4], hi_x[4], hi_y[4], hi_z[4];
    int child[4];
    int count[4];
  };
  int build_binary(int begin, int end, const std::vector<vec3>& lo, const std::vector<vec3>& hi,
                   const std::vector<vec3>& centre, std::vector<binary_node>& out);
  int collapse(int index, const std::vector<binary_node>& tree);
  template <bool AnyHit>
  bool traverse(const ray& r, hit& h) const;
  bool hit_primitive(const primitive& p, const ray& r, double tmax, hit& h) const;

  std::vector<node> nodes_;
  std::vector<int> order_;
  int root_ = 0, root_count_ = 0;
  int objects_ = 0;
};

}  // namespace render
}  // namespace tristereo
