// Helpers shared by the stage tests (census_transform_test.cpp, cost_volume_test.cpp,
// path_aggregation_test.cpp, sgm_strips_test.cpp, cost_upsampling_test.cpp, ...): the arch under
// test, awkward image sizes, a census image by the kernel, and random cost volumes.
#pragma once

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "cases.hpp"
#include "reference/random.hpp"

using namespace tristereo;
using A = test_arch;

// 1x1, 7x3, widths no multiple of any lane count, and libSGM's 631x479 with a pitch of 640.
inline const size_case sizes[] = {
    {1, 1, 1}, {7, 3, 7}, {33, 17, 40}, {97, 5, 101}, {631, 479, 640}};

template <class Window>
census_image census_of(image_view<const std::uint8_t> img, bool mirrored, int overread = 0) {
  census_image c;
  REQUIRE(c.resize<Window>(img.width, img.height, overread, mirrored).ok());
  image<std::uint8_t> scratch(img.width + 2 * Window::radius_x, img.height);
  REQUIRE(census_transform<Window, A>(img, c.view(), scratch.view()).ok());
  return c;
}

// Random costs in [0, max_cost] (sparse runs of low values so that paths have something to follow).
inline cost_volume<std::uint8_t> random_costs(int w, int h, int n, int max_cost, std::uint64_t seed,
                                              std::vector<int>& flat) {
  cost_volume<std::uint8_t> v;
  REQUIRE(v.resize(w, h, n, padded_disparities<std::uint8_t, A>(n)).ok());
  reference::rng r(seed);
  flat.assign(static_cast<std::size_t>(w) * h * n, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // padding lanes get garbage: the kernels must ignore them
      for (int d = 0; d < v.view().pixel_stride; ++d)
        v.view().at(x, y)[d] = static_cast<std::uint8_t>(r.next());
      for (int d = 0; d < n; ++d) {
        const int c = r.uniform(0, 3) == 0 ? r.uniform(0, max_cost / 4) : r.uniform(0, max_cost);
        v.view().at(x, y)[d] = static_cast<std::uint8_t>(c);
        flat[(static_cast<std::size_t>(y) * w + x) * n + d] = c;
      }
    }
  return v;
}
