#include "presets.hpp"

#include <cmath>

#include "builder.hpp"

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

// Sun somewhere in the upper sky, clouds and a far tree line.
void random_sky(world& w, rng& r) {
  sky& s = w.environment;
  const double elevation = r.uniform(0.45, 1.0), azimuth = r.uniform(0, 2 * pi);
  s.sun = {std::cos(elevation) * std::sin(azimuth), std::sin(elevation), std::cos(elevation) * std::cos(azimuth)};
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
  texture t = b.make(pattern::stucco, r.uniform(0.42, 0.68), 0.14, 1.2);
  t.grain = 0.12;
  t.grain_scale = 0.05;
  return t;
}

[[maybe_unused]] texture panel_texture(builder& b) {
  rng& r = b.random();
  texture t = b.make(pattern::panels, r.uniform(0.3, 0.5), 0.12, r.uniform(1.2, 2.0));
  t.aspect = r.uniform(0.8, 1.5);
  t.line = 0.02;
  t.accent = 0.15;
  return t;
}

glass_parameters house_glass(rng& r) {
  glass_parameters g;
  g.interior_light = r.uniform(0.03, 0.06);
  g.room_depth = r.uniform(3.5, 5.5);
  return g;
}

enum class block { brick, stucco, office, shop };

// A curtain wall: storey-high vision panes over coated spandrel panes, aluminium fins.
void curtain_wall(builder& b, const kit& k, vec3 o, vec3 along, double width, double height, double storey, int vision,
                  int spandrel) {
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
  for (int c = 0; c <= columns; ++c) {  // vertical fins: two sides and a face
    const vec3 p = o + along * (c * pw - 0.03);
    b.rect(p, outward, world_up, 0.15, top, k.metal);
    b.rect(p + along * 0.06, outward, world_up, 0.15, top, k.metal);
    b.rect(p + outward * 0.15, along, world_up, 0.06, top, k.metal);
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
void street_side(builder& b, const kit& k, int side, double x_front, double z0, double z1, block style,
                 const glass_parameters& glass_base) {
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
      curtain_wall(b, k, o + normalize(cross(world_up, along)) * 0.05, along, width, height, storey, vm, sm);
    } else {
      const double storey = r.uniform(3.0, 3.4);
      const int floors = style == block::shop ? r.below(2) + 3 : r.below(3) + 3;
      const double height = floors * storey + r.uniform(0.6, 1.2);
      const int facade = b.material(style == block::brick && r.chance(0.75) ? brick_texture(b) : stucco_texture(b));
      const int side_wall = b.material(stucco_texture(b));
      const double ww = r.uniform(1.1, 1.5), wh = r.uniform(1.4, 1.8);
      const double pitch = r.uniform(2.6, 3.4);
      const int cols = std::max(1, static_cast<int>((width - 1.0) / pitch));
      const double u0 = 0.5 * (width - (cols - 1) * pitch - ww);
      std::vector<opening> windows;
      const int first_floor = style == block::shop ? 1 : 0;
      for (int f = first_floor; f < floors; ++f)
        for (int c = 0; c < cols; ++c) windows.push_back({u0 + c * pitch, f * storey + 0.9, ww, wh});
      if (style == block::shop) {
        // ground floor: display windows and a glazed door, shop interiors are deeper and dimmer
        glass_parameters shop = g;
        shop.interior_light = r.uniform(0.02, 0.04);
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
        windows.erase(windows.begin() + r.below(static_cast<int>(std::min<std::size_t>(windows.size(), cols))));
      }
      const int walls[4] = {facade, side_wall, side_wall, side_wall};
      b.building(o, along, width, depth, height, walls, roof, windows, ws);
      // cornice: a protruding band under the roof line (a horizontal edge)
      const vec3 outward = normalize(cross(world_up, along));
      const int cornice = b.material(stucco_texture(b));
      b.rect(o + world_up * (height - 0.5) + outward * 0.25, along, world_up, width, 0.5, cornice);
      b.rect(o + world_up * (height - 0.5), along, outward, width, 0.25, cornice);
    }
    z = zb + (r.chance(0.25) ? r.uniform(1.5, 4.0) : 0.0);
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
  for (double z = z0 + r.uniform(0, 6); z < z1; z += r.uniform(7, 13))
    b.tree({x + r.uniform(-0.4, 0.4), 0, z}, r.uniform(6, 10), r.uniform(2.0, 3.2), k.bark, k.leaves);
  if (!line) return;
  std::vector<vec3> prev;
  for (double z = z0; z < z1; z += r.uniform(30, 40)) {
    const auto attach = b.utility_pole({x - 0.6, 0, z}, r.uniform(8.5, 10), {1, 0, 0}, 3, 2.2, k.wood, k.insulator);
    if (!prev.empty())
      for (std::size_t i = 0; i < attach.size(); ++i) b.wire(prev[i], attach[i], r.uniform(0.5, 1.0), 0.01, k.grey_conductor);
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
  street_side(b, k, -1, xb, -30, 200, r.chance(0.5) ? block::brick : block::stucco, house_glass(r));
  street_furniture(b, k, -xb + 1.3, -20, 160, true);
  s.cameras.position = {r.uniform(-2.0, 1.0), r.uniform(1.6, 4.0), 0};
  s.cameras.yaw = r.uniform(0.62, 0.85);
  s.cameras.pitch = r.uniform(0.06, 0.16);
  s.cameras.baseline = 0.25;
  const int far = b.material([&] {
    texture t = b.make(pattern::treeline, 0.12, 0.3, 0.8);
    t.size_v = 40;
    t.cutout = true;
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
  street_side(b, k, +1, xa, -40, 120, block::shop, house_glass(r));
  street_side(b, k, -1, xb, -40, 120, block::brick, house_glass(r));
  street_furniture(b, k, -xb + 1.5, -25, 60, true);
  s.cameras.position = {r.uniform(-2.0, -0.5), r.uniform(1.4, 2.2), 0};
  s.cameras.yaw = r.uniform(1.15, 1.35);
  s.cameras.pitch = r.uniform(0.0, 0.08);
  s.cameras.baseline = 0.2;
}

using builder_fn = void (*)(scene_setup&, builder&);
struct preset_entry {
  preset_info info;
  builder_fn build;
};

const std::vector<preset_entry>& registry() {
  static const std::vector<preset_entry> r = {
      {{"facade_brick", "brick and plaster houses seen obliquely; windows reflect trees, a power line, the houses opposite"},
       facade_brick},
      {{"facade_office", "office towers with coated curtain walls, looking up; storey-high mirrors of the street"},
       facade_office},
      {{"facade_shop", "shop fronts nearly face-on; display windows reflect the street behind the camera"}, facade_shop},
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

bool make_preset(const std::string& name, std::uint64_t seed, int width, int height, scene_setup& out,
                 std::string& error) {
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
  random_sky(out.scene, b.random());
  random_radiometry(out, b.random());
  entry->build(out, b);
  const int w = width > 0 ? width : 640, h = height > 0 ? height : 480;
  out.cameras.focal *= static_cast<double>(w) / out.cameras.width;
  out.cameras.width = w;
  out.cameras.height = h;
  out.scene.build();
  return true;
}

std::vector<std::pair<std::string, std::uint64_t>> standard_set() {
  std::vector<std::pair<std::string, std::uint64_t>> set;
  for (const auto& e : registry()) set.emplace_back(e.info.name, 1);
  return set;
}

}  // namespace render
}  // namespace tristereo
