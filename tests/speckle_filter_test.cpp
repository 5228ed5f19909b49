// The speckle filter (stages/speckle_filter.hpp): bit for bit against the union-find reference
// on random blob images at awkward sizes and strides, in both encodings; analytic cases for
// each part of the rule; bad input and caller memory.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <tristereo/stages/speckle_filter.hpp>

#include "reference/random.hpp"
#include "reference/speckle.hpp"

using namespace tristereo;

namespace {

const float inf = std::numeric_limits<float>::infinity();
const float not_a_number = std::numeric_limits<float>::quiet_NaN();

// A grid in a padded buffer (stride >= width), the padding filled with a marker that must
// survive.
template <class T>
struct strided {
  int w, h;
  std::ptrdiff_t stride;
  std::vector<T> data;
  strided(const reference::disparity_grid<T>& g, std::ptrdiff_t stride_, T padding)
      : w(g.w), h(g.h), stride(stride_), data(static_cast<std::size_t>(stride_) * g.h, padding) {
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        data[static_cast<std::size_t>(y * stride + x)] = g.px[static_cast<std::size_t>(y) * w + x];
  }
  image_view<T> view() { return {data.data(), w, h, stride}; }
  T at(int x, int y) const { return data[static_cast<std::size_t>(y * stride + x)]; }
};

template <class T>
bool same_bits(T a, T b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

// Filters g with the stage (heap memory) and returns the result as a grid.
template <class T>
reference::disparity_grid<T> filtered(const reference::disparity_grid<T>& g, int max_size,
                                      float max_difference, std::size_t* removed = nullptr) {
  speckle_filter f(g.w, g.h, {max_size, max_difference});
  REQUIRE(f.state().ok());
  strided<T> s(g, g.w, T{});
  REQUIRE(f.compute(s.view()).ok());
  if (removed) *removed = f.removed();
  reference::disparity_grid<T> out = g;
  for (int y = 0; y < g.h; ++y)
    for (int x = 0; x < g.w; ++x) out.at(x, y) = s.at(x, y);
  return out;
}

reference::disparity_grid<float> grid(int w, int h, float fill) {
  return {w, h, std::vector<float>(static_cast<std::size_t>(w) * h, fill)};
}

// Random blobs: rectangles of random disparity painted over each other, noise on a 1/32 px grid
// (half the fixed-point step: rounding ties), and invalid pixels sprinkled and in blocks.
reference::disparity_grid<float> blob_image(int w, int h, std::uint64_t seed) {
  reference::rng r(seed);
  reference::disparity_grid<float> g = grid(w, h, static_cast<float>(r.uniform(0, 40)));
  const int blobs = 1 + w * h / 40;
  for (int b = 0; b < blobs; ++b) {
    const int bw = r.uniform(1, 1 + w / 3), bh = r.uniform(1, 1 + h / 3);
    const int x0 = r.uniform(0, w - 1), y0 = r.uniform(0, h - 1);
    const int kind = r.uniform(0, 9);
    const float base = static_cast<float>(r.uniform(0, 40 * 32)) / 32.0f;
    for (int y = y0; y < y0 + bh && y < h; ++y)
      for (int x = x0; x < x0 + bw && x < w; ++x)
        g.at(x, y) = kind == 0 ? inf : base + static_cast<float>(r.uniform(-48, 48)) / 32.0f;
  }
  for (int i = 0; i < w * h / 12; ++i) {
    const int x = r.uniform(0, w - 1), y = r.uniform(0, h - 1);
    const int kind = r.uniform(0, 5);
    g.at(x, y) = kind == 0  ? not_a_number
                 : kind < 3 ? inf
                            : g.at(x, y) + 0.03125f * r.uniform(-90, 90);
  }
  for (float& d : g.px)
    if (std::isfinite(d) && d < 0) d = -d;  // non-negative, as the matcher's output
  return g;
}

// The fixed-point encoding of the pipelines (matcher_core's encoded()).
reference::disparity_grid<std::int16_t> fixed_of(const reference::disparity_grid<float>& g) {
  reference::disparity_grid<std::int16_t> f{g.w, g.h, {}};
  for (float d : g.px)
    f.px.push_back(std::isfinite(d) ? static_cast<std::int16_t>(std::lround(d * 16))
                                    : invalid_fixed_disparity);
  return f;
}

}  // namespace

TEST_CASE("the speckle filter matches the reference bit for bit on random blobs",
          "[speckle][reference]") {
  const int sizes[][2] = {{1, 1}, {1, 17}, {17, 1}, {2, 2}, {7, 5}, {33, 19}, {64, 48}, {101, 67}};
  const int max_sizes[] = {1, 3, 12, 60, 100000};
  const float differences[] = {0.0f, 0.5f, 1.0f, 2.0f, 3.03f, inf};
  std::uint64_t seed = 1;
  long long removed_total = 0, kept_total = 0;
  for (const auto& size : sizes) {
    const int w = size[0], h = size[1];
    for (const std::ptrdiff_t pad : {0, 1, 13}) {
      const reference::disparity_grid<float> g = blob_image(w, h, seed++);
      const reference::disparity_grid<std::int16_t> g16 = fixed_of(g);
      for (const int max_size : max_sizes)
        for (const float r : differences) {
          CAPTURE(w, h, pad, max_size, r);
          speckle_filter f(w, h, {max_size, r});
          REQUIRE(f.state().ok());
          // float: padding NaN with a payload, which must come back bit for bit
          reference::disparity_grid<float> want = g;
          const long long removed = reference::speckle_filter(want, max_size, r);
          strided<float> s(g, w + pad, -not_a_number);
          REQUIRE(f.compute(s.view()).ok());
          CHECK(static_cast<long long>(f.removed()) == removed);
          bool same = true, padding = true;
          for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) same = same && same_bits(s.at(x, y), want.at(x, y));
            for (int x = w; x < w + pad; ++x)
              padding = padding && same_bits(s.at(x, y), -not_a_number);
          }
          CHECK(same);
          CHECK(padding);
          // int16, and the two encodings lose the same pixels
          reference::disparity_grid<std::int16_t> want16 = g16;
          CHECK(reference::speckle_filter(want16, max_size, r) == removed);
          strided<std::int16_t> s16(g16, w + pad, 0x5A5A);
          REQUIRE(f.compute(s16.view()).ok());
          CHECK(static_cast<long long>(f.removed()) == removed);
          const reference::disparity_grid<std::int16_t> encoded = fixed_of(want);
          bool same16 = true, agree = true, padding16 = true;
          for (int y = 0; y < h; ++y) {
            for (int x = 0; x < w; ++x) {
              same16 = same16 && s16.at(x, y) == want16.at(x, y);
              agree = agree && s16.at(x, y) == encoded.at(x, y);
            }
            for (int x = w; x < w + pad; ++x) padding16 = padding16 && s16.at(x, y) == 0x5A5A;
          }
          CHECK(same16);
          CHECK(agree);
          CHECK(padding16);
          removed_total += removed;
          for (float d : want.px) kept_total += std::isfinite(d);
        }
    }
  }
  // the blobs exercise both outcomes
  CHECK(removed_total > 10000);
  CHECK(kept_total > 10000);
}

TEST_CASE("a small island goes, its surroundings stay", "[speckle][analytic]") {
  reference::disparity_grid<float> g = grid(12, 9, 10.0f);
  g.at(4, 4) = g.at(5, 4) = 30.0f;  // an L of three pixels
  g.at(5, 5) = 30.5f;
  std::size_t removed = 0;
  const auto out = filtered(g, 3, 2.0f, &removed);
  CHECK(removed == 3);
  CHECK(out.at(4, 4) == inf);
  CHECK(out.at(5, 4) == inf);
  CHECK(out.at(5, 5) == inf);
  int background = 0;
  for (float d : out.px) background += d == 10.0f;
  CHECK(background == 12 * 9 - 3);
  // smaller limits keep it; a limit of the whole image takes everything
  CHECK(filtered(g, 2, 2.0f).at(4, 4) == 30.0f);
  filtered(g, 12 * 9, 2.0f, &removed);
  CHECK(removed == 12 * 9);
  // one pixel off by more than max_difference is an island of one
  g.at(5, 5) = 32.5f;
  const auto split = filtered(g, 2, 2.0f);
  CHECK(split.at(4, 4) == inf);
  CHECK(split.at(5, 5) == inf);
  CHECK(filtered(g, 1, 2.0f).at(4, 4) == 30.0f);
  CHECK(filtered(g, 1, 2.0f).at(5, 5) == inf);
}

TEST_CASE("a region of exactly max_size pixels goes, one more pixel keeps it",
          "[speckle][analytic]") {
  reference::disparity_grid<float> g = grid(20, 10, inf);
  for (int y = 2; y < 6; ++y)
    for (int x = 3; x < 8; ++x) g.at(x, y) = 7.25f;  // 5 x 4 = 20 pixels
  std::size_t removed = 0;
  CHECK(filtered(g, 20, 1.0f, &removed).at(3, 2) == inf);  // count <= max_size, as OpenCV
  CHECK(removed == 20);
  CHECK(filtered(g, 19, 1.0f, &removed).at(3, 2) == 7.25f);
  CHECK(removed == 0);
  g.at(8, 5) = 7.25f;
  CHECK(filtered(g, 20, 1.0f).at(3, 2) == 7.25f);
}

TEST_CASE("pixels that touch only diagonally are separate regions", "[speckle][analytic]") {
  reference::disparity_grid<float> g = grid(8, 8, inf);
  for (int y = 0; y < 2; ++y)
    for (int x = 0; x < 2; ++x) {
      g.at(1 + x, 1 + y) = 5.0f;  // two 2 x 2 blocks meeting at a corner
      g.at(3 + x, 3 + y) = 5.0f;
    }
  std::size_t removed = 0;
  filtered(g, 7, 0.0f, &removed);  // 8 pixels if they were one region
  CHECK(removed == 8);
  filtered(g, 3, 0.0f, &removed);
  CHECK(removed == 0);
  // a checkerboard of equal disparities is all single pixels
  reference::disparity_grid<float> c = grid(9, 7, inf);
  for (int y = 0; y < 7; ++y)
    for (int x = (y & 1); x < 9; x += 2) c.at(x, y) = 3.0f;
  const auto out = filtered(c, 1, 100.0f, &removed);
  CHECK(removed == 32);
  for (float d : out.px) CHECK(d == inf);
}

TEST_CASE("max_difference bounds each neighbour step, in 1/16 px, inclusively",
          "[speckle][analytic]") {
  // a ramp along a row: the steps join, the ends may differ by more than max_difference
  reference::disparity_grid<float> g = grid(10, 1, 0.0f);
  auto ramp = [&](float step) {
    for (int x = 0; x < 10; ++x) g.at(x, 0) = step * static_cast<float>(x);
  };
  std::size_t removed = 0;
  ramp(2.0f);
  filtered(g, 9, 2.0f, &removed);  // one region of 10: kept
  CHECK(removed == 0);
  filtered(g, 9, 1.9375f, &removed);  // 2 - 1/16: ten islands of one
  CHECK(removed == 10);
  filtered(g, 9, 1.99f, &removed);  // 16 x 1.99 = 31.84: a step of 32 sixteenths does not join
  CHECK(removed == 10);
  ramp(2.0625f);
  filtered(g, 9, 2.0f, &removed);
  CHECK(removed == 10);
  filtered(g, 9, 2.0625f, &removed);
  CHECK(removed == 0);
  // differences are those of the fixed-point encoding: 2.03 rounds to 32/16, 2.04 to 33/16
  g = grid(2, 1, 0.0f);
  g.at(1, 0) = 2.03f;
  filtered(g, 1, 2.0f, &removed);
  CHECK(removed == 0);
  g.at(1, 0) = 2.04f;
  filtered(g, 1, 2.0f, &removed);
  CHECK(removed == 2);
  // ties round away from zero: 1/32 -> 1/16, so 1/32 and 2 + 1/32 are 32 sixteenths apart
  g.at(0, 0) = 0.03125f;
  g.at(1, 0) = 2.03125f;
  filtered(g, 1, 2.0f, &removed);
  CHECK(removed == 0);
  // max_difference 0 joins equal encodings only; +inf joins every valid neighbour
  g.at(0, 0) = 4.0f;
  g.at(1, 0) = 4.03f;  // 64.48 -> 64
  filtered(g, 1, 0.0f, &removed);
  CHECK(removed == 0);
  g.at(1, 0) = 400.0f;
  filtered(g, 1, 0.0f, &removed);
  CHECK(removed == 2);
  filtered(g, 1, inf, &removed);
  CHECK(removed == 0);
}

TEST_CASE("invalid pixels join nothing and are left as they are", "[speckle][analytic]") {
  reference::disparity_grid<float> g = grid(7, 3, 1.0f);
  for (int y = 0; y < 3; ++y) g.at(3, y) = inf;  // a wall: two regions of 9
  g.at(1, 1) = not_a_number;                     // the left one is 8 then
  std::size_t removed = 0;
  const auto out = filtered(g, 8, 1.0f, &removed);
  CHECK(removed == 8);
  CHECK(std::isnan(out.at(1, 1)));
  CHECK(out.at(0, 0) == inf);
  CHECK(out.at(5, 1) == 1.0f);
  CHECK(out.at(3, 1) == inf);
  // -inf is not finite either
  g.at(1, 1) = -inf;
  CHECK(filtered(g, 8, 1.0f).at(1, 1) == -inf);
}

TEST_CASE("fixed-point disparities: the sentinel is invalid, max_difference is x16",
          "[speckle][analytic]") {
  reference::disparity_grid<std::int16_t> g{6, 1, {0, 32, 64, -16, 100, 140}};
  speckle_filter f(6, 1, {3, 2.0f});
  REQUIRE(f.state().ok());
  strided<std::int16_t> s(g, 6, 0);
  REQUIRE(f.compute(s.view()).ok());
  // 0, 32, 64 join (steps of 32 = 2 px): a region of 3 goes; 100 and 140 are 40 apart: islands
  const std::int16_t want[] = {-16, -16, -16, -16, -16, -16};
  for (int x = 0; x < 6; ++x) CHECK(s.at(x, 0) == want[x]);
  CHECK(f.removed() == 5);
  // negative values other than the sentinel are disparities like any other
  reference::disparity_grid<std::int16_t> n{3, 1, {-48, -40, -16}};
  speckle_filter two(3, 1, {1, 0.5f});
  strided<std::int16_t> sn(n, 3, 0);
  REQUIRE(two.compute(sn.view()).ok());
  CHECK(sn.at(0, 0) == -48);
  CHECK(sn.at(1, 0) == -40);
  CHECK(two.removed() == 0);
}

TEST_CASE("the speckle filter rejects bad sizes, parameters and images", "[speckle][errors]") {
  CHECK(speckle_filter(0, 5).state().code() == errc::empty_image);
  CHECK(speckle_filter(5, -1).state().code() == errc::empty_image);
  CHECK(speckle_filter(1 << 16, 1 << 15).state().code() == errc::bad_parameter);  // 2^31 px
  CHECK(speckle_filter::validate(1 << 16, (1 << 15) - 1, {}).ok());
  CHECK(speckle_filter(5, 5, {0, 1.0f}).state().code() == errc::bad_parameter);
  CHECK(speckle_filter(5, 5, {-3, 1.0f}).state().code() == errc::bad_parameter);
  CHECK(speckle_filter(5, 5, {10, not_a_number}).state().code() == errc::bad_parameter);
  CHECK(speckle_filter(5, 5, {10, -0.5f}).state().code() == errc::bad_parameter);
  CHECK(speckle_filter(5, 5, {10, inf}).state().ok());
  CHECK(speckle_filter(5, 5, {10, 0.0f}).state().ok());
  CHECK(std::string(speckle_filter(5, 5, {10, not_a_number}).state().message())
            .find("max_difference") != std::string::npos);
  CHECK(speckle_filter::validate(5, 5, {0, 1.0f}).code() == errc::bad_parameter);
  CHECK(speckle_filter::validate(5, 5, {1, 1.0f}).ok());
  CHECK(speckle_filter::required_bytes(5, 5, {0, 1.0f}) == 0);
  CHECK(speckle_filter::required_bytes(0, 5) == 0);

  speckle_filter f(8, 6);
  REQUIRE(f.state().ok());
  std::vector<float> d(8 * 6 + 16, 1.0f);
  std::vector<std::int16_t> d16(8 * 6 + 16, 1);
  CHECK(f.compute(image_view<float>(d.data(), 7, 6)).code() == errc::size_mismatch);
  CHECK(f.compute(image_view<float>(d.data(), 8, 7)).code() == errc::size_mismatch);
  CHECK(f.compute(image_view<std::int16_t>(d16.data(), 8, 5)).code() == errc::size_mismatch);
  CHECK(f.compute(image_view<float>(d.data(), 8, 6, 7)).code() == errc::bad_stride);
  CHECK(f.compute(image_view<float>(nullptr, 8, 6)).code() == errc::empty_image);
  CHECK(f.compute(image_view<std::int16_t>{}).code() == errc::empty_image);
  CHECK(f.compute(image_view<float>(d.data(), 8, 6)).ok());
  speckle_filter broken(8, 6, {0, 1.0f});
  CHECK(broken.compute(image_view<float>(d.data(), 8, 6)).code() == errc::not_initialized);
}

TEST_CASE("the speckle filter runs in caller memory", "[speckle][memory]") {
  const int w = 45, h = 31;
  const speckle_parameters p{25, 1.5f};
  const std::size_t bytes = speckle_filter::required_bytes(w, h, p);
  CHECK(bytes >= static_cast<std::size_t>(w) * h * 8);
  aligned_buffer block;
  REQUIRE(block.reset(bytes + cache_line));
  speckle_filter mine(w, h, p, block.data(), bytes);
  REQUIRE(mine.state().ok());
  const reference::disparity_grid<float> g = blob_image(w, h, 77);
  strided<float> a(g, w, 0.0f);
  REQUIRE(mine.compute(a.view()).ok());
  const auto want = filtered(g, p.max_size, p.max_difference);
  CHECK(std::memcmp(a.data.data(), want.px.data(), want.px.size() * sizeof(float)) == 0);
  CHECK(speckle_filter(w, h, p, block.data(), bytes - 1).state().code() == errc::out_of_memory);
  CHECK(speckle_filter(w, h, p, block.data() + 8, bytes).state().code() == errc::bad_parameter);
  // moved, it still works on its memory
  speckle_filter moved = std::move(mine);
  CHECK(moved.compute(a.view()).ok());
}
