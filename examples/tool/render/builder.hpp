// Helpers that assemble scenes out of primitives: walls with recessed windows, buildings,
// trees, utility poles, sagging wires, ground and far backgrounds.
#pragma once

#include <cstdint>
#include <vector>

#include "random.hpp"
#include "world.hpp"

namespace tristereo {
namespace render {

// A window opening in a wall, in the wall's (u, v) metres (v up from the wall's foot).
struct opening {
  double u = 0, v = 0, width = 1.2, height = 1.5;
  bool plain = false;  // a shop window or door: no mullion, transom or sill
  int glass = -1;      // overrides the style's glass material
};

struct window_style {
  double recess = 0.15;  // glass behind the wall surface
  double frame = 0.06;   // width of the frame bars
  bool mullion = true;   // vertical bar in the middle
  bool transom = true;   // horizontal bar at 70 % height
  bool sill = true;
  int glass = -1, frame_material = -1, reveal = -1, sill_material = -1;
};

class builder {
 public:
  builder(world& w, std::uint64_t seed) : w_(w), rng_(seed) {}
  rng& random() { return rng_; }
  world& scene() { return w_; }

  int material(const texture& t, double translucency = 0.0);
  int glass(const glass_parameters& g);
  // A texture with this builder's next seed.
  texture make(pattern kind, double albedo, double contrast, double period);

  // Rectangle with corner o spanning su metres along eu and sv along ev (unit vectors).
  int rect(vec3 o, vec3 eu, vec3 ev, double su, double sv, int material, int object = 0,
           std::uint8_t flags = 0);
  int capsule(vec3 a, vec3 b, double radius, int material, int object = 0, std::uint8_t flags = 0);
  // Right triangle with legs su along eu and sv along ev from o.
  int triangle(vec3 o, vec3 eu, vec3 ev, double su, double sv, int material, int object = 0);

  // A wall seen from outside: foot corner o at its left, `along` to the right (horizontal unit),
  // windows cut in and built (recess, reveals, frame, sill, glass). Returns the wall primitive.
  int wall(vec3 o, vec3 along, double width, double height, int material,
           const std::vector<opening>& windows = {}, const window_style& style = {});
  // A box building: front wall from o along `along`, going back by depth; flat roof.
  // walls[0..3] = front, right, back, left materials; windows only on the front.
  void building(vec3 o, vec3 along, double width, double depth, double height, const int walls[4],
                int roof, const std::vector<opening>& windows = {}, const window_style& style = {});
  // A gable roof over a box of that footprint: two slopes rising `ridge` metres from the
  // eaves to a ridge along `along`, 0.4 m overhang, and the two triangular gable walls.
  void gable_roof(vec3 o, vec3 along, double width, double depth, double eave, double ridge,
                  int roof, int gable_wall);
  // A regular grid of openings.
  static std::vector<opening> window_grid(double u0, double v0, double pitch_u, double pitch_v,
                                          int cols, int rows, double width, double height);

  // A tree: trunk and a crown of crossed and scattered cutout foliage billboards (real depth).
  void tree(vec3 foot, double height, double crown_radius, int trunk, const texture& leaves);
  // A wooden pole with a crossarm; returns the conductor attachment points (insulator tops).
  std::vector<vec3> utility_pole(vec3 foot, double height, vec3 across, int conductors,
                                 double arm_length, int wood, int insulator);
  // A sagging wire from a to b: a catenary with the given sag below the chord at mid-span.
  int wire(vec3 a, vec3 b, double sag, double radius, int material, double segment_length = 0.4);
  // Horizontal ground rectangle [x0, x1] x [z0, z1] at height y.
  int ground(double x0, double z0, double x1, double z1, double y, int material);
  // A far background (tree line or hills) facing the camera at `distance` along `forward`.
  int far_background(vec3 eye, vec3 forward, double distance, double width, double height,
                     int material);

 private:
  world& w_;
  rng rng_;
};

}  // namespace render
}  // namespace tristereo
