// Overflow at the worst case, through the whole pipeline (issue 9). path_aggregation_test.cpp
// shows that the SGM stage alone reaches its bound 8 (max cost + P2) without overflowing 16
// bits; here the costs come from the census pipeline itself: 3 pyramid levels with the largest
// level weights (census bits x the sum of the weights at most 255), 8 paths, N = 256 and the
// largest P2 that construction accepts (exact sums; compact sums take P2 <= 254 and saturate
// their bytes instead), on scenes where every census bit differs:
//   - "free disparity": right = left, so d = 0 costs nothing while every d > x has no partner
//     pixel and costs the maximum at every level: the path costs climb to max cost + P2 and the
//     total to its bound, 8 (max cost + P2) < 65535;
//   - "complement": right = 255 - left on an image without ties in any census window, so at
//     d = 0 every census bit differs, and the costs are near the maximum everywhere.
// The disparities (sub-pixel, uniqueness, left-right check) must equal those of the composed
// scalar references in 32-bit-or-wider arithmetic (tests/reference), bit for bit, on every arch.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/census.hpp"
#include "reference/hierarchy.hpp"
#include "reference/pair_costs.hpp"
#include "reference/selection.hpp"
#include "reference/sgm.hpp"
#include "reference/trinocular.hpp"

using namespace tristereo;
using A = test_arch;

namespace {

// The largest P2 with paths x (max cost + P2) < 65535 (path_aggregation::configure's test).
int largest_p2(int paths, int max_cost) {
  return (0xFFFF - 1) / paths - max_cost;
}

enum class scene { free_disparity, complement };

// No two pixels of a 9x7 (or smaller) window are equal: v = x + 9 y (mod 256) differs by at
// most 31 inside one.
reference::grey make_left(int w, int h) {
  reference::grey g{w, h, std::vector<std::uint8_t>(static_cast<std::size_t>(w) * h)};
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      g.px[static_cast<std::size_t>(y) * w + x] = static_cast<std::uint8_t>((x + 9 * y + 3) % 256);
  return g;
}
reference::grey make_partner(const reference::grey& left, scene s) {
  reference::grey g = left;
  if (s == scene::complement)
    for (auto& v : g.px) v = static_cast<std::uint8_t>(255 - v);
  return g;
}

struct outcome {
  long mismatches = 0, valid = 0;
  long largest_sum = 0;  // the largest aggregated cost of the reference
};

template <class Window>
outcome compare(const std::vector<long>& sum, int w, int h, const matcher_parameters& p,
                const image<float>& out, const image<std::int16_t>& fixed) {
  outcome o;
  const auto expected =
      reference::select(sum, w, h, p.disparities, p.uniqueness, p.lr_tolerance, p.subpixel);
  for (long s : sum) o.largest_sum = s > o.largest_sum ? s : o.largest_sum;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float e = expected[static_cast<std::size_t>(y) * w + x], g = out(x, y);
      const std::int16_t fe = std::isfinite(e) ? static_cast<std::int16_t>(std::lround(e * 16))
                                               : invalid_fixed_disparity;
      o.mismatches += std::memcmp(&e, &g, sizeof e) != 0;
      o.mismatches += fixed(x, y) != fe;
      o.valid += std::isfinite(e);
    }
  return o;
}

// exact: uint16 sums with the largest P2 they take; compact: saturating bytes with P2 = 254
template <class Window>
void check_binocular(scene s, int w, int h, const std::uint8_t (&weights)[3], bool exact) {
  constexpr int paths = 8, levels_used = 3;
  matcher_parameters p;
  p.disparities = 256;
  p.exact_sums = exact;
  for (int l = 0; l < 3; ++l) p.level_weights[l] = weights[l];
  const int max_cost = (weights[0] + weights[1] + weights[2]) * Window::max_cost;
  REQUIRE(max_cost <= 255);
  const int p2 = exact ? largest_p2(paths, max_cost) : 254;
  p.penalties = {static_cast<std::uint16_t>(Window::max_cost / 4), static_cast<std::uint16_t>(p2),
                 0};
  p.uniqueness = 0.01f;
  p.lr_tolerance = 1;
  using matcher = binocular<Window, sgm<paths>, levels<levels_used>, A>;
  // the largest P2 is accepted, one more is not
  REQUIRE(matcher::validate(w, h, p).ok());
  matcher_parameters over = p;
  over.penalties.p2 = static_cast<std::uint16_t>(p2 + 1);
  CHECK(matcher::validate(w, h, over).code() == errc::bad_parameter);

  const reference::grey left = make_left(w, h), right = make_partner(left, s);
  matcher m(w, h, p);
  REQUIRE(m.state().ok());
  image<float> out(w, h);
  image<std::int16_t> fixed(w, h);
  REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
  REQUIRE(m.compute(left.view(), right.view(), fixed.view()).ok());

  const auto cost = reference::pair_costs(left, right, false, Window::width, Window::height,
                                          Window::bits, p.disparities, levels_used, p);
  int largest_cost = 0;
  for (int c : cost.c) largest_cost = c > largest_cost ? c : largest_cost;
  const auto sum = reference::sgm(cost.c, w, h, p.disparities, paths, p.penalties.p1,
                                  p.penalties.p2, 0, {}, !exact);
  const outcome o = compare<Window>(sum, w, h, p, out, fixed);
  INFO((exact ? "exact" : "compact")
       << " sums, " << Window::width << "x" << Window::height << " census, weights "
       << int(weights[0]) << "," << int(weights[1]) << "," << int(weights[2]) << ", max cost "
       << max_cost << ", P2 " << p2 << ", "
       << (s == scene::complement ? "complement" : "free disparity") << ": largest cost "
       << largest_cost << ", largest sum " << o.largest_sum);
  CHECK(largest_cost == max_cost);  // every census bit differs at every level somewhere
  CHECK(o.largest_sum < 0xFFFF);
  // the bound is reached (compact: every path saturated)
  if (s == scene::free_disparity)
    CHECK(o.largest_sum == (exact ? paths * (max_cost + p2) : paths * 255));
  CHECK(o.mismatches == 0);
  CHECK(o.valid > 0);
}

}  // namespace

TEST_CASE("the 3-level pipeline at the worst case does not overflow 16 bits",
          "[overflow][pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  // A path climbs to the bound in P2 / max cost (about 33) steps over costs at the maximum, so
  // the pixels where all 8 do lie 33 pixels from the top and bottom (72 rows), at least 33 from
  // the left and 33 below d (x - d < 0 all the way for the path from the right).
  const int w = 260, h = 72;
  const std::uint8_t fine_heavy[3] = {2, 1, 1}, coarse_heavy[3] = {1, 1, 2},
                     middle_heavy[3] = {1, 2, 1};
  for (bool exact : {true, false}) {
    check_binocular<census_9x7>(scene::free_disparity, w, h, fine_heavy, exact);  // 4 x 62 = 248
    check_binocular<census_9x7>(scene::free_disparity, w, h, coarse_heavy, exact);
    check_binocular<census_9x7>(scene::complement, w, h, middle_heavy, exact);
    const std::uint8_t ten[3] = {8, 1, 1};  // 10 x 24 = 240
    check_binocular<census_5x5>(scene::complement, w, h, ten, exact);
  }
}

TEST_CASE("the 3-level trinocular pipeline at the worst case equals the references",
          "[overflow][trinocular]") {
  TRISTEREO_REQUIRE_CPU();
  // N is bounded by the height for the top camera: 64 disparities on 96 rows
  const int w = 90, h = 96;
  for (bool exact : {true, false}) {
    matcher_parameters p;
    p.disparities = 64;
    p.exact_sums = exact;
    p.level_weights[0] = 2;
    p.level_weights[1] = 1;
    p.level_weights[2] = 1;
    const int max_cost = 4 * census_9x7::max_cost, p2 = exact ? largest_p2(8, max_cost) : 254;
    p.penalties = {15, static_cast<std::uint16_t>(p2), 0};
    using matcher = trinocular<census_9x7, sgm<8>, levels<3>, A>;
    matcher m(w, h, p);
    REQUIRE(m.state().ok());
    matcher_parameters over = p;
    over.penalties.p2 = static_cast<std::uint16_t>(p2 + 1);
    CHECK(matcher(w, h, over).state().code() == errc::bad_parameter);
    // base without ties; right and top its complement: every census bit differs at d = 0
    const reference::grey base = make_left(w, h), right = make_partner(base, scene::complement);
    reference::grey top = right;
    image<float> out(w, h);
    image<std::int16_t> fixed(w, h);
    REQUIRE(m.compute(base.view(), right.view(), top.view(), out.view()).ok());
    REQUIRE(m.compute(base.view(), right.view(), top.view(), fixed.view()).ok());
    const auto ch = reference::pair_costs(base, right, false, 9, 7, 62, p.disparities, 3, p);
    const auto cv = reference::pair_costs(base, top, true, 9, 7, 62, p.disparities, 3, p);
    const auto wh = reference::weights(base, 9, 7, p.weight_regularization);
    const auto cost = reference::combine(ch, cv, wh, 64);
    const auto sum = reference::sgm(cost.c, w, h, p.disparities, 8, p.penalties.p1, p.penalties.p2,
                                    0, {}, !exact);
    const outcome o = compare<census_9x7>(sum, w, h, p, out, fixed);
    INFO((exact ? "exact" : "compact") << " sums, largest sum " << o.largest_sum);
    CHECK(o.largest_sum < 0xFFFF);
    CHECK(o.mismatches == 0);
    CHECK(o.valid > 0);
  }
}
