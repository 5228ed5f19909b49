// Bit-identical results on every arch (issue 9): the disparities of a fixed analytic scene,
// hashed, against the values measured on x86-64 (every x86 arch program and the NEON one under
// qemu must give them). The scene is made with integer arithmetic only, so that it is the same
// bytes on every compiler and machine (floating-point contraction differs between them), and the
// pipelines checked are those whose arithmetic is integer up to the final float division of the
// sub-pixel fit: binocular and trinocular in every variant below, and the polarized pipeline's
// demosaiced intensity, regions and dense disparities (its plane fit uses double-precision
// least squares, which a fused multiply-add may change in the last bit, so it is left out).
// Each configuration is also tied to what it should compute: bit for bit to the composed scalar
// references of tests/reference at this size (160x96, N = 32), and to the scene's truth. The
// polarized pipeline with its plane fill is checked against a composed oracle (demosaicing,
// dense matcher, regions, the fill's rules) on a scene with glass.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/census.hpp"
#include "reference/hierarchy.hpp"
#include "reference/pair_costs.hpp"
#include "reference/plane_fill.hpp"
#include "reference/polarization.hpp"
#include "reference/selection.hpp"
#include "reference/sgm.hpp"
#include "reference/trinocular.hpp"

using namespace tristereo;
using A = test_arch;

namespace {

constexpr int width = 160, height = 96;

// Value noise on an 8 px lattice, bilinear in integers, plus a little per-pixel hash noise.
std::uint32_t hash(std::uint32_t a, std::uint32_t b, std::uint32_t seed) {
  std::uint32_t h = a * 0x9E3779B1u ^ (b + 0x7F4A7C15u) * 0x85EBCA77u ^ seed * 0xC2B2AE3Du;
  h ^= h >> 15;
  h *= 0x2C1B3C6Du;
  h ^= h >> 12;
  h *= 0x297A2D39u;
  return h ^ (h >> 15);
}
std::uint8_t texture(int u, int v, std::uint32_t seed) {
  const int cu = u >> 3, cv = v >> 3, fu = u & 7, fv = v & 7;
  auto lattice = [&](int i, int j) {
    return static_cast<int>(hash(static_cast<std::uint32_t>(i + 1000),
                                 static_cast<std::uint32_t>(j + 1000), seed) %
                            180) +
           30;
  };
  const int top = lattice(cu, cv) * (8 - fu) + lattice(cu + 1, cv) * fu;
  const int bottom = lattice(cu, cv + 1) * (8 - fu) + lattice(cu + 1, cv + 1) * fu;
  const int value = (top * (8 - fv) + bottom * fv + 32) / 64 +
                    static_cast<int>(hash(static_cast<std::uint32_t>(u + 5000),
                                          static_cast<std::uint32_t>(v + 5000), seed + 1) %
                                     7) -
                    3;
  return static_cast<std::uint8_t>(value < 0 ? 0 : (value > 255 ? 255 : value));
}

// A background plane at disparity 5 and a foreground box at disparity 12 (base-image columns
// [50, 110), rows [30, 70)), seen by the base, right (+x) and top (-y) cameras.
constexpr int background = 5, foreground = 12;
bool in_box(int x, int y) {
  return x >= 50 && x < 110 && y >= 30 && y < 70;
}
std::uint8_t base_at(int x, int y) {
  return in_box(x, y) ? texture(x, y, 2) : texture(x, y, 1);
}
std::uint8_t right_at(int x, int y) {  // base(x, y) matches right(x - d, y)
  return in_box(x + foreground, y) ? texture(x + foreground, y, 2) : texture(x + background, y, 1);
}
std::uint8_t top_at(int x, int y) {  // base(x, y) matches top(x, y + d)
  return in_box(x, y - foreground) ? texture(x, y - foreground, 2) : texture(x, y - background, 1);
}

struct scene_images {
  image<std::uint8_t> base{width, height}, right{width, height}, top{width, height};
  scene_images() {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        base(x, y) = base_at(x, y);
        right(x, y) = right_at(x, y);
        top(x, y) = top_at(x, y);
      }
  }
};

// FNV-1a over the bytes of every pixel, row by row.
class fnv {
 public:
  template <class T>
  void add(image_view<const T> img) {
    for (int y = 0; y < img.height; ++y) {
      const auto* p = reinterpret_cast<const unsigned char*>(img.row(y));
      for (std::size_t i = 0; i < sizeof(T) * static_cast<std::size_t>(img.width); ++i)
        h_ = (h_ ^ p[i]) * 0x100000001B3ull;
    }
  }
  std::uint64_t value() const { return h_; }

 private:
  std::uint64_t h_ = 0xCBF29CE484222325ull;
};

// What a configuration gives on the scene beside its hash: pixels that differ from the composed
// scalar references (tests/reference), and the share of pixels within 1 px of the truth away
// from the borders (x in [30, width - 8), y in [8, height - 8)), percent.
struct checked_run {
  std::uint64_t hash = 0;
  long mismatches = 0;
  double right_answers = 0;
};

double right_share(image_view<const float> out) {
  long right = 0, total = 0;
  for (int y = 8; y < height - 8; ++y)
    for (int x = 30; x < width - 8; ++x, ++total)
      right += std::fabs(out(x, y) - (in_box(x, y) ? foreground : background)) < 1.0f;
  return 100.0 * right / total;
}

// The selected disparities of a matching cost by the references: SGM over `paths`, then
// winner-takes-all, uniqueness, sub-pixel fit and the left-right check.
std::vector<float> reference_selection(const reference::volume& cost, int paths,
                                       image_view<const std::uint8_t> guide,
                                       const matcher_parameters& p) {
  const auto sum = reference::sgm(cost.c, cost.w, cost.h, p.disparities, paths, p.penalties.p1,
                                  p.penalties.p2, p.penalties.adaptive_scale, guide, !p.exact_sums);
  return reference::select(sum, cost.w, cost.h, p.disparities, p.uniqueness, p.lr_tolerance,
                           p.subpixel);
}

long float_mismatches(const std::vector<float>& expected, image_view<const float> out) {
  long m = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      m += std::memcmp(&expected[static_cast<std::size_t>(y) * width + x], &out(x, y),
                       sizeof(float)) != 0;
  return m;
}

template <class Window, int Paths, int Levels>
checked_run binocular_run(const scene_images& s, const matcher_parameters& p) {
  binocular<Window, sgm<Paths>, levels<Levels>, A> m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  image<std::int16_t> fixed(width, height);
  REQUIRE(m.compute(s.base.view(), s.right.view(), out.view()).ok());
  REQUIRE(m.compute(s.base.view(), s.right.view(), fixed.view()).ok());
  checked_run r;
  fnv h;
  h.add<float>(out.view());
  h.add<std::int16_t>(fixed.view());
  r.hash = h.value();
  r.right_answers = right_share(out.view());
  const auto cost = reference::pair_costs(reference::to_grey(s.base.view()),
                                          reference::to_grey(s.right.view()), false, Window::width,
                                          Window::height, Window::bits, p.disparities, Levels, p);
  const auto expected = reference_selection(cost, Paths, s.base.view(), p);
  r.mismatches = float_mismatches(expected, out.view());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float e = expected[static_cast<std::size_t>(y) * width + x];
      r.mismatches +=
          fixed(x, y) != (std::isfinite(e) ? static_cast<std::int16_t>(std::lround(e * 16))
                                           : invalid_fixed_disparity);
    }
  return r;
}

template <class Window, int Paths, int Levels>
checked_run trinocular_run(const scene_images& s, const matcher_parameters& p) {
  trinocular<Window, sgm<Paths>, levels<Levels>, A> m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  REQUIRE(m.compute(s.base.view(), s.right.view(), s.top.view(), out.view()).ok());
  checked_run r;
  fnv h;
  h.add<float>(out.view());
  h.add<std::uint8_t>(m.weights());
  r.hash = h.value();
  r.right_answers = right_share(out.view());
  // the vertical pair's range at its baseline ratio, resampled to the horizontal one's
  const int ratio64 = static_cast<int>(std::lround(p.vertical_ratio * 64));
  const int nv = ratio64 == 64 ? p.disparities : (ratio64 * (p.disparities - 1) + 63) / 64 + 2;
  const auto gb = reference::to_grey(s.base.view()), gr = reference::to_grey(s.right.view()),
             gt = reference::to_grey(s.top.view());
  const auto ch = reference::pair_costs(gb, gr, false, Window::width, Window::height, Window::bits,
                                        p.disparities, Levels, p);
  auto cv = reference::pair_costs(gb, gt, true, Window::width, Window::height, Window::bits, nv,
                                  Levels, p);
  if (ratio64 != 64) cv = reference::resample(cv, p.disparities, ratio64);
  const auto wh =
      p.weighting == trinocular_weighting::sum
          ? std::vector<int>(static_cast<std::size_t>(width) * height, 32)
          : reference::weights(gb, Window::width, Window::height, p.weight_regularization);
  const auto cost = reference::combine(ch, cv, wh, ratio64);
  const auto expected = reference_selection(cost, Paths, s.base.view(), p);
  r.mismatches = float_mismatches(expected, out.view());
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      r.mismatches += m.weights()(x, y) != wh[static_cast<std::size_t>(y) * width + x];
  return r;
}

void report(const char* name, std::uint64_t got, std::uint64_t want) {
  // printed so that a new constant can be read off an x86 run
  std::printf("%s on %s: 0x%016llxull\n", name, A::name(), static_cast<unsigned long long>(got));
  INFO(name << " on " << A::name());
  CHECK(got == want);
}

// The hash, the scalar references and the truth for one configuration. right_answers: the
// least share of right pixels, percent (measured on x86-64, less a point or half of one).
void report(const char* name, const checked_run& r, std::uint64_t want, double right_answers) {
  report(name, r.hash, want);
  INFO(name << " on " << A::name() << ": " << r.mismatches << " pixels differ from the scalar "
            << "references, " << r.right_answers << " % within 1 px of the truth");
  CHECK(r.mismatches == 0);
  CHECK(r.right_answers >= right_answers);
}

}  // namespace

TEST_CASE("disparities of a fixed scene are the same bits on every arch", "[checksum]") {
  TRISTEREO_REQUIRE_CPU();
  const scene_images s;
  matcher_parameters p;
  p.disparities = 32;
  report("binocular 9x7 8 paths 1 level", binocular_run<census_9x7, 8, 1>(s, p),
         0xf445a5f2ad7d7616ull, 98.0);
  matcher_parameters e = p;
  e.exact_sums = true;
  report("binocular 9x7 8 paths 1 level exact sums", binocular_run<census_9x7, 8, 1>(s, e),
         0x8b6bd534352263c6ull, 98.0);

  matcher_parameters q = p;
  q.penalties = {10, 120, 0};
  q.uniqueness = 0.05f;
  q.lr_tolerance = 1;
  q.upsample = {disparity_interpolation::paper, spatial_interpolation::bilinear};
  q.level_weights[0] = 2;
  report("binocular 5x5 4 paths 3 levels", binocular_run<census_5x5, 4, 3>(s, q),
         0x9f16a1facc060b05ull, 93.0);
  matcher_parameters r = p;
  r.subpixel = false;
  r.penalties = {24, 300, 32};  // uint16 path costs (exact sums, max cost + P2 >= 255)
  r.exact_sums = true;
  report("binocular 7x7 8 paths 2 levels", binocular_run<census_7x7, 8, 2>(s, r),
         0x245a35ec00689febull, 97.0);

  report("trinocular 9x7 8 paths 1 level", trinocular_run<census_9x7, 8, 1>(s, p),
         0xf3b17f013a649b69ull, 97.5);
  matcher_parameters t = p;
  // resampled vertical costs; the scene's top camera is at ratio 1, so the vertical pair
  // misleads and only 40 % come out right
  t.vertical_ratio = 1.5f;
  t.upsample.spatial = spatial_interpolation::bilinear;
  report("trinocular 7x7 4 paths 2 levels ratio 1.5", trinocular_run<census_7x7, 4, 2>(s, t),
         0x85d6e0836925dfc3ull, 39.0);
  matcher_parameters u = p;
  u.weighting = trinocular_weighting::sum;
  report("trinocular 9x7 8 paths 3 levels summed", trinocular_run<census_9x7, 8, 3>(s, u),
         0xd9fb6aec6f571bebull, 95.5);
}

namespace {

// The polarized pipeline's products by the composed scalar references: demosaicing (bilinear),
// the dense matcher (binocular 9x7, 8 paths, 1 level) on its intensity, the specular regions
// and, with fill_planes, the plane fill (tests/reference/polarization.hpp, plane_fill.hpp).
struct polarized_oracle {
  image<std::uint8_t> intensity{width, height};
  std::vector<float> dolp, disparity;
  reference::labelling labels;
  std::vector<reference::fill_result> fills;
  std::vector<std::uint8_t> filled;

  polarized_oracle(image_view<const std::uint16_t> raw, image_view<const std::uint8_t> right,
                   const polarized_parameters& p) {
    reference::mosaic mosaic;
    mosaic.w = width;
    mosaic.h = height;
    mosaic.bits = p.mosaic.bits;
    for (int i = 0; i < 4; ++i) mosaic.angles[i] = p.mosaic.pattern.angles[i];
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) mosaic.px.push_back(raw(x, y));
    const reference::polar_planes planes = reference::demosaic_bilinear(mosaic);
    image<float> dolp_image(width, height);
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        intensity(x, y) = static_cast<std::uint8_t>(planes.intensity[planes.index(x, y)]);
        dolp_image(x, y) = static_cast<float>(planes.dolp[planes.index(x, y)]);
        dolp.push_back(dolp_image(x, y));
      }
    const matcher_parameters& q = p.matcher;
    const auto cost =
        reference::pair_costs(reference::to_grey(intensity.view()), reference::to_grey(right),
                              false, 9, 7, 62, q.disparities, 1, q);
    disparity = reference_selection(cost, 8, intensity.view(), q);
    labels = reference::specular_labels(
        dolp_image.view(), p.specular.dolp_threshold, p.specular.cleanup_radius,
        p.specular.min_area, p.specular.neighbours == connectivity::eight,
        p.specular.fill_spans ? p.specular.max_span_gap : 0, p.specular.span_min_dolp);
    if (p.fill_planes) fills = reference::plane_fill(disparity, dolp, labels, p.fill, filled);
  }

  std::size_t at(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
  // pixels of the pipeline's intensity and labels that differ from these
  long mismatches(const polarized<binocular<census_9x7, sgm<8>, levels<1>, A>>& m) const {
    long n = 0;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x)
        n +=
            (m.intensity()(x, y) != intensity(x, y)) + (m.labels()(x, y) != labels.label[at(x, y)]);
    return n;
  }
};

// A 12-bit mosaic of an 8-bit image; where `polarizing`, the 0-degree filter sees 1.6 times the
// light and the 90-degree one 0.4 times (DoLP 0.6, far from the 0.1 threshold).
template <class Polarizing>
image<std::uint16_t> mosaic_of(const image<std::uint8_t>& base, Polarizing&& polarizing) {
  image<std::uint16_t> raw(width, height);
  const mosaic_pattern pattern;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int v = base(x, y) * 16;
      if (polarizing(x, y)) {
        const int angle = pattern.angles[(y % 2) * 2 + x % 2];
        v = angle == 0 ? v * 8 / 5 : (angle == 90 ? v * 2 / 5 : v);
      }
      raw(x, y) = static_cast<std::uint16_t>(v > 4095 ? 4095 : v);
    }
  return raw;
}

}  // namespace

TEST_CASE(
    "the polarized pipeline's intensity, regions and dense disparities are the same bits on every "
    "arch",
    "[checksum][polarized]") {
  TRISTEREO_REQUIRE_CPU();
  // the box polarizes
  const scene_images s;
  const image<std::uint16_t> raw = mosaic_of(s.base, in_box);
  polarized_parameters p;
  p.matcher.disparities = 32;
  p.mosaic.bits = 12;
  p.fill_planes = false;
  polarized<binocular<census_9x7, sgm<8>, levels<1>, A>> m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  REQUIRE(m.compute(raw.view(), s.right.view(), out.view()).ok());
  CHECK(m.region_count() == 1);
  const polarized_oracle oracle(raw.view(), s.right.view(), p);
  CHECK(oracle.labels.count == 1);
  const long mismatches = oracle.mismatches(m) + float_mismatches(oracle.disparity, out.view());
  const double right = right_share(out.view());
  INFO(mismatches << " pixels differ from the scalar references, " << right
                  << " % within 1 px of the truth");
  CHECK(mismatches == 0);
  CHECK(right >= 97.0);  // measured 97.99
  fnv h;
  h.add<std::uint8_t>(m.intensity());
  h.add<std::int32_t>(m.labels());
  h.add<float>(out.view());
  report("polarized binocular 9x7", h.value(), 0xa195222e870e5f12ull);
}

namespace {

// The scene again with glass in the facade, reflecting a texture at disparity 2, behind the
// facade's 5 (the right camera sees the reflection through it): a window (columns [118, 146),
// rows [14, 44)) in a polarizing frame 5 px wide, and below it, past a mullion, an unpolarized
// pane (rows [54, 70)). The frame keeps the plane fill's ring (3 px) out of the census windows
// (4 px) that see the glass: the ring's disparities are the facade's, with no outliers near
// the inlier threshold, so RANSAC and the oracle's fit end on the same inliers.
constexpr int reflected = 2;
bool in_glass_window(int x, int y) {
  return x >= 118 && x < 146 && y >= 14 && y < 44;
}
bool in_glass_frame(int x, int y) {
  return x >= 113 && x < 151 && y >= 9 && y < 49;
}
bool in_glass_pane(int x, int y) {
  return x >= 118 && x < 146 && y >= 54 && y < 70;
}
bool in_glass(int x, int y) {
  return in_glass_window(x, y) || in_glass_pane(x, y);
}
struct glass_scene {
  image<std::uint8_t> base{width, height}, right{width, height};
  glass_scene() {
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        base(x, y) = in_box(x, y)     ? texture(x, y, 2)
                     : in_glass(x, y) ? texture(x, y, 3)
                                      : texture(x, y, 1);
        // base(x, y) matches right(x - d, y): the box in front, then the facade or its glass
        right(x, y) = in_box(x + foreground, y)     ? texture(x + foreground, y, 2)
                      : in_glass(x + background, y) ? texture(x + reflected, y, 3)
                                                    : texture(x + background, y, 1);
      }
  }
};

}  // namespace

TEST_CASE("the polarized pipeline with the plane fill equals the composed scalar references",
          "[checksum][polarized]") {
  TRISTEREO_REQUIRE_CPU();
  const glass_scene s;
  const image<std::uint16_t> raw = mosaic_of(s.base, in_glass_frame);
  polarized_parameters p;  // the defaults: plane fill, spans and the reflections step on
  p.matcher.disparities = 32;
  p.mosaic.bits = 12;
  polarized<binocular<census_9x7, sgm<8>, levels<1>, A>> m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  REQUIRE(m.compute(raw.view(), s.right.view(), out.view()).ok());
  const polarized_oracle oracle(raw.view(), s.right.view(), p);
  REQUIRE(m.region_count() == oracle.labels.count);
  REQUIRE(m.region_count() >= 1);
  long mismatches = oracle.mismatches(m), filled_mismatches = 0, unfilled_mismatches = 0;
  double worst = 0;  // |pipeline - oracle| over filled pixels
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      const float e = oracle.disparity[oracle.at(x, y)], g = out(x, y);
      filled_mismatches += m.filled()(x, y) != oracle.filled[oracle.at(x, y)];
      if (oracle.filled[oracle.at(x, y)])
        worst = std::max(worst, static_cast<double>(std::fabs(e - g)));
      else
        unfilled_mismatches += std::memcmp(&e, &g, sizeof e) != 0;
    }
  for (int i = 0; i < m.region_count(); ++i) {
    const plane_fill_result& got = m.fill_results()[i];
    const reference::fill_result& want = oracle.fills[static_cast<std::size_t>(i)];
    INFO("region " << i + 1 << ": " << to_string(got.outcome) << " (oracle "
                   << to_string(want.outcome) << "), ring " << got.ring_pixels << " ("
                   << want.ring_pixels << "), inliers " << got.inliers << " (" << want.inliers
                   << "), filled " << got.filled_pixels << " (" << want.filled_pixels
                   << "), reflections " << got.reflection_pixels << " (" << want.reflection_pixels
                   << ")");
    CHECK(want.converged);
    CHECK(got.outcome == want.outcome);
    CHECK(got.perimeter == want.perimeter);
    CHECK(got.ring_pixels == want.ring_pixels);
    CHECK(got.inliers == want.inliers);
    CHECK(got.filled_pixels == want.filled_pixels);
    CHECK(got.reflection_pixels == want.reflection_pixels);
  }
  // and the truth: the glass gets the facade's disparity (measured 1161 of its 1288 pixels
  // within 0.5 px; 203 without the fill)
  p.fill_planes = false;
  polarized<binocular<census_9x7, sgm<8>, levels<1>, A>> unfilled(width, height, p);
  image<float> plain(width, height);
  REQUIRE(unfilled.compute(raw.view(), s.right.view(), plain.view()).ok());
  long glass = 0, glass_right = 0, plain_right = 0;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x)
      if (in_glass(x, y)) {
        ++glass;
        glass_right += std::fabs(out(x, y) - background) < 0.5f;
        plain_right += std::fabs(plain(x, y) - background) < 0.5f;
      }
  INFO(mismatches << " pixels of intensity and labels, " << filled_mismatches
                  << " of the filled mask and " << unfilled_mismatches
                  << " unfilled disparities differ from the scalar references; filled ones by "
                  << worst << " px at most; " << glass_right << " of " << glass
                  << " glass pixels within 0.5 px of the facade (" << plain_right
                  << " without the fill)");
  CHECK(mismatches == 0);
  CHECK(filled_mismatches == 0);
  CHECK(unfilled_mismatches == 0);
  CHECK(worst < 1e-4);
  CHECK(glass_right >= 1130);  // 88 % of 1288
  CHECK(plain_right < 1130);
}
