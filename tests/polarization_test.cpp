// Polarization stages on the arch this program is compiled for (ctest: polarization.<arch>):
// the float conversions of simd/ops.hpp, bilinear and superpixel demosaicing against the scalar
// reference at awkward sizes, Stokes/DoLP/AoP against analytic values, and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/polarization/stokes.hpp>

#include "arch.hpp"
#include "cases.hpp"
#include "reference/polarization.hpp"
#include "reference/random.hpp"

using namespace tristereo;
using A = test_arch;

namespace {

constexpr float sentinel = -12345.0f;
constexpr std::uint8_t byte_sentinel = 0xA5;

// A float or byte image in a buffer whose padding (stride > width, and a tail) holds a sentinel,
// so a write outside the view is seen.
template <class T>
struct padded {
  std::vector<T> buf;
  image_view<T> view;
  padded(int w, int h, std::ptrdiff_t stride, T fill)
      : buf(static_cast<std::size_t>(stride) * h + 64, fill) {
    view = {buf.data(), w, h, stride};
  }
  long outside_writes(T fill) const {
    long n = 0;
    for (std::size_t i = 0; i < buf.size(); ++i) {
      const std::ptrdiff_t y = static_cast<std::ptrdiff_t>(i) / view.stride,
                           x = static_cast<std::ptrdiff_t>(i) % view.stride;
      const bool inside = y < view.height && x < view.width;
      if (!inside) n += std::memcmp(&buf[i], &fill, sizeof(T)) != 0;
    }
    return n;
  }
};

struct all_outputs {
  padded<float> s0, s1, s2, dolp, aop;
  padded<std::uint8_t> intensity;
  std::vector<padded<float>> angle;
  all_outputs(int w, int h, std::ptrdiff_t stride)
      : s0(w, h, stride, sentinel),
        s1(w, h, stride, sentinel),
        s2(w, h, stride, sentinel),
        dolp(w, h, stride, sentinel),
        aop(w, h, stride, sentinel),
        intensity(w, h, stride, byte_sentinel) {
    for (int k = 0; k < 4; ++k) angle.emplace_back(w, h, stride, sentinel);
  }
  polarization_images images() {
    polarization_images o;
    o.s0 = s0.view;
    o.s1 = s1.view;
    o.s2 = s2.view;
    o.dolp = dolp.view;
    o.aop = aop.view;
    o.intensity = intensity.view;
    for (int k = 0; k < 4; ++k) o.angle[k] = angle[static_cast<std::size_t>(k)].view;
    return o;
  }
  long outside_writes() const {
    long n = s0.outside_writes(sentinel) + s1.outside_writes(sentinel) +
             s2.outside_writes(sentinel) + dolp.outside_writes(sentinel) +
             aop.outside_writes(sentinel) + intensity.outside_writes(byte_sentinel);
    for (const auto& a : angle) n += a.outside_writes(sentinel);
    return n;
  }
};

bool same_bits(float a, float b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// Compares every output with the reference: exact where the arithmetic is exact, DoLP to a few
// ulps, AoP to 2e-6 rad.
void compare(all_outputs& got, const reference::polar_planes& want, const char* what) {
  long exact = 0, dolp = 0, aop = 0, bytes = 0;
  for (int y = 0; y < want.h; ++y)
    for (int x = 0; x < want.w; ++x) {
      const std::size_t i = want.index(x, y);
      for (int k = 0; k < 4; ++k)
        exact += !same_bits(got.angle[static_cast<std::size_t>(k)].view(x, y),
                            static_cast<float>(want.angle[k][i]));
      exact += !same_bits(got.s0.view(x, y), static_cast<float>(want.s0[i]));
      exact += !same_bits(got.s1.view(x, y), static_cast<float>(want.s1[i]));
      exact += !same_bits(got.s2.view(x, y), static_cast<float>(want.s2[i]));
      bytes += got.intensity.view(x, y) != want.intensity[i];
      dolp += !(std::fabs(got.dolp.view(x, y) - want.dolp[i]) <= 3e-7 * want.dolp[i] + 1e-12);
      aop += !(std::fabs(got.aop.view(x, y) - want.aop[i]) <= 2e-6);
    }
  INFO(what << " " << want.w << "x" << want.h << " on " << A::name());
  CHECK(exact == 0);
  CHECK(bytes == 0);
  CHECK(dolp == 0);
  CHECK(aop == 0);
  CHECK(got.outside_writes() == 0);
}

template <class T>
struct raw_image {
  std::vector<T> buf;
  reference::mosaic ref;
  image_view<const T> view;
};

// A random mosaic, with a few rows and blocks of zeros and of full-scale samples (S0 = 0, DoLP
// = 1 and saturation cases).
template <class T>
raw_image<T> random_mosaic(int w, int h, std::ptrdiff_t stride, int bits, const int angles[4],
                           std::uint64_t seed) {
  raw_image<T> r;
  reference::rng g(seed);
  r.buf.assign(static_cast<std::size_t>(stride) * h + 64,
               static_cast<T>(0x7FFF & ((1u << (sizeof(T) * 8 - 1)) - 1)));
  r.ref.w = w;
  r.ref.h = h;
  r.ref.bits = bits;
  for (int k = 0; k < 4; ++k) r.ref.angles[k] = angles[k];
  r.ref.px.resize(static_cast<std::size_t>(w) * h);
  const int top = (1 << bits) - 1;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int v = g.uniform(0, top);
      if (y % 7 == 3) v = 0;
      if (x % 11 == 5 && y % 5 == 1) v = top;
      r.buf[static_cast<std::size_t>(y) * stride + x] = static_cast<T>(v);
      r.ref.px[static_cast<std::size_t>(y) * w + x] = v;
    }
  r.view = {r.buf.data(), w, h, stride};
  return r;
}

const size_case mosaic_sizes[] = {{2, 2, 2},   {2, 2, 3},    {6, 4, 7},    {10, 6, 13},
                                  {18, 2, 18}, {34, 18, 37}, {66, 10, 66}, {630, 478, 640}};
const int patterns[][4] = {{90, 45, 135, 0}, {0, 45, 135, 90}, {0, 90, 45, 135}, {45, 135, 0, 90}};

template <class T>
void check_demosaic(const size_case& s, int bits, const int pattern[4], demosaic_mode mode,
                    std::uint64_t seed) {
  const auto raw = random_mosaic<T>(s.w, s.h, s.stride, bits, pattern, seed);
  const int ow = demosaiced_width(s.w, mode), oh = demosaiced_height(s.h, mode);
  all_outputs out(ow, oh, mode == demosaic_mode::bilinear ? s.stride : ow + 3);
  mosaic_format f;
  for (int k = 0; k < 4; ++k) f.pattern.angles[k] = pattern[k];
  f.bits = bits;
  REQUIRE(demosaic<A>(raw.view, f, mode, out.images()).ok());
  const auto want = mode == demosaic_mode::bilinear ? reference::demosaic_bilinear(raw.ref)
                                                    : reference::demosaic_superpixel(raw.ref);
  INFO("pattern " << pattern[0] << "," << pattern[1] << "," << pattern[2] << "," << pattern[3]
                  << " bits " << bits << " stride " << s.stride
                  << (sizeof(T) == 1 ? " uint8" : " uint16"));
  compare(out, want, mode == demosaic_mode::bilinear ? "bilinear" : "superpixel");
}

}  // namespace

TEST_CASE("float conversions of simd/ops equal their scalar definitions and the generic fallback",
          "[polarization][simd]") {
  TRISTEREO_REQUIRE_CPU();
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  reference::rng r(3);
  for (int trial = 0; trial < 200; ++trial) {
    std::uint16_t w16[17];
    std::uint8_t w8[17];
    for (int i = 0; i < 17; ++i) {
      w16[i] = static_cast<std::uint16_t>(trial % 3 == 0 ? 0xFFFF - r.uniform(0, 3)
                                                         : r.uniform(0, 0xFFFF));
      w8[i] = static_cast<std::uint8_t>(r.next());
    }
    alignas(64) float got[16], gen[16];
    // unaligned on purpose: from element 1
    simd::load_as_float<A>(w16 + 1).store_aligned(got);
    simd::kernel::load_as_float<A>(w16 + 1, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n; ++i) {
      REQUIRE(got[i] == static_cast<float>(w16[i + 1]));
      REQUIRE(gen[i] == static_cast<float>(w16[i + 1]));
    }
    simd::load_as_float<A>(w8 + 1).store_aligned(got);
    simd::kernel::load_as_float<A>(w8 + 1, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n; ++i) {
      REQUIRE(got[i] == static_cast<float>(w8[i + 1]));
      REQUIRE(gen[i] == static_cast<float>(w8[i + 1]));
    }
    // store_as_u8: truncation and saturation, negative, fractional, large and NaN lanes
    alignas(64) float f[16];
    for (int i = 0; i < 16; ++i) {
      const int kind = r.uniform(0, 5);
      f[i] = kind == 0   ? static_cast<float>(r.uniform(-100000, 100000)) / 7.0f
             : kind == 1 ? static_cast<float>(r.uniform(0, 255)) + 0.5f
             : kind == 2 ? 255.999f
             : kind == 3 ? -0.75f
             : kind == 4 ? (trial % 2 ? std::numeric_limits<float>::quiet_NaN() : 1e9f)
                         : static_cast<float>(r.uniform(0, 300));
    }
    std::uint8_t b[17], bg[17];
    b[n] = bg[n] = 0x5A;
    const bf v = bf::load_aligned(f);
    simd::store_as_u8<A>(b, v);
    simd::kernel::store_as_u8<A>(bg, v, xsimd::generic{});
    for (int i = 0; i < n; ++i) {
      const int want =
          std::isnan(f[i]) || f[i] < 1.0f ? 0 : (f[i] >= 255.0f ? 255 : static_cast<int>(f[i]));
      INFO("lane " << i << " value " << f[i]);
      REQUIRE(b[i] == want);
      REQUIRE(bg[i] == want);
    }
    REQUIRE(b[n] == 0x5A);  // exactly lanes bytes are stored
    REQUIRE(bg[n] == 0x5A);
    // sqrt, min, max, floor of finite lanes: IEEE results (their generic kernel is xsimd's own,
    // the public op on sse2..avx2; on AVX-512 the public op is the maskz kernel)
    alignas(64) float g[16], o[4][16];
    for (int i = 0; i < 16; ++i) {
      f[i] = static_cast<float>(r.uniform(0, 2000000)) / 64.0f - 10000.0f;
      g[i] = static_cast<float>(r.uniform(0, 2000000)) / 64.0f - 10000.0f;
    }
    const bf x = bf::load_aligned(f), y = bf::load_aligned(g), ax = xsimd::abs(x);
    simd::sqrt<A>(ax).store_aligned(o[0]);
    simd::min<A>(x, y).store_aligned(o[1]);
    simd::max<A>(x, y).store_aligned(o[2]);
    simd::floor<A>(x).store_aligned(o[3]);
    for (int i = 0; i < n; ++i) {
      const float want[4] = {std::sqrt(std::fabs(f[i])), std::min(f[i], g[i]), std::max(f[i], g[i]),
                             std::floor(f[i])};
      for (int k = 0; k < 4; ++k) {
        INFO("op " << k << " lane " << i);
        REQUIRE(o[k][i] == want[k]);
      }
    }
  }
}

TEST_CASE("bilinear demosaicing equals the scalar reference at awkward sizes",
          "[polarization][demosaic]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 100;
  for (const auto& s : mosaic_sizes) {
    const bool big = s.w * s.h > 10000;
    for (const auto& pattern : patterns) {
      check_demosaic<std::uint16_t>(s, 12, pattern, demosaic_mode::bilinear, seed++);
      if (big) break;  // one pattern on the big image
      check_demosaic<std::uint16_t>(s, 16, pattern, demosaic_mode::bilinear, seed++);
      check_demosaic<std::uint8_t>(s, 8, pattern, demosaic_mode::bilinear, seed++);
      check_demosaic<std::uint16_t>(s, 10, pattern, demosaic_mode::bilinear, seed++);
    }
  }
}

TEST_CASE("superpixel demosaicing equals the scalar reference", "[polarization][demosaic]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 500;
  for (const auto& s : mosaic_sizes)
    for (const auto& pattern : patterns) {
      check_demosaic<std::uint16_t>(s, 12, pattern, demosaic_mode::superpixel, seed++);
      check_demosaic<std::uint8_t>(s, 8, pattern, demosaic_mode::superpixel, seed++);
      if (s.w * s.h > 10000) break;
    }
}

TEST_CASE("demosaicing is the same with threads", "[polarization][demosaic]") {
  TRISTEREO_REQUIRE_CPU();
  const int pattern[4] = {90, 45, 135, 0};
  const auto raw = random_mosaic<std::uint16_t>(130, 98, 130, 12, pattern, 9);
  mosaic_format f;
  image<float> a(130, 98), b(130, 98);
  polarization_images oa, ob;
  oa.aop = a.view();
  ob.aop = b.view();
  REQUIRE(demosaic<A>(raw.view, f, demosaic_mode::bilinear, oa).ok());
  thread_pool pool(3);
  REQUIRE(demosaic<A>(raw.view, f, demosaic_mode::bilinear, ob, pool).ok());
  long diff = 0;
  for (int y = 0; y < 98; ++y)
    for (int x = 0; x < 130; ++x) diff += !same_bits(a(x, y), b(x, y));
  CHECK(diff == 0);
}

TEST_CASE("Stokes, DoLP and AoP equal analytic values for synthetic polarizer intensities",
          "[polarization][stokes]") {
  TRISTEREO_REQUIRE_CPU();
  // I_phi = (S0 + S1 cos 2phi + S2 sin 2phi) / 2 with S1 = S0 DoLP cos 2AoP, S2 = S0 DoLP sin 2AoP
  const double s0s[] = {1000.0, 3000.0};
  const double dolps[] = {0.0, 0.05, 0.3, 0.7, 1.0};
  const double aops_deg[] = {-89.0, -60.0, -45.0, -10.0, 0.0, 22.5, 45.0, 77.0, 90.0};
  const int cases = 2 * 5 * 9;
  struct truth {
    double s0, dolp, aop;
  };
  std::vector<truth> t;
  image<float> in[4];
  for (auto& i : in) REQUIRE(i.resize(cases, 1).ok());
  // the same scenes as uniform 12-bit mosaics (default pattern), rounded to integers
  std::vector<std::vector<std::uint16_t>> mosaics;
  const int pattern[4] = {90, 45, 135, 0};
  for (double s0 : s0s)
    for (double dolp : dolps)
      for (double aop_deg : aops_deg) {
        const int c = static_cast<int>(t.size());
        const double aop = aop_deg * pi / 180.0;
        const double s1 = s0 * dolp * std::cos(2 * aop), s2 = s0 * dolp * std::sin(2 * aop);
        for (int k = 0; k < 4; ++k) {
          const double phi = k * 45.0 * pi / 180.0;
          in[k](c, 0) =
              static_cast<float>((s0 + s1 * std::cos(2 * phi) + s2 * std::sin(2 * phi)) / 2);
        }
        mosaics.emplace_back(6 * 4);
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 6; ++x) {
            const double phi = pattern[(y % 2) * 2 + x % 2] * pi / 180.0;
            mosaics.back()[static_cast<std::size_t>(y) * 6 + x] = static_cast<std::uint16_t>(
                std::lround((s0 + s1 * std::cos(2 * phi) + s2 * std::sin(2 * phi)) / 2));
          }
        t.push_back({s0, dolp, aop});
      }
  // AoP is defined modulo pi; +-90 degrees are the same angle
  auto angle_error = [](double a, double b) {
    double d = std::fmod(std::fabs(a - b), pi);
    return d > pi / 2 ? pi - d : d;
  };

  image<float> s0(cases, 1), dolp(cases, 1), aop(cases, 1);
  image<std::uint8_t> intensity(cases, 1);
  polarization_images out;
  out.s0 = s0.view();
  out.dolp = dolp.view();
  out.aop = aop.view();
  out.intensity = intensity.view();
  angle_images ai;
  for (int k = 0; k < 4; ++k) ai.angle[k] = in[k].view();
  REQUIRE(stokes<A>(ai, 12, out).ok());
  for (int c = 0; c < cases; ++c) {
    INFO("S0 " << t[c].s0 << " DoLP " << t[c].dolp << " AoP " << t[c].aop);
    CHECK(std::fabs(s0(c, 0) - t[c].s0) <= 1e-6 * t[c].s0);
    CHECK(std::fabs(dolp(c, 0) - t[c].dolp) <= 1e-5);
    if (t[c].dolp > 0) CHECK(angle_error(aop(c, 0), t[c].aop) <= 1e-4);
    CHECK(aop(c, 0) > -pi / 2 - 1e-6);
    CHECK(aop(c, 0) <= pi / 2 + 1e-6);
    // 8-bit intensity: the mean S0 / 2 from 12 to 8 bits, rounded
    CHECK(intensity(c, 0) == static_cast<int>(std::floor(t[c].s0 / 32 + 0.5)));
  }

  // through the mosaic: every pixel of a uniform mosaic sees the same four intensities, in both
  // modes and at the borders too
  mosaic_format f;
  for (demosaic_mode mode : {demosaic_mode::bilinear, demosaic_mode::superpixel})
    for (int c = 0; c < cases; ++c) {
      const int ow = demosaiced_width(6, mode), oh = demosaiced_height(4, mode);
      image<float> ms0(ow, oh), mdolp(ow, oh), maop(ow, oh);
      polarization_images mo;
      mo.s0 = ms0.view();
      mo.dolp = mdolp.view();
      mo.aop = maop.view();
      const image_view<const std::uint16_t> raw(mosaics[static_cast<std::size_t>(c)].data(), 6, 4,
                                                6);
      REQUIRE(demosaic<A>(raw, f, mode, mo).ok());
      const truth& e = t[static_cast<std::size_t>(c)];
      for (int y = 0; y < oh; ++y)
        for (int x = 0; x < ow; ++x) {
          INFO((mode == demosaic_mode::bilinear ? "bilinear" : "superpixel")
               << " S0 " << e.s0 << " DoLP " << e.dolp << " AoP " << e.aop << " at " << x << ","
               << y);
          // rounding the intensities moves S0 by <= 1 and (S1, S2) by <= sqrt(2)
          CHECK(std::fabs(ms0(x, y) - e.s0) <= 1.0);
          CHECK(std::fabs(mdolp(x, y) - e.dolp) <= 2.5 / e.s0);
          if (e.dolp > 0) CHECK(angle_error(maop(x, y), e.aop) <= 0.75 / (e.s0 * e.dolp));
        }
    }
}

TEST_CASE("bad mosaics and bad outputs get a clear status", "[polarization][errors]") {
  TRISTEREO_REQUIRE_CPU();
  const int pattern[4] = {90, 45, 135, 0};
  auto raw = random_mosaic<std::uint16_t>(8, 6, 8, 12, pattern, 1);
  image<float> s0(8, 6);
  polarization_images out;
  out.s0 = s0.view();
  mosaic_format f;
  const auto mode = demosaic_mode::bilinear;
  REQUIRE(demosaic<A>(raw.view, f, mode, out).ok());

  auto code = [&](image_view<const std::uint16_t> v, const mosaic_format& fm,
                  const polarization_images& o) {
    const status s = demosaic<A>(v, fm, mode, o);
    INFO(s.message());
    CHECK(s.message() != nullptr);
    return s.code();
  };
  // odd sizes
  image<float> s75(7, 6), s86(8, 5);
  polarization_images o75, o86;
  o75.s0 = s75.view();
  o86.s0 = s86.view();
  CHECK(code({raw.buf.data(), 7, 6, 8}, f, o75) == errc::bad_format);
  CHECK(code({raw.buf.data(), 8, 5, 8}, f, o86) == errc::bad_format);
  CHECK(demosaic<A>(image_view<const std::uint16_t>(raw.buf.data(), 8, 5, 8), f,
                    demosaic_mode::superpixel, o86)
            .code() == errc::bad_format);
  // empty, short stride
  CHECK(code({nullptr, 8, 6, 8}, f, out) == errc::empty_image);
  CHECK(code({raw.buf.data(), 0, 6, 8}, f, out) == errc::empty_image);
  CHECK(code({raw.buf.data(), 8, 6, 7}, f, out) == errc::bad_stride);
  // patterns that are not a permutation of 0, 45, 90, 135; bit depths out of range
  mosaic_format g = f;
  g.pattern = {{0, 0, 90, 135}};
  CHECK(code(raw.view, g, out) == errc::bad_parameter);
  g.pattern = {{0, 45, 90, 30}};
  CHECK(code(raw.view, g, out) == errc::bad_parameter);
  g.pattern = {{0, 45, 90, 180}};
  CHECK(code(raw.view, g, out) == errc::bad_parameter);
  g = f;
  g.bits = 7;
  CHECK(code(raw.view, g, out) == errc::bad_parameter);
  g.bits = 17;
  CHECK(code(raw.view, g, out) == errc::bad_parameter);
  // a sample beyond the bit depth, and nothing written
  for (int x = 0; x < 8; ++x) s0(x, 5) = sentinel;
  raw.buf[5 * 8 + 7] = 4096;
  CHECK(code(raw.view, f, out) == errc::bad_format);
  CHECK(s0(7, 5) == sentinel);
  CHECK(s0(0, 5) == sentinel);
  raw.buf[5 * 8 + 7] = 4095;
  CHECK(code(raw.view, f, out) == errc::ok);
  g = f;
  g.bits = 16;
  raw.buf[0] = 65535;
  CHECK(code(raw.view, g, out) == errc::ok);
  g.bits = 15;
  CHECK(code(raw.view, g, out) == errc::bad_format);
  // 8-bit samples need bits = 8
  std::vector<std::uint8_t> raw8(48, 200);
  const image_view<const std::uint8_t> v8(raw8.data(), 8, 6, 8);
  CHECK(demosaic<A>(v8, f, mode, out).code() == errc::bad_parameter);
  g.bits = 8;
  CHECK(demosaic<A>(v8, g, mode, out).ok());
  // outputs: none, a wrong size, a short stride
  raw.buf[0] = 0;
  CHECK(code(raw.view, f, polarization_images{}) == errc::bad_parameter);
  image<float> small(4, 3);
  polarization_images wrong;
  wrong.dolp = small.view();
  CHECK(code(raw.view, f, wrong) == errc::size_mismatch);
  CHECK(demosaic<A>(raw.view, f, demosaic_mode::superpixel, wrong)
            .ok());  // 4x3 is the superpixel size
  wrong.dolp = {s0.data(), 8, 6, 4};
  CHECK(code(raw.view, f, wrong) == errc::size_mismatch);
  // stokes(): angle outputs are its inputs
  angle_images ai;
  for (auto& a : ai.angle) a = s0.view();
  polarization_images with_angles;
  with_angles.angle[0] = small.view();
  CHECK(stokes<A>(ai, 12, with_angles).code() == errc::bad_parameter);
  CHECK(stokes<A>(ai, 20, out).code() == errc::bad_parameter);
  ai.angle[3] = small.view();
  CHECK(stokes<A>(ai, 12, out).code() == errc::size_mismatch);
}
