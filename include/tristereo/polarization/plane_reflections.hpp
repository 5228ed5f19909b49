// The reflections step of plane_fill (plane_fill.hpp, reflection_reach > 0): around a filled
// region, each 4-connected component of unlabelled pixels whose disparities lie more than
// reflection_margin behind the plane gets the plane, when at least reflection_support of its
// border pixels are the region or lie on the plane.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "../core/image.hpp"
#include "plane_fit.hpp"
#include "specular_regions.hpp"

TRISTEREO_NAMESPACE_BEGIN

namespace detail {

// b grown by r on every side, clipped to a width x height image.
inline pixel_box grown(const pixel_box& b, int r, int width, int height) noexcept {
  return {b.x0 - r < 0 ? 0 : b.x0 - r, b.y0 - r < 0 ? 0 : b.y0 - r,
          b.x1 + r >= width ? width - 1 : b.x1 + r, b.y1 + r >= height ? height - 1 : b.y1 + r};
}

// The step over one image, in plane_fill's memory: visited_by_pixels (per pixel the last region
// that visited it, -1 once given a plane; zero before the first region) and component, width x
// height each. reach, margin, support_share and min_disparity: plane_fill_parameters'
// reflection_reach, reflection_margin, reflection_support and min_disparity.
struct plane_reflections {
  int width, height;
  int reach;
  float margin, support_share, min_disparity;
  std::int32_t* visited_by_pixels;
  std::int32_t* component;

  std::int32_t& visited_by(int x, int y) const noexcept {
    return visited_by_pixels[static_cast<std::size_t>(y) * width + x];
  }

  // The step for one filled region; stamp marks the pixels this region has visited in
  // visited_by. Returns the pixels given the plane.
  int fill(image_view<float> disparity, image_view<const std::int32_t> labels,
           const specular_region& region, const disparity_plane& plane, std::int32_t stamp,
           image_view<std::uint8_t> filled) const noexcept {
    const pixel_box window = grown(region.box, reach, width, height);
    auto inside = [&](int x, int y) {
      return x >= window.x0 && x <= window.x1 && y >= window.y0 && y <= window.y1;
    };
    // unlabelled, not given a plane yet (-1), and behind the plane (NaN and +inf compare
    // false), where that lies in the range searched
    auto behind = [&](int x, int y) {
      const float d = static_cast<float>(plane.at(x, y));
      return labels(x, y) == 0 && visited_by(x, y) >= 0 && d >= min_disparity &&
             disparity(x, y) < d - margin;
    };
    auto joins = [&](int x, int y) { return inside(x, y) && behind(x, y); };
    // a border pixel of a component that frames it: the region, or on the plane
    auto frames = [&](int x, int y) {
      const float d = disparity(x, y);
      // NaN: false
      const bool on_plane = std::fabs(d - static_cast<float>(plane.at(x, y))) <= margin;
      return inside(x, y) && (labels(x, y) == region.label || on_plane);
    };
    int given = 0;
    for (int y = window.y0; y <= window.y1; ++y)
      for (int x = window.x0; x <= window.x1; ++x) {
        if (visited_by(x, y) == stamp || !behind(x, y)) continue;
        long support = 0, other = 0;
        const int n = trace_component(x, y, stamp, joins, frames, support, other);
        if (support + other == 0 ||
            static_cast<double>(support) < static_cast<double>(support_share) * (support + other))
          continue;
        give_plane(n, plane, disparity, filled);
        given += n;
      }
    return given;
  }

  // Breadth first over the 4-connected component of (x, y) through pixels that join it;
  // component[0, n) ends up holding all of it, n returned. Its border pixels inside the image
  // count as support where they frame it, as other otherwise (the image's edge says nothing).
  template <class Joins, class Frames>
  int trace_component(int x, int y, std::int32_t stamp, const Joins& joins, const Frames& frames,
                      long& support, long& other) const noexcept {
    const int w = width, h = height;
    int n = 0, head = 0;
    component[n++] = y * w + x;
    visited_by(x, y) = stamp;
    while (head < n) {
      const int q = component[head++], qx = q % w, qy = q / w;
      const int nx[4] = {qx - 1, qx + 1, qx, qx}, ny[4] = {qy, qy, qy - 1, qy + 1};
      for (int k = 0; k < 4; ++k) {
        const int u = nx[k], v = ny[k];
        if (u < 0 || v < 0 || u >= w || v >= h) continue;
        if (joins(u, v)) {
          if (visited_by(u, v) != stamp) {
            visited_by(u, v) = stamp;
            component[n++] = v * w + u;
          }
          continue;
        }
        if (frames(u, v))
          ++support;
        else
          ++other;
      }
    }
    return n;
  }

  // The plane at the n pixels of component, which no later region may take (visited_by -1).
  void give_plane(int n, const disparity_plane& plane, image_view<float> disparity,
                  image_view<std::uint8_t> filled) const noexcept {
    for (int i = 0; i < n; ++i) {
      const int qx = component[i] % width, qy = component[i] / width;
      disparity(qx, qy) = static_cast<float>(plane.at(qx, qy));
      visited_by(qx, qy) = -1;
      if (filled.data != nullptr) filled(qx, qy) = 255;
    }
  }
};

}  // namespace detail

TRISTEREO_NAMESPACE_END
