// Canny against its scalar reference and on analytic images (a disc, a step edge, noise), and
// its argument checks (ctest: wires.<arch>).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/wires.hpp"
#include "wire_checks.hpp"

namespace {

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
