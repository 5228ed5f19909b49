#include "renderer.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <thread>
#include <vector>

#include <tristereo/geometry/rectification.hpp>

#include "random.hpp"
#include "shading.hpp"

namespace tristereo {
namespace render {

namespace {

// The rectified rig's base frame in the world and camera v's centre.
void rig_frame(const rig& r, view v, vec3& right, vec3& down, vec3& forward, vec3& center) {
  forward = {std::sin(r.yaw) * std::cos(r.pitch), std::sin(r.pitch),
             std::cos(r.yaw) * std::cos(r.pitch)};
  right = normalize(cross(world_up, forward));
  const vec3 up = cross(forward, right);
  down = -up;
  center = r.position;
  if (v == view::right) center = r.position + right * r.baseline;
  if (v == view::top) center = r.position + up * (r.baseline * r.ratio);
}

}  // namespace

vec3 camera::direction(double px, double py) const {
  double x = (px - cx) / focal, y = (py - cy) / fy;
  const double* k = distortion;
  if (k[0] != 0 || k[1] != 0 || k[2] != 0 || k[3] != 0 || k[4] != 0) {
    // the undistorted ray of the pixel, by fixed-point iteration (to 1e-12 here)
    const double x0 = x, y0 = y;
    for (int i = 0; i < 100; ++i) {
      const double r2 = x * x + y * y;
      const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
      const double nx = (x0 - 2 * k[2] * x * y - k[3] * (r2 + 2 * x * x)) / radial;
      const double ny = (y0 - k[2] * (r2 + 2 * y * y) - 2 * k[3] * x * y) / radial;
      const bool done = std::fabs(nx - x) + std::fabs(ny - y) < 1e-12;
      x = nx;
      y = ny;
      if (done) break;
    }
  }
  return normalize(forward + right * x + down * y);
}

bool camera::project(vec3 p, double& px, double& py) const {
  const vec3 q = p - center;
  const double z = dot(q, forward);
  if (z <= 1e-6) return false;
  const double x = dot(q, right) / z, y = dot(q, down) / z, r2 = x * x + y * y;
  const double* k = distortion;
  const double radial = 1 + r2 * (k[0] + r2 * (k[1] + r2 * k[4]));
  px = cx + focal * (x * radial + 2 * k[2] * x * y + k[3] * (r2 + 2 * x * x));
  py = cy + fy * (y * radial + k[2] * (r2 + 2 * y * y) + 2 * k[3] * x * y);
  return true;
}

camera make_camera(const rig& r, view v, const camera_model& m, const double (&rotation)[9]) {
  camera c;
  vec3 right, down, forward;
  rig_frame(r, v, right, down, forward, c.center);
  // the camera's axes are the rows of rotation in the base frame
  const double* q = rotation;
  c.right = right * q[0] + down * q[1] + forward * q[2];
  c.down = right * q[3] + down * q[4] + forward * q[5];
  c.forward = right * q[6] + down * q[7] + forward * q[8];
  c.focal = m.fx;
  c.fy = m.fy;
  c.cx = m.cx;
  c.cy = m.cy;
  for (int i = 0; i < 5; ++i) c.distortion[i] = m.distortion[i];
  c.width = r.width;
  c.height = r.height;
  return c;
}

camera_rig calibration(const rig& r) {
  camera_rig out;
  out.has_top = true;
  camera_model* cams[3] = {&out.base, &out.right, &out.top};
  const double centres[3][3] = {{0, 0, 0}, {r.baseline, 0, 0}, {0, -r.baseline * r.ratio, 0}};
  for (int i = 0; i < 3; ++i) {
    camera_model& c = *cams[i];
    if (r.unrectified)
      c = r.raw[i];
    else {
      c.fx = c.fy = r.focal;
      c.cx = 0.5 * (r.width - 1);
      c.cy = 0.5 * (r.height - 1);
    }
    c.width = r.width;
    c.height = r.height;
    set_centre(c, centres[i][0], centres[i][1], centres[i][2]);
  }
  return out;
}

camera make_camera(const rig& r, view v) {
  const camera_rig c = calibration(r);
  const camera_model& m = v == view::base ? c.base : v == view::right ? c.right : c.top;
  camera cam = make_camera(r, v, m, m.rotation);
  return cam;
}

namespace {

// Stratified sub-samples where a pixel is not uniform: 4 x 4 near wires and sub-pixel meshes
// (partial coverage of a 0.5-pixel wire needs them), 3 x 3 on other edges.
constexpr int fine_grid = 4, edge_grid = 3;

// Per-pixel accumulation over sub-samples.
struct pixel_sum {
  double s0 = 0, s1 = 0, s2 = 0;
  int samples = 0;
  int wire_samples = 0;
  double wire_disparity = 0;
  vec3 wire_point;
  int wire_object = 0;
  double wire_radius = 0;
};

// Pixels within reach of a thin capsule (wires): always fully supersampled, because the centre
// ray alone misses a 0.5-pixel wire more often than not.
std::vector<std::uint8_t> thin_map(const world& w, const camera& c) {
  std::vector<std::uint8_t> map(static_cast<std::size_t>(c.width) * c.height, 0);
  for (const primitive& p : w.primitives) {
    if (p.type != primitive::shape::capsule) continue;
    vec3 a = p.a, b = p.b;
    double za = c.depth(a), zb = c.depth(b);
    const double near = 0.05;
    if (za < near && zb < near) continue;
    if (za < near) a = a + (b - a) * ((near - za) / (zb - za)), za = near;
    if (zb < near) b = b + (a - b) * ((near - zb) / (za - zb)), zb = near;
    const double reach = c.focal * p.radius / std::fmin(za, zb) + 1.5;
    if (reach > 6.0) continue;  // wide poles are handled by the edge test
    double ax = 0, ay = 0, bx = 0, by = 0;
    c.project(a, ax, ay);
    c.project(b, bx, by);
    const int x0 = std::max(0, static_cast<int>(std::floor(std::fmin(ax, bx) - reach)));
    const int x1 = std::min(c.width - 1, static_cast<int>(std::ceil(std::fmax(ax, bx) + reach)));
    const int y0 = std::max(0, static_cast<int>(std::floor(std::fmin(ay, by) - reach)));
    const int y1 = std::min(c.height - 1, static_cast<int>(std::ceil(std::fmax(ay, by) + reach)));
    const double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x) {
        const double t = len2 > 0 ? clamp(((x - ax) * dx + (y - ay) * dy) / len2, 0.0, 1.0) : 0.0;
        const double ex = ax + t * dx - x, ey = ay + t * dy - y;
        if (ex * ex + ey * ey <= reach * reach) map[static_cast<std::size_t>(y) * c.width + x] = 1;
      }
  }
  return map;
}

// Runs body(y) for every row, rows interleaved over the threads; results never depend on the
// thread count because every pixel's randomness is a hash of its coordinates.
template <class Body>
void for_rows(int height, int threads, Body body) {
  if (threads <= 1) {
    for (int y = 0; y < height; ++y) body(y);
    return;
  }
  std::atomic<int> next{0};
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&] {
      for (int y = next++; y < height; y = next++) body(y);
    });
  for (auto& th : pool) th.join();
}

struct view_result {
  std::vector<pixel_sum> pixels;
  std::vector<trace_result> centre;  // the ray through each pixel centre
  long rays = 0;
};

// Two passes: one ray through every pixel centre, then a full 4 x 4 stratified grid (jittered,
// hashed per pixel) wherever the pixel is not uniform: its centre sees another primitive (or
// another reflected primitive) than a 4-neighbour, differs from one in brightness, passed a
// sub-pixel mesh, or lies near a thin wire. Elsewhere textures are band-limited to the pixel,
// so the centre sample is the pixel's value.
void render_view(const scene_setup& setup, const camera& cam, view which, int threads,
                 view_result& out) {
  const world& w = setup.scene;
  const int width = cam.width, height = cam.height;
  const std::vector<std::uint8_t> thin = thin_map(w, cam);
  out.pixels.assign(static_cast<std::size_t>(width) * height, pixel_sum{});
  std::vector<trace_result>& centre = out.centre;
  centre.assign(static_cast<std::size_t>(width) * height, trace_result{});
  std::atomic<long> rays{0};
  const std::uint64_t view_seed =
      hash(setup.seed, 0x7669657700ull + static_cast<std::uint64_t>(which));
  const double disparity_scale = cam.focal * setup.cameras.baseline;
  auto trace_at = [&](double sx, double sy) {
    ray r;
    r.origin = cam.center;
    r.dir = cam.direction(sx, sy);
    r.tmin = 1e-3;
    r.spread = 1.0 / cam.focal;
    const vec3 axis = normalize(cam.right - r.dir * dot(cam.right, r.dir));
    return trace_camera_ray(w, r, axis);
  };
  auto add = [&](pixel_sum& px, const trace_result& t) {
    px.s0 += t.light.s0;
    px.s1 += t.light.s1;
    px.s2 += t.light.s2;
    ++px.samples;
    if (t.wire) {
      ++px.wire_samples;
      px.wire_disparity += disparity_scale / cam.depth(t.point);
      px.wire_point += t.point;
      px.wire_object = w.primitives[t.prim].object;
      px.wire_radius = w.primitives[t.prim].radius;
    }
  };
  for_rows(height, threads, [&](int y) {
    for (int x = 0; x < width; ++x)
      centre[static_cast<std::size_t>(y) * width + x] = trace_at(x, y);
    rays += width;
  });
  for_rows(height, threads, [&](int y) {
    long row_rays = 0;
    for (int x = 0; x < width; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * width + x;
      const trace_result& c = centre[i];
      const bool thin_detail = thin[i] != 0 || c.touched_fine;
      bool full = thin_detail;
      auto differs = [&](int nx, int ny) {
        if (nx < 0 || ny < 0 || nx >= width || ny >= height) return false;
        const trace_result& n = centre[static_cast<std::size_t>(ny) * width + nx];
        const double mean = 0.5 * (c.light.s0 + n.light.s0);
        return n.signature != c.signature || n.touched_fine ||
               std::fabs(n.light.s0 - c.light.s0) > 0.4 * mean + 0.03;
      };
      full =
          full || differs(x - 1, y) || differs(x + 1, y) || differs(x, y - 1) || differs(x, y + 1);
      pixel_sum& px = out.pixels[i];
      if (!full) {
        add(px, c);
        continue;
      }
      const int grid = thin_detail ? fine_grid : edge_grid;
      for (int s = 0; s < grid * grid; ++s) {
        const std::uint64_t h = hash(view_seed, static_cast<std::uint64_t>(x),
                                     static_cast<std::uint64_t>(y), static_cast<std::uint64_t>(s));
        add(px, trace_at(x - 0.5 + ((s % grid) + to_unit(h)) / grid,
                         y - 0.5 + ((s / grid) + to_unit(mix64(h))) / grid));
      }
      row_rays += grid * grid;
    }
    rays += row_rays;
  });
  out.rays = rays;
}

// Whether the surface point p (of `object`) is visible from camera centre c: the first hit on
// the way from c towards p is p's own surface (or lies beyond it).
bool visible_from(const world& w, const camera& c, vec3 p, int object, double object_tolerance) {
  double px, py;
  if (!c.project(p, px, py)) return false;
  if (px < -0.5 || px > c.width - 0.5 || py < -0.5 || py > c.height - 0.5)
    return false;  // outside the frame
  const vec3 d = p - c.center;
  const double dist = length(d);
  ray r;
  r.origin = c.center;
  r.dir = d / dist;
  r.tmin = 1e-3;
  r.spread = 1.0 / c.focal;
  const double tolerance = 1e-4 * dist + 1e-3;
  r.tmax = dist + tolerance;
  hit h;
  if (!w.intersect(r, h)) return true;
  if (h.t >= dist - tolerance) return true;
  return object != 0 && w.primitives[h.prim].object == object && h.t >= dist - object_tolerance;
}

std::uint8_t to_u8(double v) {
  return static_cast<std::uint8_t>(clamp(std::nearbyint(v), 0.0, 255.0));
}

// Ideal 8-bit grey level of linear radiance: exposure, then gamma encoding.
double encode(double radiance, double exposure, double gamma) {
  return 255.0 * std::pow(clamp(radiance * exposure, 0.0, 1.0), 1.0 / gamma);
}

void develop(const std::vector<pixel_sum>& pixels, const scene_setup& s, const radiometry& r,
             std::uint64_t seed, image<std::uint8_t>& out) {
  const int w = s.cameras.width, h = s.cameras.height;
  out.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const pixel_sum& p = pixels[static_cast<std::size_t>(y) * w + x];
      const double v = encode(p.s0 / p.samples, s.exposure, s.gamma);
      const double n = r.noise * to_gaussian(hash(seed, static_cast<std::uint64_t>(x),
                                                  static_cast<std::uint64_t>(y)));
      out(x, y) = to_u8(r.gain * v + r.offset + n);
    }
}

}  // namespace

void render_scene(const scene_setup& setup, const render_options& options, render_output& out) {
  const auto start = std::chrono::steady_clock::now();
  const rig& rg = setup.cameras;
  const int w = rg.width, h = rg.height;
  out.width = w;
  out.height = h;
  const camera raw_base = make_camera(rg, view::base), raw_right = make_camera(rg, view::right),
               raw_top = make_camera(rg, view::top);
  view_result vb, vr, vt;
  render_view(setup, raw_base, view::base, options.threads, vb);
  render_view(setup, raw_right, view::right, options.threads, vr);
  render_view(setup, raw_top, view::top, options.threads, vt);
  out.rays = vb.rays + vr.rays + vt.rays;
  // The cameras of the ground truth: the rig's own, or for an unrectified rig the rectified ones
  // (the base camera rendered again for its centre rays and wire samples).
  camera base = raw_base, right = raw_right, top = raw_top;
  view_result rectified_base;
  const view_result* truth_view = &vb;
  // unrectified: whether a point lies inside raw camera k's frame (the rectified frames reach
  // past the raw ones, where the rectified images are black: no truth, no partner there)
  const camera* raw_cams[3] = {&raw_base, &raw_right, &raw_top};
  auto in_raw = [&](int k, vec3 p) {
    double px, py;
    return !rg.unrectified ||
           (raw_cams[k]->project(p, px, py) && px >= 0 && py >= 0 && px <= w - 1 && py <= h - 1);
  };
  if (rg.unrectified) {
    rectification r;
    out.rectify_status = rectify(calibration(rg), rectification_parameters{}, r);
    if (!out.rectify_status) return;
    base = make_camera(rg, view::base, r.rectified.base, r.rotation[0]);
    right = make_camera(rg, view::right, r.rectified.right, r.rotation[0]);
    top = make_camera(rg, view::top, r.rectified.top, r.rotation[0]);
    render_view(setup, base, view::base, options.threads, rectified_base);
    out.rays += rectified_base.rays;
    truth_view = &rectified_base;
  }
  out.truth_focal = base.focal;
  out.truth_cx = base.cx;
  out.truth_cy = base.cy;
  out.samples.resize(w, h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      out.samples(x, y) =
          static_cast<std::uint8_t>(vb.pixels[static_cast<std::size_t>(y) * w + x].samples);
  out.primitives = static_cast<int>(setup.scene.primitives.size());

  develop(vb.pixels, setup, setup.base, hash(setup.seed, 0x4c), out.left);
  develop(vr.pixels, setup, setup.right, hash(setup.seed, 0x52), out.right);
  develop(vt.pixels, setup, setup.top, hash(setup.seed, 0x54), out.top);

  // Stokes images of the base camera and the micropolariser mosaic.
  out.s0.resize(w, h);
  out.s1.resize(w, h);
  out.s2.resize(w, h);
  out.dolp.resize(w, h);
  out.aop.resize(w, h);
  out.polar_raw.resize(w, h);
  const polar_sensor& ps = setup.polar;
  const double max_dn = std::ldexp(1.0, ps.bits) - 1.0;
  const std::uint64_t polar_seed = hash(setup.seed, 0x50);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const pixel_sum& p = vb.pixels[static_cast<std::size_t>(y) * w + x];
      const double s0 = p.s0 / p.samples * setup.exposure, s1 = p.s1 / p.samples * setup.exposure,
                   s2 = p.s2 / p.samples * setup.exposure;
      out.s0(x, y) = static_cast<float>(s0);
      out.s1(x, y) = static_cast<float>(s1);
      out.s2(x, y) = static_cast<float>(s2);
      out.dolp(x, y) = s0 > 0 ? static_cast<float>(std::sqrt(s1 * s1 + s2 * s2) / s0) : 0.0f;
      out.aop(x, y) = static_cast<float>(0.5 * std::atan2(s2, s1));
      const double phi = ps.angles[(y % 2) * 2 + x % 2] * pi / 180.0;
      const double intensity = 0.5 * (s0 + s1 * std::cos(2 * phi) + s2 * std::sin(2 * phi));
      const double signal = ps.gain * ps.full_scale * std::fmax(0.0, intensity);
      const double sigma = std::sqrt(signal / ps.electrons_per_dn + ps.read_noise * ps.read_noise);
      const double dn = signal + sigma * to_gaussian(hash(polar_seed, static_cast<std::uint64_t>(x),
                                                          static_cast<std::uint64_t>(y)));
      out.polar_raw(x, y) = static_cast<std::uint16_t>(clamp(std::nearbyint(dn), 0.0, max_dn));
    }

  // Ground truth from the pixel centre (first surface, wires left out), except where a wire
  // covers a quarter of the pixel or more: there the wire's own disparity.
  out.truth.resize(w, h);
  out.nonocc.resize(w, h);
  out.wire.resize(w, h);
  out.specular.resize(w, h);
  out.occluded.resize(w, h);
  out.occluded_top.resize(w, h);
  const double disparity_scale = base.focal * rg.baseline;
  std::vector<double> max_per_row(static_cast<std::size_t>(h), 0.0);
  std::atomic<long> extra_rays{0};
  for_rows(h, options.threads, [&](int y) {
    long row_rays = 0;
    for (int x = 0; x < w; ++x) {
      const pixel_sum& p = truth_view->pixels[static_cast<std::size_t>(y) * w + x];
      float d = std::numeric_limits<float>::infinity();
      vec3 point;
      int object = 0;
      double object_tolerance = 0;
      bool glass = false;
      const bool wire = 4 * p.wire_samples >= p.samples;
      if (wire) {
        d = static_cast<float>(p.wire_disparity / p.wire_samples);
        point = p.wire_point / p.wire_samples;
        object = p.wire_object;
        // the other cameras see the same wire a little further round its circumference
        object_tolerance = 4.0 * p.wire_radius + 1e-3;
      } else {
        // the centre ray of the render, unless it hit a wire: then again without wires
        const trace_result& c = truth_view->centre[static_cast<std::size_t>(y) * w + x];
        int prim = c.prim;
        point = c.point;
        if (c.wire) {
          ray r;
          r.origin = base.center;
          r.dir = base.direction(x, y);
          r.tmin = 1e-3;
          r.spread = 1.0 / base.focal;
          r.skip_wires = true;
          hit hh;
          ++row_rays;
          prim = setup.scene.intersect(r, hh) ? hh.prim : -1;
          point = hh.point;
        }
        if (prim >= 0) {
          const primitive& q = setup.scene.primitives[prim];
          d = static_cast<float>(disparity_scale / base.depth(point));
          object = q.object;
          object_tolerance = 1e-3;
          glass = setup.scene.materials[q.material].type == surface::glass;
        }
      }
      if (std::isfinite(d) && !in_raw(0, point)) d = std::numeric_limits<float>::infinity();
      out.truth(x, y) = d;
      out.wire(x, y) = wire ? 255 : 0;
      out.specular(x, y) = glass ? 255 : 0;
      bool seen_right = false, seen_top = false;
      if (std::isfinite(d)) {
        max_per_row[static_cast<std::size_t>(y)] =
            std::fmax(max_per_row[static_cast<std::size_t>(y)], d);
        seen_right =
            visible_from(setup.scene, right, point, object, object_tolerance) && in_raw(1, point);
        seen_top =
            visible_from(setup.scene, top, point, object, object_tolerance) && in_raw(2, point);
        row_rays += 2;
      }
      out.occluded(x, y) = std::isfinite(d) && !seen_right ? 255 : 0;
      out.occluded_top(x, y) = std::isfinite(d) && !seen_top ? 255 : 0;
      out.nonocc(x, y) = std::isfinite(d) && seen_right ? 255 : 0;
    }
    extra_rays += row_rays;
  });
  out.rays += extra_rays;
  out.max_disparity = *std::max_element(max_per_row.begin(), max_per_row.end());
  // A search range [0, N) with N a multiple of 16 and room for the sub-pixel fit above the largest.
  out.num_disparities =
      std::max(16, static_cast<int>(std::ceil((std::floor(out.max_disparity) + 2.0) / 16.0)) * 16);
  out.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace render
}  // namespace tristereo
