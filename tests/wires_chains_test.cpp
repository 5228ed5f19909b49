// Edge linking (edge_chains.hpp): known polylines, junctions, loops, staircases, minimum length,
// deterministic order, and the structural promises every chain keeps.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <utility>
#include <vector>

#include <tristereo/wires/edge_chains.hpp>

#include "reference/random.hpp"

using namespace tristereo;

namespace {

using pixel = std::pair<int, int>;  // (x, y)

struct canvas {
  int w, h;
  std::vector<std::uint8_t> px;
  canvas(int w_, int h_) : w(w_), h(h_), px(static_cast<std::size_t>(w_) * h_, 0) {}
  void set(int x, int y) { px[static_cast<std::size_t>(y) * w + x] = 255; }
  bool get(int x, int y) const { return px[static_cast<std::size_t>(y) * w + x] != 0; }
  image_view<const std::uint8_t> view() const { return {px.data(), w, h, w}; }
};

// Bresenham's line from a to b, both included: an 8-connected run with no redundant pixel.
std::vector<pixel> bresenham(pixel a, pixel b) {
  std::vector<pixel> out;
  int x = a.first, y = a.second;
  const int dx = std::abs(b.first - x), dy = -std::abs(b.second - y);
  const int sx = x < b.first ? 1 : -1, sy = y < b.second ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    out.push_back({x, y});
    if (x == b.first && y == b.second) break;
    const int e2 = 2 * err;
    if (e2 >= dy) err += dy, x += sx;
    if (e2 <= dx) err += dx, y += sy;
  }
  return out;
}

std::vector<pixel> polyline(const std::vector<pixel>& vertices) {
  std::vector<pixel> out;
  for (std::size_t i = 0; i + 1 < vertices.size(); ++i) {
    auto seg = bresenham(vertices[i], vertices[i + 1]);
    out.insert(out.end(), seg.begin() + (i == 0 ? 0 : 1), seg.end());
  }
  return out;
}

std::vector<pixel> points_of(const edge_chains& c, int i) {
  std::vector<pixel> out;
  for (const chain_point* p = c.begin(i); p != c.end(i); ++p) out.push_back({p->x, p->y});
  return out;
}

// What every result must satisfy: consecutive points are 8-neighbours, loops close, each
// point is an edge pixel used once, and chains are at least min_length long.
void check_structure(const edge_chains& c, const canvas& img, int min_length) {
  std::set<pixel> used;
  for (int i = 0; i < c.chain_count(); ++i) {
    const auto pts = points_of(c, i);
    REQUIRE(static_cast<int>(pts.size()) >= min_length);
    for (std::size_t k = 0; k < pts.size(); ++k) {
      REQUIRE(img.get(pts[k].first, pts[k].second));
      REQUIRE(used.insert(pts[k]).second);
      if (k > 0) {
        const int dx = std::abs(pts[k].first - pts[k - 1].first),
                  dy = std::abs(pts[k].second - pts[k - 1].second);
        REQUIRE(std::max(dx, dy) == 1);
      }
    }
    if (c.chain(i).closed) {
      const int dx = std::abs(pts.front().first - pts.back().first),
                dy = std::abs(pts.front().second - pts.back().second);
      REQUIRE(std::max(dx, dy) == 1);
    }
  }
}

}  // namespace

TEST_CASE("edge chains: a known polyline is recovered as one chain, in order", "[chains]") {
  const std::vector<pixel> truth = polyline({{5, 5}, {40, 12}, {60, 40}, {30, 55}, {8, 50}});
  canvas img(80, 64);
  for (const auto& p : truth) img.set(p.first, p.second);
  edge_chains c(img.w, img.h, {1});
  REQUIRE(c.state().ok());
  REQUIRE(c.compute(img.view()).ok());
  check_structure(c, img, 1);
  REQUIRE(c.chain_count() == 1);
  CHECK_FALSE(c.chain(0).closed);
  const auto got = points_of(c, 0);
  // listed from the endpoint that comes first in raster order: (5, 5)
  CHECK(got == truth);
  CHECK(c.point_count() == static_cast<int>(truth.size()));
  // reversed drawing order: same chain, still from (5, 5)
  std::vector<pixel> reversed(truth.rbegin(), truth.rend());
  canvas again(80, 64);
  for (const auto& p : reversed) again.set(p.first, p.second);
  REQUIRE(c.compute(again.view()).ok());
  REQUIRE(c.chain_count() == 1);
  CHECK(points_of(c, 0) == truth);
}

TEST_CASE("edge chains: a T junction splits into three chains", "[chains]") {
  canvas img(50, 40);
  for (int x = 5; x <= 40; ++x) img.set(x, 10);
  for (int y = 11; y <= 30; ++y) img.set(20, y);
  edge_chains c(img.w, img.h, {1});
  REQUIRE(c.compute(img.view()).ok());
  check_structure(c, img, 1);
  REQUIRE(c.chain_count() == 3);
  // raster order of first pixels: the left arm, the right arm, the stem; the junction (20, 10)
  // belongs to none
  const auto left = points_of(c, 0), right = points_of(c, 1), stem = points_of(c, 2);
  CHECK(left.front() == pixel{5, 10});
  CHECK(left.back() == pixel{19, 10});
  CHECK(right.front() == pixel{21, 10});
  CHECK(right.back() == pixel{40, 10});
  CHECK(stem.front() == pixel{20, 11});
  CHECK(stem.back() == pixel{20, 30});
  CHECK(c.point_count() == 15 + 20 + 20);
  // a diagonal T (the stem leaves at 45 degrees) splits too
  canvas diag(50, 40);
  for (int x = 5; x <= 40; ++x) diag.set(x, 10);
  for (int k = 1; k <= 15; ++k) diag.set(20 + k, 10 + k);
  REQUIRE(c.compute(diag.view()).ok());
  check_structure(c, diag, 1);
  CHECK(c.chain_count() == 3);
}

TEST_CASE("edge chains: crossings, loops, staircases and the minimum length", "[chains]") {
  SECTION("an X crossing gives four arms") {
    canvas img(40, 40);
    for (int k = 0; k < 31; ++k) {
      img.set(5 + k, 5 + k);
      img.set(35 - k, 5 + k);
    }
    edge_chains c(img.w, img.h, {3});
    REQUIRE(c.compute(img.view()).ok());
    check_structure(c, img, 3);
    CHECK(c.chain_count() == 4);
  }
  SECTION("a digital circle is one closed chain, broken at its first pixel in raster order") {
    canvas img(64, 64);
    // midpoint circle: 8-connected and thin
    const int cx = 31, cy = 30, r = 20;
    int x = r, y = 0, err = 1 - r;
    while (x >= y) {
      for (const auto& p : std::vector<pixel>{
               {x, y}, {y, x}, {-y, x}, {-x, y}, {-x, -y}, {-y, -x}, {y, -x}, {x, -y}})
        img.set(cx + p.first, cy + p.second);
      ++y;
      if (err < 0) {
        err += 2 * y + 1;
      } else {
        --x;
        err += 2 * (y - x) + 1;
      }
    }
    const long total = std::count(img.px.begin(), img.px.end(), 255);
    edge_chains c(img.w, img.h, {4});
    REQUIRE(c.compute(img.view()).ok());
    check_structure(c, img, 4);
    REQUIRE(c.chain_count() == 1);
    CHECK(c.chain(0).closed);
    CHECK(c.chain(0).length == total);
    // the first pixel in raster order: the top row's leftmost pixel
    int first_y = 64, first_x = 64;
    for (int yy = 0; yy < 64 && first_y == 64; ++yy)
      for (int xx = 0; xx < 64; ++xx)
        if (img.get(xx, yy)) {
          first_y = yy;
          first_x = xx;
          break;
        }
    CHECK(points_of(c, 0).front() == pixel{first_x, first_y});
  }
  SECTION("a 4-connected staircase is one chain, not a tangle of triangles") {
    canvas img(30, 30);
    std::vector<pixel> truth;
    for (int k = 0; k < 12; ++k) {
      truth.push_back({3 + k, 3 + k});
      truth.push_back({4 + k, 3 + k});
    }
    for (const auto& p : truth) img.set(p.first, p.second);
    edge_chains c(img.w, img.h, {1});
    REQUIRE(c.compute(img.view()).ok());
    check_structure(c, img, 1);
    REQUIRE(c.chain_count() == 1);
    CHECK(points_of(c, 0) == truth);
  }
  SECTION("chains shorter than min_length are dropped, isolated pixels included") {
    canvas img(40, 20);
    for (int x = 2; x < 9; ++x) img.set(x, 2);    // 7 pixels
    for (int x = 2; x < 10; ++x) img.set(x, 6);   // 8 pixels
    for (int x = 2; x < 30; ++x) img.set(x, 10);  // 28 pixels
    img.set(35, 15);                              // 1 pixel
    edge_chains c8(img.w, img.h, {8});
    REQUIRE(c8.compute(img.view()).ok());
    check_structure(c8, img, 8);
    CHECK(c8.chain_count() == 2);
    CHECK(c8.point_count() == 8 + 28);
    edge_chains c1(img.w, img.h, {1});
    REQUIRE(c1.compute(img.view()).ok());
    CHECK(c1.chain_count() == 4);
    CHECK(c1.chain(3).length == 1);
  }
}

TEST_CASE("edge chains: random edge maps give the same, well-formed answer every time",
          "[chains]") {
  reference::rng r(9);
  for (int trial = 0; trial < 20; ++trial) {
    const int w = 1 + r.uniform(0, 70), h = 1 + r.uniform(0, 50);
    canvas img(w, h);
    for (auto& v : img.px) v = r.uniform(0, 3) == 0 ? 255 : 0;
    edge_chains a(w, h, {1}), b(w, h, {1});
    REQUIRE(a.compute(img.view()).ok());
    REQUIRE(b.compute(img.view()).ok());
    REQUIRE(a.compute(img.view()).ok());  // a second run on the same object
    check_structure(a, img, 1);
    REQUIRE(a.chain_count() == b.chain_count());
    for (int i = 0; i < a.chain_count(); ++i) {
      CHECK(points_of(a, i) == points_of(b, i));
      CHECK(a.chain(i).closed == b.chain(i).closed);
    }
    // paths start in raster order
    long previous = -1;
    for (int i = 0; i < a.chain_count() && !a.chain(i).closed; ++i) {
      const long start = static_cast<long>(a.begin(i)->y) * w + a.begin(i)->x;
      CHECK(start > previous);
      previous = start;
    }
  }
}

TEST_CASE("edge chains: bad arguments", "[chains]") {
  CHECK(edge_chains(10, 10, {0}).state().code() == errc::bad_parameter);
  CHECK(edge_chains(0, 10).state().code() == errc::empty_image);
  edge_chains c(10, 10);
  canvas wrong(11, 10);
  CHECK(c.compute(wrong.view()).code() == errc::size_mismatch);
  const std::size_t bytes = edge_chains::required_bytes(10, 10);
  REQUIRE(bytes > 0);
  aligned_buffer memory(bytes);
  CHECK(edge_chains(10, 10, {}, memory.data(), bytes).state().ok());
  CHECK(edge_chains(10, 10, {}, memory.data(), bytes / 2).state().code() == errc::out_of_memory);
}
