// The binocular pipeline against the composed scalar references (census, hierarchy, SGM,
// selection), bit for bit (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/census.hpp"
#include "reference/pair_costs.hpp"
#include "reference/random.hpp"
#include "reference/selection.hpp"
#include "reference/sgm.hpp"
#include "reference/speckle.hpp"
#include "stage_checks.hpp"

namespace {

// A textured random image and a shifted, re-noised copy, so that matching has a real answer:
// shifts min_disparity + 3 (left half) and min_disparity + far (right half), inside the range
// searched.
struct textured_pair {
  std::vector<std::uint8_t> ls, rs;
  image_view<std::uint8_t> left, right;
  textured_pair(int w, int h, std::ptrdiff_t stride, int min_disparity, int far, std::uint64_t seed)
      : left(reference::random_image(ls, w, h, stride, seed, 200)),
        right(reference::random_image(rs, w, h, stride, seed + 1, 200)) {
    reference::rng r(seed + 2);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int shift = min_disparity + (x < w / 2 ? 3 : far);
        if (x + shift >= 0 && x + shift < w && r.uniform(0, 9) != 0)
          right(x, y) = static_cast<std::uint8_t>(left(x + shift, y) + r.uniform(0, 3));
      }
  }
};

// The aggregated costs S of the pair by the composed references (census, hierarchy, SGM).
template <class Window, int Paths, int Levels>
std::vector<long> reference_sums(const textured_pair& t, const matcher_parameters& p) {
  const auto cost = reference::pair_costs(reference::to_grey(t.left), reference::to_grey(t.right),
                                          false, Window::width, Window::height, Window::bits,
                                          p.disparities, Levels, p, p.min_disparity);
  return reference::sgm(cost.c, t.left.width, t.left.height, p.disparities, Paths, p.penalties.p1,
                        p.penalties.p2, p.penalties.adaptive_scale, t.left, !p.exact_sums);
}

template <class Window, int Paths, int Levels>
void check_pipeline(int w, int h, std::ptrdiff_t stride, const matcher_parameters& p,
                    std::uint64_t seed) {
  const textured_pair t(w, h, stride, p.min_disparity, 7, seed);
  const auto &left = t.left, &right = t.right;
  binocular<Window, sgm<Paths>, levels<Levels>, A> m(w, h, p);
  REQUIRE(m.state().ok());
  image<float> out(w, h);
  REQUIRE(m.compute(left, right, out.view()).ok());
  image<std::int16_t> fixed(w, h);
  REQUIRE(m.compute(left, right, fixed.view()).ok());

  const auto sum = reference_sums<Window, Paths, Levels>(t, p);
  reference::disparity_grid<float> expected{
      w, h,
      reference::select(sum, w, h, p.disparities, p.uniqueness, p.lr_tolerance, p.subpixel,
                        p.min_disparity)};
  // OpenCV's invalid value, (min_disparity - 1) x 16, where -1 is inside the range
  const std::int16_t invalid = p.min_disparity < 0 ? (p.min_disparity - 1) * 16 : -16;
  reference::disparity_grid<std::int16_t> fixed_expected{w, h, {}};
  for (const float e : expected.px)
    fixed_expected.px.push_back(std::isfinite(e) ? static_cast<std::int16_t>(std::lround(e * 16))
                                                 : invalid);
  // the speckle filter on each encoding of the selected disparities
  long long removed = 0;
  if (p.speckle_size > 0) {
    removed = reference::speckle_filter(expected, p.speckle_size, p.speckle_range);
    CHECK(reference::speckle_filter(fixed_expected, p.speckle_size, p.speckle_range, invalid) ==
          removed);
  }
  long mismatches = 0, fixed_mismatches = 0, valid = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float e = expected.at(x, y);
      const float g = out(x, y);
      mismatches += std::memcmp(&e, &g, sizeof e) != 0;
      fixed_mismatches += fixed(x, y) != fixed_expected.at(x, y);
      valid += std::isfinite(e);
    }
  INFO(Window::width << "x" << Window::height << ", " << Paths << " paths, " << Levels
                     << " levels, " << w << "x" << h << " N = " << p.disparities << " from "
                     << p.min_disparity << ", speckle " << p.speckle_size << " / "
                     << p.speckle_range << " px");
  CHECK(mismatches == 0);
  CHECK(fixed_mismatches == 0);
  CHECK(valid > 0);
  CHECK((p.speckle_size == 0 || removed > 0));
}

}  // namespace

TEST_CASE("binocular pipeline equals the composed scalar references", "[pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  // compact sums (the default: saturating byte paths, averaged forward sums) and exact ones
  for (bool exact : {false, true}) {
    INFO((exact ? "exact" : "compact") << " sums");
    matcher_parameters p;
    p.exact_sums = exact;
    p.disparities = 16;
    check_pipeline<census_9x7, 8, 1>(61, 29, 64, p, 1);
    check_pipeline<census_9x7, 8, 3>(61, 29, 64, p, 11);
    p.disparities = 1;
    check_pipeline<census_5x5, 4, 1>(7, 3, 7, p, 2);
    check_pipeline<census_5x5, 4, 3>(7, 3, 7, p, 12);
    p.disparities = 17;
    p.penalties = {7, 90, 16};
    p.uniqueness = 0.1f;
    p.lr_tolerance = 1;
    check_pipeline<census_7x7, 8, 2>(83, 21, 90, p, 3);
    p.speckle_size = 6;  // and the speckle filter after selection
    p.speckle_range = 1.5f;
    check_pipeline<census_7x7, 8, 2>(83, 21, 90, p, 3);
    p.speckle_size = 0;
    p.upsample = {disparity_interpolation::paper, spatial_interpolation::bilinear};
    p.level_weights[1] = 2;
    check_pipeline<census_7x7, 8, 2>(83, 21, 90, p, 13);
    p.disparities = 33;
    p.subpixel = false;
    p.lr_tolerance = 0;
    p.upsample = {disparity_interpolation::unbiased, spatial_interpolation::bilinear};
    p.level_weights[0] = 2;
    p.level_weights[1] = 1;
    check_pipeline<census_9x7, 4, 3>(120, 17, 128, p, 4);
    p.speckle_size = 40;  // integer disparities, equal ones only
    p.speckle_range = 0.0f;
    check_pipeline<census_9x7, 4, 3>(120, 17, 128, p, 4);
    // the sweep's pixel loops with the vector count fixed at compile time (1, 2 and 4 vectors
    // a pixel, depending on the arch) and the general one
    p = matcher_parameters{};
    p.exact_sums = exact;
    for (int n : {100, 200}) {
      p.disparities = n;
      check_pipeline<census_9x7, 8, 1>(230, 6, 256, p, 5 + static_cast<std::uint64_t>(n));
    }
  }
}

TEST_CASE("binocular pipeline with a minimum disparity equals the composed scalar references",
          "[pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  // (the configurations of the test above: each new one costs every arch's build a pipeline)
  for (bool exact : {false, true}) {
    INFO((exact ? "exact" : "compact") << " sums");
    matcher_parameters p;
    p.exact_sums = exact;
    p.disparities = 16;
    p.lr_tolerance = 1;
    p.min_disparity = -5;  // converging cameras: the range straddles 0
    check_pipeline<census_9x7, 8, 1>(61, 29, 64, p, 21);
    p.min_disparity = -60;  // the range's ends at the image's: few pixels have any partner
    check_pipeline<census_9x7, 8, 1>(61, 29, 64, p, 22);
    p.min_disparity = 45;
    check_pipeline<census_9x7, 8, 1>(61, 29, 64, p, 23);
    p.disparities = 17;
    p.min_disparity = 7;
    p.uniqueness = 0.1f;
    p.speckle_size = 6;
    p.speckle_range = 1.5f;
    check_pipeline<census_5x5, 4, 1>(83, 21, 90, p, 24);
    p.min_disparity = -7;     // the fixed-point invalid value moves below the range
    p.speckle_range = 0.25f;  // (at 1.5 px this scene has no small region)
    check_pipeline<census_5x5, 4, 1>(83, 21, 90, p, 25);
    p.speckle_size = 0;
    p.uniqueness = 0;
    p.disparities = 20;
    p.min_disparity = -6;  // the coarse level from -3
    p.lr_tolerance = 0;
    check_pipeline<census_7x7, 8, 2>(83, 21, 90, p, 26);
    p.disparities = 33;
    p.min_disparity = 8;
    p.subpixel = false;
    p.upsample = {disparity_interpolation::unbiased, spatial_interpolation::bilinear};
    check_pipeline<census_9x7, 4, 3>(120, 17, 128, p, 27);
    p.min_disparity = -12;
    p.subpixel = true;
    check_pipeline<census_5x5, 4, 3>(120, 17, 128, p, 28);
  }
}

TEST_CASE("binocular pipeline refuses a disparity range off the image", "[pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  const auto refused = [](int scales, int min_disparity, int n) {
    matcher_parameters p;
    p.disparities = n;
    p.min_disparity = min_disparity;
    const status s = scales == 1 ? binocular<census_9x7, sgm<8>, levels<1>, A>::validate(64, 32, p)
                     : scales == 2
                         ? binocular<census_9x7, sgm<8>, levels<2>, A>::validate(64, 32, p)
                         : binocular<census_9x7, sgm<8>, levels<3>, A>::validate(64, 32, p);
    INFO(scales << " levels, " << n << " disparities from " << min_disparity << ": "
                << s.message());
    return !s && s.code() == errc::bad_disparity_range;
  };
  CHECK_FALSE(refused(1, -63, 16));  // -63 .. -48: inside (-64, 64)
  CHECK_FALSE(refused(1, 48, 16));   // 48 .. 63
  CHECK(refused(1, -64, 16));
  CHECK(refused(1, 49, 16));
  CHECK(refused(1, 1000, 16));
  CHECK(refused(2, -7, 16));  // odd with two levels
  CHECK_FALSE(refused(2, -8, 16));
  CHECK(refused(3, -6, 16));  // not a multiple of 4 with three
  CHECK_FALSE(refused(3, 8, 16));
  // what the fixed-point output holds: [-2047, 2047]
  matcher_parameters p;
  p.disparities = 16;
  p.min_disparity = 2040;
  CHECK(binocular<census_9x7, sgm<8>, levels<1>, A>::validate(5000, 8, p).code() ==
        errc::bad_disparity_range);
  p.min_disparity = -2047;
  CHECK(binocular<census_9x7, sgm<8>, levels<1>, A>::validate(5000, 8, p).ok());
  p.min_disparity = -2048;
  CHECK(binocular<census_9x7, sgm<8>, levels<1>, A>::validate(5000, 8, p).code() ==
        errc::bad_disparity_range);
}

namespace {

// The optional outputs (confidence, the right view) against the reference selection, in one
// thread and in three (whose strips select whole rows from the ring).
template <class Window, int Paths, int Levels>
void check_outputs(int w, int h, const matcher_parameters& p, std::uint64_t seed) {
  const textured_pair t(w, h, w, p.min_disparity, 6, seed);
  const auto &left = t.left, &right = t.right;
  const auto sum = reference_sums<Window, Paths, Levels>(t, p);
  const auto want = reference::select_views(sum, w, h, p.disparities, p.uniqueness, p.lr_tolerance,
                                            p.subpixel, p.min_disparity);
  binocular<Window, sgm<Paths>, levels<Levels>, A> m(w, h, p);
  REQUIRE(m.state().ok());
  for (int threads : {1, 3}) {
    image<float> d(w, h), confidence(w, h), right_view(w, h);
    thread_pool pool(threads);
    REQUIRE(m.compute(left, right, d.view(), {confidence.view(), right_view.view()}, pool).ok());
    long mismatches[3] = {}, right_valid = 0, ranked = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        const float got[3] = {d(x, y), confidence(x, y), right_view(x, y)};
        const float expected[3] = {want.disparity[i], want.confidence[i], want.right[i]};
        for (int k = 0; k < 3; ++k)
          mismatches[k] += std::memcmp(&got[k], &expected[k], sizeof(float)) != 0;
        right_valid += std::isfinite(want.right[i]);
        ranked += want.confidence[i] > 0.0f && want.confidence[i] < 1.0f;
      }
    INFO(Window::width << "x" << Window::height << ", " << Paths << " paths, " << Levels
                       << " levels, N = " << p.disparities << " from " << p.min_disparity << ", lr "
                       << p.lr_tolerance << ", " << threads << " threads");
    CHECK(mismatches[0] == 0);
    CHECK(mismatches[1] == 0);
    CHECK(mismatches[2] == 0);
    CHECK(right_valid > w * h / 2);
    CHECK(ranked > w * h / 2);
  }
}

}  // namespace

TEST_CASE("binocular confidence and right view equal the reference selection", "[pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  matcher_parameters p;
  p.right_view = true;
  p.disparities = 16;
  check_outputs<census_9x7, 8, 1>(200, 23, p, 31);
  p.lr_tolerance = 1;  // the right view's mirror check
  p.uniqueness = 0.05f;
  p.min_disparity = -3;
  check_outputs<census_9x7, 8, 1>(200, 23, p, 32);
  p.lr_tolerance = -1;
  p.subpixel = false;
  p.min_disparity = 4;
  check_outputs<census_9x7, 4, 3>(200, 23, p, 33);
  // the right view is asked for at construction
  matcher_parameters q;
  q.disparities = 16;
  binocular<census_9x7, sgm<8>, levels<1>, A> m(64, 16, q);
  image<std::uint8_t> img(64, 16);
  image<float> d(64, 16), other(64, 16), small(63, 16);
  CHECK(m.compute(img.view(), img.view(), d.view(), {{}, other.view()}).code() ==
        errc::bad_parameter);
  CHECK(m.compute(img.view(), img.view(), d.view(), {small.view(), {}}).code() ==
        errc::size_mismatch);
  CHECK(m.compute(img.view(), img.view(), d.view(), {other.view(), {}}).ok());
}
