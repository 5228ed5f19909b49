// The wire regions: thresholded disc dilation against brute force, edges outside the regions,
// and the errors of bad maps (ctest: wires.<arch>).
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/random.hpp"
#include "reference/wires.hpp"
#include "wire_checks.hpp"

namespace {

// A probability map: smooth blobs in [0, 1] and a few thin bands; the uint8 map holds
// round(255 p).
void random_maps(int w, int h, std::uint64_t seed, std::vector<float>& p,
                 std::vector<std::uint8_t>& p8) {
  const auto noise = rw::smooth_noise(w, h, seed, 2.0, 0.25, 0.35);
  p.resize(static_cast<std::size_t>(w) * h);
  p8.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i] = static_cast<float>(std::min(1.0, std::max(0.0, noise.v[i])));
    p8[i] = static_cast<std::uint8_t>(std::lround(p[i] * 255.0f));
    p[i] = p8[i] / 255.0f;  // the two maps say the same
  }
}

}  // namespace

TEST_CASE("wire regions: thresholded disc dilation equals brute force", "[regions]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 500;
  for (const auto& s :
       {size_case{1, 1, 1}, size_case{7, 3, 9}, size_case{97, 61, 101}, size_case{131, 40, 131}})
    for (int radius : {0, 1, 3, 7})
      for (float threshold : {0.5f, 0.3f, 1.0f}) {
        std::vector<float> p;
        std::vector<std::uint8_t> p8;
        random_maps(s.w, s.h, seed++, p, p8);
        std::vector<float> pf(static_cast<std::size_t>(s.stride) * s.h, 0.25f);
        std::vector<std::uint8_t> pb(static_cast<std::size_t>(s.stride) * s.h, 0);
        std::vector<std::uint8_t> seeds(p.size());
        for (int y = 0; y < s.h; ++y)
          for (int x = 0; x < s.w; ++x) {
            const std::size_t k = static_cast<std::size_t>(y) * s.w + x;
            pf[static_cast<std::size_t>(y * s.stride + x)] = p[k];
            pb[static_cast<std::size_t>(y * s.stride + x)] = p8[k];
            seeds[k] = p[k] >= threshold;
          }
        const auto expected = rw::dilate_disc(seeds, s.w, s.h, radius);
        wire_regions<A> regions(s.w, s.h, {threshold, radius});
        REQUIRE(regions.state().ok());
        for (int kind = 0; kind < 2; ++kind) {
          if (kind == 0)
            REQUIRE(regions.compute_regions(image_view<const float>(pf.data(), s.w, s.h, s.stride))
                        .ok());
          else
            REQUIRE(
                regions
                    .compute_regions(image_view<const std::uint8_t>(pb.data(), s.w, s.h, s.stride))
                    .ok());
          long mismatches = 0, inside = 0;
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x) {
              mismatches +=
                  regions.regions()(x, y) != expected[static_cast<std::size_t>(y) * s.w + x];
              inside += expected[static_cast<std::size_t>(y) * s.w + x] != 0;
            }
          INFO(s.w << "x" << s.h << " radius " << radius << " threshold " << threshold
                   << (kind ? " uint8" : " float") << " map, " << inside << " pixels inside");
          CHECK(mismatches == 0);
        }
      }
}

TEST_CASE("wire regions: edges outside the regions are never returned", "[regions]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 131, h = 77;
  std::vector<float> p;
  std::vector<std::uint8_t> p8;
  random_maps(w, h, 77, p, p8);
  std::vector<std::uint8_t> storage;
  auto edges = reference::random_image(storage, w, h, w, 78, 4);  // a quarter of the pixels are 0
  for (int radius : {0, 2, 5}) {
    wire_regions<A> regions(w, h, {0.5f, radius});
    image<std::uint8_t> wire_edges(w, h);
    std::vector<std::uint8_t> seeds(p.size());
    for (std::size_t i = 0; i < p.size(); ++i) seeds[i] = p[i] >= 0.5f;
    const auto region = rw::dilate_disc(seeds, w, h, radius);
    for (int kind = 0; kind < 2; ++kind) {
      if (kind == 0)
        REQUIRE(regions.compute(image_view<const float>(p.data(), w, h), edges, wire_edges.view())
                    .ok());
      else
        REQUIRE(
            regions
                .compute(image_view<const std::uint8_t>(p8.data(), w, h), edges, wire_edges.view())
                .ok());
      long outside = 0, wrong = 0, kept = 0, dropped = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const bool in = region[static_cast<std::size_t>(y) * w + x] != 0, e = edges(x, y) != 0;
          const std::uint8_t got = wire_edges(x, y);
          outside += got != 0 && !in;
          wrong += got != ((in && e) ? 255 : 0);
          kept += got != 0;
          dropped += e && !in;
        }
      INFO("radius " << radius << (kind ? " uint8" : " float") << " map");
      CHECK(outside == 0);
      CHECK(wrong == 0);
      CHECK(kept > 0);
      CHECK(dropped > 0);  // the test had edges to drop
    }
  }
}

TEST_CASE("wire regions: maps of the wrong size, NaN or values outside [0, 1] give clear errors",
          "[regions]") {
  TRISTEREO_REQUIRE_CPU();
  const int w = 40, h = 30;
  wire_regions<A> regions(w, h);
  REQUIRE(regions.state().ok());
  std::vector<float> good(static_cast<std::size_t>(w) * h, 0.0f);
  for (int x = 5; x < 35; ++x) good[static_cast<std::size_t>(15) * w + x] = 0.9f;
  image<std::uint8_t> edges(w, h), out(w, h), out_small(w - 1, h);
  for (int x = 0; x < w; ++x) edges(x, 15) = 255;
  REQUIRE(
      regions.compute(image_view<const float>(good.data(), w, h), edges.view(), out.view()).ok());
  auto inside = [&] {
    long n = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) n += regions.regions()(x, y) != 0;
    return n;
  };
  const long before = inside();
  REQUIRE(before > 0);
  // wrong sizes
  std::vector<float> wide(static_cast<std::size_t>(w + 1) * h, 0.5f);
  std::vector<std::uint8_t> tall(static_cast<std::size_t>(w) * (h + 1), 128);
  status s =
      regions.compute(image_view<const float>(wide.data(), w + 1, h), edges.view(), out.view());
  CHECK(s.code() == errc::size_mismatch);
  CHECK(std::string(s.message()).find("size") != std::string::npos);
  CHECK(regions.compute_regions(image_view<const std::uint8_t>(tall.data(), w, h + 1)).code() ==
        errc::size_mismatch);
  CHECK(regions.compute(image_view<const float>(good.data(), w, h), edges.view(), out_small.view())
            .code() == errc::size_mismatch);
  // NaN, infinities and values outside [0, 1]
  for (float v : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity(),
                  -0.01f, 1.01f, 255.0f}) {
    std::vector<float> bad = good;
    bad[static_cast<std::size_t>(29) * w + 39] = v;  // the very last pixel
    s = regions.compute(image_view<const float>(bad.data(), w, h), edges.view(), out.view());
    INFO("value " << v);
    CHECK(s.code() == errc::bad_parameter);
    CHECK(std::string(s.message()).find("NaN") != std::string::npos);
    CHECK(inside() == before);  // a refused map leaves the last regions alone
  }
  // the boundaries themselves are fine
  std::vector<float> edge_values = good;
  edge_values[0] = 0.0f;
  edge_values[1] = 1.0f;
  CHECK(regions.compute(image_view<const float>(edge_values.data(), w, h), edges.view(), out.view())
            .ok());
  // bad parameters
  CHECK(wire_regions<A>(w, h, {0.0f, 3}).state().code() == errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {1.5f, 3}).state().code() == errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {std::numeric_limits<float>::quiet_NaN(), 3}).state().code() ==
        errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {0.5f, -1}).state().code() == errc::bad_parameter);
  CHECK(wire_regions<A>(w, h, {0.5f, 101}).state().code() == errc::bad_parameter);
  // mask_edges on its own
  image<std::uint8_t> a(9, 4), b(9, 4), c(9, 4), d(8, 4);
  a(3, 2) = 1;
  b(3, 2) = 200;
  a(4, 2) = 1;
  b(5, 2) = 1;
  REQUIRE(mask_edges<A>(a.view(), b.view(), c.view()).ok());
  CHECK(c(3, 2) == 255);
  CHECK(c(4, 2) == 0);
  CHECK(c(5, 2) == 0);
  CHECK(mask_edges<A>(a.view(), b.view(), d.view()).code() == errc::size_mismatch);
}
