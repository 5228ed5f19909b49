#include "world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "noise.hpp"

namespace tristereo {
namespace render {

namespace {

void bounds_of(const primitive& p, vec3& lo, vec3& hi) {
  if (p.type != primitive::shape::capsule) {
    const vec3 c[4] = {p.origin, p.origin + p.eu * p.su, p.origin + p.ev * p.sv,
                       p.origin + p.eu * p.su + p.ev * p.sv};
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

// Four floats in one SSE/NEON register (GCC/Clang vector extension, no intrinsics).
typedef float float4 __attribute__((vector_size(16)));

inline float4 load4(const float* p) {
  float4 v;
  __builtin_memcpy(&v, p, sizeof v);
  return v;
}
inline float4 splat(float f) {
  return float4{f, f, f, f};
}
inline float4 min4(float4 a, float4 b) {
  return a < b ? a : b;
}
inline float4 max4(float4 a, float4 b) {
  return a > b ? a : b;
}

// Rounds a box outwards to float with a margin for the float ray arithmetic.
void to_float_box(vec3 lo, vec3 hi, float* l, float* h) {
  const double v[6] = {lo.x, lo.y, lo.z, hi.x, hi.y, hi.z};
  for (int k = 0; k < 3; ++k) {
    const double margin = 1e-5 * (std::fabs(v[k]) + std::fabs(v[k + 3])) + 1e-4;
    l[k] =
        std::nextafter(static_cast<float>(v[k] - margin), -std::numeric_limits<float>::infinity());
    h[k] = std::nextafter(static_cast<float>(v[k + 3] + margin),
                          std::numeric_limits<float>::infinity());
  }
}

// Ray (unit direction) against a capsule (segment pa-pb, radius ra): nearest entry distance, or
// -1 (after I. Quilez's capsule intersection).
double capsule_entry(vec3 ro, vec3 rd, vec3 pa, vec3 pb, double ra) {
  const vec3 ba = pb - pa, oa = ro - pa;
  const double baba = dot(ba, ba), bard = dot(ba, rd), baoa = dot(ba, oa), rdoa = dot(rd, oa),
               oaoa = dot(oa, oa);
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
  nodes_.clear();
  root_ = ~0;
  root_count_ = 0;
  if (n == 0) return;
  std::vector<binary_node> tree;
  tree.reserve(2 * static_cast<std::size_t>(n));
  const int top = build_binary(0, n, lo, hi, centre, tree);
  if (tree[top].left < 0) {
    root_ = ~tree[top].first;
    root_count_ = tree[top].count;
    return;
  }
  root_ = collapse(top, tree);
}

namespace {
double half_area(vec3 lo, vec3 hi) {
  const vec3 e = hi - lo;
  return e.x * e.y + e.y * e.z + e.z * e.x;
}
}  // namespace

// Binned surface-area heuristic: streets mix 300 m ground planes with 2 cm wires, where a
// median split makes deep, overlapping trees.
int world::build_binary(int begin, int end, const std::vector<vec3>& lo,
                        const std::vector<vec3>& hi, const std::vector<vec3>& centre,
                        std::vector<binary_node>& out) {
  binary_node nd;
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
  nd.first = begin;
  nd.count = count;
  const int index = static_cast<int>(out.size());
  out.push_back(nd);
  if (count <= 2) return index;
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
      const int k = std::min(
          bins - 1, static_cast<int>((centre[order_[i]][axis] - clo[axis]) / extent * bins));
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
  // a leaf when no split beats testing everything here (a traversal step ~ one primitive test)
  if (best_axis < 0 || (count <= 4 && best_cost >= (count - 1) * half_area(nd.lo, nd.hi)))
    return index;
  const double extent = chi[best_axis] - clo[best_axis];
  const auto mid_it = std::partition(order_.begin() + begin, order_.begin() + end, [&](int p) {
    return std::min(bins - 1, static_cast<int>((centre[p][best_axis] - clo[best_axis]) / extent *
                                               bins)) < best_split;
  });
  int mid = static_cast<int>(mid_it - order_.begin());
  if (mid == begin || mid == end) mid = (begin + end) / 2;
  const int left = build_binary(begin, mid, lo, hi, centre, out);
  const int right = build_binary(mid, end, lo, hi, centre, out);
  out[index].left = left;
  out[index].right = right;
  return index;
}

// Gathers up to four descendants of an inner binary node (opening the largest inner child
// first) into one wide node.
int world::collapse(int index, const std::vector<binary_node>& tree) {
  int kids[4] = {tree[index].left, tree[index].right, -1, -1};
  int n = 2;
  while (n < 4) {
    int open = -1;
    double area = -1;
    for (int k = 0; k < n; ++k) {
      const binary_node& c = tree[kids[k]];
      if (c.left >= 0 && half_area(c.lo, c.hi) > area) area = half_area(c.lo, c.hi), open = k;
    }
    if (open < 0) break;
    const int opened = kids[open];
    kids[open] = tree[opened].left;
    kids[n++] = tree[opened].right;
  }
  const int me = static_cast<int>(nodes_.size());
  nodes_.push_back({});
  node nd;
  for (int k = 0; k < 4; ++k) {
    if (k >= n) {  // an empty slot: a box no ray enters
      nd.lo_x[k] = nd.lo_y[k] = nd.lo_z[k] = std::numeric_limits<float>::infinity();
      nd.hi_x[k] = nd.hi_y[k] = nd.hi_z[k] = -std::numeric_limits<float>::infinity();
      nd.child[k] = ~0;
      nd.count[k] = 0;
      continue;
    }
    const binary_node& c = tree[kids[k]];
    float fl[3], fh[3];
    to_float_box(c.lo, c.hi, fl, fh);
    nd.lo_x[k] = fl[0], nd.lo_y[k] = fl[1], nd.lo_z[k] = fl[2];
    nd.hi_x[k] = fh[0], nd.hi_y[k] = fh[1], nd.hi_z[k] = fh[2];
    nd.child[k] = c.left < 0 ? ~c.first : collapse(kids[k], tree);
    nd.count[k] = c.left < 0 ? c.count : 0;
  }
  nodes_[me] = nd;
  return me;
}

bool world::hit_primitive(const primitive& p, const ray& r, double tmax, hit& h) const {
  if (r.skip_wires && (p.flags & flag_wire)) return false;
  double t, u, v;
  vec3 q, n;
  if (p.type != primitive::shape::capsule) {
    const double denom = dot(p.normal, r.dir);
    if (std::fabs(denom) < 1e-12) return false;
    t = dot(p.normal, p.origin - r.origin) / denom;
    if (!(t > r.tmin && t < tmax)) return false;
    q = r.origin + r.dir * t;
    const vec3 rel = q - p.origin;
    u = dot(rel, p.eu);
    v = dot(rel, p.ev);
    if (u < 0 || u > p.su || v < 0 || v > p.sv) return false;
    if (p.type == primitive::shape::triangle && u / p.su + v / p.sv > 1.0) return false;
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
  double best = r.tmax;
  bool found = false;
  auto leaf = [&](int first, int count) {
    for (int i = first; i < first + count; ++i) {
      const primitive& p = primitives[order_[i]];
      if (AnyHit && (p.flags & flag_no_shadow)) continue;
      if (hit_primitive(p, r, best, h)) {
        h.prim = order_[i];
        best = h.t;
        found = true;
        if (AnyHit) return true;
      }
    }
    return false;
  };
  if (root_ < 0) {  // the whole scene is one leaf
    leaf(~root_, root_count_);
    return found;
  }
  const float4 ox = splat(static_cast<float>(r.origin.x)),
               oy = splat(static_cast<float>(r.origin.y)),
               oz = splat(static_cast<float>(r.origin.z));
  const float4 ix = splat(static_cast<float>(1.0 / r.dir.x)),
               iy = splat(static_cast<float>(1.0 / r.dir.y)),
               iz = splat(static_cast<float>(1.0 / r.dir.z));
  const float4 tmin = splat(static_cast<float>(r.tmin));
  int stack[256];
  int sp = 0;
  stack[sp++] = root_;
  while (sp > 0) {
    const node& nd = nodes_[stack[--sp]];
    // slab test of the four children
    const float4 ax = (load4(nd.lo_x) - ox) * ix, bx = (load4(nd.hi_x) - ox) * ix;
    const float4 ay = (load4(nd.lo_y) - oy) * iy, by = (load4(nd.hi_y) - oy) * iy;
    const float4 az = (load4(nd.lo_z) - oz) * iz, bz = (load4(nd.hi_z) - oz) * iz;
    const float4 enter = max4(max4(min4(ax, bx), min4(ay, by)), max4(min4(az, bz), tmin));
    const float4 leave =
        min4(min4(max4(ax, bx), max4(ay, by)), min4(max4(az, bz), splat(static_cast<float>(best))));
    // children hit, sorted near to far (at most four: insertion sort)
    int order[4];
    float dist[4];
    int n = 0;
    for (int k = 0; k < 4; ++k) {
      if (!(enter[k] <= leave[k])) continue;
      int j = n++;
      while (j > 0 && dist[j - 1] > enter[k]) {
        dist[j] = dist[j - 1];
        order[j] = order[j - 1];
        --j;
      }
      dist[j] = enter[k];
      order[j] = k;
    }
    // leaves now, near to far; inner nodes pushed far to near so the nearest pops first
    for (int j = 0; j < n; ++j) {
      const int k = order[j];
      if (nd.child[k] < 0 && leaf(~nd.child[k], nd.count[k]) && AnyHit) return true;
    }
    for (int j = n - 1; j >= 0; --j) {
      const int k = order[j];
      if (nd.child[k] >= 0) stack[sp++] = nd.child[k];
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
  const double horizontal = std::sqrt(d.x * d.x + d.z * d.z) + 1e-12;
  const double ca = d.z / horizontal, sa = d.x / horizontal;  // cos and sin of the azimuth
  // A far tree line (or hills) on the horizon: a silhouette that depends only on the azimuth.
  if (s.treeline > 0) {
    const double profile =
        s.treeline * (0.55 + 0.45 * fbm(ca * 4.0, sa * 4.0, 2.0, 5, 0.0, s.seed ^ 0x7ull));
    if (elevation < profile) {
      if (elevation < 0)
        return s.ground * (1.0 + 0.3 * fbm(ca * 40.0, elevation * 200.0, 1.0, 3, 0.0, s.seed));
      const double leaves =
          fbm(std::atan2(d.x, d.z) * 300.0, elevation * 300.0, 1.5, 4, 0.0, s.seed ^ 0x11ull);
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
  if (cos_sun > 0.99996) radiance += 8.0;               // the disc itself (0.5 degrees)
  return radiance;
}

}  // namespace render
}  // namespace tristereo
