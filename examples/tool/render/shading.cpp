#include "shading.hpp"

#include <cmath>

#include "noise.hpp"
#include "random.hpp"

namespace tristereo {
namespace render {

namespace {

// Any unit vector perpendicular to d.
vec3 perpendicular(vec3 d) {
  return normalize(cross(d, std::fabs(d.y) < 0.9 ? world_up : vec3{1, 0, 0}));
}

// Irradiance (in units of the sun's) at p with normal n: sun if unshadowed, sky above, ground
// below.
double irradiance(const world& w, vec3 p, vec3 n, double translucency, bool* lit = nullptr) {
  const sky& s = w.environment;
  double e = s.sky_ambient * (0.5 + 0.5 * n.y) + s.ground_ambient * (0.5 - 0.5 * n.y);
  double c = dot(n, s.sun);
  double share = 1.0;
  if (c < 0 && translucency > 0) {  // leaves let some light through from behind
    c = -c;
    share = translucency;
  }
  if (c > 0) {
    ray shadow;
    shadow.origin = p + (dot(n, s.sun) > 0 ? n : -n) * 2e-3;
    shadow.dir = s.sun;
    shadow.tmin = 1e-4;
    if (!w.occluded(shadow)) {
      e += share * s.sun_irradiance * c;
      if (lit) *lit = true;
    }
  }
  return e;
}

// Lambertian reflection with the weak polarisation of diffuse light (parallel to the plane of
// emission, i.e. along the surface normal projected into the image).
stokes shade_diffuse(const world& w, const ray& r, const hit& h, bool* lit = nullptr) {
  const primitive& p = w.primitives[h.prim];
  const material& m = w.materials[p.material];
  const texel tx = sample_texture(m.tex, h.u, h.v, r.spread * (r.path + h.t));
  const double radiance = tx.albedo * irradiance(w, h.point, h.normal, m.translucency, lit);
  stokes s;
  s.s0 = radiance;
  const double cos_e = clamp(-dot(r.dir, h.normal), 0.0, 1.0);
  const vec3 axis = cross(r.dir, h.normal);  // perpendicular to the plane of emission
  if (length(axis) < 1e-9) {
    s.axis = perpendicular(r.dir);
    return s;
  }
  s.axis = normalize(axis);
  s.s1 = -m.depolarization * diffuse_dolp(cos_e, 1.5) * radiance;  // polarised along dir x axis
  return s;
}

double positive_fraction(double a) {
  return a - std::floor(a);
}

// The room behind a pane, traced analytically in the pane's frame (u along, v up, w inwards):
// blinds or curtains just behind the glass, or a box room with furnished back wall, floor and
// ceiling. Returns unpolarised radiance; the room's depth never enters the ground truth.
double interior_radiance(const world& w, const primitive& p, const glass_parameters& g,
                         const hit& h, const ray& r) {
  const std::uint64_t id =
      hash(static_cast<std::uint64_t>(p.object), w.environment.seed, 0x1a7e11ull);
  const double du = dot(r.dir, p.eu), dv = dot(r.dir, p.ev);
  const double dw = h.front ? -dot(r.dir, p.normal) : dot(r.dir, p.normal);  // > 0 going in
  if (dw <= 1e-6) return 0.0;
  const double light = g.interior_light;
  if (g.spandrel) {  // insulated panel 10 cm behind the glass
    const double u = h.u + du / dw * 0.1, v = h.v + dv / dw * 0.1;
    return 0.05 * light * 6.0 * (1.0 + 0.3 * fbm(u, v, 0.5, 3, 0.0, id));
  }
  const double pick = to_unit(id);
  // Blinds: horizontal slats 6 cm behind the glass, lowered from the top; lit by the window.
  // Their 5 cm pitch aliases beyond ~30 m, so there they fade to their mean.
  if (pick < g.blinds) {
    const double drop = 0.3 + 0.7 * to_unit(mix64(id));
    const double u = h.u + du / dw * 0.06, v = h.v + dv / dw * 0.06;
    if (v > p.sv * (1.0 - drop) && u > 0 && u < p.su) {
      const double phase = positive_fraction(v / 0.05);
      const double detail = smoothstep(2.0, 4.0, 0.05 / (r.spread * (r.path + h.t)));
      const double slat = phase > 0.15 ? 0.35 + 0.35 * phase : 0.0;
      const double mean = 0.85 * (0.35 + 0.35 * 0.575);
      if (detail < 1.0 || phase > 0.15) return lerp(mean, slat, detail) * light * 5.0;
    }
  } else if (pick < g.blinds + g.curtains) {
    // Curtains 10 cm behind the glass, drawn in from both sides: vertical folds.
    const double open = 0.2 + 0.6 * to_unit(mix64(id ^ 7));
    const double u = h.u + du / dw * 0.1, v = h.v + dv / dw * 0.1;
    const double rel = u / p.su;
    if (std::fabs(rel - 0.5) > 0.5 * open) {
      const double fold =
          0.6 + 0.4 * std::sin(6.283185307179586 * u / 0.13 + 2.0 * fbm(u, v, 0.4, 2, 0.0, id));
      return 0.45 * fold * light * 3.0;
    }
  }
  // The room box: back wall at depth D, floor `sill` below the opening, ceiling `lintel` above,
  // side walls 1.5 m beyond the opening.
  const double depth = g.room_depth * (0.7 + 0.6 * to_unit(mix64(id ^ 0x33)));
  const double u_lo = -1.5, u_hi = p.su + 1.5, v_lo = -g.sill, v_hi = p.sv + g.lintel;
  double t = depth / dw;
  int face = 0;  // 0 back, 1 side, 2 floor, 3 ceiling
  if (du > 1e-9 && (u_hi - h.u) / du < t) t = (u_hi - h.u) / du, face = 1;
  if (du < -1e-9 && (u_lo - h.u) / du < t) t = (u_lo - h.u) / du, face = 1;
  if (dv < -1e-9 && (v_lo - h.v) / dv < t) t = (v_lo - h.v) / dv, face = 2;
  if (dv > 1e-9 && (v_hi - h.v) / dv < t) t = (v_hi - h.v) / dv, face = 3;
  const double u = h.u + du * t, v = h.v + dv * t, in = dw * t;
  double albedo;
  if (face == 0) {
    // furniture and pictures: a coarse grid of darker and lighter blocks
    const double cu = std::floor(u / 0.7), cv = std::floor((v - v_lo) / 0.6);
    const std::uint64_t cell =
        hash_lattice(id, static_cast<std::int64_t>(cu), static_cast<std::int64_t>(cv));
    albedo = to_unit(cell) < 0.4 ? 0.12 + 0.5 * to_unit(mix64(cell)) : 0.55;
  } else if (face == 1) {
    albedo = 0.5;
  } else if (face == 2) {
    albedo = 0.25;
  } else {
    albedo = 0.7;
  }
  albedo *= 1.0 + 0.25 * fbm(u + in, v, 0.5, 3, 0.0, id ^ 0x5);
  return albedo * light * 1.5 / (1.0 + 0.35 * in);  // daylight falls off into the room
}

// Radiance a reflected ray brings back; a second glass surface reflects only the sky.
stokes trace_secondary(const world& w, const ray& r, int& prim) {
  hit h;
  prim = -1;
  if (!w.intersect(r, h)) {
    stokes s;
    s.s0 = w.sky_radiance(r.dir);
    s.axis = perpendicular(r.dir);
    return s;
  }
  prim = h.prim;
  const primitive& p = w.primitives[h.prim];
  const material& m = w.materials[p.material];
  if (m.type == surface::glass) {
    const vec3 mirrored = r.dir - h.normal * (2.0 * dot(r.dir, h.normal));
    const fresnel_terms f = pane_reflectance(-dot(r.dir, h.normal), m.glass);
    stokes s;
    s.s0 = 0.5 * (f.rs + f.rp) * w.sky_radiance(mirrored) + 0.02;
    s.axis = perpendicular(r.dir);
    return s;
  }
  return shade_diffuse(w, r, h);
}

}  // namespace

stokes rotate_reference(const stokes& s, vec3 dir, vec3 new_axis) {
  // new_axis at angle psi from the old axis: (c, s) = (cos psi, sin psi); no trigonometry needed
  const vec3 y = cross(dir, s.axis);
  double c = dot(new_axis, s.axis), sn = dot(new_axis, y);
  const double norm = c * c + sn * sn;
  stokes out;
  out.s0 = s.s0;
  out.axis = new_axis;
  if (norm <= 0) return out;
  const double cos2 = (c * c - sn * sn) / norm, sin2 = 2.0 * c * sn / norm;
  out.s1 = s.s1 * cos2 + s.s2 * sin2;
  out.s2 = -s.s1 * sin2 + s.s2 * cos2;
  return out;
}

fresnel_terms fresnel(double cos_i, double ior) {
  cos_i = clamp(cos_i, 0.0, 1.0);
  const double sin2_t = (1.0 - cos_i * cos_i) / (ior * ior);
  const double cos_t = std::sqrt(std::fmax(0.0, 1.0 - sin2_t));
  const double rs = (cos_i - ior * cos_t) / (cos_i + ior * cos_t);
  const double rp = (ior * cos_i - cos_t) / (ior * cos_i + cos_t);
  return {rs * rs, rp * rp, rs * rp < 0 ? -1.0 : 1.0};
}

fresnel_terms pane_reflectance(double cos_i, const glass_parameters& g) {
  fresnel_terms f = fresnel(cos_i, g.ior);
  const double k = g.interfaces;
  f.rs = k * f.rs / (1.0 + (k - 1.0) * f.rs);
  f.rp = k * f.rp / (1.0 + (k - 1.0) * f.rp);
  f.rs = g.coating + (1.0 - g.coating) * f.rs;
  f.rp = g.coating + (1.0 - g.coating) * f.rp;
  return f;
}

double diffuse_dolp(double cos_e, double n) {
  const double s2 = 1.0 - cos_e * cos_e;
  const double k = n - 1.0 / n, q = n + 1.0 / n;
  return (k * k * s2) / (2.0 + 2.0 * n * n - q * q * s2 + 4.0 * cos_e * std::sqrt(n * n - s2));
}

trace_result trace_camera_ray(const world& w, const ray& r, vec3 camera_axis) {
  trace_result out;
  hit h;
  stokes light;
  if (!w.intersect(r, h)) {
    light.s0 = w.sky_radiance(r.dir);
    light.axis = camera_axis;
    out.light = light;
    out.signature = 0x5c7ull;
    return out;
  }
  const primitive& p = w.primitives[h.prim];
  const material& m = w.materials[p.material];
  out.prim = h.prim;
  out.point = h.point;
  out.t = h.t;
  out.wire = (p.flags & flag_wire) != 0;
  out.touched_fine = h.fine_t <= h.t + 1e-9;
  out.signature = mix64(static_cast<std::uint64_t>(p.object) + 1);
  if (m.type == surface::diffuse) {
    bool lit = false;
    light = shade_diffuse(w, r, h, &lit);
    if (lit) out.signature = ~out.signature;  // shadow edges are edges too
  } else {
    out.glass = true;
    const glass_parameters& g = m.glass;
    const double cos_i = clamp(-dot(r.dir, h.normal), 0.0, 1.0);
    const fresnel_terms f = pane_reflectance(cos_i, g);
    vec3 s_axis = cross(r.dir, h.normal);  // perpendicular to the plane of incidence
    s_axis = length(s_axis) < 1e-9 ? perpendicular(r.dir) : normalize(s_axis);
    // One bounce: the mirrored ray, its light expressed in the s/p frame, times the Mueller
    // matrix of reflection.
    ray mirrored;
    mirrored.dir = r.dir - h.normal * (2.0 * dot(r.dir, h.normal));
    mirrored.origin = h.point + h.normal * 1e-3;
    mirrored.spread = r.spread;
    mirrored.path = r.path + h.t;
    int reflected = -1;
    const stokes incoming =
        rotate_reference(trace_secondary(w, mirrored, reflected), mirrored.dir, s_axis);
    out.signature =
        hash(out.signature,
             reflected < 0 ? 0 : static_cast<std::uint64_t>(w.primitives[reflected].object) + 1);
    light.axis = s_axis;
    light.s0 = 0.5 * ((f.rs + f.rp) * incoming.s0 + (f.rs - f.rp) * incoming.s1);
    light.s1 = 0.5 * ((f.rs - f.rp) * incoming.s0 + (f.rs + f.rp) * incoming.s1);
    light.s2 = f.sign * std::sqrt(f.rs * f.rp) * incoming.s2;
    // The room, seen through the pane: transmission favours p, so it is weakly p-polarised.
    const double room = interior_radiance(w, p, g, h, r) * g.transmission;
    const double ts = 1.0 - f.rs, tp = 1.0 - f.rp;
    light.s0 += 0.5 * (ts + tp) * room;
    light.s1 += 0.5 * (ts - tp) * room;
    // Dust on the pane: faint diffuse texture at the glass's own depth.
    if (g.dirt > 0) {
      const double dust = g.dirt * (1.0 + 0.8 * fbm(h.u, h.v, 0.3, 5, r.spread * (r.path + h.t),
                                                    0xd057ull + p.object));
      const sky& s = w.environment;
      light.s0 += dust * (s.sky_ambient + s.sun_irradiance * std::fmax(0.0, dot(h.normal, s.sun)));
    }
  }
  out.light = rotate_reference(light, r.dir, camera_axis);
  return out;
}

}  // namespace render
}  // namespace tristereo
