// The robust plane fit and the plane fill of specular regions: on synthetic scenes with known
// planes, and on bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <vector>

#include <tristereo/core/memory.hpp>
#include <tristereo/core/workspace.hpp>
#include <tristereo/polarization/plane_fill.hpp>
#include <tristereo/polarization/specular_regions.hpp>

#include "reference/polarization.hpp"
#include "reference/random.hpp"
#include "region_checks.hpp"

using namespace tristereo;
using namespace region_checks;

TEST_CASE("the robust plane fit recovers a known plane among 40 % outliers",
          "[polarization][plane]") {
  const double a = 0.03, b = -0.02, c = 25.0;
  reference::rng r(21);
  std::vector<float> xs, ys, ds;
  int outliers = 0;
  for (int i = 0; i < 500; ++i) {
    const int x = r.uniform(0, 199), y = r.uniform(0, 149);
    const double plane = a * x + b * y + c;
    double d = plane + 0.05 * (r.uniform(-1000, 1000) / 1000.0);
    if (i % 5 < 2) {  // 40 %: far from the plane (at least 2 px)
      do d = r.uniform(0, 6000) / 100.0;
      while (std::fabs(d - plane) < 2.0);
      ++outliers;
    }
    xs.push_back(static_cast<float>(x));
    ys.push_back(static_cast<float>(y));
    ds.push_back(static_cast<float>(d));
  }
  REQUIRE(outliers == 200);
  ransac_parameters p;
  const plane_fit fit = fit_plane(xs.data(), ys.data(), ds.data(), 500, p);
  REQUIRE(fit.ok);
  CHECK(std::fabs(fit.plane.a - a) < 1e-3);
  CHECK(std::fabs(fit.plane.b - b) < 1e-3);
  double worst = 0;
  for (int y = 0; y < 150; y += 149)
    for (int x = 0; x < 200; x += 199)
      worst = std::max(worst, std::fabs(fit.plane.at(x, y) - (a * x + b * y + c)));
  CHECK(worst < 0.05);
  CHECK(fit.inliers == 300);
  CHECK(fit.rms < 0.05f);
  // deterministic: the same seed gives the same plane; another seed the same inliers
  const plane_fit again = fit_plane(xs.data(), ys.data(), ds.data(), 500, p);
  CHECK(again.plane.a == fit.plane.a);
  CHECK(again.plane.c == fit.plane.c);
  p.seed = 99;
  const plane_fit other = fit_plane(xs.data(), ys.data(), ds.data(), 500, p);
  CHECK(other.inliers == 300);
  CHECK(std::fabs(other.plane.c - fit.plane.c) < 1e-6);
  // plain least squares over every point would miss the tolerances above: the outliers matter
  disparity_plane plain;
  REQUIRE(detail::refit_plane(xs.data(), ys.data(), ds.data(), 500, {a, b, c}, 1e9, 0.0, plain));
  CHECK(std::fabs(plain.a - a) > 5e-3);

  // degenerate input: too few points, points on a line
  CHECK_FALSE(fit_plane(xs.data(), ys.data(), ds.data(), 2, p).ok);
  std::vector<float> lx, ly, ld;
  for (int i = 0; i < 50; ++i) {
    lx.push_back(static_cast<float>(i));
    ly.push_back(static_cast<float>(2 * i));
    ld.push_back(static_cast<float>(3 + 0.1 * i));
  }
  CHECK_FALSE(fit_plane(lx.data(), ly.data(), ld.data(), 50, p).ok);
}

namespace {

struct fill_scene {
  static constexpr int w = 160, h = 120;
  image<float> disparity{w, h}, dolp{w, h};
  const rect window{50, 30, 99, 69};     // filled
  const rect negative{0, 20, 15, 50};    // at the left edge, its ring's plane goes below 0
  const rect poor{10, 85, 29, 104};      // ring of random disparities
  const rect sparse{120, 85, 139, 104};  // ring mostly invalid
  static double truth(int x, int y) { return 0.04 * x + 0.02 * y + 12.0; }

  fill_scene() {
    reference::rng r(8);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        disparity(x, y) =
            static_cast<float>(truth(x, y) + 0.03 * (r.uniform(-1000, 1000) / 1000.0));
        dolp(x, y) = 0.03f;
      }
    auto band = [](const rect& q, int x, int y, int width) {
      return !q.contains(x, y) && x >= q.x0 - width && x <= q.x1 + width && y >= q.y0 - width &&
             y <= q.y1 + width;
    };
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        // the window: the reflection's disparities, some invalid; a fifth of its ring corrupted
        if (window.contains(x, y))
          disparity(x, y) = r.uniform(0, 9) == 0 ? inf : static_cast<float>(30 + r.uniform(0, 10));
        if (band(window, x, y, 3) && r.uniform(0, 4) == 0)
          disparity(x, y) = static_cast<float>(r.uniform(0, 60));
        if (band(negative, x, y, 4)) disparity(x, y) = static_cast<float>(0.5 * x - 3.0);
        if (negative.contains(x, y)) disparity(x, y) = 20.0f;
        if (band(poor, x, y, 4)) disparity(x, y) = static_cast<float>(r.uniform(0, 5000) / 100.0);
        if (poor.contains(x, y)) disparity(x, y) = 21.0f;
        if (band(sparse, x, y, 5)) disparity(x, y) = inf;
        if (sparse.contains(x, y)) disparity(x, y) = 22.0f;
      }
    for (int i = 0; i < 5; ++i)
      disparity(118 + 6 * i, 84) = static_cast<float>(truth(118 + 6 * i, 84));  // 5 valid
    for (const rect& q : {window, negative, poor, sparse}) fill(dolp, q, 0.7f);
  }
  image<float> disparity_copy() const {
    image<float> c(w, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) c(x, y) = disparity(x, y);
    return c;
  }
};

// The scene's 4 regions labelled and filled with some parameters.
struct fill_run {
  plane_fill_result results[4];
  image<std::uint8_t> filled{fill_scene::w, fill_scene::h};
  image<std::int32_t> labels{fill_scene::w, fill_scene::h};

  fill_run(fill_scene& s, const plane_fill_parameters& p) {
    specular_regions regions = configured(fill_scene::w, fill_scene::h, specular_parameters{});
    REQUIRE(regions.compute(s.dolp.view(), labels.view()).ok());
    REQUIRE(regions.count() == 4);
    plane_fill filler(fill_scene::w, fill_scene::h, p);
    REQUIRE(filler.state().ok());
    REQUIRE(filler
                .compute(s.disparity.view(), s.dolp.view(), labels.view(), regions.regions(), 4,
                         results, filled.view())
                .ok());
    REQUIRE(results[1].outcome == fill_outcome::filled);
  }
};

}  // namespace

TEST_CASE("plane fill: a window inside a plane is filled, sparse and poor rings are left alone",
          "[polarization][plane]") {
  fill_scene s;
  const image<float> before = s.disparity_copy();

  specular_regions regions = configured(fill_scene::w, fill_scene::h, specular_parameters{});
  image<std::int32_t> labels(fill_scene::w, fill_scene::h);
  REQUIRE(regions.compute(s.dolp.view(), labels.view()).ok());
  REQUIRE(regions.count() == 4);  // raster order: negative, window, poor, sparse
  const rect* order[4] = {&s.negative, &s.window, &s.poor, &s.sparse};
  for (int i = 0; i < 4; ++i) {
    const pixel_box& b = regions.regions()[i].box;
    INFO("region " << i);
    CHECK((b.x0 == order[i]->x0 && b.y0 == order[i]->y0 && b.x1 == order[i]->x1 &&
           b.y1 == order[i]->y1));
  }

  plane_fill filler(fill_scene::w, fill_scene::h, plane_fill_parameters{});
  REQUIRE(filler.state().ok());
  plane_fill_result results[4];
  image<std::uint8_t> filled(fill_scene::w, fill_scene::h);
  REQUIRE(filler
              .compute(s.disparity.view(), s.dolp.view(), labels.view(), regions.regions(), 4,
                       results, filled.view())
              .ok());
  for (const auto& res : results)
    UNSCOPED_INFO("label " << res.label << ": " << to_string(res.outcome) << ", ring "
                           << res.ring_pixels << ", inliers " << res.inliers << ", rms "
                           << res.rms);
  CHECK(results[0].outcome == fill_outcome::negative_disparity);
  CHECK(results[1].outcome == fill_outcome::filled);
  CHECK(results[2].outcome == fill_outcome::poor_fit);
  CHECK(results[3].outcome == fill_outcome::sparse_ring);
  CHECK(results[3].ring_pixels == 5);
  CHECK(results[1].filled_pixels == 50 * 40);
  CHECK(results[1].inlier_share > 0.7f);
  CHECK(std::fabs(results[1].plane.a - 0.04) < 0.005);

  double worst = 0;
  long changed_outside = 0, mask_errors = 0;
  for (int y = 0; y < fill_scene::h; ++y)
    for (int x = 0; x < fill_scene::w; ++x) {
      const bool in = s.window.contains(x, y);
      if (in)
        worst = std::max(worst, std::fabs(s.disparity(x, y) - fill_scene::truth(x, y)));
      else
        changed_outside += !(s.disparity(x, y) == before(x, y) ||
                             (std::isinf(before(x, y)) && std::isinf(s.disparity(x, y))));
      mask_errors += filled(x, y) != (in ? 255 : 0);
    }
  CHECK(worst < 0.1);
  CHECK(changed_outside == 0);  // the other regions and every ring are left alone
  CHECK(mask_errors == 0);

  // the same again from the same input: the same numbers
  fill_scene s2;
  plane_fill_result again[4];
  REQUIRE(
      filler
          .compute(s2.disparity.view(), s2.dolp.view(), labels.view(), regions.regions(), 4, again)
          .ok());
  for (int i = 0; i < 4; ++i) {
    CHECK(again[i].outcome == results[i].outcome);
    CHECK(again[i].plane.c == results[i].plane.c);
  }
}

TEST_CASE("plane fill: with keep_in_front, disparities in front of the plane are kept",
          "[polarization][plane]") {
  // the window's pixels: a third behind the plane (a reflection), a third in front (an
  // occluder, the scene's 30..40), the rest as they are (in front, some invalid)
  fill_scene s;
  for (int y = s.window.y0; y <= s.window.y1; ++y)
    for (int x = s.window.x0; x <= s.window.x1; ++x)
      if ((x + y) % 3 == 0) s.disparity(x, y) = static_cast<float>(fill_scene::truth(x, y) - 5.0);
  const image<float> before = s.disparity_copy();
  plane_fill_parameters p;
  p.keep_in_front = 1.0f;
  const fill_run run(s, p);
  long replaced = 0, wrong = 0;
  for (int y = s.window.y0; y <= s.window.y1; ++y)
    for (int x = s.window.x0; x <= s.window.x1; ++x) {
      const float was = before(x, y);
      const bool behind = !std::isfinite(was) || was < fill_scene::truth(x, y);
      replaced += behind;
      if (behind)
        wrong += !(std::fabs(s.disparity(x, y) - fill_scene::truth(x, y)) < 0.1) ||
                 run.filled(x, y) != 255;
      else
        wrong += s.disparity(x, y) != was || run.filled(x, y) != 0;
    }
  CHECK(wrong == 0);
  CHECK(replaced > 50 * 40 / 3);
  CHECK(run.results[1].filled_pixels == replaced);
}

TEST_CASE("plane fill: with reflection_reach, patches behind the plane framed by it get the plane",
          "[polarization][plane]") {
  // beside the window, past a mullion on the plane: an unlabelled pane showing a reflection
  // (behind the plane), framed by the facade; below it a patch as far behind, framed by
  // something else (what is seen past a facade's edge); and a patch in front of the plane
  fill_scene s;
  const rect pane{105, 35, 116, 60}, past{104, 76, 112, 80}, front{105, 63, 116, 67};
  for (int y = 0; y < fill_scene::h; ++y)
    for (int x = 0; x < fill_scene::w; ++x) {
      const double t = fill_scene::truth(x, y);
      if (pane.contains(x, y)) s.disparity(x, y) = static_cast<float>(t - 5.0);
      if (rect{past.x0 - 2, past.y0 - 2, past.x1 + 2, past.y1 + 2}.contains(x, y))
        s.disparity(x, y) = static_cast<float>(past.contains(x, y) ? t - 5.0 : t + 9.0);
      if (front.contains(x, y)) s.disparity(x, y) = static_cast<float>(t + 4.0);
    }
  const image<float> before = s.disparity_copy();
  plane_fill_parameters p;
  p.reflection_reach = 24;
  const fill_run run(s, p);
  long pane_wrong = 0, kept_wrong = 0, changed = 0, wrong_change = 0, mask_errors = 0;
  for (int y = 0; y < fill_scene::h; ++y)
    for (int x = 0; x < fill_scene::w; ++x) {
      const double t = fill_scene::truth(x, y);
      if (pane.contains(x, y)) pane_wrong += !(std::fabs(s.disparity(x, y) - t) < 0.1);
      if (past.contains(x, y) || front.contains(x, y))
        kept_wrong += s.disparity(x, y) != before(x, y);
      if (s.window.contains(x, y)) continue;
      const bool moved = !(s.disparity(x, y) == before(x, y) ||
                           (std::isinf(before(x, y)) && std::isinf(s.disparity(x, y))));
      changed += moved;
      // only what was behind the plane, within reach of the window, and it lands on the plane
      if (moved)
        wrong_change += !(before(x, y) < t - p.reflection_margin) ||
                        !(std::fabs(s.disparity(x, y) - t) < 0.1) ||
                        x > s.window.x1 + p.reflection_reach ||
                        y > s.window.y1 + p.reflection_reach;
      mask_errors += run.filled(x, y) != (moved ? 255 : 0);
    }
  CHECK(pane_wrong == 0);
  CHECK(kept_wrong == 0);
  CHECK(wrong_change == 0);
  CHECK(mask_errors == 0);
  CHECK(changed >= 12 * 26);  // the pane, and the corrupted ring pixels behind the plane
  CHECK(run.results[1].reflection_pixels == changed);
  CHECK(run.results[1].filled_pixels == 50 * 40);

  // off (the default): nothing outside the window changes
  fill_scene s2;
  for (int y = pane.y0; y <= pane.y1; ++y)
    for (int x = pane.x0; x <= pane.x1; ++x)
      s2.disparity(x, y) = static_cast<float>(fill_scene::truth(x, y) - 5.0);
  const fill_run plain(s2, plane_fill_parameters{});
  CHECK(plain.results[1].reflection_pixels == 0);
  CHECK(s2.disparity(110, 40) == static_cast<float>(fill_scene::truth(110, 40) - 5.0));
}

TEST_CASE("plane fill: caller memory and bad input", "[polarization][plane][errors]") {
  fill_scene s;
  specular_regions regions = configured(fill_scene::w, fill_scene::h, specular_parameters{});
  image<std::int32_t> labels(fill_scene::w, fill_scene::h);
  REQUIRE(regions.compute(s.dolp.view(), labels.view()).ok());
  plane_fill_parameters p;
  const std::size_t bytes = plane_fill::required_bytes(fill_scene::w, fill_scene::h, p);
  REQUIRE(bytes > 0);
  aligned_buffer memory(bytes);
  plane_fill_result results[4];
  plane_fill f(fill_scene::w, fill_scene::h, p, memory.data(), memory.size());
  REQUIRE(f.state().ok());
  REQUIRE(f.compute(s.disparity.view(), s.dolp.view(), labels.view(), regions.regions(), 4, results)
              .ok());
  CHECK(results[1].outcome == fill_outcome::filled);
  plane_fill g(fill_scene::w, fill_scene::h, p, memory.data(), bytes - 64);
  CHECK(g.state().code() == errc::out_of_memory);
  CHECK(g.compute(s.disparity.view(), s.dolp.view(), labels.view(), regions.regions(), 4, results)
            .code() == errc::not_initialized);

  image<float> other(10, 10);
  CHECK(
      f.compute(other.view(), s.dolp.view(), labels.view(), regions.regions(), 4, results).code() ==
      errc::size_mismatch);
  CHECK(f.compute(s.disparity.view(), s.dolp.view(), labels.view(), nullptr, 4, results).code() ==
        errc::bad_parameter);
  specular_region outside = regions.regions()[0];
  outside.box.x1 = fill_scene::w;
  CHECK(f.compute(s.disparity.view(), s.dolp.view(), labels.view(), &outside, 1, results).code() ==
        errc::bad_parameter);
  CHECK(f.compute(s.disparity.view(), s.dolp.view(), labels.view(), regions.regions(), 0, nullptr)
            .ok());
  auto refused = [&](void (*change)(plane_fill_parameters&)) {
    plane_fill_parameters bad = p;
    change(bad);
    return plane_fill::validate(10, 10, bad).code() == errc::bad_parameter &&
           plane_fill(10, 10, bad).state().code() == errc::bad_parameter &&
           plane_fill::required_bytes(10, 10, bad) == 0;
  };
  CHECK(refused([](plane_fill_parameters& q) { q.ring_width = 0; }));
  CHECK(refused([](plane_fill_parameters& q) { q.ransac.inlier_threshold = 0.0f; }));
  CHECK(refused([](plane_fill_parameters& q) { q.min_inlier_share = 1.5f; }));
  CHECK(refused([](plane_fill_parameters& q) { q.keep_in_front = NAN; }));
  CHECK(refused([](plane_fill_parameters& q) { q.reflection_reach = -1; }));
  CHECK(refused([](plane_fill_parameters& q) { q.reflection_margin = 0.0f; }));
  CHECK(refused([](plane_fill_parameters& q) { q.reflection_support = 1.5f; }));
}
