#include "builder.hpp"

#include <cmath>

namespace tristereo {
namespace render {

int builder::material(const texture& t, double translucency) {
  render::material m;
  m.tex = t;
  m.translucency = translucency;
  return w_.add_material(m);
}

int builder::glass(const glass_parameters& g) {
  render::material m;
  m.type = surface::glass;
  m.glass = g;
  return w_.add_material(m);
}

texture builder::make(pattern kind, double albedo, double contrast, double period) {
  texture t;
  t.kind = kind;
  t.albedo = albedo;
  t.contrast = contrast;
  t.period = period;
  t.seed = rng_.seed();
  return t;
}

int builder::rect(vec3 o, vec3 eu, vec3 ev, double su, double sv, int mat, int object,
                  std::uint8_t flags) {
  primitive p;
  p.type = primitive::shape::rect;
  p.origin = o;
  p.eu = normalize(eu);
  p.ev = normalize(ev);
  p.normal = normalize(cross(p.eu, p.ev));
  p.su = su;
  p.sv = sv;
  p.material = mat;
  p.object = object != 0 ? object : w_.next_object();
  p.flags = flags;
  p.holes_begin = p.holes_end = static_cast<int>(w_.holes.size());
  w_.primitives.push_back(p);
  return static_cast<int>(w_.primitives.size()) - 1;
}

int builder::triangle(vec3 o, vec3 eu, vec3 ev, double su, double sv, int mat, int object) {
  const int i = rect(o, eu, ev, su, sv, mat, object);
  w_.primitives[i].type = primitive::shape::triangle;
  return i;
}

int builder::capsule(vec3 a, vec3 b, double radius, int mat, int object, std::uint8_t flags) {
  primitive p;
  p.type = primitive::shape::capsule;
  p.a = a;
  p.b = b;
  p.radius = radius;
  p.material = mat;
  p.object = object != 0 ? object : w_.next_object();
  p.flags = flags;
  w_.primitives.push_back(p);
  return static_cast<int>(w_.primitives.size()) - 1;
}

int builder::wall(vec3 o, vec3 along, double width, double height, int mat,
                  const std::vector<opening>& windows, const window_style& style) {
  const vec3 outward = normalize(cross(world_up, along));
  const vec3 inward = -outward;
  const int index = rect(o, along, world_up, width, height, mat);
  w_.primitives[index].holes_begin = static_cast<int>(w_.holes.size());
  for (const opening& win : windows)
    w_.holes.push_back({win.u, win.v, win.u + win.width, win.v + win.height});
  w_.primitives[index].holes_end = static_cast<int>(w_.holes.size());
  for (const opening& win : windows) {
    const vec3 c = o + along * win.u + world_up * win.v;
    const double r = style.recess, ww = win.width, hh = win.height;
    rect(c + inward * r, along, world_up, ww, hh, win.glass >= 0 ? win.glass : style.glass, 0,
         flag_no_shadow);
    // reveals: the sides of the recess
    rect(c, inward, world_up, r, hh, style.reveal);
    rect(c + along * ww, inward, world_up, r, hh, style.reveal);
    rect(c + world_up * hh, along, inward, ww, r, style.reveal);
    if (style.sill && !win.plain) {
      const vec3 s = c - along * 0.05 + outward * 0.06;
      rect(s, along, inward, ww + 0.1, r + 0.06, style.sill_material);
      rect(s - world_up * 0.05, along, world_up, ww + 0.1, 0.05, style.sill_material);
    } else {
      rect(c, along, inward, ww, r, style.reveal);
    }
    // the frame, 2 cm in front of the glass
    const double f = style.frame;
    if (f > 0) {
      const vec3 fo = c + inward * (r - 0.02);
      const int obj = w_.next_object();
      rect(fo, along, world_up, ww, f, style.frame_material, obj);
      rect(fo + world_up * (hh - f), along, world_up, ww, f, style.frame_material, obj);
      rect(fo + world_up * f, along, world_up, f, hh - 2 * f, style.frame_material, obj);
      rect(fo + along * (ww - f) + world_up * f, along, world_up, f, hh - 2 * f,
           style.frame_material, obj);
      if (style.mullion && !win.plain)
        rect(fo + along * (0.5 * (ww - 0.8 * f)) + world_up * f, along, world_up, 0.8 * f,
             hh - 2 * f, style.frame_material, obj);
      if (style.transom && !win.plain)
        rect(fo + along * f + world_up * (0.7 * hh), along, world_up, ww - 2 * f, 0.8 * f,
             style.frame_material, obj);
    }
  }
  return index;
}

void builder::building(vec3 o, vec3 along, double width, double depth, double height,
                       const int walls[4], int roof, const std::vector<opening>& windows,
                       const window_style& style) {
  const vec3 inward = normalize(cross(along, world_up));
  const vec3 fr = o + along * width, br = fr + inward * depth, bl = o + inward * depth;
  wall(o, along, width, height, walls[0], windows, style);
  wall(fr, inward, depth, height, walls[1]);
  wall(br, -along, width, height, walls[2]);
  wall(bl, -inward, depth, height, walls[3]);
  rect(o + world_up * height, along, inward, width, depth, roof);
}

void builder::gable_roof(vec3 o, vec3 along, double width, double depth, double eave, double ridge,
                         int roof, int gable_wall) {
  const vec3 inward = normalize(cross(along, world_up));
  const double over = 0.4, half = 0.5 * depth;
  const vec3 front = o + world_up * eave - inward * over - along * over;
  const vec3 back = o + world_up * eave + inward * (depth + over) - along * over;
  const vec3 slope_front = normalize(inward * (half + over) + world_up * ridge);
  const vec3 slope_back = normalize(-inward * (half + over) + world_up * ridge);
  const double slope_len = length(inward * (half + over) + world_up * ridge);
  const int obj = w_.next_object();
  rect(front, along, slope_front, width + 2 * over, slope_len, roof, obj);
  rect(back, along, slope_back, width + 2 * over, slope_len, roof, obj);
  for (double u :
       {0.0, width}) {  // gable ends: two right triangles each, right angle under the ridge
    const vec3 mid = o + along * u + inward * half + world_up * eave;
    triangle(mid, -inward, world_up, half, ridge, gable_wall);
    triangle(mid, inward, world_up, half, ridge, gable_wall);
  }
}

std::vector<opening> builder::window_grid(double u0, double v0, double pitch_u, double pitch_v,
                                          int cols, int rows, double width, double height) {
  std::vector<opening> out;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      out.push_back({u0 + c * pitch_u, v0 + r * pitch_v, width, height});
  return out;
}

void builder::tree(vec3 foot, double height, double crown_radius, int trunk,
                   const texture& leaves) {
  // the crown is an ellipsoid, a little taller than wide, reaching the top of the tree
  const double rv = 1.15 * crown_radius;
  const vec3 centre = foot + world_up * (height - rv);
  capsule(foot, centre + world_up * (0.4 * rv), 0.1 + 0.012 * height, trunk);
  const int obj = w_.next_object();
  auto billboard = [&](vec3 c, double size, double yaw) {
    texture t = leaves;
    t.seed = rng_.seed();
    t.size_u = size;
    t.size_v = size * rng_.uniform(1.0, 1.25);
    const vec3 along = heading(yaw);
    const int m = material(t, 0.35);
    rect(c - along * (0.5 * t.size_u) - world_up * (0.5 * t.size_v), along, world_up, t.size_u,
         t.size_v, m, obj);
  };
  const double yaw0 = rng_.uniform(0, pi);
  for (int k = 0; k < 3; ++k) billboard(centre, 2.0 * crown_radius, yaw0 + k * pi / 3.0);
  // clumps scattered through the crown give it depth and an irregular outline
  for (int k = 0; k < 9; ++k) {
    const double a = rng_.uniform(0, 2 * pi), e = rng_.uniform(-0.7, 0.9),
                 r = rng_.uniform(0.35, 0.7);
    const vec3 c = centre + vec3{std::cos(a) * std::cos(e) * crown_radius, std::sin(e) * rv,
                                 std::sin(a) * std::cos(e) * crown_radius} *
                                r;
    billboard(c, crown_radius * rng_.uniform(0.8, 1.2), rng_.uniform(0, pi));
  }
}

std::vector<vec3> builder::utility_pole(vec3 foot, double height, vec3 across, int conductors,
                                        double arm_length, int wood, int insulator) {
  const vec3 top = foot + world_up * height;
  capsule(foot, top, 0.13, wood);
  std::vector<vec3> attach;
  if (conductors <= 0) return attach;
  const vec3 arm = top - world_up * 0.35;
  capsule(arm - across * (0.5 * arm_length), arm + across * (0.5 * arm_length), 0.05, wood);
  for (int i = 0; i < conductors; ++i) {
    const double s = conductors == 1 ? 0.0 : (i / (conductors - 1.0) - 0.5) * (arm_length - 0.2);
    const vec3 base = arm + across * s + world_up * 0.05;
    capsule(base, base + world_up * 0.16, 0.04, insulator);
    attach.push_back(base + world_up * 0.2);
  }
  return attach;
}

int builder::wire(vec3 a, vec3 b, double sag, double radius, int mat, double segment_length) {
  const int obj = w_.next_object();
  const vec3 chord = b - a;
  const double span = std::sqrt(chord.x * chord.x + chord.z * chord.z);
  // Catenary y = c (cosh(x / c) - 1) through the mid-span low point: find c for this sag.
  double c = 0;
  if (sag > 1e-4 && span > 1e-3) {
    double lo = 1e-3, hi = 1e7;
    for (int i = 0; i < 100; ++i) {
      const double mid = std::sqrt(lo * hi);
      (mid * (std::cosh(0.5 * span / mid) - 1.0) > sag ? lo : hi) = mid;
    }
    c = std::sqrt(lo * hi);
  }
  auto drop = [&](double t) {  // below the chord at parameter t
    if (c <= 0) return 0.0;
    const double x = (t - 0.5) * span;
    return sag - c * (std::cosh(x / c) - 1.0);
  };
  const int n = std::max(2, static_cast<int>(std::ceil(length(chord) / segment_length)));
  vec3 prev = a;
  for (int i = 1; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const vec3 p = a + chord * t - world_up * drop(t);
    capsule(prev, p, radius, mat, obj, flag_wire);
    prev = p;
  }
  return obj;
}

int builder::ground(double x0, double z0, double x1, double z1, double y, int mat) {
  return rect({x0, y, z0}, {1, 0, 0}, {0, 0, 1}, x1 - x0, z1 - z0, mat);
}

int builder::far_background(vec3 eye, vec3 forward, double distance, double width, double height,
                            int mat) {
  vec3 f = normalize(vec3{forward.x, 0, forward.z});
  const vec3 right = normalize(cross(world_up, f));
  const vec3 centre = vec3{eye.x, 0, eye.z} + f * distance;
  return rect(centre - right * (0.5 * width), right, world_up, width, height, mat);
}

}  // namespace render
}  // namespace tristereo
