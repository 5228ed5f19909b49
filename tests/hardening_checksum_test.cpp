// Bit-identical results on every arch (issue 9): the disparities of a fixed analytic scene,
// hashed, against the values measured on x86-64 (every x86 arch program and the NEON one under
// qemu must give them). The scene is made with integer arithmetic only, so that it is the same
// bytes on every compiler and machine (floating-point contraction differs between them), and the
// pipelines checked are those whose arithmetic is integer up to the final float division of the
// sub-pixel fit: binocular and trinocular in every variant below, and the polarized pipeline's
// demosaiced intensity, regions and dense disparities (its plane fit uses double-precision
// least squares, which a fused multiply-add may change in the last bit, so it is left out).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"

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

template <class M>
std::uint64_t binocular_hash(const scene_images& s, const matcher_parameters& p,
                             long& right_answers) {
  M m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  image<std::int16_t> fixed(width, height);
  REQUIRE(m.compute(s.base.view(), s.right.view(), out.view()).ok());
  REQUIRE(m.compute(s.base.view(), s.right.view(), fixed.view()).ok());
  right_answers = 0;
  for (int y = 8; y < height - 8; ++y)
    for (int x = 30; x < width - 8; ++x)
      right_answers += std::fabs(out(x, y) - (in_box(x, y) ? foreground : background)) < 1.0f;
  fnv h;
  h.add<float>(out.view());
  h.add<std::int16_t>(fixed.view());
  return h.value();
}

template <class M>
std::uint64_t trinocular_hash(const scene_images& s, const matcher_parameters& p) {
  M m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  REQUIRE(m.compute(s.base.view(), s.right.view(), s.top.view(), out.view()).ok());
  fnv h;
  h.add<float>(out.view());
  h.add<std::uint8_t>(m.weights());
  return h.value();
}

void report(const char* name, std::uint64_t got, std::uint64_t want) {
  // printed so that a new constant can be read off an x86 run
  std::printf("%s on %s: 0x%016llxull\n", name, A::name(), static_cast<unsigned long long>(got));
  INFO(name << " on " << A::name());
  CHECK(got == want);
}

}  // namespace

TEST_CASE("disparities of a fixed scene are the same bits on every arch", "[checksum]") {
  TRISTEREO_REQUIRE_CPU();
  const scene_images s;
  matcher_parameters p;
  p.disparities = 32;
  long right_answers = 0;
  report("binocular 9x7 8 paths 1 level",
         binocular_hash<binocular<census_9x7, sgm<8>, levels<1>, A>>(s, p, right_answers),
         0xf445a5f2ad7d7616ull);
  CHECK(right_answers > (width - 38) * (height - 16) * 9 / 10);  // the scene is matched, not noise
  matcher_parameters e = p;
  e.exact_sums = true;
  report("binocular 9x7 8 paths 1 level exact sums",
         binocular_hash<binocular<census_9x7, sgm<8>, levels<1>, A>>(s, e, right_answers),
         0x8b6bd534352263c6ull);

  matcher_parameters q = p;
  q.penalties = {10, 120, 0};
  q.uniqueness = 0.05f;
  q.lr_tolerance = 1;
  q.upsample = {disparity_interpolation::paper, spatial_interpolation::bilinear};
  q.level_weights[0] = 2;
  report("binocular 5x5 4 paths 3 levels",
         binocular_hash<binocular<census_5x5, sgm<4>, levels<3>, A>>(s, q, right_answers),
         0x9f16a1facc060b05ull);
  matcher_parameters r = p;
  r.subpixel = false;
  r.penalties = {24, 300, 32};  // uint16 path costs (exact sums, max cost + P2 >= 255)
  r.exact_sums = true;
  report("binocular 7x7 8 paths 2 levels",
         binocular_hash<binocular<census_7x7, sgm<8>, levels<2>, A>>(s, r, right_answers),
         0x245a35ec00689febull);

  report("trinocular 9x7 8 paths 1 level",
         trinocular_hash<trinocular<census_9x7, sgm<8>, levels<1>, A>>(s, p),
         0xf3b17f013a649b69ull);
  matcher_parameters t = p;
  t.vertical_ratio = 1.5f;  // resampled vertical costs
  t.upsample.spatial = spatial_interpolation::bilinear;
  report("trinocular 7x7 4 paths 2 levels ratio 1.5",
         trinocular_hash<trinocular<census_7x7, sgm<4>, levels<2>, A>>(s, t),
         0x85d6e0836925dfc3ull);
  matcher_parameters u = p;
  u.weighting = trinocular_weighting::sum;
  report("trinocular 9x7 8 paths 3 levels summed",
         trinocular_hash<trinocular<census_9x7, sgm<8>, levels<3>, A>>(s, u),
         0xd9fb6aec6f571bebull);
}

TEST_CASE(
    "the polarized pipeline's intensity, regions and dense disparities are the same bits on every "
    "arch",
    "[checksum][polarized]") {
  TRISTEREO_REQUIRE_CPU();
  // A 12-bit mosaic of the base image; inside the box the 0-degree filter sees 1.6 times the
  // light and the 90-degree one 0.4 times (DoLP 0.6, far from the 0.1 threshold).
  const scene_images s;
  image<std::uint16_t> raw(width, height);
  const mosaic_pattern pattern;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      int v = s.base(x, y) * 16;
      if (in_box(x, y)) {
        const int angle = pattern.angles[(y % 2) * 2 + x % 2];
        v = angle == 0 ? v * 8 / 5 : (angle == 90 ? v * 2 / 5 : v);
      }
      raw(x, y) = static_cast<std::uint16_t>(v > 4095 ? 4095 : v);
    }
  polarized_parameters p;
  p.matcher.disparities = 32;
  p.mosaic.bits = 12;
  p.fill_planes = false;
  polarized<binocular<census_9x7, sgm<8>, levels<1>, A>> m(width, height, p);
  REQUIRE(m.state().ok());
  image<float> out(width, height);
  REQUIRE(m.compute(raw.view(), s.right.view(), out.view()).ok());
  CHECK(m.region_count() == 1);
  fnv h;
  h.add<std::uint8_t>(m.intensity());
  h.add<std::int32_t>(m.labels());
  h.add<float>(out.view());
  report("polarized binocular 9x7", h.value(), 0xa195222e870e5f12ull);
}
