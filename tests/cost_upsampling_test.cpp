// The hierarchy: coarse-to-fine cost upsampling and the box pyramid against their scalar
// references, bit for bit (ctest: stages.<arch>).
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "reference/hierarchy.hpp"
#include "reference/random.hpp"
#include "stage_checks.hpp"

TEST_CASE("coarse-to-fine cost upsampling equals the scalar reference", "[hierarchy]") {
  TRISTEREO_REQUIRE_CPU();
  reference::rng r(31);
  for (const auto& s :
       {size_case{1, 1, 1}, size_case{7, 3, 7}, size_case{33, 17, 33}, size_case{64, 9, 64}})
    for (int n : {1, 2, 15, 16, 17, 64, 129})
      for (bool paper : {false, true})
        for (bool bilinear : {false, true}) {
          const int cn = coarser_disparities(n), cw = coarser_size(s.w), ch = coarser_size(s.h);
          cost_volume<std::uint8_t> coarse, fine;
          REQUIRE(coarse.resize(cw, ch, cn, padded_disparities<std::uint8_t, A>(cn)).ok());
          REQUIRE(fine.resize(s.w, s.h, n, padded_disparities<std::uint8_t, A>(n)).ok());
          reference::volume rc{cw, ch, cn,
                               std::vector<int>(static_cast<std::size_t>(cw) * ch * cn)};
          reference::volume rf{s.w, s.h, n,
                               std::vector<int>(static_cast<std::size_t>(s.w) * s.h * n)};
          for (int y = 0; y < ch; ++y)
            for (int x = 0; x < cw; ++x)
              for (int d = 0; d < coarse.view().pixel_stride; ++d) {
                const int v = r.uniform(0, 124);
                coarse.view().at(x, y)[d] = static_cast<std::uint8_t>(v);
                if (d < cn) rc.at(x, y, d) = v;
              }
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x)
              for (int d = 0; d < n; ++d) {
                const int v = r.uniform(0, 62);
                fine.view().at(x, y)[d] = static_cast<std::uint8_t>(v);
                rf.at(x, y, d) = v;
              }
          std::vector<std::uint8_t> scratch(upsampling_scratch_bytes(coarse.view().pixel_stride) +
                                            64);
          const upsampling mode{
              paper ? disparity_interpolation::paper : disparity_interpolation::unbiased,
              bilinear ? spatial_interpolation::bilinear : spatial_interpolation::nearest};
          REQUIRE(add_upsampled<A>(coarse, fine.view(), mode, scratch.data()).ok());
          reference::add_upsampled(rc, rf, paper, bilinear);
          long mismatches = 0;
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x)
              for (int d = 0; d < n; ++d) mismatches += fine.view().at(x, y)[d] != rf.at(x, y, d);
          INFO(s.w << "x" << s.h << " N = " << n << (paper ? " paper" : " unbiased")
                   << (bilinear ? " bilinear" : " nearest"));
          CHECK(mismatches == 0);
        }
}

TEST_CASE("box pyramid equals the scalar reference", "[hierarchy]") {
  for (const auto& s : sizes) {
    std::vector<std::uint8_t> storage;
    const auto img = reference::random_image(storage, s.w, s.h, s.stride, 5);
    image<std::uint8_t> coarse(coarser_size(s.w), coarser_size(s.h));
    REQUIRE(downsample_box(img, coarse.view()).ok());
    const auto expected = reference::downsample(reference::to_grey(img));
    long mismatches = 0;
    for (int y = 0; y < coarse.height(); ++y)
      for (int x = 0; x < coarse.width(); ++x) mismatches += coarse(x, y) != expected.at(x, y);
    CHECK(mismatches == 0);
  }
}
