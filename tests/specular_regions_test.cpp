// Specular regions (threshold, cleanup, components): against a brute-force reference, on
// synthetic scenes with known answers, and on bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <tristereo/core/memory.hpp>
#include <tristereo/core/workspace.hpp>
#include <tristereo/polarization/specular_regions.hpp>

#include "reference/polarization.hpp"
#include "reference/random.hpp"
#include "region_checks.hpp"

using namespace tristereo;
using namespace region_checks;

namespace {

// labels of compute() against the brute-force reference, pixel for pixel
long label_mismatches(const image<std::int32_t>& labels, const reference::labelling& want) {
  long n = 0;
  for (int y = 0; y < want.h; ++y)
    for (int x = 0; x < want.w; ++x)
      n += labels(x, y) != want.label[static_cast<std::size_t>(y) * want.w + x];
  return n;
}

}  // namespace

TEST_CASE("specular regions: two blobs among speckles give exactly the two regions",
          "[polarization][specular]") {
  const int w = 120, h = 90;
  image<float> dolp(w, h);
  reference::rng r(5);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      dolp(x, y) = 0.02f + 0.03f * static_cast<float>(r.uniform(0, 1000)) / 1000.0f;
  // blob 1: a pane with small holes (1 and 2 pixels) of low DoLP
  const rect pane{10, 10, 39, 29};
  for (int y = pane.y0; y <= pane.y1; ++y)
    for (int x = pane.x0; x <= pane.x1; ++x)
      dolp(x, y) = 0.55f + 0.1f * static_cast<float>(r.uniform(0, 100)) / 100.0f;
  dolp(20, 15) = dolp(21, 15) = dolp(30, 22) = dolp(14, 26) = dolp(14, 27) = 0.05f;
  // blob 2: a disk (water)
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if ((x - 85) * (x - 85) + (y - 60) * (y - 60) <= 144) dolp(x, y) = 0.8f;
  // speckles: single pixels, 2x2 dots and a one-pixel line; a small square below min_area
  for (int i = 0; i < 25; ++i) {
    const int x = r.uniform(45, 65), y = r.uniform(40, 85);
    dolp(x, y) = 0.9f;
    if (i % 2) dolp(x + 1, y) = dolp(x, y + 1) = dolp(x + 1, y + 1) = 0.9f;
  }
  for (int x = 5; x < 30; ++x) dolp(x, 80) = 0.7f;
  fill(dolp, {100, 5, 105, 10}, 0.7f);

  specular_parameters p;  // threshold 0.25, radius 1, min area 64, 8-connectivity
  specular_regions s = configured(w, h, p);
  image<std::int32_t> labels(w, h);
  REQUIRE(s.compute(dolp.view(), labels.view()).ok());
  REQUIRE(s.count() == 2);
  const specular_region& a = s.regions()[0];
  const specular_region& b = s.regions()[1];
  CHECK(a.label == 1);
  CHECK(a.area == 600);  // the holes are filled
  CHECK(a.box.x0 == 10);
  CHECK(a.box.y0 == 10);
  CHECK(a.box.x1 == 39);
  CHECK(a.box.y1 == 29);
  CHECK(b.label == 2);
  CHECK(b.box.x0 >= 72);
  CHECK(b.box.x0 <= 74);
  CHECK(b.box.x1 >= 96);
  CHECK(b.box.x1 <= 98);
  CHECK(b.box.y0 >= 47);
  CHECK(b.box.y1 <= 73);
  CHECK(std::abs(b.area - 452) < 30);  // pi 12^2, less the disk's one-pixel tips
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      INFO(x << "," << y);
      if (pane.contains(x, y)) REQUIRE(labels(x, y) == 1);
      if (labels(x, y) == 2) REQUIRE((x - 85) * (x - 85) + (y - 60) * (y - 60) <= 144);
    }
  const auto want =
      reference::specular_labels(dolp.view(), p.dolp_threshold, p.cleanup_radius, p.min_area, true);
  CHECK(want.count == 2);
  CHECK(label_mismatches(labels, want) == 0);
  CHECK(b.area == want.area[1]);

  // without the cleanup the speckles and the line are regions of their own once min_area allows
  specular_parameters raw = p;
  raw.cleanup_radius = 0;
  raw.min_area = 1;
  specular_regions t = configured(w, h, raw);
  REQUIRE(t.compute(dolp.view(), labels.view()).ok());
  CHECK(t.count() > 5);
}

TEST_CASE("specular regions equal the brute-force reference on random images",
          "[polarization][specular]") {
  const int w = 67, h = 41;
  image<float> dolp(w, h);
  reference::rng r(11);
  for (int trial = 0; trial < 3; ++trial) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) dolp(x, y) = static_cast<float>(r.uniform(0, 100)) / 100.0f;
    for (int radius : {0, 1, 2})
      for (bool eight : {false, true})
        for (int min_area : {1, 4, 30}) {
          specular_parameters p;
          p.dolp_threshold = trial == 0 ? 0.5f : 0.35f;
          p.cleanup_radius = radius;
          p.min_area = min_area;
          p.neighbours = eight ? connectivity::eight : connectivity::four;
          specular_regions s = configured(w, h, p);
          image<std::int32_t> labels(w, h);
          REQUIRE(s.compute(dolp.view(), labels.view()).ok());
          const auto want =
              reference::specular_labels(dolp.view(), p.dolp_threshold, radius, min_area, eight);
          INFO("radius " << radius << (eight ? " 8" : " 4") << "-connected, min area " << min_area);
          REQUIRE(s.count() == want.count);
          CHECK(label_mismatches(labels, want) == 0);
          for (int i = 0; i < s.count(); ++i) {
            const specular_region& g = s.regions()[i];
            CHECK(g.label == i + 1);
            CHECK(g.area == want.area[static_cast<std::size_t>(i)]);
            int x0 = w, y0 = h, x1 = -1, y1 = -1;
            for (int y = 0; y < h; ++y)
              for (int x = 0; x < w; ++x)
                if (labels(x, y) == g.label) {
                  x0 = std::min(x0, x), y0 = std::min(y0, y), x1 = std::max(x1, x),
                  y1 = std::max(y1, y);
                }
            CHECK((g.box.x0 == x0 && g.box.y0 == y0 && g.box.x1 == x1 && g.box.y1 == y1));
          }
        }
  }
  // two squares that touch at a corner: one region with 8-connectivity, two with 4
  image<float> two(20, 20);
  fill(two, {2, 2, 5, 5}, 1.0f);
  fill(two, {6, 6, 9, 9}, 1.0f);
  specular_parameters p;
  p.cleanup_radius = 0;
  p.min_area = 1;
  image<std::int32_t> labels(20, 20);
  specular_regions s8 = configured(20, 20, p);
  REQUIRE(s8.compute(two.view(), labels.view()).ok());
  CHECK(s8.count() == 1);
  p.neighbours = connectivity::four;
  specular_regions s4 = configured(20, 20, p);
  REQUIRE(s4.compute(two.view(), labels.view()).ok());
  CHECK(s4.count() == 2);
}

TEST_CASE("specular regions: fill_spans closes a window across weakly polarized gaps only",
          "[polarization][specular]") {
  // two U-shaped windows (DoLP 0.3) open at the top: in the first the gap is weakly polarized
  // glass (0.05, below the threshold, above span_min_dolp), in the second a matte mullion (0)
  const int w = 130, h = 80;
  image<float> dolp(w, h);
  fill(dolp, {0, 0, w - 1, h - 1}, 0.0f);
  const rect first{20, 10, 79, 59}, second{90, 10, 119, 59};
  fill(dolp, first, 0.3f);
  fill(dolp, {40, 10, 49, 49}, 0.05f);
  fill(dolp, second, 0.3f);
  fill(dolp, {100, 10, 104, 49}, 0.0f);
  specular_parameters p;
  p.dolp_threshold = 0.1f;
  image<std::int32_t> labels(w, h);
  specular_regions plain = configured(w, h, p);
  REQUIRE(plain.compute(dolp.view(), labels.view()).ok());
  REQUIRE(plain.count() == 2);
  CHECK(plain.regions()[0].area == 60 * 50 - 10 * 40);
  p.fill_spans = true;
  specular_regions spans = configured(w, h, p);
  REQUIRE(spans.compute(dolp.view(), labels.view()).ok());
  REQUIRE(spans.count() == 2);
  CHECK(spans.regions()[0].area == 60 * 50);           // closed
  CHECK(spans.regions()[1].area == 30 * 50 - 5 * 40);  // the mullion stays out
  for (int y = 10; y <= 49; ++y) CHECK(labels(45, y) == 1);
  // a gap wider than max_span_gap stays open
  p.max_span_gap = 9;
  specular_regions narrow = configured(w, h, p);
  REQUIRE(narrow.compute(dolp.view(), labels.view()).ok());
  CHECK(narrow.regions()[0].area == 60 * 50 - 10 * 40);
}

TEST_CASE("specular regions: caller memory and bad input", "[polarization][specular][errors]") {
  specular_parameters p;
  const std::size_t bytes = specular_regions::required_bytes(50, 40, p);
  REQUIRE(bytes > 0);
  aligned_buffer memory(bytes);
  image<float> dolp(50, 40);
  image<std::int32_t> labels(50, 40);
  specular_regions s(50, 40, p, memory.data(), memory.size());
  REQUIRE(s.state().ok());
  fill(dolp, {10, 10, 30, 30}, 0.9f);
  REQUIRE(s.compute(dolp.view(), labels.view()).ok());
  CHECK(s.count() == 1);
  specular_regions t(50, 40, p, memory.data(), bytes / 2);
  CHECK(t.state().code() == errc::out_of_memory);
  CHECK(t.compute(dolp.view(), labels.view()).code() == errc::not_initialized);

  image<float> other(51, 40);
  CHECK(s.compute(other.view(), labels.view()).code() == errc::size_mismatch);
  CHECK(s.compute({dolp.data(), 50, 40, 20}, labels.view()).code() == errc::bad_stride);
  CHECK(s.compute({nullptr, 50, 40, 50}, labels.view()).code() == errc::empty_image);
  // each parameter out of its range is refused
  auto refused = [&](void (*change)(specular_parameters&)) {
    specular_parameters bad = p;
    change(bad);
    return specular_regions::validate(50, 40, bad).code() == errc::bad_parameter &&
           specular_regions(50, 40, bad).state().code() == errc::bad_parameter &&
           specular_regions::required_bytes(50, 40, bad) == 0;
  };
  CHECK(refused([](specular_parameters& q) { q.dolp_threshold = 0.0f; }));
  CHECK(refused([](specular_parameters& q) { q.min_area = 0; }));
  CHECK(refused([](specular_parameters& q) { q.cleanup_radius = -1; }));
  CHECK(refused([](specular_parameters& q) { q.max_span_gap = 0; }));
  CHECK(refused([](specular_parameters& q) { q.span_min_dolp = NAN; }));
  CHECK(specular_regions(0, 40, p).state().code() == errc::empty_image);
}
