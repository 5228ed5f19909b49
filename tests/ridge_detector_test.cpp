// The ridge detector against its double reference and on synthetic wires over textures
// (ctest: wires.<arch>).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/wires.hpp"
#include "wire_checks.hpp"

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
    long off_r = 0, outside = 0, seen = 0;
    double worst_p = 0, worst_r = 0;  // worst_r: |dR| in units of the allowance below
    for (int y = 0; y < r.h; ++y)
      for (int x = 0; x < r.w; ++x) {
        const std::size_t k = static_cast<std::size_t>(y) * r.w + x;
        const double dp = std::abs(p(x, y) - ref.probability[k]);
        worst_p = std::max(worst_p, dp);
        const double dr = std::abs(det.response()(x, y) - ref.response[k]),
                     allowance = 0.02 + 1e-3 * ref.response[k];
        off_r += dr > allowance;
        worst_r = std::max(worst_r, dr / allowance);
        outside += !(p(x, y) >= 0.0f && p(x, y) <= 1.0f);
        seen += ref.response[k] > 1.0;
      }
    INFO(r.w << "x" << r.h << " worst |dp| " << worst_p << "; " << off_r
             << " pixels off in R, the worst by " << worst_r << " times the allowance");
    // float against double: every probability within 0.01 (measured 0.0061 at most over the
    // runs and arches), and a handful of responses beyond 0.02 + 1e-3 R (a bin border or a
    // scale tie), by at most 1.5 times that (measured 1.15; 0-3 such pixels)
    CHECK(worst_p < 0.01);
    CHECK(off_r <= static_cast<long>(r.w) * r.h / 500);
    CHECK(worst_r < 1.5);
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
