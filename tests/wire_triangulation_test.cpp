// Semantic wire triangulation: analytic wires of known depth, where edges are matched, and
// the errors for bad probability maps.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include <tristereo/tristereo.hpp>

#include "reference/scenes.hpp"

using namespace tristereo;

namespace {
constexpr int w = 200, h = 150, n = 32;
constexpr double fg = 17.0, bg = 5.0;

struct outcome {
  double on_wire = 0;  // share of wire pixels within 1 px of the wire's disparity, percent
  double dense = 0;    // the same for the dense trinocular result alone
  long matched = 0, outside = 0;  // matched chain pixels; of those, not on a wire edge pixel
};

outcome run(const reference::wire_scene& s) {
  matcher_parameters p;
  p.disparities = n;
  trinocular<> dense(w, h, p);
  image<float> d(w, h), alone(w, h);
  REQUIRE(dense.compute(s.base.view(), s.right.view(), s.top.view(), d.view()).ok());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) alone(x, y) = d(x, y);
  wire_triangulation<> wires(w, h, n, 3, wire_parameters{});
  REQUIRE(wires.state().ok());
  wire_inputs in;
  in.base = s.base.view();
  in.right = s.right.view();
  in.top = s.top.view();
  image<std::uint8_t> flags(w, h);
  REQUIRE(wires.compute(in, d.view(), flags.view()).ok());
  outcome o;
  long total = 0, good = 0, good_dense = 0;
  for (int y = 10; y < h - n; ++y)  // rows and columns that both partners see
    for (int x = n + 5; x < w - 5; ++x) {
      if (!s.wire(x, y)) continue;
      ++total;
      good += std::fabs(d(x, y) - fg) <= 1.0;
      good_dense += std::fabs(alone(x, y) - fg) <= 1.0;
    }
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      if (std::isfinite(wires.wire_disparity()(x, y))) {
        ++o.matched;
        o.outside += wires.wire_edges(0)(x, y) == 0;
      }
  REQUIRE(total > 50);
  o.on_wire = 100.0 * good / total;
  o.dense = 100.0 * good_dense / total;
  return o;
}

outcome run(double degrees, double thickness) {
  reference::wire_scene s;
  reference::wire_triple(s, w, h, degrees, thickness, fg, bg, 21);
  return run(s);
}
}  // namespace

TEST_CASE("wires of known depth are recovered within a pixel", "[wires]") {
  // Measured: 3 px wires 100 % at 0, 25 and 60 degrees, and 1 px wires horizontally, where the
  // dense matcher alone has them too (99.5-100 %); 1 px wires 82.1 % at 25 and 63.7 % at 60
  // degrees (the dense matcher alone: 61.8 and 58.1 %), bounds 2 points below. A one-pixel
  // oblique digital line has two Canny edges that meet at every step, so its chains come in
  // short pieces.
  for (double degrees : {0.0, 25.0, 60.0})
    for (double thickness : {1.0, 3.0}) {
      const outcome o = run(degrees, thickness);
      INFO("wire at " << degrees << " degrees, " << thickness << " px: " << o.on_wire
                      << " % within 1 px (dense alone " << o.dense << " %), " << o.matched
                      << " chain pixels matched");
      const bool thin_oblique = thickness < 2 && degrees > 0;
      CHECK(o.on_wire >= (!thin_oblique ? 98.0 : degrees < 45 ? 80.0 : 61.5));
      CHECK(o.on_wire >= o.dense);  // merging never loses the wire the dense matcher had
      if (thin_oblique && degrees < 45) CHECK(o.on_wire >= o.dense + 15.0);
      CHECK(o.matched > 0);
      CHECK(o.outside == 0);  // only wire edge pixels are ever matched
    }
}

TEST_CASE("edges outside wire regions are never matched", "[wires]") {
  // a strong vertical step edge and no wire: the probability map (all zero) allows nothing
  image<std::uint8_t> base(120, 80), right(120, 80), top(120, 80), none(120, 80);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x) {
      base(x, y) = x < 60 ? 30 : 220;
      right(x, y) = x < 54 ? 30 : 220;
      top(x, y) = x < 60 ? 30 : 220;
    }
  wire_triangulation<> wires(120, 80, 16, 3, wire_parameters{});
  wire_inputs in;
  in.base = base.view();
  in.right = right.view();
  in.top = top.view();
  for (auto& p : in.probability) p = none.view();
  image<float> d(120, 80);
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x) d(x, y) = 3.0f;
  REQUIRE(wires.compute(in, d.view()).ok());
  CHECK(wires.matched_pixels() == 0);
  long changed = 0;
  for (int y = 0; y < 80; ++y)
    for (int x = 0; x < 120; ++x) changed += d(x, y) != 3.0f;
  CHECK(changed == 0);
}

TEST_CASE("wire probability maps of the wrong size or with NaN are refused", "[wires][errors]") {
  image<std::uint8_t> a(64, 48), b(64, 48), c(64, 48), small(64, 47);
  image<float> f(64, 48), d(64, 48);
  wire_triangulation<> wires(64, 48, 16, 3, wire_parameters{});
  wire_inputs in;
  in.base = a.view();
  in.right = b.view();
  in.top = c.view();
  CHECK(wires.compute(in, d.view()).ok());
  in.probability[1] = small.view();
  CHECK(wires.compute(in, d.view()).code() == errc::size_mismatch);
  in.probability[1] = {};
  f(10, 10) = std::numeric_limits<float>::quiet_NaN();
  in.probability_float[0] = f.view();
  CHECK(wires.compute(in, d.view()).code() == errc::bad_parameter);
  f(10, 10) = 1.5f;
  CHECK(wires.compute(in, d.view()).code() == errc::bad_parameter);
  f(10, 10) = 0.5f;
  CHECK(wires.compute(in, d.view()).ok());
  in.probability[0] = a.view();  // both kinds for one image
  CHECK(wires.compute(in, d.view()).code() == errc::bad_parameter);
  CHECK(wire_triangulation<>(64, 48, 65, 3, wire_parameters{}).state().code() ==
        errc::bad_disparity_range);
  CHECK(wire_triangulation<>(64, 48, 16, 4, wire_parameters{}).state().code() ==
        errc::bad_parameter);
}

TEST_CASE("thin wires along the horizontal baseline are the wire stage's, not the dense matcher's",
          "[wires]") {
  // Wires of 0.5 to 1 px, antialiased, within 12 degrees of the horizontal baseline, in front of
  // the textured background: the census windows see mostly background, so the dense
  // (trinocular) matcher gives most wire pixels the background's depth; the wire stage matches
  // their edges in the vertical pair. Bounds: the measured share less 2 points (3 of the 160-320
  // wire pixels); the dense matcher alone, the stage switched off, fails every one of them.
  struct thin_case {
    double degrees, thickness, stage, dense;  // measured: % within 1 px with the stage, without
  };
  const thin_case cases[] = {
      {0, 0.5, 99.37, 72.78},  {4, 0.5, 93.04, 24.68},   {4, 0.75, 98.73, 53.16},
      {8, 0.5, 85.53, 16.35},  {8, 0.75, 98.74, 38.36},  {8, 1.0, 100.0, 60.38},
      {12, 0.5, 82.50, 13.12}, {12, 0.75, 98.75, 38.75}, {12, 1.0, 100.0, 58.75},
      {-6, 0.5, 96.23, 17.61}, {-6, 0.75, 100.0, 61.64},
  };
  for (const thin_case& c : cases) {
    reference::wire_scene s;
    reference::thin_wire_triple(s, w, h, c.degrees, c.thickness, fg, bg, 0.35, 21);
    const outcome o = run(s);
    INFO("wire at " << c.degrees << " degrees, " << c.thickness << " px: " << o.on_wire
                    << " % within 1 px (measured " << c.stage << "), dense alone " << o.dense
                    << " % (measured " << c.dense << "), " << o.matched << " chain pixels matched");
    const double bound = c.stage - 2.0;
    CHECK(o.on_wire >= bound);
    CHECK(o.dense < bound);  // the control: without the stage the test fails
    CHECK(o.outside == 0);
  }
}
