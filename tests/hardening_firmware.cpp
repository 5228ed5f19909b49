// Firmware build (issue 9): the umbrella header and every pipeline compiled with -fno-exceptions
// -fno-rtti (tests/hardening.cmake), running in static memory where the pipeline allows it (the
// binocular and trinocular matchers take a caller block; the polarized pipeline allocates its
// own, once, at construction). No test framework: it returns non-zero on a wrong answer.
#include <cmath>
#include <cstdio>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/io/pfm.hpp>
#include <tristereo/io/pgm.hpp>
#include <tristereo/tristereo.hpp>

#if defined(__cpp_exceptions) || defined(__EXCEPTIONS)
#error "this test must be compiled with -fno-exceptions"
#endif
#if defined(__cpp_rtti) || defined(__GXX_RTTI)
#error "this test must be compiled with -fno-rtti"
#endif

namespace {

constexpr int width = 96, height = 64, shift = 6;
alignas(64) std::byte memory[1 << 22];
std::uint8_t base[height][width], right[height][width], top[height][width];
std::uint16_t raw[height][width];
float disparity[height][width];

int texture(int u, int v) {
  return (u * 37 + v * 91 + (u * u * v) % 61) % 251;
}

// Share of the inner pixels within half a pixel of the true disparity.
double right_share() {
  long good = 0, total = 0;
  for (int y = 6; y < height - 12; ++y)
    for (int x = 24; x < width - 6; ++x, ++total) good += std::fabs(disparity[y][x] - shift) < 0.5f;
  return static_cast<double>(good) / static_cast<double>(total);
}

int check(const char* name, const tristereo::status& s, double share, double least = 0.9) {
  if (!s) {
    std::printf("%s: %s\n", name, s.message());
    return 1;
  }
  std::printf("firmware: %s: %.1f %% at disparity %d\n", name, 100.0 * share, shift);
  return share >= least ? 0 : 1;
}

}  // namespace

int main() {
  using namespace tristereo;
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      base[y][x] = static_cast<std::uint8_t>(texture(x, y));
      right[y][x] = static_cast<std::uint8_t>(texture(x + shift, y));
      top[y][x] = static_cast<std::uint8_t>(texture(x, y - shift));
      raw[y][x] = static_cast<std::uint16_t>(texture(x, y) *
                                             16);  // unpolarized: every filter sees the same
    }
  const image_view<const std::uint8_t> b(&base[0][0], width, height),
      r(&right[0][0], width, height), t(&top[0][0], width, height);
  const image_view<float> out(&disparity[0][0], width, height);
  matcher_parameters p;
  p.disparities = 16;
  int failures = 0;

  // (each result is checked after its compute(): argument evaluation order is unspecified)
  {
    using matcher = binocular<census_9x7, sgm<8>, levels<3>>;
    const std::size_t need = matcher::required_bytes(width, height, p);
    if (need == 0 || need > sizeof memory)
      return std::printf("binocular needs %zu bytes\n", need), 1;
    matcher m(width, height, p, memory, sizeof memory);
    status s = m.state() ? m.compute(b, r, out) : m.state();
    failures += check("binocular in static memory", s, right_share());
    thread_pool pool(3);
    s = m.compute(b, r, out, pool);
    failures += check("binocular on a thread pool", s, right_share());
  }
  {
    using matcher = trinocular<census_7x7, sgm<4>, levels<2>>;
    const std::size_t need = matcher::required_bytes(width, height, p);
    if (need == 0 || need > sizeof memory)
      return std::printf("trinocular needs %zu bytes\n", need), 1;
    matcher m(width, height, p, memory, sizeof memory);
    const status s = m.state() ? m.compute(b, r, t, out) : m.state();
    failures += check("trinocular in static memory", s, right_share());
  }
  {
    polarized_parameters pp;
    pp.matcher = p;
    pp.mosaic.bits = 12;
    const image_view<const std::uint16_t> mosaic(&raw[0][0], width, height);
    polarized<binocular<>> m(width, height, pp);
    status s = m.state() ? m.compute(mosaic, r, out) : m.state();
    failures += check("polarized binocular", s, right_share());
    polarized<trinocular<>> n(width, height, pp);
    s = n.state() ? n.compute(mosaic, r, t, out) : n.state();
    failures += check("polarized trinocular", s, right_share());
  }
  // the stages on their own
  {
    census_image c;
    image<std::uint8_t> scratch(width + 8, height);
    const status s = c.resize<census_9x7>(width, height);
    failures += !(s && census_transform<census_9x7>(b, c.view(), scratch.view()).ok());
  }
  std::printf("firmware: %s\n", failures == 0 ? "all pipelines ran" : "FAILED");
  return failures == 0 ? 0 : 1;
}
