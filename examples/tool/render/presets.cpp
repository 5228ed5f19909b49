#include "presets.hpp"

#include <cmath>

#include "builder.hpp"
#include "random.hpp"

namespace tristereo {
namespace render {

namespace {

// Materials most scenes share.
struct kit {
  int asphalt, sidewalk, grass, bark, wood, insulator, frame, reveal, stone, metal;
  int black_cable, grey_conductor, white_line, steel;
  texture leaves;
};

kit make_kit(builder& b) {
  rng& r = b.random();
  kit k;
  texture t = b.make(pattern::asphalt, r.uniform(0.16, 0.24), 0.25, 3.0);
  k.asphalt = b.material(t);
  t = b.make(pattern::tiles, r.uniform(0.38, 0.48), 0.06, 0.6);  // concrete paving slabs
  t.line = 0.012;
  t.accent = 0.2;
  t.grain = 0.15;
  k.sidewalk = b.material(t);
  k.grass = b.material(b.make(pattern::grass, r.uniform(0.14, 0.2), 0.3, 2.0));
  t = b.make(pattern::bark, 0.22, 0.35, 0.4);
  k.bark = b.material(t);
  t = b.make(pattern::bark, r.uniform(0.22, 0.3), 0.3, 0.5);  // weathered pole wood
  k.wood = b.material(t);
  k.insulator = b.material(b.make(pattern::noise, 0.55, 0.1, 0.2));
  t = b.make(pattern::noise, r.uniform(0.6, 0.78), 0.06, 0.5);  // painted window frames
  k.frame = b.material(t);
  k.reveal = b.material(b.make(pattern::stucco, 0.45, 0.12, 0.6));
  k.stone = b.material(b.make(pattern::stucco, 0.55, 0.1, 0.3));
  k.metal = b.material(b.make(pattern::noise, 0.35, 0.15, 0.8));
  k.black_cable = b.material(b.make(pattern::noise, 0.05, 0.1, 1.0));
  k.grey_conductor = b.material(b.make(pattern::noise, 0.3, 0.1, 1.0));
  k.white_line = b.material(b.make(pattern::noise, 0.75, 0.05, 1.0));
  k.steel = b.material(b.make(pattern::noise, 0.4, 0.1, 1.0));
  k.leaves = b.make(pattern::crown, r.uniform(0.16, 0.24), 0.4, r.uniform(0.06, 0.1));
  k.leaves.aspect = 0.28;  // holes where the foliage is thin
  k.leaves.cutout = true;
  k.leaves.grain = 0.0;
  return k;
}

// Sun in the upper sky (azimuth from +z towards +x, or anywhere when negative), clouds, a far
// tree line.
void set_sky(world& w, rng& r, double azimuth_lo = -1, double azimuth_hi = -1,
             double elevation_lo = 0.45, double elevation_hi = 1.0) {
  sky& s = w.environment;
  const double elevation = r.uniform(elevation_lo, elevation_hi);
  const double azimuth = azimuth_lo < 0 ? r.uniform(0, 2 * pi) : r.uniform(azimuth_lo, azimuth_hi);
  s.sun = {std::cos(elevation) * std::sin(azimuth), std::sin(elevation),
           std::cos(elevation) * std::cos(azimuth)};
  s.clouds = r.uniform(0.15, 0.55);
  s.treeline = r.uniform(0.015, 0.04);
  s.seed = r.seed();
}

// The three cameras differ in gain, offset and noise, as real cameras do.
void random_radiometry(scene_setup& s, rng& r) {
  s.base = {r.uniform(0.95, 1.05), r.uniform(-3, 3), r.uniform(0.8, 1.2)};
  s.right = {r.uniform(0.82, 1.18), r.uniform(-12, 12), r.uniform(1.0, 2.0)};
  s.top = {r.uniform(0.82, 1.18), r.uniform(-12, 12), r.uniform(1.0, 2.0)};
  s.polar.gain = r.uniform(0.9, 1.1);
}

texture brick_texture(builder& b) {
  rng& r = b.random();
  texture t = b.make(pattern::bricks, r.uniform(0.26, 0.4), 0.25, 0.225);
  t.aspect = 0.075;
  t.line = 0.012;
  t.accent = r.uniform(0.48, 0.62);
  t.grain = 0.1;
  return t;
}

texture stucco_texture(builder& b) {
  rng& r = b.random();
  texture t = b.make(pattern::stucco, r.uniform(0.42, 0.68), 0.2, 1.2);
  t.grain = 0.2;
  t.grain_scale = 0.05;
  return t;
}

texture panel_texture(builder& b) {
  rng& r = b.random();
  texture t = b.make(pattern::panels, r.uniform(0.3, 0.5), 0.12, r.uniform(1.2, 2.0));
  t.aspect = r.uniform(0.8, 1.5);
  t.line = 0.02;
  t.accent = 0.15;
  return t;
}

// Double glazing with a low-emissivity coating (a few per cent of extra reflectance), rooms lit
// at a few per cent of daylight: what makes real windows look like mirrors from outside.
glass_parameters house_glass(rng& r) {
  glass_parameters g;
  g.coating = r.uniform(0.03, 0.08);
  g.dirt = 0.006;
  g.interior_light = r.uniform(0.02, 0.045);
  g.room_depth = r.uniform(3.5, 5.5);
  g.blinds = 0.15;
  g.curtains = 0.15;
  return g;
}

// A parked car: body and cabin boxes, dark glass all round the cabin, four wheels.
void car(builder& b, vec3 centre, vec3 along, int paint, int glass, int tyre) {
  const vec3 across = normalize(cross(along, world_up));
  const double l = 4.3, w = 1.75;
  const vec3 o = centre - along * (0.5 * l) - across * (0.5 * w) + world_up * 0.25;
  const int body[4] = {paint, paint, paint, paint};
  b.building(o, along, l, w, 0.75, body, paint);
  const vec3 c = o + along * 1.1 + across * 0.08 + world_up * 0.75;
  const int cabin[4] = {glass, glass, glass, glass};
  b.building(c, along, 2.2, w - 0.16, 0.6, cabin, paint);
  for (double s : {0.8, l - 0.8})
    for (double t : {0.0, w}) {
      const vec3 hub = o + along * s + across * t + world_up * 0.1;
      b.capsule(hub - across * 0.1, hub + across * 0.1, 0.3, tyre);
    }
}

// Cars along a curb at x (facing along +z).
void parked_cars(builder& b, double x, double z0, double z1) {
  rng& r = b.random();
  glass_parameters g;
  g.interfaces = 2;
  g.spandrel = true;
  g.interior_light = 0.01;
  const int glass = b.glass(g);
  const int tyre = b.material(b.make(pattern::noise, 0.05, 0.2, 0.3));
  for (double z = z0 + r.uniform(0, 4); z < z1; z += r.uniform(5.5, 9.0)) {
    if (r.chance(0.2)) continue;
    texture paint = b.make(pattern::noise,
                           r.chance(0.5) ? r.uniform(0.05, 0.2) : r.uniform(0.4, 0.75), 0.05, 1.0);
    paint.grain = 0.02;
    car(b, {x + r.uniform(-0.2, 0.2), 0, z}, normalize(vec3{r.uniform(-0.03, 0.03), 0, 1}),
        b.material(paint), glass, tyre);
  }
}

enum class block { brick, stucco, office, shop };

// A curtain wall: storey-high vision panes over coated spandrel panes, aluminium fins.
void curtain_wall(builder& b, const kit& k, vec3 o, vec3 along, double width, double height,
                  double storey, int vision, int spandrel) {
  const vec3 outward = normalize(cross(world_up, along));
  const double pane = 1.5;
  const int columns = std::max(1, static_cast<int>(width / pane));
  const double pw = width / columns;
  const int floors = std::max(1, static_cast<int>(height / storey));
  for (int f = 0; f < floors; ++f)
    for (int c = 0; c < columns; ++c) {
      const vec3 p = o + along * (c * pw) + world_up * (f * storey);
      b.rect(p, along, world_up, pw, 1.0, spandrel, 0, flag_no_shadow);
      b.rect(p + world_up * 1.0, along, world_up, pw, storey - 1.0, vision, 0, flag_no_shadow);
    }
  const double top = floors * storey;
  for (int c = 0; c <= columns; ++c) {  // mullion caps: two sides and a face
    const vec3 p = o + along * (c * pw - 0.025);
    b.rect(p, outward, world_up, 0.07, top, k.metal);
    b.rect(p + along * 0.05, outward, world_up, 0.07, top, k.metal);
    b.rect(p + outward * 0.07, along, world_up, 0.05, top, k.metal);
  }
  for (int f = 0; f <= floors; ++f) {  // slab edges
    const vec3 p = o + world_up * (f * storey);
    b.rect(p + outward * 0.08 - world_up * 0.05, along, world_up, width, 0.1, k.metal);
    b.rect(p + world_up * 0.05, along, outward, width, 0.08, k.metal);
  }
  // the rest of the tower above the last full storey
  if (height > top) b.rect(o + world_up * top, along, world_up, width, height - top, k.metal);
}

// A row of buildings whose fronts face the street (which runs along +z).
// side +1: fronts at x = +x_front facing -x; side -1: at x = -x_front facing +x.
void street_side(builder& b, const kit& k, int side, double x_front, double z0, double z1,
                 block style, const glass_parameters& glass_base, bool gaps = true,
                 int extra_floors = 0) {
  rng& r = b.random();
  const vec3 along = side > 0 ? vec3{0, 0, -1} : vec3{0, 0, 1};
  double z = z0;
  while (z < z1) {
    const double width = style == block::office ? r.uniform(22, 34) : r.uniform(9, 17);
    const double setback = r.uniform(0.0, 0.6);
    const double xf = x_front + setback;
    const double za = z, zb = z + width;
    const vec3 o = side > 0 ? vec3{xf, 0, zb} : vec3{-xf, 0, za};
    const double depth = r.uniform(10, 16);
    glass_parameters g = glass_base;
    g.interior_light *= r.uniform(0.7, 1.3);
    window_style ws;
    ws.frame_material = k.frame;
    ws.reveal = k.reveal;
    ws.sill_material = k.stone;
    ws.glass = b.glass(g);
    ws.recess = r.uniform(0.1, 0.22);
    const int roof = b.material(b.make(pattern::noise, 0.3, 0.2, 2.0));
    if (style == block::office) {
      const double storey = 3.8;
      const int floors = r.below(6) + 8;
      const double height = floors * storey + r.uniform(0.5, 2.0);
      glass_parameters vision = glass_base, spandrel = glass_base;
      vision.coating = r.uniform(0.12, 0.25);
      vision.blinds = 0.35;
      vision.curtains = 0.0;
      vision.room_depth = 8.0;
      spandrel.coating = vision.coating;
      spandrel.spandrel = true;
      const int vm = b.glass(vision), sm = b.glass(spandrel);
      const int walls[4] = {k.metal, k.metal, k.metal, k.metal};
      b.building(o, along, width, depth, height, walls, roof);
      // the curtain wall hangs 5 cm in front of the front wall
      curtain_wall(b, k, o + normalize(cross(world_up, along)) * 0.05, along, width, height, storey,
                   vm, sm);
    } else {
      const double storey = r.uniform(3.0, 3.4);
      const int floors = (style == block::shop ? r.below(2) + 3 : r.below(3) + 3) + extra_floors;
      const double height = floors * storey + r.uniform(0.6, 1.2);
      const int facade = b.material(style == block::brick && r.chance(0.75) ? brick_texture(b)
                                                                            : stucco_texture(b));
      const int side_wall = b.material(stucco_texture(b));
      const double ww = r.uniform(1.3, 1.7), wh = r.uniform(1.6, 2.0);
      const double pitch = ww + r.uniform(0.9, 1.6);
      const int cols = std::max(1, static_cast<int>((width - 1.0) / pitch));
      const double u0 = 0.5 * (width - (cols - 1) * pitch - ww);
      std::vector<opening> windows;
      const int first_floor = style == block::shop ? 1 : 0;
      for (int f = first_floor; f < floors; ++f)
        for (int c = 0; c < cols; ++c)
          windows.push_back({u0 + c * pitch, f * storey + 0.9, ww, wh});
      if (style == block::shop) {
        // ground floor: display windows and a glazed door, shop interiors are deeper and dimmer
        glass_parameters shop = g;
        shop.interfaces = 2;  // one thick pane
        shop.interior_light = r.uniform(0.015, 0.03);
        shop.room_depth = r.uniform(6, 10);
        shop.blinds = 0.0;
        shop.curtains = 0.0;
        shop.sill = 0.4;
        shop.lintel = 0.6;
        const int sg = b.glass(shop);
        double u = 0.6;
        while (u + 2.0 < width - 0.6) {
          const bool door = r.chance(0.3);
          const double w = door ? 1.0 : std::fmin(r.uniform(2.2, 3.6), width - 0.6 - u);
          opening o2{u, door ? 0.05 : 0.45, w, door ? 2.2 : 2.1};
          o2.plain = true;
          o2.glass = sg;
          windows.push_back(o2);
          u += w + r.uniform(0.5, 0.9);
        }
      } else if (r.chance(0.5)) {
        windows.erase(windows.begin() +
                      r.below(static_cast<int>(std::min<std::size_t>(windows.size(), cols))));
      }
      const int walls[4] = {facade, side_wall, side_wall, side_wall};
      b.building(o, along, width, depth, height, walls, roof, windows, ws);
      // cornice: a protruding band under the roof line (a horizontal edge)
      const vec3 outward = normalize(cross(world_up, along));
      const int cornice = b.material(stucco_texture(b));
      b.rect(o + world_up * (height - 0.5) + outward * 0.25, along, world_up, width, 0.5, cornice);
      b.rect(o + world_up * (height - 0.5), along, outward, width, 0.25, cornice);
    }
    z = zb + (gaps && r.chance(0.25) ? r.uniform(1.5, 4.0) : 0.0);
  }
}

void sidewalks_and_road(builder& b, const kit& k, double xa, double xb, double z0, double z1) {
  b.ground(-xb - 20, z0, -xb + 2.5, z1, 0.0, k.sidewalk);
  b.ground(-xb + 2.5, z0, xa - 2.5, z1, 0.0, k.asphalt);
  b.ground(xa - 2.5, z0, xa + 20, z1, 0.0, k.sidewalk);
}

// Trees and a power line along the far side of the street: what the windows will reflect.
void street_furniture(builder& b, const kit& k, double x, double z0, double z1, bool line) {
  rng& r = b.random();
  for (double z = z0 + r.uniform(0, 4); z < z1; z += r.uniform(5, 9))
    b.tree({x + r.uniform(-0.4, 0.4), 0, z}, r.uniform(7, 12), r.uniform(2.4, 3.6), k.bark,
           k.leaves);
  if (!line) return;
  std::vector<vec3> prev;
  for (double z = z0; z < z1; z += r.uniform(30, 40)) {
    const auto attach =
        b.utility_pole({x - 0.6, 0, z}, r.uniform(8.5, 10), {1, 0, 0}, 3, 2.2, k.wood, k.insulator);
    if (!prev.empty())
      for (std::size_t i = 0; i < attach.size(); ++i)
        b.wire(prev[i], attach[i], r.uniform(0.5, 1.0), 0.01, k.grey_conductor);
    prev = attach;
  }
}

// --- window scenes --------------------------------------------------------------------------

// A residential street: brick and plaster fronts seen obliquely, reflecting the trees, the
// power line and the houses across the street.
void facade_brick(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  const double xa = r.uniform(7, 9.5), xb = r.uniform(8, 11);
  sidewalks_and_road(b, k, xa, xb, -60, 300);
  street_side(b, k, +1, xa, -30, 180, block::brick, house_glass(r));
  street_side(b, k, -1, xb, -30, 200, r.chance(0.5) ? block::brick : block::stucco, house_glass(r),
              true, 2);
  street_furniture(b, k, -xb + 1.3, -20, 160, true);
  parked_cars(b, -xb + 3.6, -10, 120);
  parked_cars(b, xa - 3.6, -10, 120);
  // the classic case: the facade in shade, the houses it reflects in the sun
  set_sky(b.scene(), r, 0.4 * pi, 0.7 * pi, 0.35, 0.8);
  s.cameras.position = {r.uniform(-2.0, 1.0), r.uniform(1.6, 4.0), 0};
  s.cameras.yaw = r.uniform(0.45, 0.65);
  s.cameras.pitch = r.uniform(0.08, 0.16);
  s.cameras.baseline = 0.25;
  const int far = b.material([&] {
    texture t = b.make(pattern::treeline, 0.12, 0.3, 0.8);
    t.size_v = 40;
    t.cutout = true;
    t.aspect = 0.0;
    return t;
  }());
  b.far_background(s.cameras.position, {0, 0, 1}, 450, 1200, 60, far);
}

// Office towers with coated curtain walls: storey-high mirrors.
void facade_office(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  const double xa = r.uniform(8, 11), xb = r.uniform(9, 12);
  sidewalks_and_road(b, k, xa, xb, -60, 300);
  street_side(b, k, +1, xa, -40, 220, block::office, house_glass(r));
  street_side(b, k, -1, xb, -40, 240, r.chance(0.5) ? block::brick : block::stucco, house_glass(r));
  street_furniture(b, k, -xb + 1.3, -20, 200, false);
  parked_cars(b, -xb + 3.6, -10, 150);
  if (r.chance(0.6)) set_sky(b.scene(), r, 0.35 * pi, 0.75 * pi);
  s.cameras.position = {r.uniform(-3.0, 0.0), r.uniform(1.6, 6.0), 0};
  s.cameras.yaw = r.uniform(0.6, 0.85);
  s.cameras.pitch = r.uniform(0.18, 0.32);
  s.cameras.baseline = 0.3;
}

// Shop fronts seen nearly face-on from across a narrow street: the street behind the camera
// (trees, a pole, the houses opposite) shows in the display windows.
void facade_shop(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  const double xa = r.uniform(5.5, 7.5), xb = r.uniform(6, 8);
  sidewalks_and_road(b, k, xa, xb, -60, 200);
  street_side(b, k, +1, xa, -40, 120, block::shop, house_glass(r), false);
  street_side(b, k, -1, xb, -40, 120, block::brick, house_glass(r));
  street_furniture(b, k, -xb + 1.5, -25, 60, true);
  parked_cars(b, -xb + 3.6, -25, 60);
  set_sky(b.scene(), r, 0.4 * pi, 0.7 * pi, 0.35, 0.8);
  s.cameras.position = {r.uniform(-2.0, -0.5), r.uniform(1.4, 2.2), 0};
  s.cameras.yaw = r.uniform(1.15, 1.35);
  s.cameras.pitch = r.uniform(0.0, 0.08);
  s.cameras.baseline = 0.2;
}

// --- wire scenes ----------------------------------------------------------------------------

// A scattering of trees over an area (x0..x1, z0..z1).
void forest(builder& b, const kit& k, double x0, double x1, double z0, double z1, int count,
            double h_lo, double h_hi) {
  rng& r = b.random();
  for (int i = 0; i < count; ++i) {
    const double hgt = r.uniform(h_lo, h_hi);
    b.tree({r.uniform(x0, x1), 0, r.uniform(z0, z1)}, hgt, hgt * r.uniform(0.28, 0.38), k.bark,
           k.leaves);
  }
}

// A far tree line (or hills) behind everything, with known (small) disparity.
void far_trees(builder& b, const scene_setup& s, double distance, double height) {
  texture t = b.make(pattern::treeline, b.random().uniform(0.1, 0.16), 0.3, 0.9);
  t.size_v = height;
  t.cutout = true;
  t.aspect = 0.0;  // opaque below the skyline
  const vec3 f = heading(s.cameras.yaw);
  b.far_background(s.cameras.position, f, distance, 6.0 * distance, 1.5 * height, b.material(t));
}

// A run of poles along `dir` through `start`, spaced `span`, each span strung with the
// conductors of the crossarm and a lower telephone cable. Returns nothing; wires are objects.
void pole_line(builder& b, const kit& k, vec3 start, vec3 dir, double span, int poles,
               double height, int conductors, double sag, double conductor_radius, bool telephone,
               double telephone_radius) {
  rng& r = b.random();
  const vec3 across = normalize(cross(dir, world_up));
  std::vector<vec3> prev;
  vec3 prev_phone;
  for (int i = 0; i < poles; ++i) {
    const vec3 foot = start + dir * (i * span + r.uniform(-0.1, 0.1) * span);
    const auto attach = b.utility_pole(foot, height + r.uniform(-0.4, 0.4), across, conductors, 2.4,
                                       k.wood, k.insulator);
    const vec3 phone = foot + world_up * (height - 3.2) + across * 0.16;
    if (i > 0) {
      for (std::size_t c = 0; c < attach.size(); ++c)
        b.wire(prev[c], attach[c], sag * r.uniform(0.85, 1.15), conductor_radius, k.grey_conductor);
      if (telephone)
        b.wire(prev_phone, phone, sag * r.uniform(1.1, 1.5), telephone_radius, k.black_cable);
    }
    prev = attach;
    prev_phone = phone;
  }
}

// Power distribution line across a meadow in front of trees: three conductors on crossarms
// and a telephone cable, sagging between wooden poles.
void wires_power(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-400, -50, 400, 700, 0.0, k.grass);
  s.cameras.position = {0, r.uniform(1.6, 3.5), 0};
  s.cameras.yaw = r.uniform(-0.15, 0.15);
  s.cameras.pitch = r.uniform(0.1, 0.2);
  s.cameras.baseline = 0.3;
  const double distance = r.uniform(12, 18), angle = r.uniform(-0.35, 0.35);
  const vec3 dir = heading(pi / 2 + angle);
  const vec3 start = vec3{0, 0, distance} - dir * 70.0;
  pole_line(b, k, start, dir, r.uniform(38, 48), 5, r.uniform(9, 11), 3, r.uniform(0.6, 1.4), 0.011,
            true, 0.014);
  forest(b, k, -50, 50, distance + 14, distance + 30, 30, 14, 22);
  forest(b, k, -60, 60, distance + 30, distance + 60, 25, 14, 22);
  far_trees(b, s, 300, 25);
}

// A row of two-storey houses with gable roofs facing -x at x_front, with front gardens.
void house_row(builder& b, const kit& k, double x_front, double z0, double z1) {
  rng& r = b.random();
  window_style ws;
  ws.glass = b.glass(house_glass(r));
  ws.frame_material = k.frame;
  ws.reveal = k.reveal;
  ws.sill_material = k.stone;
  ws.recess = 0.12;
  const int roof = b.material([&] {
    texture t = b.make(pattern::roof_tiles, r.uniform(0.18, 0.3), 0.2, 0.3);
    t.aspect = 0.25;
    t.line = 0.01;
    t.accent = 0.1;
    return t;
  }());
  for (double z = z0; z < z1;) {
    const double width = r.uniform(8, 12), depth = r.uniform(8, 10), eave = r.uniform(5.4, 6.2);
    texture t = r.chance(0.5) ? brick_texture(b)
                              : b.make(pattern::siding, r.uniform(0.45, 0.68), 0.07, 0.2);
    if (t.kind == pattern::siding) t.line = 0.02, t.accent = 0.2;
    const int m = b.material(t);
    const int walls[4] = {m, m, m, m};
    const vec3 o{x_front + r.uniform(0, 2), 0, z + width};
    const int cols = std::max(1, static_cast<int>((width - 1.5) / 2.6));
    b.building(o, {0, 0, -1}, width, depth, eave, walls, roof,
               builder::window_grid(1.0, 0.9, (width - 2.0 - 1.3) / std::max(1, cols - 1), 2.8,
                                    cols, 2, 1.3, 1.5),
               ws);
    b.gable_roof(o, {0, 0, -1}, width, depth, eave, r.uniform(2.2, 3.2), roof, m);
    z += width + r.uniform(3, 8);
  }
}

// Telephone and low-voltage cables strung along a village street, seen across the street: they
// cross the view in front of the houses (twice as far away) and the trees behind them.
void wires_telephone(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  const double pole_x = r.uniform(9, 12), house_x = pole_x + r.uniform(8, 12);
  b.ground(-200, -100, 2.0, 300, 0.0, k.sidewalk);
  b.ground(2.0, -100, pole_x - 1.0, 300, 0.0, k.asphalt);
  b.ground(pole_x - 1.0, -100, 400, 300, 0.0, k.grass);
  house_row(b, k, house_x, -60, 90);
  forest(b, k, house_x + 14, house_x + 40, -60, 90, 26, 10, 18);
  far_trees(b, s, 300, 25);
  // poles along the far curb; three cables at different heights, a thick bundled one on top
  std::vector<vec3> prev;
  const vec3 across{1, 0, 0};
  for (int i = 0; i < 6; ++i) {
    const vec3 foot{pole_x + r.uniform(-0.2, 0.2), 0, -70.0 + i * r.uniform(27, 32)};
    b.utility_pole(foot, r.uniform(7.5, 8.5), across, 0, 0, k.wood, k.insulator);
    std::vector<vec3> attach;
    for (int c = 0; c < 3; ++c) attach.push_back(foot + world_up * (7.0 - 0.5 * c) - across * 0.16);
    if (i > 0)
      for (int c = 0; c < 3; ++c)
        b.wire(prev[c], attach[c], r.uniform(0.4, 0.9), c == 0 ? 0.016 : r.uniform(0.005, 0.01),
               k.black_cable);
    if (r.chance(0.6))  // a service drop to a house
      b.wire(attach[2], vec3{house_x, r.uniform(4.5, 5.5), foot.z + r.uniform(-4, 4)}, 0.25, 0.006,
             k.black_cable);
    prev = attach;
  }
  // a drone at cable height: the cables cross the houses and trees rather than the sky
  s.cameras.position = {r.uniform(-1.0, 1.0), r.uniform(4.0, 6.0), 0};
  s.cameras.yaw = pi / 2 + r.uniform(-0.3, 0.3);
  s.cameras.pitch = r.uniform(-0.04, 0.06);
  s.cameras.baseline = 0.3;
}

// High-voltage line on tall H-frame poles against the sky and far hills: thin conductors
// (half a pixel to a pixel) and two shield wires, one span across the view and one receding.
void wires_sky(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-600, -50, 600, 1200, 0.0, k.grass);
  s.cameras.position = {0, r.uniform(2.0, 6.0), 0};
  s.cameras.yaw = r.uniform(-0.2, 0.2);
  s.cameras.pitch = r.uniform(0.18, 0.3);
  s.cameras.baseline = 0.35;
  auto h_frame = [&](vec3 foot, vec3 across, double height) {
    std::vector<vec3> attach;
    const vec3 l = foot - across * 3.5, rr = foot + across * 3.5;
    b.capsule(l, l + world_up * height, 0.2, k.wood);
    b.capsule(rr, rr + world_up * height, 0.2, k.wood);
    const vec3 beam = foot + world_up * (height - 1.0);
    b.capsule(beam - across * 6.0, beam + across * 6.0, 0.16, k.wood);
    for (int c = -1; c <= 1; ++c) {
      const vec3 top = beam + across * (4.5 * c);
      b.capsule(top, top - world_up * 1.6, 0.08, k.insulator);
      attach.push_back(top - world_up * 1.7);
    }
    attach.push_back(l + world_up * (height + 0.1));  // shield wires on the pole tops
    attach.push_back(rr + world_up * (height + 0.1));
    return attach;
  };
  auto line = [&](vec3 start, vec3 dir, int poles, double span) {
    const vec3 across = normalize(cross(dir, world_up));
    std::vector<vec3> prev;
    for (int i = 0; i < poles; ++i) {
      const auto attach = h_frame(start + dir * (i * span), across, r.uniform(17, 21));
      if (i > 0)
        for (std::size_t c = 0; c < attach.size(); ++c)
          b.wire(prev[c], attach[c], c < 3 ? r.uniform(2.5, 4.0) : r.uniform(2.0, 3.0),
                 c < 3 ? 0.014 : 0.006, c < 3 ? k.grey_conductor : k.steel, 1.0);
      prev = attach;
    }
  };
  const double distance = r.uniform(30, 45);
  const vec3 across_dir = heading(pi / 2 + r.uniform(-0.25, 0.25));
  line(vec3{0, 0, distance} - across_dir * 250.0, across_dir, 4, r.uniform(150, 190));
  const double side = r.chance(0.5) ? 1.0 : -1.0;
  line(vec3{side * r.uniform(18, 28), 0, -20}, heading(side * r.uniform(0.05, 0.2)), 4, 120);
  far_trees(b, s, 700, 70);
}

// A road through a forest with a pole line along it: wires recede into the trees at low contrast.
void wires_forest(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-300, -50, -3, 600, 0.0, k.grass);
  b.ground(-3, -50, 3, 600, 0.0, k.asphalt);
  b.ground(3, -50, 300, 600, 0.0, k.grass);
  forest(b, k, -70, -7, -10, 200, 70, 10, 20);
  forest(b, k, 10, 70, -10, 200, 60, 10, 20);
  const double side = r.uniform(4.5, 6.5);
  pole_line(b, k, {side, 0, r.uniform(5, 10)}, normalize(vec3{r.uniform(-0.02, 0.02), 0, 1}),
            r.uniform(30, 38), 7, r.uniform(9, 10.5), 3, r.uniform(0.5, 1.0), 0.011, true, 0.016);
  // a line crossing the road through a cutting in the forest, and a cable from it to the other line
  const double z = r.uniform(16, 24);
  pole_line(b, k, {-90, 0, z}, normalize(vec3{1, 0, r.uniform(-0.1, 0.1)}), r.uniform(35, 42), 6,
            r.uniform(9, 10), 3, r.uniform(0.6, 1.0), 0.01, true, 0.012);
  s.cameras.position = {r.uniform(-1.5, 1.5), r.uniform(1.6, 3.0), 0};
  s.cameras.yaw = r.uniform(-0.12, 0.12);
  s.cameras.pitch = r.uniform(0.06, 0.14);
  s.cameras.baseline = 0.3;
  far_trees(b, s, 400, 30);
}

// A back yard: a house, a pole with its guy wire, a service drop, a clothesline and a
// telephone cable at very different depths and slopes, a fence and trees.
void wires_yard(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-200, -50, 200, 300, 0.0, k.grass);
  s.cameras.position = {0, r.uniform(1.5, 2.2), 0};
  s.cameras.yaw = r.uniform(-0.1, 0.1);
  s.cameras.pitch = r.uniform(0.08, 0.16);
  s.cameras.baseline = 0.25;
  // the house
  const double hz = r.uniform(13, 17);
  texture siding = b.make(pattern::siding, r.uniform(0.45, 0.65), 0.08, 0.2);
  siding.line = 0.025;
  siding.accent = 0.2;
  const int wall = b.material(siding);
  const int roof = b.material([&] {
    texture t = b.make(pattern::roof_tiles, 0.25, 0.2, 0.3);
    t.aspect = 0.25;
    t.line = 0.01;
    t.accent = 0.1;
    return t;
  }());
  const double hx = r.uniform(-8, -3), width = r.uniform(10, 13), eave = 5.6;
  window_style ws;
  ws.glass = b.glass(house_glass(r));
  ws.frame_material = k.frame;
  ws.reveal = k.reveal;
  ws.sill_material = k.stone;
  ws.recess = 0.1;
  const int walls[4] = {wall, wall, wall, wall};
  b.building({hx, 0, hz}, {1, 0, 0}, width, 9, eave, walls, roof,
             {{1.2, 0.9, 1.2, 1.4},
              {width - 2.4, 0.9, 1.2, 1.4},
              {1.2, 3.4, 1.0, 1.2},
              {width - 2.2, 3.4, 1.0, 1.2}},
             ws);
  b.gable_roof({hx, 0, hz}, {1, 0, 0}, width, 9, eave, 2.8, roof, wall);
  // pole with a guy wire
  const vec3 pole{r.uniform(3, 6), 0, r.uniform(7, 10)};
  b.utility_pole(pole, 8.5, {1, 0, 0}, 0, 0, k.wood, k.insulator);
  const vec3 top = pole + world_up * 8.2;
  b.wire(top, pole + vec3{r.uniform(2.5, 3.5), 0.05, r.uniform(1.5, 2.5)}, 0.0, 0.006, k.steel);
  // service drop from the pole to the eave
  b.wire(top - world_up * 0.6, {hx + width - 0.5, eave - 0.3, hz}, 0.35, 0.008, k.black_cable);
  // a telephone cable across the yard
  b.wire({-40, 6.5, r.uniform(20, 26)}, pole + world_up * 6.8, 0.8, 0.012, k.black_cable);
  b.wire(pole + world_up * 6.8, {40, 6.3, r.uniform(4, 8)}, 0.8, 0.012, k.black_cable);
  // a clothesline between two posts, close to the camera
  const double cz = r.uniform(4.5, 6.5), cx = r.uniform(-3, -1);
  b.capsule({cx - 2.5, 0, cz}, {cx - 2.5, 1.9, cz}, 0.04, k.metal);
  b.capsule({cx + 2.5, 0, cz + 1.0}, {cx + 2.5, 1.9, cz + 1.0}, 0.04, k.metal);
  b.wire({cx - 2.5, 1.85, cz}, {cx + 2.5, 1.85, cz + 1.0}, 0.08, 0.0035, k.white_line);
  b.wire({cx - 2.5, 1.65, cz}, {cx + 2.5, 1.65, cz + 1.0}, 0.08, 0.0035, k.white_line);
  // a picket fence and trees behind the house
  texture pk = b.make(pattern::pickets, 0.6, 0.08, 0.14);
  pk.aspect = 0.6;
  pk.size_v = 1.1;
  pk.cutout = true;
  pk.accent = 0.0;
  b.rect({-20, 0, 10}, {1, 0, 0}, world_up, 40, 1.3, b.material(pk));
  forest(b, k, -40, 40, 30, 60, 16, 9, 16);
  far_trees(b, s, 300, 25);
}

// --- ambiguous textures -----------------------------------------------------------------------

// Repeating structures with periods well inside the search range: a chain-link fence, a picket
// fence, a tiled wall with little variation, a car park with identical openings.
void repeating(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-200, -50, 200, 300, 0.0, k.asphalt);
  s.cameras.position = {0, r.uniform(1.5, 2.0), 0};
  s.cameras.yaw = r.uniform(-0.15, 0.15);
  s.cameras.pitch = r.uniform(0.02, 0.1);
  s.cameras.baseline = 0.3;
  // the car park: concrete floors with a grid of identical openings onto dark decks
  const double gz = r.uniform(16, 22);
  texture concrete = panel_texture(b);
  concrete.contrast = 0.04;
  concrete.grain = 0.06;
  const int cm = b.material(concrete);
  std::vector<opening> holes = builder::window_grid(1.0, 0.8, 3.0, 3.0, 13, 5, 2.2, 1.6);
  window_style plain;
  plain.recess = 2.5;  // the depth of a parking deck
  plain.frame = 0;
  plain.sill = false;
  plain.reveal = cm;
  const int deck = b.material(b.make(pattern::noise, 0.06, 0.3, 1.0));
  plain.glass = deck;  // the "pane" of each opening is the dark back of the deck
  b.wall({-20, 0, gz}, {1, 0, 0}, 40, 16, cm, holes, plain);
  // a tiled wall at mid distance with very regular tiles
  texture tiles = b.make(pattern::tiles, r.uniform(0.45, 0.6), 0.03, r.uniform(0.2, 0.3));
  tiles.line = 0.012;
  tiles.accent = 0.25;
  tiles.grain = 0.04;
  const double tz = r.uniform(8, 11), tx = r.uniform(1.5, 4);
  b.rect({tx, 0, tz}, {1, 0, 0}, world_up, 14, 3.2, b.material(tiles));
  // a picket fence and a chain-link fence close by
  texture pk = b.make(pattern::pickets, 0.55, 0.06, 0.12);
  pk.aspect = 0.55;
  pk.size_v = 1.0;
  pk.cutout = true;
  b.rect({-12, 0, r.uniform(6, 7.5)}, {1, 0, 0}, world_up, 12.5, 1.2, b.material(pk));
  texture mesh = b.make(pattern::chain_link, 0.5, 0.1, 0.06);
  mesh.line = 0.0045;
  mesh.cutout = true;
  mesh.grain = 0;
  const double fz = r.uniform(3.5, 4.5);
  const int mm = b.material(mesh);
  b.rect({-1.0, 0, fz}, normalize(vec3{1, 0, 0.15}), world_up, 9, 2.0, mm, 0, flag_fine);
  for (int i = 0; i < 4; ++i) {
    const vec3 post = vec3{-1.0, 0, fz} + normalize(vec3{1, 0, 0.15}) * (3.0 * i);
    b.capsule(post, post + world_up * 2.05, 0.03, k.metal);
  }
  b.capsule({-1.0, 2.0, fz}, vec3{-1.0, 2.0, fz} + normalize(vec3{1, 0, 0.15}) * 9.0, 0.02,
            k.metal);
  s.description =
      "chain-link and picket fences, a plain tiled wall and a car park of identical openings";
  far_trees(b, s, 300, 20);
}

// Slats and edges parallel to the baseline: louvres over windows, clapboard siding, a
// horizontal board fence, a ribbed roller door, balcony rails, roof edges.
void slats(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-200, -50, 200, 300, 0.0, k.asphalt);
  s.cameras.position = {0, r.uniform(1.4, 2.0), 0};
  s.cameras.yaw = r.uniform(-0.08, 0.08);
  s.cameras.pitch = r.uniform(0.08, 0.14);
  s.cameras.baseline = 0.3;
  set_sky(b.scene(), r, 0.75 * pi, 1.25 * pi);  // the sun behind the camera lights the fronts
  // an office block behind: louvres (horizontal aluminium slats) in front of every window band
  const double bz = r.uniform(16, 22);
  const int walls[4] = {b.material(stucco_texture(b)), k.metal, k.metal, k.metal};
  const int roof = b.material(b.make(pattern::noise, 0.3, 0.2, 2.0));
  std::vector<opening> bands;
  for (int f = 0; f < 3; ++f) bands.push_back({1.0, 1.0 + 3.4 * f, 22.0, 1.8});
  window_style ws;
  ws.glass = b.glass(house_glass(r));
  ws.frame_material = k.frame;
  ws.reveal = k.reveal;
  ws.sill_material = k.stone;
  ws.mullion = false;
  ws.transom = false;
  b.building({-12, 0, bz}, {1, 0, 0}, 24, 12, 11.0, walls, roof, bands, ws);
  texture louvre = b.make(pattern::slats, 0.55, 0.05, 0.12);
  louvre.aspect = 0.6;
  louvre.cutout = true;
  louvre.grain = 0.03;
  const int lm = b.material(louvre);
  for (int f = 0; f < 3; ++f)
    b.rect({-11.2, 0.9 + 3.4 * f, bz - 0.35}, {1, 0, 0}, world_up, 22.4, 2.0, lm);
  // a flat-roofed block beside it whose roof edge and parapet cap run parallel to the baseline
  const int walls2[4] = {b.material(brick_texture(b)), k.metal, k.metal, k.metal};
  b.building({12.5, 0, bz + 4}, {1, 0, 0}, 14, 10, 7.5, walls2, roof,
             builder::window_grid(1.0, 1.0, 3.0, 3.2, 4, 2, 1.4, 1.6), ws);
  b.rect({12.3, 7.5, bz + 3.7}, {1, 0, 0}, world_up, 14.4, 0.4, k.metal);
  // a clapboard house on the left with balcony rails
  texture siding = b.make(pattern::siding, r.uniform(0.5, 0.65), 0.06, 0.18);
  siding.line = 0.02;
  siding.accent = 0.2;
  const int sw = b.material(siding);
  const int house[4] = {sw, sw, sw, sw};
  const double hz = r.uniform(9, 12);
  b.building({-16, 0, hz}, {1, 0, 0}, 9, 8, 6.5, house, roof,
             {{1.5, 1.0, 1.3, 1.4}, {5.5, 3.8, 1.3, 1.4}}, ws);
  for (int i = 0; i < 3; ++i)
    b.capsule({-11, 3.3 + 0.35 * i, hz - 1.2}, {-7.5, 3.3 + 0.35 * i, hz - 1.2}, 0.025, k.metal);
  // a garage with a ribbed roller door
  texture door = b.make(pattern::stripes, 0.5, 0.05, 0.1);
  door.aspect = 0.5;
  door.accent = 0.36;
  door.grain = 0.03;
  const double gx = r.uniform(0.0, 1.5), gz = r.uniform(10, 12);
  const int gw = b.material(stucco_texture(b));
  const int garage[4] = {gw, gw, gw, gw};
  b.building({gx, 0, gz}, {1, 0, 0}, 6, 6, 3.0, garage, roof, {}, ws);
  b.rect({gx + 0.8, 0, gz - 0.02}, {1, 0, 0}, world_up, 4.4, 2.4, b.material(door));
  // a fence of horizontal boards with gaps, close to the camera
  texture boards = b.make(pattern::slats, 0.4, 0.15, 0.15);
  boards.aspect = 0.75;
  boards.cutout = true;
  const double fz = r.uniform(6.5, 8.0);
  b.rect({-6.5, 0.05, fz}, {1, 0, 0}, world_up, 6.0, 1.6, b.material(boards));
  s.description =
      "louvres, clapboards, a horizontal board fence, a ribbed door and rails parallel to the "
      "baseline";
  far_trees(b, s, 300, 20);
}

// --- everything at once -----------------------------------------------------------------------

// A suburban corner: houses with windows, a tree, a pole with power and telephone wires in
// front, a picket fence, clapboards and a far tree line.
void mixed(scene_setup& s, builder& b) {
  rng& r = b.random();
  const kit k = make_kit(b);
  b.ground(-200, -50, 200, 300, 0.0, k.grass);
  b.ground(-200, 2.0, 200, 8.0, 0.001, k.asphalt);
  s.cameras.position = {0, r.uniform(1.6, 3.0), 0};
  s.cameras.yaw = r.uniform(0.2, 0.4);
  s.cameras.pitch = r.uniform(0.12, 0.18);
  s.cameras.baseline = 0.3;
  if (r.chance(0.7))
    set_sky(b.scene(), r, 1.1 * pi, 1.5 * pi);  // houses in shade, reflecting the lit side
  window_style ws;
  ws.glass = b.glass(house_glass(r));
  ws.frame_material = k.frame;
  ws.reveal = k.reveal;
  ws.sill_material = k.stone;
  const int roof = b.material(b.make(pattern::noise, 0.28, 0.2, 2.0));
  for (int i = 0; i < 3; ++i) {
    texture t = r.chance(0.5) ? brick_texture(b)
                              : b.make(pattern::siding, r.uniform(0.45, 0.65), 0.07, 0.2);
    t.line = t.kind == pattern::siding ? 0.02 : t.line;
    const int m = b.material(t);
    const int walls[4] = {m, m, m, m};
    const double w = r.uniform(9, 12);
    const vec3 o{-6.0 + i * 14.0 + r.uniform(-1, 1), 0, r.uniform(14, 18) + 2.0 * i};
    const vec3 along = normalize(vec3{1, 0, r.uniform(-0.15, 0.15)});
    b.building(
        o, along, w, 9, 6.2, walls, roof,
        builder::window_grid(1.2, 0.9, 2.7, 3.0, static_cast<int>((w - 1.5) / 2.7), 2, 1.3, 1.5),
        ws);
    b.gable_roof(o, along, w, 9, 6.2, r.uniform(2.2, 3.2), roof, m);
  }
  forest(b, k, -12, 40, 8, 14, 3, 7, 11);
  forest(b, k, -20, 60, 35, 60, 12, 9, 15);
  // reflected by the windows: trees and a house behind the camera
  forest(b, k, -20, 20, -25, -8, 8, 7, 12);
  const int bw = b.material(brick_texture(b));
  const int back[4] = {bw, bw, bw, bw};
  b.building({20, 0, -20}, {-1, 0, 0}, 30, 10, 9, back, roof,
             builder::window_grid(1.5, 1.0, 3.0, 3.2, 9, 2, 1.3, 1.5), ws);
  pole_line(b, k, {-60, 0, r.uniform(12, 15)}, normalize(vec3{1, 0, r.uniform(-0.12, 0.12)}), 35, 5,
            9.5, 3, r.uniform(0.6, 1.1), 0.011, true, 0.014);
  texture pk = b.make(pattern::pickets, 0.6, 0.08, 0.14);
  pk.aspect = 0.6;
  pk.size_v = 1.0;
  pk.cutout = true;
  b.rect({-15, 0, r.uniform(9.5, 11)}, {1, 0, 0}, world_up, 45, 1.2, b.material(pk));
  far_trees(b, s, 350, 25);
}

using builder_fn = void (*)(scene_setup&, builder&);
struct preset_entry {
  preset_info info;
  builder_fn build;
};

const std::vector<preset_entry>& registry() {
  static const std::vector<preset_entry> r = {
      {{"facade_brick",
        "brick and plaster houses seen obliquely; windows reflect trees, a power line, the houses "
        "opposite"},
       facade_brick},
      {{"facade_office",
        "office towers with coated curtain walls, looking up; storey-high mirrors of the street"},
       facade_office},
      {{"facade_shop",
        "shop fronts nearly face-on; display windows reflect the street behind the camera"},
       facade_shop},
      {{"wires_power",
        "power line (three conductors, a telephone cable) across a meadow in front of trees"},
       wires_power},
      {{"wires_telephone",
        "telephone cables and service drops along a village street, before houses and trees"},
       wires_telephone},
      {{"wires_sky",
        "high-voltage line on H-frame poles against the sky: half-pixel conductors, shield wires"},
       wires_sky},
      {{"wires_forest",
        "pole line along a forest road: wires receding into foliage at low contrast"},
       wires_forest},
      {{"wires_yard",
        "back yard: guy wire, service drop, clothesline, telephone cable at many depths"},
       wires_yard},
      {{"repeating",
        "chain-link and picket fences, a plain tiled wall, a car park of identical openings"},
       repeating},
      {{"slats",
        "louvres, clapboards, a board fence, a ribbed door and rails parallel to the baseline"},
       slats},
      {{"mixed", "suburban corner: windows, a tree, power and telephone wires, fences, clapboards"},
       mixed},
  };
  return r;
}

}  // namespace

const std::vector<preset_info>& presets() {
  static const std::vector<preset_info> list = [] {
    std::vector<preset_info> l;
    for (const auto& e : registry()) l.push_back(e.info);
    return l;
  }();
  return list;
}

bool make_preset(const std::string& name, std::uint64_t seed, int width, int height,
                 scene_setup& out, std::string& error) {
  const preset_entry* entry = nullptr;
  for (const auto& e : registry())
    if (name == e.info.name) entry = &e;
  if (entry == nullptr) {
    error = "unknown preset '" + name + "' (tristereo scene --list names them)";
    return false;
  }
  out = scene_setup{};
  out.preset = name;
  out.description = entry->info.description;
  out.seed = seed;
  // FNV-1a of the name, so every preset draws different numbers from the same seed
  std::uint64_t name_hash = 0xcbf29ce484222325ull;
  for (unsigned char c : name) name_hash = (name_hash ^ c) * 0x100000001b3ull;
  builder b(out.scene, hash(seed, name_hash));
  set_sky(out.scene, b.random());
  random_radiometry(out, b.random());
  entry->build(out, b);
  const int w = width > 0 ? width : 640, h = height > 0 ? height : 480;
  out.cameras.focal *= static_cast<double>(w) / out.cameras.width;
  out.cameras.width = w;
  out.cameras.height = h;
  out.scene.build();
  return true;
}

void make_unrectified(rig& r, std::uint64_t seed, double k1) {
  r.unrectified = true;
  int draw = 0;
  auto uniform = [&](double lo, double hi) {
    return lo +
           (hi - lo) * to_unit(hash(seed, 0x756e72656374ull, static_cast<std::uint64_t>(draw++)));
  };
  for (int i = 0; i < 3; ++i) {
    camera_model& c = r.raw[i];
    c = camera_model{};
    c.fx = r.focal * uniform(0.97, 1.03);
    c.fy = c.fx * uniform(0.995, 1.005);
    c.cx = 0.5 * (r.width - 1) + uniform(-0.015, 0.015) * r.width;
    c.cy = 0.5 * (r.height - 1) + uniform(-0.015, 0.015) * r.width;
    c.distortion[0] = std::isfinite(k1) ? k1 : uniform(-0.3, 0.1);
    c.distortion[1] = uniform(-0.05, 0.05);
    c.distortion[2] = uniform(-0.001, 0.001);
    c.distortion[3] = uniform(-0.001, 0.001);
    if (i == 0) continue;  // the base camera is the rig's frame
    const double a = uniform(-3, 3), b = uniform(-3, 3), g = uniform(-3, 3);  // degrees
    rotation_from_angles(a, b, g, c.rotation);
  }
}

// Every preset once, and a second variant of the scenes the paper has most of (windows and
// wires): 14 scenes, about 30 s on one core at 640 x 480.
std::vector<std::pair<std::string, std::uint64_t>> standard_set() {
  std::vector<std::pair<std::string, std::uint64_t>> set;
  for (const auto& e : registry()) set.emplace_back(e.info.name, 1);
  for (const char* name : {"facade_brick", "wires_power", "wires_telephone"})
    set.emplace_back(name, 2);
  return set;
}

}  // namespace render
}  // namespace tristereo
