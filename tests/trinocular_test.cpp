// The trinocular kernels and pipeline against scalar references, on the arch this program is
// compiled for (one program per arch).
#include <catch2/catch.hpp>

#include <cmath>
#include <cstring>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "executors.hpp"
#include "reference/census.hpp"
#include "reference/hierarchy.hpp"
#include "reference/pair_costs.hpp"
#include "reference/random.hpp"
#include "reference/selection.hpp"
#include "reference/sgm.hpp"
#include "reference/trinocular.hpp"

using namespace tristereo;
using A = test_arch;

TEST_CASE("weighted byte average equals its definition", "[simd]") {
  TRISTEREO_REQUIRE_CPU();
  using b8 = simd::batch<std::uint8_t, A>;
  constexpr int n = static_cast<int>(simd::lanes<std::uint8_t, A>());
  reference::rng r(3);
  for (int trial = 0; trial < 300; ++trial) {
    alignas(64) std::uint8_t a[64], b[64], w[64], got[64], gen[64];
    for (int i = 0; i < 64; ++i) {
      a[i] = static_cast<std::uint8_t>(r.next());
      b[i] = static_cast<std::uint8_t>(r.next());
      w[i] = static_cast<std::uint8_t>(r.uniform(0, 64));
    }
    const b8 va = b8::load_aligned(a), vb = b8::load_aligned(b), vw = b8::load_aligned(w);
    simd::weighted_average<A>(va, vb, vw).store_aligned(got);
    simd::kernel::weighted_average<A>(va, vb, vw, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n; ++i) {
      const int want = (w[i] * a[i] + (64 - w[i]) * b[i] + 32) / 64;
      REQUIRE(got[i] == want);
      REQUIRE(gen[i] == want);
    }
  }
}

TEST_CASE("vertical-pair costs equal the scalar reference", "[trinocular][cost]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 500;
  for (auto s : {std::pair<int, int>{1, 1}, {7, 3}, {33, 40}, {97, 70}, {631, 300}})
    for (int n : {1, 15, 16, 17, 64, 128}) {
      const int w = s.first, h = s.second;
      if (n > h) continue;
      std::vector<std::uint8_t> bs, ts;
      const auto base = reference::random_image(bs, w, h, w + 3, seed++);
      const auto top = reference::random_image(ts, w, h, w + 3, seed++);
      // the top image transposed, the base as it is, both codes in the transposed window's order
      using W = census_9x7::transposed;
      using B = column_major_window<census_9x7>;
      image<std::uint8_t> tt(h, w);
      REQUIRE(transpose<std::uint8_t>(top, tt.view()).ok());
      const int n8 = padded_disparities<std::uint8_t, A>(n);
      census_image cb, ct;
      REQUIRE(cb.resize<B>(w, h, 0, false).ok());
      REQUIRE(ct.resize<W>(h, w, n8, false).ok());
      image<std::uint8_t> scratch(w + h + 128, w + h);
      REQUIRE(census_transform<B, A>(base, cb.view(), scratch.view()).ok());
      REQUIRE(census_transform<W, A>(tt.view(), ct.view(), scratch.view()).ok());
      cost_volume<std::uint8_t> v;
      REQUIRE(v.resize(w, h, n, n8).ok());
      REQUIRE(vertical_cost<census_9x7, A>(cb.view(), ct.view(), v.view()).ok());
      const auto expected = reference::vertical_cost(reference::census(base, 9, 7),
                                                     reference::census(top, 9, 7), w, h, n, 62);
      long mismatches = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
          for (int d = 0; d < n; ++d) mismatches += v.view().at(x, y)[d] != expected.at(x, y, d);
      INFO(w << "x" << h << " N = " << n);
      CHECK(mismatches == 0);
    }
}

TEST_CASE("structure-tensor weights equal the brute-force reference and lie in [0, 1]",
          "[trinocular][weights]") {
  for (auto s : {std::pair<int, int>{1, 1}, {5, 9}, {61, 37}}) {
    std::vector<std::uint8_t> storage;
    const auto img = reference::random_image(storage, s.first, s.second, s.first, 9, 256);
    image<std::uint8_t> w(s.first, s.second);
    std::vector<std::byte> scratch(weights_scratch_bytes(s.first));
    REQUIRE(structure_tensor_weights(img, w.view(), 9, 7, 16, scratch.data(), scratch.size()).ok());
    const auto expected = reference::weights(reference::to_grey(img), 9, 7, 16);
    long mismatches = 0;
    for (int y = 0; y < s.second; ++y)
      for (int x = 0; x < s.first; ++x) {
        mismatches += w(x, y) != expected[static_cast<std::size_t>(y) * s.first + x];
        REQUIRE(w(x, y) <= weight_one);  // w_h in [0, 1]; w_v = 1 - w_h by construction
      }
    CHECK(mismatches == 0);
  }
  // stripes decide: vertical stripes (structure along x) go to the horizontal pair, horizontal
  // stripes to the vertical pair, a flat image splits evenly
  image<std::uint8_t> v(40, 30), hz(40, 30), flat(40, 30);
  for (int y = 0; y < 30; ++y)
    for (int x = 0; x < 40; ++x) {
      v(x, y) = static_cast<std::uint8_t>((x / 3) % 2 ? 200 : 40);
      hz(x, y) = static_cast<std::uint8_t>((y / 3) % 2 ? 200 : 40);
      flat(x, y) = 90;
    }
  image<std::uint8_t> w(40, 30);
  std::vector<std::byte> scratch(weights_scratch_bytes(40));
  REQUIRE(
      structure_tensor_weights(v.view(), w.view(), 9, 7, 16, scratch.data(), scratch.size()).ok());
  CHECK(w(20, 15) >= 62);
  REQUIRE(
      structure_tensor_weights(hz.view(), w.view(), 9, 7, 16, scratch.data(), scratch.size()).ok());
  CHECK(w(20, 15) <= 2);
  REQUIRE(structure_tensor_weights(flat.view(), w.view(), 9, 7, 16, scratch.data(), scratch.size())
              .ok());
  CHECK(w(20, 15) == 32);
  image<std::uint8_t> wrong(39, 30);
  CHECK(structure_tensor_weights(v.view(), wrong.view(), 9, 7, 16, scratch.data(), scratch.size())
            .code() == errc::size_mismatch);
}

namespace {

template <int Levels>
void check_trinocular(int w, int h, const matcher_parameters& p, std::uint64_t seed) {
  std::vector<std::uint8_t> bs, rs, ts;
  const auto base = reference::random_image(bs, w, h, w + 1, seed, 200);
  const auto right = reference::random_image(rs, w, h, w + 1, seed + 1, 200);
  const auto top = reference::random_image(ts, w, h, w + 1, seed + 2, 200);
  const int dh = p.min_disparity + 4, dv = p.min_disparity + 3;  // inside the range searched
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      if (x + dh >= 0 && x + dh < w) right(x, y) = base(x + dh, y);
      if (y - dv >= 0 && y - dv < h) top(x, y) = base(x, y - dv);  // base(x, y) at top(x, y + dv)
    }
  trinocular<census_9x7, sgm<8>, levels<Levels>, A> m(w, h, p);
  REQUIRE(m.state().ok());
  image<float> out(w, h);
  REQUIRE(m.compute(base, right, top, out.view()).ok());

  // the top camera's range (DESIGN.md step 6): ratio x [m, m + N - 1] in whole disparities
  // from a multiple of 2^(levels - 1), and one more for the interpolation
  const int ratio64 = static_cast<int>(std::lround(p.vertical_ratio * 64)), m0 = p.min_disparity;
  const int step = 1 << (Levels - 1);
  int mv = m0, nv = p.disparities;
  if (ratio64 != 64) {
    mv = static_cast<int>(std::floor(std::floor(ratio64 * m0 / 64.0) / step)) * step;
    nv = static_cast<int>(std::ceil(ratio64 * (m0 + p.disparities - 1) / 64.0)) - mv + 2;
  }
  const auto gb = reference::to_grey(base), gr = reference::to_grey(right),
             gt = reference::to_grey(top);
  const auto ch = reference::pair_costs(gb, gr, false, 9, 7, 62, p.disparities, Levels, p, m0);
  auto cv = reference::pair_costs(gb, gt, true, 9, 7, 62, nv, Levels, p, mv);
  if (ratio64 != 64) cv = reference::resample(cv, p.disparities, ratio64, m0, mv);
  const auto wh = p.weighting == trinocular_weighting::sum
                      ? std::vector<int>(static_cast<std::size_t>(w) * h, 32)
                      : reference::weights(gb, 9, 7, p.weight_regularization);
  const auto cost = reference::combine(ch, cv, wh, ratio64, m0);
  const auto sum = reference::sgm(cost.c, w, h, p.disparities, 8, p.penalties.p1, p.penalties.p2,
                                  p.penalties.adaptive_scale, base, !p.exact_sums);
  const auto expected =
      reference::select(sum, w, h, p.disparities, p.uniqueness, p.lr_tolerance, p.subpixel, m0);
  long mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float e = expected[static_cast<std::size_t>(y) * w + x], g = out(x, y);
      mismatches += std::memcmp(&e, &g, sizeof e) != 0;
    }
  INFO(Levels << " levels, " << w << "x" << h << ", N = " << p.disparities << " from " << m0
              << ", ratio " << p.vertical_ratio);
  CHECK(mismatches == 0);
  if (p.right_view) {  // the confidence and the right view from the combined costs
    const auto want = reference::select_views(sum, w, h, p.disparities, p.uniqueness,
                                              p.lr_tolerance, p.subpixel, m0);
    image<float> confidence(w, h), right_view(w, h);
    REQUIRE(m.compute(base, right, top, out.view(), {confidence.view(), right_view.view()}).ok());
    long other = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * w + x;
        other += std::memcmp(&want.confidence[i], &confidence(x, y), sizeof(float)) != 0;
        other += std::memcmp(&want.right[i], &right_view(x, y), sizeof(float)) != 0;
        other += std::memcmp(&want.disparity[i], &out(x, y), sizeof(float)) != 0;
      }
    CHECK(other == 0);
  }
}

}  // namespace

TEST_CASE("trinocular pipeline equals the composed scalar references", "[trinocular][pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  matcher_parameters p;
  p.disparities = 16;
  check_trinocular<1>(61, 37, p, 1);
  check_trinocular<3>(61, 37, p, 2);
  p.weighting = trinocular_weighting::sum;
  check_trinocular<1>(70, 33, p, 3);
  p.weighting = trinocular_weighting::structure_tensor;
  p.disparities = 17;
  p.lr_tolerance = 1;
  p.upsample.spatial = spatial_interpolation::bilinear;
  check_trinocular<2>(50, 44, p, 4);
  p.vertical_ratio = 0.75f;  // a shorter vertical baseline: costs resampled along d
  check_trinocular<1>(64, 40, p, 5);
  p.vertical_ratio = 1.5f;
  check_trinocular<3>(64, 40, p, 6);
}

TEST_CASE("trinocular pipeline with a minimum disparity equals the composed scalar references",
          "[trinocular][pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  matcher_parameters p;
  p.disparities = 16;
  p.min_disparity = -5;  // both pairs' ranges straddle 0
  check_trinocular<1>(61, 37, p, 11);
  p.min_disparity = 9;
  p.lr_tolerance = 1;
  check_trinocular<1>(61, 37, p, 12);
  p.min_disparity = -8;
  p.upsample.spatial = spatial_interpolation::bilinear;
  check_trinocular<3>(61, 37, p, 13);
  p.disparities = 17;
  p.vertical_ratio = 0.75f;  // the top camera's range from floor(0.75 m), resampled
  p.min_disparity = -7;
  check_trinocular<1>(64, 40, p, 14);
  p.vertical_ratio = 1.5f;
  p.min_disparity = 6;
  check_trinocular<2>(64, 40, p, 15);
  p.vertical_ratio = 0.6f;  // ratio x m not whole, and the range's start rounded down to 4
  p.min_disparity = -12;
  check_trinocular<3>(64, 40, p, 16);
  p.right_view = true;  // and the optional outputs
  p.vertical_ratio = 1.0f;
  p.min_disparity = -4;
  check_trinocular<1>(61, 37, p, 17);
  p.right_view = false;
  // refused: the top camera's range off the image
  p = matcher_parameters{};
  p.disparities = 16;
  p.min_disparity = 30;  // 30 .. 45 fits the width of 64, not the height of 40
  CHECK(trinocular<census_9x7, sgm<8>, levels<1>, A>(64, 40, p).state().code() ==
        errc::bad_disparity_range);
  p.min_disparity = 24;
  CHECK(trinocular<census_9x7, sgm<8>, levels<1>, A>(64, 40, p).state().ok());
}

TEST_CASE("trinocular thread counts give bit-identical results", "[trinocular][threads]") {
  // wide enough for four strips; 45 rows end in a partial block of vertical cost rows
  TRISTEREO_REQUIRE_CPU();
  const int w = 200, h = 45;
  std::vector<std::uint8_t> bs, rs, ts;
  const auto base = reference::random_image(bs, w, h, w, 901);
  const auto right = reference::random_image(rs, w, h, w, 902);
  const auto top = reference::random_image(ts, w, h, w, 903);
  matcher_parameters p;
  p.disparities = 24;
  for (float ratio : {1.0f, 1.5f}) {
    p.vertical_ratio = ratio;
    trinocular<census_9x7, sgm<8>, levels<2>, A> m(w, h, p);
    REQUIRE(m.state().ok());
    image<float> one(w, h), many(w, h);
    REQUIRE(m.compute(base, right, top, one.view()).ok());
    // (many is poisoned before each run: see executors.hpp)
    for (int threads : {2, 3, 8}) {
      INFO("ratio " << ratio << ", threads " << threads);
      thread_pool pool(threads);
      tristereo_test::poison(many);
      REQUIRE(m.compute(base, right, top, many.view(), pool).ok());
      CHECK(std::memcmp(one.row(0), many.row(0),
                        static_cast<std::size_t>(one.stride()) * h * sizeof(float)) == 0);
    }
    // strips that do each other's rows: one held back till the rest are done, or one after another
    {
      thread_pool pool(4);
      tristereo_test::held_back late{pool, 0};
      INFO("ratio " << ratio << ", strip 0 held back");
      tristereo_test::poison(many);
      REQUIRE(m.compute(base, right, top, many.view(), late).ok());
      CHECK_FALSE(late.timed_out);
      CHECK(std::memcmp(one.row(0), many.row(0),
                        static_cast<std::size_t>(one.stride()) * h * sizeof(float)) == 0);
    }
    for (bool reverse : {false, true}) {
      INFO("ratio " << ratio << ", one after another" << (reverse ? ", last first" : ""));
      tristereo_test::one_after_another serial{4, reverse};
      tristereo_test::poison(many);
      status done;
      tristereo_test::finish_within_a_minute("trinocular, strips one after another", [&] {
        done = m.compute(base, right, top, many.view(), serial);
      });
      REQUIRE(done.ok());
      CHECK(std::memcmp(one.row(0), many.row(0),
                        static_cast<std::size_t>(one.stride()) * h * sizeof(float)) == 0);
    }
  }
}
