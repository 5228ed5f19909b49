// The wire stages (DESIGN.md step 7) on the arch this program is compiled for (wires_sse4_2,
// wires_avx2, ...): Sobel bit for bit against the scalar reference at awkward sizes, Canny
// against its reference and on analytic images, the ridge detector against its double
// reference and on synthetic wires over textures, the wire regions and their errors.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/wires.hpp"

using namespace tristereo;
using A = test_arch;
namespace rw = reference::wires;

namespace {

constexpr double pi = 3.14159265358979323846;

struct size_case {
  int w, h;
  std::ptrdiff_t stride;
};
const size_case sizes[] = {{1, 1, 1},    {2, 1, 2},    {1, 9, 1},      {7, 3, 7},
                           {33, 17, 40}, {97, 5, 101}, {631, 479, 640}};

// An int16 image in a buffer whose padding (past the width, and one row after) holds a marker.
struct guarded16 {
  static constexpr std::int16_t marker = 0x5A5A;
  int w, h;
  std::ptrdiff_t stride;
  std::vector<std::int16_t> data;
  guarded16(int w_, int h_, std::ptrdiff_t stride_)
      : w(w_), h(h_), stride(stride_), data(static_cast<std::size_t>(stride_) * (h_ + 1), marker) {}
  image_view<std::int16_t> view() { return {data.data(), w, h, stride}; }
  bool padding_intact() const {
    for (int y = 0; y <= h; ++y)
      for (std::ptrdiff_t x = y < h ? w : 0; x < stride; ++x)
        if (data[static_cast<std::size_t>(y * stride + x)] != marker) return false;
    return true;
  }
};

// A binary image of 0 and 255: the largest gradients.
image_view<std::uint8_t> binary_image(std::vector<std::uint8_t>& storage, int w, int h,
                                      std::ptrdiff_t stride, std::uint64_t seed) {
  auto img = reference::random_image(storage, w, h, stride, seed, 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) img(x, y) = img(x, y) ? 255 : 0;
  return img;
}

void check_sobel(image_view<const std::uint8_t> img) {
  const int w = img.width, h = img.height;
  guarded16 gh(w, h, w + 3), gv(w, h, w + 1);
  std::vector<std::byte> scratch(sobel_scratch_bytes(w));
  REQUIRE(sobel<A>(img, gh.view(), gv.view(), scratch.data(), scratch.size()).ok());
  const auto ref = rw::sobel(img);
  image<std::uint16_t> mag(w, h);
  image<std::uint8_t> dir(w, h);
  REQUIRE(gradient_magnitude<A>(gh.view(), gv.view(), mag.view()).ok());
  REQUIRE(gradient_direction<A>(gh.view(), gv.view(), dir.view()).ok());
  long mismatches = 0, mag_mismatches = 0, dir_mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      mismatches += gh.view()(x, y) != ref.H(x, y) || gv.view()(x, y) != ref.V(x, y);
      mag_mismatches += mag(x, y) != std::abs(ref.H(x, y)) + std::abs(ref.V(x, y));
      dir_mismatches += dir(x, y) != rw::direction(ref.H(x, y), ref.V(x, y));
    }
  INFO(w << "x" << h << " stride " << img.stride);
  CHECK(mismatches == 0);
  CHECK(mag_mismatches == 0);
  CHECK(dir_mismatches == 0);
  CHECK(gh.padding_intact());
  CHECK(gv.padding_intact());
}

// A disc of radius r around (cx, cy), `inside` on `outside`, antialiased (4 x 4 subsamples).
rw::canvas disc(int w, int h, double cx, double cy, double r, double inside, double outside) {
  rw::canvas c(w, h, outside);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const double dx = x - 0.375 + 0.25 * i - cx, dy = y - 0.375 + 0.25 * j - cy;
          in += dx * dx + dy * dy <= r * r;
        }
      c.at(x, y) = outside + (inside - outside) * in / 16.0;
    }
  return c;
}

// Half plane a x + b y + c >= 0 at `bright`, the rest at `dark`, antialiased.
rw::canvas step(int w, int h, double a, double b, double c0, double bright, double dark) {
  rw::canvas c(w, h, dark);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
          in += a * (x - 0.375 + 0.25 * i) + b * (y - 0.375 + 0.25 * j) + c0 >= 0;
      c.at(x, y) = dark + (bright - dark) * in / 16.0;
    }
  return c;
}

std::vector<std::uint8_t> canny_edges(const image<std::uint8_t>& img, int low, int high) {
  canny<A> c(img.width(), img.height(), {low, high});
  REQUIRE(c.state().ok());
  image<std::uint8_t> edges(img.width(), img.height());
  REQUIRE(c.compute(img.view(), edges.view()).ok());
  std::vector<std::uint8_t> out(static_cast<std::size_t>(img.width()) * img.height());
  for (int y = 0; y < img.height(); ++y)
    for (int x = 0; x < img.width(); ++x)
      out[static_cast<std::size_t>(y) * img.width() + x] = edges(x, y);
  return out;
}

long count_nonzero(const std::vector<std::uint8_t>& v) {
  return static_cast<long>(
      std::count_if(v.begin(), v.end(), [](std::uint8_t e) { return e != 0; }));
}

}  // namespace

// ---------------------------------------------------------------- simd additions

TEST_CASE("float min, max and sqrt equal their scalar definitions and the generic fallback",
          "[simd]") {
  TRISTEREO_REQUIRE_CPU();
  using bf = simd::batch<float, A>;
  constexpr int n = static_cast<int>(simd::lanes<float, A>());
  // the generic fallback is xsimd's own operation, the very one that trips GCC 12 on AVX-512:
  // it is checked on the other arches
  constexpr bool check_generic = !std::is_base_of<xsimd::avx512f, A>::value;
  reference::rng r(3);
  for (int trial = 0; trial < 100; ++trial) {
    alignas(64) float a[16], b[16], got[16];
    for (int i = 0; i < n; ++i) {
      a[i] = static_cast<float>(r.uniform(-100000, 100000)) / 100.0f;
      b[i] =
          i % 3 == 0 ? a[i] : static_cast<float>(r.uniform(-100000, 100000)) / 100.0f;  // ties too
    }
    const bf va = bf::load_aligned(a), vb = bf::load_aligned(b), va2 = xsimd::abs(va);
    simd::min_f32<A>(va, vb).store_aligned(got);
    for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::min(a[i], b[i]));
    simd::max_f32<A>(va, vb).store_aligned(got);
    for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::max(a[i], b[i]));
    simd::sqrt_f32<A>(va2).store_aligned(got);
    for (int i = 0; i < n; ++i)
      REQUIRE(got[i] == std::sqrt(std::abs(a[i])));  // IEEE square roots are exact
    if constexpr (check_generic) {
      simd::kernel::min_f32<A>(va, vb, xsimd::generic{}).store_aligned(got);
      for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::min(a[i], b[i]));
      simd::kernel::max_f32<A>(va, vb, xsimd::generic{}).store_aligned(got);
      for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::max(a[i], b[i]));
      simd::kernel::sqrt_f32<A>(va2, xsimd::generic{}).store_aligned(got);
      for (int i = 0; i < n; ++i) REQUIRE(got[i] == std::sqrt(std::abs(a[i])));
    }
  }
}

// ---------------------------------------------------------------- Sobel

TEST_CASE("Sobel, magnitude and direction equal the scalar reference at awkward sizes", "[sobel]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 21;
  for (const auto& s : sizes) {
    std::vector<std::uint8_t> storage;
    check_sobel(reference::random_image(storage, s.w, s.h, s.stride, seed++));
    check_sobel(binary_image(storage, s.w, s.h, s.stride, seed++));  // |H|, |V| up to 1020
  }
  // smooth content: every direction bin, gradients near the 22.5 degree borders
  const auto smooth = rw::smooth_noise(131, 67, 5, 2.0, 50, 128).image();
  check_sobel(smooth.view());
}

TEST_CASE("Sobel reports bad arguments", "[sobel]") {
  image<std::uint8_t> img(10, 8);
  image<std::int16_t> h(10, 8), v(10, 8), small(9, 8);
  std::vector<std::byte> scratch(sobel_scratch_bytes(10));
  CHECK(sobel<A>(img.view(), h.view(), small.view(), scratch.data(), scratch.size()).code() ==
        errc::size_mismatch);
  CHECK(sobel<A>(img.view(), h.view(), v.view(), scratch.data(), scratch.size() - 1).code() ==
        errc::bad_parameter);
  CHECK(
      sobel<A>(image_view<const std::uint8_t>{}, h.view(), v.view(), scratch.data(), scratch.size())
          .code() == errc::empty_image);
}

// ---------------------------------------------------------------- Canny

TEST_CASE("Canny equals the scalar reference", "[canny]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 300;
  const int thresholds[][2] = {{40, 100}, {0, 0}, {10, 400}, {2040, 2040}, {150, 150}};
  for (const auto& s : {size_case{1, 1, 1}, size_case{7, 3, 7}, size_case{33, 17, 40},
                        size_case{160, 120, 160}, size_case{631, 479, 640}}) {
    // smooth noise: edges of every direction, plateaus, junctions and weak chains
    const auto content = rw::smooth_noise(s.w, s.h, seed++, 1.5, 40, 128).image();
    std::vector<std::uint8_t> storage(static_cast<std::size_t>(s.stride) * s.h);
    image_view<std::uint8_t> img(storage.data(), s.w, s.h, s.stride);
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x) img(x, y) = content(x, y);
    const auto grad = rw::sobel(img);
    for (const auto& t : thresholds) {
      canny<A> c(s.w, s.h, {t[0], t[1]});
      REQUIRE(c.state().ok());
      image<std::uint8_t> edges(s.w, s.h), from_gradients(s.w, s.h);
      REQUIRE(c.compute(img, edges.view()).ok());
      // the entry point for gradients the caller has (strided, as another stage would hold them)
      guarded16 gh(s.w, s.h, s.w + 5), gv(s.w, s.h, s.w + 2);
      std::vector<std::byte> scratch(sobel_scratch_bytes(s.w));
      REQUIRE(sobel<A>(img, gh.view(), gv.view(), scratch.data(), scratch.size()).ok());
      REQUIRE(c.compute(image_view<const std::int16_t>(gh.view()),
                        image_view<const std::int16_t>(gv.view()), from_gradients.view())
                  .ok());
      const auto expected = rw::canny(grad, t[0], t[1]);
      long mismatches = 0, mismatches_g = 0, kept_h = 0, edge_count = 0;
      for (int y = 0; y < s.h; ++y)
        for (int x = 0; x < s.w; ++x) {
          const std::uint8_t e = expected[static_cast<std::size_t>(y) * s.w + x];
          mismatches += edges(x, y) != e;
          mismatches_g += from_gradients(x, y) != e;
          kept_h += c.horizontal()(x, y) == grad.H(x, y) && c.vertical()(x, y) == grad.V(x, y);
          edge_count += e != 0;
        }
      INFO(s.w << "x" << s.h << " low " << t[0] << " high " << t[1] << ", " << edge_count
               << " edge pixels");
      CHECK(mismatches == 0);
      CHECK(mismatches_g == 0);
      CHECK(kept_h ==
            static_cast<long>(s.w) * s.h);  // horizontal() / vertical(): the image's Sobel
      if (s.w >= 33 && t[1] <= 400) CHECK(edge_count > 0);  // the comparison saw edges
    }
    // the same object, new thresholds
    canny<A> c(s.w, s.h);
    REQUIRE(c.set_thresholds(10, 400).ok());
    image<std::uint8_t> edges(s.w, s.h);
    REQUIRE(c.compute(img, edges.view()).ok());
    const auto expected = rw::canny(grad, 10, 400);
    long mismatches = 0;
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x)
        mismatches += edges(x, y) != expected[static_cast<std::size_t>(y) * s.w + x];
    CHECK(mismatches == 0);
  }
}

TEST_CASE("Canny: a bright disc gives a closed one-pixel-wide contour at its radius", "[canny]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 81, h = 77;
  for (const double r : {6.5, 20.5, 31.2}) {
    const double cx = 40.3, cy = 37.6;
    const auto img = disc(w, h, cx, cy, r, 200, 60).image();
    const auto e = canny_edges(img, 40, 100);
    auto edge = [&](int x, int y) { return e[static_cast<std::size_t>(y) * w + x] != 0; };
    INFO("radius " << r);
    // at the right radius
    double sum = 0;
    long n = 0, off = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (edge(x, y)) {
          const double d = std::hypot(x - cx, y - cy);
          sum += d;
          ++n;
          off += std::abs(d - r) > 1.0;
        }
    REQUIRE(n > 0);
    CHECK(off == 0);
    CHECK(std::abs(sum / n - r) < 0.6);
    CHECK(n >= static_cast<long>(
                   4 * r * std::sqrt(2.0)));  // at least an 8-connected circle's worth of pixels
    // closed: the inside cannot reach the image border through 4-connected non-edge pixels
    std::vector<std::uint8_t> seen(static_cast<std::size_t>(w) * h, 0);
    std::vector<int> todo{static_cast<int>(std::lround(cy)) * w +
                          static_cast<int>(std::lround(cx))};
    bool leaked = false;
    while (!todo.empty()) {
      const int p = todo.back();
      todo.pop_back();
      const int x = p % w, y = p / w;
      if (seen[static_cast<std::size_t>(p)] || edge(x, y)) continue;
      seen[static_cast<std::size_t>(p)] = 1;
      if (x == 0 || y == 0 || x == w - 1 || y == h - 1) leaked = true;
      if (x > 0) todo.push_back(p - 1);
      if (x < w - 1) todo.push_back(p + 1);
      if (y > 0) todo.push_back(p - w);
      if (y < h - 1) todo.push_back(p + w);
    }
    CHECK_FALSE(leaked);
    // one pixel wide: no 2 x 2 block of edges, and the contour links into a single closed chain
    long blocks = 0;
    for (int y = 0; y + 1 < h; ++y)
      for (int x = 0; x + 1 < w; ++x)
        blocks += edge(x, y) && edge(x + 1, y) && edge(x, y + 1) && edge(x + 1, y + 1);
    CHECK(blocks == 0);
    edge_chains chains(w, h, {1});
    REQUIRE(chains.compute(image_view<const std::uint8_t>(e.data(), w, h)).ok());
    CHECK(chains.chain_count() == 1);
    if (chains.chain_count() == 1) {
      CHECK(chains.chain(0).closed);
      CHECK(chains.chain(0).length == n);
    }
  }
}

TEST_CASE("Canny: a step edge gives a single straight line", "[canny]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 64, h = 48;
  {
    // vertical step between columns 31 and 32: one edge per row, all in one column
    const auto img = step(w, h, 1, 0, -31.5, 180, 60).image();
    const auto e = canny_edges(img, 40, 100);
    int column = -1;
    bool one_per_row = true, same_column = true;
    for (int y = 0; y < h; ++y) {
      int count = 0;
      for (int x = 0; x < w; ++x)
        if (e[static_cast<std::size_t>(y) * w + x]) {
          ++count;
          if (column < 0) column = x;
          same_column = same_column && x == column;
        }
      one_per_row = one_per_row && count == 1;
    }
    CHECK(one_per_row);
    CHECK(same_column);
    CHECK((column == 31 || column == 32));
  }
  {
    // horizontal, dark side below
    const auto img = step(w, h, 0, -1, 20.5, 170, 40).image();
    const auto e = canny_edges(img, 40, 100);
    for (int x = 0; x < w; ++x) {
      int count = 0;
      for (int y = 0; y < h; ++y) count += e[static_cast<std::size_t>(y) * w + x] != 0;
      CHECK(count == 1);
    }
  }
  {
    // oblique (30 degrees): a single chain along the line, every pixel within a pixel of it
    const double a = std::sin(pi / 6), b = -std::cos(pi / 6), c0 = 22.0 - a * 32.0;
    const auto img = step(w, h, a, b, c0, 190, 50).image();
    const auto e = canny_edges(img, 40, 100);
    long far = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (e[static_cast<std::size_t>(y) * w + x]) far += std::abs(a * x + b * y + c0) > 1.0;
    CHECK(far == 0);
    edge_chains chains(w, h, {1});
    REQUIRE(chains.compute(image_view<const std::uint8_t>(e.data(), w, h)).ok());
    REQUIRE(chains.chain_count() == 1);
    CHECK(chains.chain(0).length == count_nonzero(e));
    CHECK(chains.chain(0).length >= w - 2);  // it spans the image
  }
}

TEST_CASE("Canny: noise below the low threshold gives no edges", "[canny]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 97, h = 61;
  // values in [100, 106]: |H| + |V| <= 8 x 6 = 48 <= low
  std::vector<std::uint8_t> storage;
  auto quiet = reference::random_image(storage, w, h, w, 17, 7);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) quiet(x, y) = static_cast<std::uint8_t>(quiet(x, y) + 100);
  canny<A> c(w, h, {48, 100});
  image<std::uint8_t> edges(w, h);
  REQUIRE(c.compute(quiet, edges.view()).ok());
  long n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) n += edges(x, y) != 0;
  CHECK(n == 0);
  // the control: stronger noise, same thresholds, does give edges
  auto loud = reference::random_image(storage, w, h, w, 17, 60);
  REQUIRE(c.compute(loud, edges.view()).ok());
  n = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) n += edges(x, y) != 0;
  CHECK(n > 0);
}

TEST_CASE("Canny reports bad parameters and sizes", "[canny]") {
  CHECK(canny<A>(10, 10, {-1, 10}).state().code() == errc::bad_parameter);
  CHECK(canny<A>(10, 10, {50, 40}).state().code() == errc::bad_parameter);
  CHECK(canny<A>(10, 10, {50, 2041}).state().code() == errc::bad_parameter);
  CHECK(canny<A>(0, 10).state().code() == errc::empty_image);
  canny<A> c(10, 10);
  REQUIRE(c.state().ok());
  CHECK(c.set_thresholds(20, 10).code() == errc::bad_parameter);
  image<std::uint8_t> img(11, 10), edges(10, 10);
  CHECK(c.compute(img.view(), edges.view()).code() == errc::size_mismatch);
  // caller memory
  const std::size_t bytes = canny<A>::required_bytes(10, 10);
  REQUIRE(bytes > 0);
  aligned_buffer memory(bytes);
  canny<A> placed(10, 10, {}, memory.data(), bytes);
  CHECK(placed.state().ok());
  canny<A> too_small(10, 10, {}, memory.data(), bytes - 64);
  CHECK(too_small.state().code() == errc::out_of_memory);
}

// ---------------------------------------------------------------- ridge detector

namespace {

constexpr int rw_w = 160, rw_h = 120;

rw::canvas smooth_texture(std::uint64_t seed) {
  return rw::smooth_noise(rw_w, rw_h, seed, 3.0, 10, 128);
}
rw::canvas brick_texture(std::uint64_t seed) {
  return rw::bricks(rw_w, rw_h, seed, 36, 14, 105, 150);
}

// The share of positions along a line (sampled every pixel in x, 8 px from the left and right
// borders) where the probability within half a pixel of the centre line exceeds 0.5.
template <class Centre>
double share_along(const image<float>& p, Centre&& centre_y) {
  int ok = 0, n = 0;
  for (int x = 8; x < rw_w - 8; ++x, ++n) {
    const double cy = centre_y(x);
    float best = 0;
    for (int y = static_cast<int>(std::floor(cy - 0.5)); y <= static_cast<int>(std::ceil(cy + 0.5));
         ++y)
      if (y >= 0 && y < rw_h) best = std::max(best, p(x, y));
    ok += best > 0.5f;
  }
  return static_cast<double>(ok) / n;
}

}  // namespace

TEST_CASE("ridge detector equals its double reference", "[ridge]") {
  TRISTEREO_REQUIRE_CPU();
  ridge_parameters defaults;
  ridge_parameters bright = defaults, plain = defaults, few = defaults;
  bright.polarity = ridge_polarity::bright;
  plain.guard_scale = 0;
  plain.coherence_sigma = 0;
  plain.polarity = ridge_polarity::dark;
  few.scale_count = 2;
  few.scales[0] = 1.2f;
  few.scales[1] = 2.5f;
  few.guard_scale = 6.0f;
  few.coherence_sigma = 1.5f;
  few.midpoint = 3.0f;
  few.softness = 2.5f;
  struct run {
    int w, h;
    const ridge_parameters* p;
  };
  std::uint64_t seed = 40;
  for (const run& r :
       {run{97, 61, &defaults}, run{97, 61, &bright}, run{97, 61, &plain}, run{97, 61, &few},
        run{1, 1, &defaults}, run{7, 3, &defaults}, run{33, 40, &few}}) {
    rw::canvas c = rw::smooth_noise(r.w, r.h, seed++, 2.0, 10, 128);
    rw::draw_line(c, -3, 0.3 * r.h, r.w + 3, 0.7 * r.h, 1.5, 45);
    rw::draw_sag(c, 0, r.w, 0.2 * r.h, 0.3 * r.h, 2.0, -45);
    const auto img = c.image();
    // the image through a strided view
    std::vector<std::uint8_t> storage(static_cast<std::size_t>(r.w + 3) * r.h);
    image_view<std::uint8_t> strided(storage.data(), r.w, r.h, r.w + 3);
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x) strided(x, y) = img(x, y);
    ridge_detector<A> det(r.w, r.h, *r.p);
    REQUIRE(det.state().ok());
    image<float> p(r.w, r.h);
    REQUIRE(det.compute(strided, p.view()).ok());
    const auto ref = rw::ridge(img.view(), *r.p);
    long off_p = 0, off_r = 0, outside = 0, seen = 0;
    double worst_p = 0;
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * r.w + x;
        const double dp = std::abs(p(x, y) - ref.probability[k]);
        worst_p = std::max(worst_p, dp);
        off_p += dp > 0.01;
        off_r += std::abs(det.response()(x, y) - ref.response[k]) > 0.02 + 1e-3 * ref.response[k];
        outside += !(p(x, y) >= 0.0f && p(x, y) <= 1.0f);
        seen += ref.response[k] > 1.0;
      }
    INFO(r.w << "x" << r.h << " worst |dp| " << worst_p << ", " << off_p << " pixels off in p, "
             << off_r << " in R");
    // float against double: a handful of pixels may sit on a bin border or a scale tie
    CHECK(off_p <= static_cast<long>(r.w) * r.h / 500);
    CHECK(off_r <= static_cast<long>(r.w) * r.h / 500);
    CHECK(outside == 0);
    if (r.w * r.h > 1000) CHECK(seen > 50);  // the comparison covered responses, not only zeros
  }
}

TEST_CASE("ridge detector: lines of width 1, 2 and 4 px over textures", "[ridge]") {
  TRISTEREO_REQUIRE_CPU();
  ridge_detector<A> det(rw_w, rw_h);
  REQUIRE(det.state().ok());
  image<float> p(rw_w, rw_h);
  const double t30 = std::tan(pi / 6);
  double sum = 0, worst = 1;
  int cases = 0;
  for (double width : {1.0, 2.0, 4.0})
    for (double contrast : {50.0, -50.0})
      for (int shape = 0; shape < 3; ++shape)
        for (int texture = 0; texture < 2; ++texture) {
          rw::canvas c = texture == 0 ? smooth_texture(7 + shape) : brick_texture(7 + shape);
          if (shape == 0) rw::draw_line(c, -5, 60.3, rw_w + 5, 60.3, width, contrast);
          if (shape == 1)
            rw::draw_line(c, -5, 20 - 5 * t30, rw_w + 5, 20 + (rw_w + 5) * t30, width, contrast);
          if (shape == 2) rw::draw_sag(c, 0, rw_w, 30, 40, width, contrast);
          const auto img = c.image();
          REQUIRE(det.compute(img.view(), p.view()).ok());
          const double share = share_along(p, [&](int x) {
            return shape == 0 ? 60.3 : shape == 1 ? 20 + x * t30 : rw::sag_y(x, 0, rw_w, 30, 40);
          });
          INFO("width " << width << (contrast > 0 ? " bright " : " dark ")
                        << (shape == 0   ? "horizontal"
                            : shape == 1 ? "oblique 30"
                                         : "sagging")
                        << " over " << (texture == 0 ? "smooth noise" : "bricks") << ": "
                        << 100 * share << "% along the line");
          // gaps only where the texture crosses the wire with an edge stronger than the wire
          CHECK(share >= 0.85);
          sum += share;
          worst = std::min(worst, share);
          ++cases;
        }
  INFO("mean " << 100 * sum / cases << "%, worst " << 100 * worst << "%");
  CHECK(sum / cases >= 0.97);
  // on a flat background every pixel of the wire's centre is found
  for (double width : {1.0, 2.0, 4.0})
    for (double contrast : {30.0, -30.0}) {
      rw::canvas c(rw_w, rw_h, 128);
      rw::draw_sag(c, 0, rw_w, 30, 40, width, contrast);
      const auto img = c.image();
      REQUIRE(det.compute(img.view(), p.view()).ok());
      INFO("width " << width << " contrast " << contrast << " on flat grey");
      CHECK(share_along(p, [&](int x) { return rw::sag_y(x, 0, rw_w, 30, 40); }) == 1.0);
    }
}

TEST_CASE("ridge detector: low on textured backgrounds without lines, nothing on edges",
          "[ridge]") {
  TRISTEREO_REQUIRE_CPU();
  ridge_detector<A> det(rw_w, rw_h);
  image<float> p(rw_w, rw_h);
  auto shares = [&](const image<std::uint8_t>& img, double& over02, double& over05) {
    REQUIRE(det.compute(img.view(), p.view()).ok());
    long a = 0, b = 0;
    for (int y = 0; y < rw_h; ++y)
      for (int x = 0; x < rw_w; ++x) {
        a += p(x, y) >= 0.2f;
        b += p(x, y) > 0.5f;
      }
    over02 = static_cast<double>(a) / (rw_w * rw_h);
    over05 = static_cast<double>(b) / (rw_w * rw_h);
  };
  for (std::uint64_t seed = 1; seed <= 3; ++seed)
    for (int texture = 0; texture < 2; ++texture) {
      double over02, over05;
      shares((texture == 0 ? smooth_texture(seed) : brick_texture(seed)).image(), over02, over05);
      INFO((texture == 0 ? "smooth noise" : "bricks") << " seed " << seed << ": " << 100 * over02
                                                      << "% >= 0.2, " << 100 * over05 << "% > 0.5");
      CHECK(over02 <= 0.05);
      CHECK(over05 <= 0.02);
    }
  // flat grey, and strong step edges (the two-sided check): nothing
  double over02, over05;
  shares(rw::canvas(rw_w, rw_h, 90).image(), over02, over05);
  CHECK(over02 == 0);
  shares(step(rw_w, rw_h, 0.5, -0.866, 10, 230, 20).image(), over02, over05);
  CHECK(over02 == 0);
  shares(disc(rw_w, rw_h, 80.5, 60.2, 30, 30, 220).image(), over02, over05);
  CHECK(over02 == 0);
  // a band 10 px wide is no wire (the width guard); the same band 3 px wide is
  rw::canvas band(rw_w, rw_h, 100);
  rw::draw_line(band, -5, 60.5, rw_w + 5, 60.5, 10, 60);
  shares(band.image(), over02, over05);
  CHECK(over02 == 0);
  rw::canvas thin(rw_w, rw_h, 100);
  rw::draw_line(thin, -5, 60.5, rw_w + 5, 60.5, 3, 60);
  shares(thin.image(), over02, over05);
  CHECK(over05 > 0.01);
}

TEST_CASE("ridge detector: uint8 output, polarity, caller memory and bad parameters", "[ridge]") {
  TRISTEREO_REQUIRE_CPU();
  rw::canvas c = smooth_texture(3);
  rw::draw_line(c, -5, 30.4, rw_w + 5, 50, 2, 50);   // bright
  rw::draw_line(c, -5, 90.6, rw_w + 5, 70, 2, -50);  // dark
  const auto img = c.image();
  ridge_detector<A> det(rw_w, rw_h);
  image<float> p(rw_w, rw_h);
  image<std::uint8_t> p8(rw_w, rw_h);
  REQUIRE(det.compute(img.view(), p.view()).ok());
  REQUIRE(det.compute(img.view(), p8.view()).ok());
  long off = 0;
  for (int y = 0; y < rw_h; ++y)
    for (int x = 0; x < rw_w; ++x) off += std::abs(p8(x, y) - std::lround(p(x, y) * 255.0f)) > 0;
  CHECK(off == 0);
  // polarity: the bright detector misses the dark wire and keeps the bright one
  ridge_parameters bp;
  bp.polarity = ridge_polarity::bright;
  ridge_detector<A> bright(rw_w, rw_h, bp);
  image<float> pb(rw_w, rw_h);
  REQUIRE(bright.compute(img.view(), pb.view()).ok());
  auto at_line = [&](const image<float>& q, double y0, double y1) {
    return share_along(q, [&](int x) { return y0 + (y1 - y0) * (x + 5) / (rw_w + 10.0); });
  };
  CHECK(at_line(p, 30.4, 50) >= 0.9);
  CHECK(at_line(p, 90.6, 70) >= 0.9);
  CHECK(at_line(pb, 30.4, 50) >= 0.9);
  CHECK(at_line(pb, 90.6, 70) <= 0.1);
  // caller memory gives the same result
  const std::size_t bytes = ridge_detector<A>::required_bytes(rw_w, rw_h);
  REQUIRE(bytes > 0);
  aligned_buffer memory(bytes);
  ridge_detector<A> placed(rw_w, rw_h, {}, memory.data(), bytes);
  REQUIRE(placed.state().ok());
  image<float> pp(rw_w, rw_h);
  REQUIRE(placed.compute(img.view(), pp.view()).ok());
  long diff = 0;
  for (int y = 0; y < rw_h; ++y)
    for (int x = 0; x < rw_w; ++x) diff += pp(x, y) != p(x, y);
  CHECK(diff == 0);
  CHECK(ridge_detector<A>(rw_w, rw_h, {}, memory.data(), bytes - 64).state().code() ==
        errc::out_of_memory);
  // bands of rows on threads: the same bits
  thread_pool pool(4);
  image<float> pt(rw_w, rw_h);
  REQUIRE(det.compute(img.view(), pt.view(), pool).ok());
  diff = 0;
  for (int y = 0; y < rw_h; ++y)
    for (int x = 0; x < rw_w; ++x) diff += pt(x, y) != p(x, y);
  CHECK(diff == 0);
  // bad parameters
  auto bad = [](auto change) {
    ridge_parameters q;
    change(q);
    return ridge_detector<A>::validate(50, 40, q).code();
  };
  CHECK(bad([](ridge_parameters& q) { q.scale_count = 0; }) == errc::bad_parameter);
  CHECK(bad([](ridge_parameters& q) { q.scales[1] = 0.6f; }) ==
        errc::bad_parameter);  // not increasing
  CHECK(bad([](ridge_parameters& q) { q.scales[0] = 0.3f; }) == errc::bad_parameter);
  CHECK(bad([](ridge_parameters& q) { q.guard_scale = 2.5f; }) ==
        errc::bad_parameter);  // below the last scale
  CHECK(bad([](ridge_parameters& q) { q.softness = 0; }) == errc::bad_parameter);
  CHECK(bad([](ridge_parameters& q) { q.midpoint = std::numeric_limits<float>::quiet_NaN(); }) ==
        errc::bad_parameter);
  CHECK(bad([](ridge_parameters& q) { q.coherence_sigma = 0.2f; }) == errc::bad_parameter);
  CHECK(bad([](ridge_parameters&) {}) == errc::ok);
  image<std::uint8_t> other(rw_w + 1, rw_h);
  CHECK(det.compute(other.view(), p.view()).code() == errc::size_mismatch);
}

// ---------------------------------------------------------------- wire regions

namespace {

// A probability map: smooth blobs in [0, 1] and a few thin bands; the uint8 map holds
// round(255 p).
void random_maps(int w, int h, std::uint64_t seed, std::vector<float>& p,
                 std::vector<std::uint8_t>& p8) {
  const auto noise = rw::smooth_noise(w, h, seed, 2.0, 0.25, 0.35);
  p.resize(static_cast<std::size_t>(w) * h);
  p8.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = static_cast<float>(std::min(1.0, std::max(0.0, noise.v[i])));
    p8[i] = static_cast<std::uint8_t>(std::lround(p[i] * 255.0f));
    p[i] = p8[i] / 255.0f;  // the two maps say the same
  }
}

}  // namespace

TEST_CASE("wire regions: thresholded disc dilation equals brute force", "[regions]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 500;
  for (const auto& s :
       {size_case{1, 1, 1}, size_case{7, 3, 9}, size_case{97, 61, 101}, size_case{131, 40, 131}})
    for (int radius : {0, 1, 3, 7})
      for (float threshold : {0.5f, 0.3f, 1.0f}) {
        std::vector<float> p;
        std::vector<std::uint8_t> p8;
        random_maps(s.w, s.h, seed++, p, p8);
        std::vector<float> pf(static_cast<std::size_t>(s.stride) * s.h, 0.25f);
        std::vector<std::uint8_t> pb(static_cast<std::size_t>(s.stride) * s.h, 0);
        std::vector<std::uint8_t> seeds(p.size());
        for (int y = 0; y < s.h; ++y)
          for (int x = 0; x < s.w; ++x) {
            const std::size_t k = static_cast<std::size_t>(y) * s.w + x;
            pf[static_cast<std::size_t>(y * s.stride + x)] = p[k];
            pb[static_cast<std::size_t>(y * s.stride + x)] = p8[k];
            seeds[k] = p[k] >= threshold;
          }
        const auto expected = rw::dilate_disc(seeds, s.w, s.h, radius);
        wire_regions<A> regions(s.w, s.h, {threshold, radius});
        REQUIRE(regions.state().ok());
        for (int kind = 0; kind < 2; ++kind) {
          if (kind == 0)
            REQUIRE(regions.compute_regions(image_view<const float>(pf.data(), s.w, s.h, s.stride))
                        .ok());
          else
            REQUIRE(
                regions
                    .compute_regions(image_view<const std::uint8_t>(pb.data(), s.w, s.h, s.stride))
                    .ok());
          long mismatches = 0, inside = 0;
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x) {
              mismatches +=
                  regions.regions()(x, y) != expected[static_cast<std::size_t>(y) * s.w + x];
              inside += expected[static_cast<std::size_t>(y) * s.w + x] != 0;
            }
          INFO(s.w << "x" << s.h << " radius " << radius << " threshold " << threshold
                   << (kind ? " uint8" : " float") << " map, " << inside << " pixels inside");
          CHECK(mismatches == 0);
        }
      }
}

TEST_CASE("wire regions: edges outside the regions are never returned", "[regions]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 131, h = 77;
  std::vector<float> p;
  std::vector<std::uint8_t> p8;
  random_maps(w, h, 77, p, p8);
  std::vector<std::uint8_t> storage;
  auto edges = reference::random_image(storage, w, h, w, 78, 4);  // a quarter of the pixels are 0
  for (int radius : {0, 2, 5}) {
    wire_regions<A> regions(w, h, {0.5f, radius});
    image<std::uint8_t> wire_edges(w, h);
    std::vector<std::uint8_t> seeds(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) seeds[i] = p[i] >= 0.5f;
    const auto region = rw::dilate_disc(seeds, w, h, radius);
    for (int kind = 0; kind < 2; ++kind) {
      if (kind == 0)
        REQUIRE(regions.compute(image_view<const float>(p.data(), w, h), edges, wire_edges.view())
                    .ok());
      else
        REQUIRE(
            regions
                .compute(image_view<const std::uint8_t>(p8.data(), w, h), edges, wire_edges.view())
                .ok());
      long outside = 0, wrong = 0, kept = 0, dropped = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const bool in = region[static_cast<std::size_t>(y) * w + x] != 0, e = edges(x, y) != 0;
          const std::uint8_t got = wire_edges(x, y);
          outside += got != 0 && !in;
          wrong += got != ((in && e) ? 255 : 0);
          kept += got != 0;
          dropped += e && !in;
        }
      INFO("radius " << radius << (kind ? " uint8" : " float") << " map");
      CHECK(outside == 0);
      CHECK(wrong == 0);
      CHECK(kept > 0);
      CHECK(dropped > 0);  // the test had edges to drop
    }
  }
}

TEST_CASE("wire regions: maps of the wrong size, NaN or values outside [0, 1] give clear errors",
          "[regions]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 40, h = 30;
  wire_regions<A> regions(w, h);
  REQUIRE(regions.state().ok());
  std::vector<float> good(static_cast<std::size_t>(w) * h, 0.0f);
  for (int x = 5; x < 35; ++x) good[static_cast<std::size_t>(15) * w + x] = 0.9f;
  image<std::uint8_t> edges(w, h), out(w, h), out_small(w - 1, h);
  for (int x = 0; x < w; ++x) edges(x, 15) = 255;
  REQUIRE(
      regions.compute(image_view<const float>(good.data(), w, h), edges.view(), out.view()).ok());
  auto inside = [&] {
    long n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) n += regions.regions()(x, y) != 0;
    return n;
  };
  const long before = inside();
  REQUIRE(before > 0);
  // wrong sizes
  std::vector<float> wide(static_cast<std::size_t>(w + 1) * h, 0.5f);
  std::vector<std::uint8_t> tall(static_cast<std::size_t>(w) * (h + 1), 128);
  status s =
      regions.compute(image_view<const float>(wide.data(), w + 1, h), edges.view(), out.view());
  CHECK(s.code() == errc::size_mismatch);
  CHECK(std::string(s.message()).find("size") != std::string::npos);
  CHECK(regions.compute_regions(image_view<const std::uint8_t>(tall.data(), w, h + 1)).code() ==
        errc::size_mismatch);
  CHECK(regions.compute(image_view<const float>(good.data(), w, h), edges.view(), out_small.view())
            .code() == errc::size_mismatch);
  // NaN, infinities and values outside [0, 1]
  for (float v : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                  -0.01f, 1.01f, 255.0f}) {
    std::vector<float> bad = good;
    bad[static_cast<std::size_t>(29) * w + 39] = v;  // the very last pixel
    s = regions.compute(image_view<const float>(bad.data(), w, h), edges.view(), out.view());
    INFO("value " << v);
    CHECK(s.code() == errc::bad_parameter);
    CHECK(std::string(s.message()).find("NaN") != std::string::npos);
    CHECK(inside() == before);  // a refused map leaves the last regions alone
  }
  // the boundaries themselves are fine
  std::vector<float> edge_values = good;
  edge_values[0] = 0.0f;
  edge_values[1] = 1.0f;
  CHECK(regions.compute(image_view<const float>(edge_values.data(), w, h), edges.view(), out.view())
            .ok());
  // bad parameters
  CHECK(wire_regions<A>(w, h, {0.0f, 3}).state().code() == errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {1.5f, 3}).state().code() == errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {std::numeric_limits<float>::quiet_NaN(), 3}).state().code() ==
        errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {0.5f, -1}).state().code() == errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {0.5f, 101}).state().code() == errc::bad_parameter);
  // mask_edges on its own
  image<std::uint8_t> a(9, 4), b(9, 4), c(9, 4), d(8, 4);
  a(3, 2) = 1;
  b(3, 2) = 200;
  a(4, 2) = 1;
  b(5, 2) = 1;
  REQUIRE(mask_edges<A>(a.view(), b.view(), c.view()).ok());
  CHECK(c(3, 2) == 255);
  CHECK(c(4, 2) == 0);
  CHECK(c(5, 2) == 0);
  CHECK(mask_edges<A>(a.view(), b.view(), d.view()).code() == errc::size_mismatch);
}
