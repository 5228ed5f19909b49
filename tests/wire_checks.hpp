// Helpers shared by the wire stage tests (sobel_test.cpp, canny_test.cpp,
// ridge_detector_test.cpp, wire_regions_test.cpp): the arch under test, awkward image sizes, an
// int16 image with guarded padding, and antialiased discs and half planes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "cases.hpp"
#include "reference/wires.hpp"

using namespace tristereo;
using A = test_arch;
namespace rw = reference::wires;

inline const size_case wire_sizes[] = {{1, 1, 1},    {2, 1, 2},    {1, 9, 1},      {7, 3, 7},
                                       {33, 17, 40}, {97, 5, 101}, {631, 479, 640}};

// An int16 image in a buffer whose padding (past the width, and one row after) holds a marker.
struct guarded16 {
  static constexpr std::int16_t marker = 0x5A5A;
  int w, h;
  std::ptrdiff_t stride;
  std::vector<std::int16_t> data;
  guarded16(int w_, int h_, std::ptrdiff_t stride_)
      : w(w_), h(h_), stride(stride_), data(static_cast<std::size_t>(stride_) * (h_ + 1), marker) {}
  image_view<std::int16_t> view() { return {data.data(), w, h, stride}; }
  bool padding_intact() const {
    for (int y = 0; y <= h; ++y)
      for (std::ptrdiff_t x = y < h ? w : 0; x < stride; ++x)
        if (data[static_cast<std::size_t>(y * stride + x)] != marker) return false;
    return true;
  }
};

// A disc of radius r around (cx, cy), `inside` on `outside`, antialiased (4 x 4 subsamples).
inline rw::canvas disc(int w, int h, double cx, double cy, double r, double inside,
                       double outside) {
  rw::canvas c(w, h, outside);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i) {
          const double dx = x - 0.375 + 0.25 * i - cx, dy = y - 0.375 + 0.25 * j - cy;
          in += dx * dx + dy * dy <= r * r;
        }
      c.at(x, y) = outside + (inside - outside) * in / 16.0;
    }
  return c;
}

// Half plane a x + b y + c >= 0 at `bright`, the rest at `dark`, antialiased.
inline rw::canvas step(int w, int h, double a, double b, double c0, double bright, double dark) {
  rw::canvas c(w, h, dark);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      int in = 0;
      for (int j = 0; j < 4; ++j)
        for (int i = 0; i < 4; ++i)
          in += a * (x - 0.375 + 0.25 * i) + b * (y - 0.375 + 0.25 * j) + c0 >= 0;
      c.at(x, y) = dark + (bright - dark) * in / 16.0;
    }
  return c;
}
