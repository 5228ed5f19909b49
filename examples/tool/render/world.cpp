#include "world.hpp"

#include <algorithm>
#include <cmath>

#include "noise.hpp"

namespace tristereo {
namespace render {

namespace {

void bounds_of(const primitive& p, vec3& lo, vec3& hi) {
  if (p.type == primitive::shape::rect) {
    const vec3 c[4] = {p.origin, p.origin + p.eu * p.su, p.origin + p.ev * p.sv, p.origin + p.eu * p.su + p.ev * p.sv};
    lo = hi = c[0];
    for (const vec3& v : c) {
      lo = min(lo, v);
      hi = max(hi, v);
    }
  } else {
    const vec3 r{p.radius, p.radius, p.radius};
    lo = min(p.a, p.b) - r;
    hi = max(p.a, p.b) + r;
  }
  const vec3 pad{1e-6, 1e-6, 1e-6};  // flat boxes would make the slab test degenerate
  lo = lo - pad;
  hi = hi + pad;
}

// Slab test; returns the entry distance or infinity when the box is missed within [tmin, tmax].
// Written out per axis with plain comparisons: std::fmin/fmax are library calls here and a
// branchy operator[] dominated the traversal.
inline double box_entry(const vec3& lo, const vec3& hi, const vec3& origin, const vec3& inv, double tmin, double tmax) {
  auto slab = [&](double l, double h, double o, double i) {
    double t0 = (l - o) * i, t1 = (h - o) * i;
    if (t0 > t1) std::swap(t0, t1);
    tmin = t0 > tmin ? t0 : tmin;
    tmax = t1 < tmax ? t1 : tmax;
  };
  slab(lo.x, hi.x, origin.x, inv.x);
  slab(lo.y, hi.y, origin.y, inv.y);
  slab(lo.z, hi.z, origin.z, inv.z);
  return tmin <= tmax ? tmin : infinity;
}

// Ray (unit direction) against a capsule (segment pa-pb, radius ra): nearest entry distance, or
// -1 (after I. Quilez's capsule intersection).
double capsule_entry(vec3 ro, vec3 rd, vec3 pa, vec3 pb, double ra) {
  const vec3 ba = pb - pa, oa = ro - pa;
  const double baba = dot(ba, ba), bard = dot(ba, rd), baoa = dot(ba, oa), rdoa = dot(rd, oa), oaoa = dot(oa, oa);
  const double a = baba - bard * bard;
  const double b = baba * rdoa - baoa * bard;
  const double c = baba * oaoa - baoa * baoa - ra * ra * baba;
  const double h = b * b - a * c;
  double y = baoa;  // where along the axis the infinite cylinder is entered
  if (a > 1e-12 * baba) {
    if (h < 0.0) return -1.0;
    const double t = (-b - std::sqrt(h)) / a;
    y = baoa + t * bard;
    if (y > 0.0 && y < baba) return t;
  }
  const vec3 oc = y <= 0.0 ? oa : ro - pb;  // the spherical cap on that side
  const double bc = dot(rd, oc), cc = dot(oc, oc) - ra * ra, hc = bc * bc - cc;
  return hc > 0.0 ? -bc - std::sqrt(hc) : -1.0;
}

}  // namespace

void world::build() {
  const int n = static_cast<int>(primitives.size());
  std::vector<vec3> lo(n), hi(n), centre(n);
  order_.resize(n);
  for (int i = 0; i < n; ++i) {
    bounds_of(primitives[i], lo[i], hi[i]);
    centre[i] = (lo[i] + hi[i]) * 0.5;
    order_[i] = i;
  }
  nodes_.assign(1, node{});
  if (n > 0) build_node(0, 0, n, lo, hi, centre);
}

namespace {
double half_area(vec3 lo, vec3 hi) {
  const vec3 e = hi - lo;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}
}  // namespace

// Binned surface-area heuristic: streets mix 300 m ground planes with 2 cm wires, where a
// median split makes deep, overlapping trees.
void world::build_node(int index, int begin, int end, const std::vector<vec3>& lo, const std::vector<vec3>& hi,
                       const std::vector<vec3>& centre) {
  node nd;
  nd.lo = lo[order_[begin]];
  nd.hi = hi[order_[begin]];
  vec3 clo = centre[order_[begin]], chi = clo;
  for (int i = begin; i < end; ++i) {
    nd.lo = min(nd.lo, lo[order_[i]]);
    nd.hi = max(nd.hi, hi[order_[i]]);
    clo = min(clo, centre[order_[i]]);
    chi = max(chi, centre[order_[i]]);
  }
  const int count = end - begin;
  auto make_leaf = [&] {
    nd.first = begin;
    nd.count = count;
    nodes_[index] = nd;
  };
  if (count <= 2) return make_leaf();
  constexpr int bins = 16;
  double best_cost = infinity;
  int best_axis = -1, best_split = 0;
  for (int axis = 0; axis < 3; ++axis) {
    const double extent = chi[axis] - clo[axis];
    if (extent <= 1e-9) continue;
    struct bin {
      vec3 lo{infinity, infinity, infinity}, hi{-infinity, -infinity, -infinity};
      int n = 0;
    } b[bins];
    for (int i = begin; i < end; ++i) {
      const int k = std::min(bins - 1, static_cast<int>((centre[order_[i]][axis] - clo[axis]) / extent * bins));
      b[k].lo = min(b[k].lo, lo[order_[i]]);
      b[k].hi = max(b[k].hi, hi[order_[i]]);
      ++b[k].n;
    }
    double right_area[bins];
    int right_n[bins];
    vec3 rlo{infinity, infinity, infinity}, rhi{-infinity, -infinity, -infinity};
    int rn = 0;
    for (int k = bins - 1; k > 0; --k) {
      if (b[k].n) rlo = min(rlo, b[k].lo), rhi = max(rhi, b[k].hi);
      rn += b[k].n;
      right_area[k] = rn ? half_area(rlo, rhi) : 0.0;
      right_n[k] = rn;
    }
    vec3 llo{infinity, infinity, infinity}, lhi{-infinity, -infinity, -infinity};
    int ln = 0;
    for (int k = 1; k < bins; ++k) {
      if (b[k - 1].n) llo = min(llo, b[k - 1].lo), lhi = max(lhi, b[k - 1].hi);
      ln += b[k - 1].n;
      if (ln == 0 || right_n[k] == 0) continue;
      const double cost = ln * half_area(llo, lhi) + right_n[k] * right_area[k];
      if (cost < best_cost) best_cost = cost, best_axis = axis, best_split = k;
    }
  }
  // a leaf when no split beats testing everything here (traversal step ~ one primitive test)
  if (best_axis < 0 || (count <= 4 && best_cost >= count * half_area(nd.lo, nd.hi) - half_area(nd.lo, nd.hi)))
    return make_leaf();
  const double extent = chi[best_axis] - clo[best_axis];
  const auto mid_it = std::partition(order_.begin() + begin, order_.begin() + end, [&](int p) {
    return std::min(bins - 1, static_cast<int>((centre[p][best_axis] - clo[best_axis]) / extent * bins)) < best_split;
  });
  int mid = static_cast<int>(mid_it - order_.begin());
  if (mid == begin || mid == end) mid = (begin + end) / 2;
  nd.first = static_cast<int>(nodes_.size());
  nd.count = 0;
  nodes_.push_back({});
  nodes_.push_back({});
  nodes_[index] = nd;
  build_node(nd.first, begin, mid, lo, hi, centre);
  build_node(nd.first + 1, mid, end, lo, hi, centre);
}

bool world::hit_primitive(const primitive& p, const ray& r, double tmax, hit& h) const {
  if (r.skip_wires && (p.flags & flag_wire)) return false;
  double t, u, v;
  vec3 q, n;
  if (p.type == primitive::shape::rect) {
    const double denom = dot(p.normal, r.dir);
    if (std::fabs(denom) < 1e-12) return false;
    t = dot(p.normal, p.origin - r.origin) / denom;
    if (!(t > r.tmin && t < tmax)) return false;
    q = r.origin + r.dir * t;
    const vec3 rel = q - p.origin;
    u = dot(rel, p.eu);
    v = dot(rel, p.ev);
    if (u < 0 || u > p.su || v < 0 || v > p.sv) return false;
    if (p.flags & flag_fine) h.fine_t = std::fmin(h.fine_t, t);
    for (int i = p.holes_begin; i < p.holes_end; ++i) {
      const hole& o = holes[i];
      if (u > o.u0 && u < o.u1 && v > o.v0 && v < o.v1) return false;
    }
    const texture& tex = materials[p.material].tex;
    // Opacity is decided at the scale of one sub-sample (a quarter pixel), so that supersampling
    // turns a sub-pixel mesh wire into partial coverage instead of dropping it.
    if (tex.cutout && !texture_opaque(tex, u, v, 0.25 * r.spread * (r.path + t))) return false;
    n = p.normal;
  } else {
    t = capsule_entry(r.origin, r.dir, p.a, p.b, p.radius);
    if (!(t > r.tmin && t < tmax)) return false;
    if (p.flags & flag_fine) h.fine_t = std::fmin(h.fine_t, t);
    q = r.origin + r.dir * t;
    const vec3 axis = p.b - p.a;
    const double len = length(axis);
    const vec3 ax = axis / len;
    const double s = clamp(dot(q - p.a, ax), 0.0, len);
    n = normalize(q - (p.a + ax * s));
    // u: arc length around the axis from a fixed reference direction, v: along the axis
    const vec3 ref = normalize(cross(ax, std::fabs(ax.y) < 0.9 ? world_up : vec3{1, 0, 0}));
    u = std::atan2(dot(n, cross(ax, ref)), dot(n, ref)) * p.radius;
    v = s;
  }
  h.t = t;
  h.point = q;
  h.front = dot(n, r.dir) < 0;
  h.normal = h.front ? n : -n;
  h.u = u;
  h.v = v;
  return true;
}

template <bool AnyHit>
bool world::traverse(const ray& r, hit& h) const {
  if (order_.empty()) return false;
  const vec3 inv{1.0 / r.dir.x, 1.0 / r.dir.y, 1.0 / r.dir.z};
  int stack[128];
  int sp = 0;
  stack[sp++] = 0;
  double best = r.tmax;
  bool found = false;
  while (sp > 0) {
    const node& nd = nodes_[stack[--sp]];
    if (box_entry(nd.lo, nd.hi, r.origin, inv, r.tmin, best) == infinity) continue;
    if (nd.count > 0) {
      for (int i = nd.first; i < nd.first + nd.count; ++i) {
        const primitive& p = primitives[order_[i]];
        if (AnyHit && (p.flags & flag_no_shadow)) continue;
        if (hit_primitive(p, r, best, h)) {
          h.prim = order_[i];
          best = h.t;
          found = true;
          if (AnyHit) return true;
        }
      }
    } else {
      // nearer child last, so it is popped first and shrinks `best` for the other
      const node& a = nodes_[nd.first];
      const node& b = nodes_[nd.first + 1];
      const double ta = box_entry(a.lo, a.hi, r.origin, inv, r.tmin, best);
      const double tb = box_entry(b.lo, b.hi, r.origin, inv, r.tmin, best);
      if (ta <= tb) {
        if (tb != infinity) stack[sp++] = nd.first + 1;
        if (ta != infinity) stack[sp++] = nd.first;
      } else {
        if (ta != infinity) stack[sp++] = nd.first;
        if (tb != infinity) stack[sp++] = nd.first + 1;
      }
    }
  }
  return found;
}

bool world::intersect(const ray& r, hit& h) const {
  h = hit{};
  return traverse<false>(r, h);
}

bool world::occluded(const ray& r) const {
  hit h;
  return traverse<true>(r, h);
}

double world::sky_radiance(vec3 d) const {
  const sky& s = environment;
  const double elevation = std::asin(clamp(d.y, -1.0, 1.0));
  const double azimuth = std::atan2(d.x, d.z);
  const double ca = std::cos(azimuth), sa = std::sin(azimuth);
  // A far tree line (or hills) on the horizon: a silhouette that depends only on the azimuth.
  if (s.treeline > 0) {
    const double profile = s.treeline * (0.55 + 0.45 * fbm(ca * 4.0, sa * 4.0, 2.0, 5, 0.0, s.seed ^ 0x7ull));
    if (elevation < profile) {
      if (elevation < 0) return s.ground * (1.0 + 0.3 * fbm(ca * 40.0, elevation * 200.0, 1.0, 3, 0.0, s.seed));
      const double leaves = fbm(azimuth * 300.0, elevation * 300.0, 1.5, 4, 0.0, s.seed ^ 0x11ull);
      return s.treeline_albedo * (1.0 + 0.45 * leaves);
    }
  } else if (elevation < 0) {
    return s.ground;
  }
  const double height = std::sin(std::fmax(elevation, 0.0));
  double radiance = lerp(s.horizon, s.zenith, std::pow(height, 0.6));
  // Sunlit clouds on a layer 1 km up, seen in perspective.
  if (s.clouds > 0 && d.y > 0.01) {
    const double cx = d.x / d.y * 1000.0, cz = d.z / d.y * 1000.0;
    const double cover = smoothstep(0.0, 0.6, fbm(cx, cz, 900.0, 5, 0.0, s.seed ^ 0x21ull) + 0.1);
    const double puff = 1.05 + 0.15 * fbm(cx, cz, 200.0, 4, 0.0, s.seed ^ 0x22ull);
    radiance = lerp(radiance, puff, s.clouds * cover * smoothstep(0.01, 0.08, d.y));
  }
  const double cos_sun = dot(d, s.sun);
  radiance += 0.35 * std::exp((cos_sun - 1.0) * 15.0);  // glow around the sun
  if (cos_sun > 0.99996) radiance += 8.0;              // the disc itself (0.5 degrees)
  return radiance;
}

}  // namespace render
}  // namespace tristereo
