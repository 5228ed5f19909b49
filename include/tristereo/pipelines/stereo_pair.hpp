// One camera pair of a pipeline: the census codes of the base and the partner image at every
// pyramid level, the coarse levels' summed cost volumes, and the full-resolution cost row on
// demand. A horizontal pair matches base(x, y) with partner(x - d, y); a vertical pair matches
// base(x, y) with partner(x, y + d) (d from the pair's min_disparity on) on the transposed partner
// image, so that its disparity runs along memory too, and on base codes in the image's layout (see
// vertical_cost_rows).
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "../stages/census_transform.hpp"
#include "../stages/cost_upsampling.hpp"
#include "../stages/cost_volume.hpp"
#include "../stages/pyramid.hpp"
#include "../stages/transpose.hpp"

TRISTEREO_NAMESPACE_BEGIN

enum class pair_orientation : std::uint8_t { horizontal, vertical };

// Hierarchy parameters shared by every pair of a pipeline.
struct hierarchy_parameters {
  upsampling upsample{};
  // w0 C0 + up(w1 C1 + up(w2 C2)); unused levels are ignored
  std::uint8_t level_weights[3] = {1, 1, 1};
};

template <class Census, int Levels, pair_orientation Orientation, class A>
class stereo_pair {
 public:
  // The census window in the orientation of the images it runs on (transposed for the
  // vertical pair: the same window on the scene, in the bit order both its codes share).
  using window = std::conditional_t<Orientation == pair_orientation::vertical,
                                    typename Census::transposed, Census>;
  // The base image's window: the same bit order, on the image as it is.
  using base_window = std::conditional_t<Orientation == pair_orientation::vertical,
                                         column_major_window<Census>, Census>;

  // Sizes only; checks are the pipeline's. disparities: of the full-resolution level, from
  // min_disparity on (a multiple of 2^(Levels - 1): level l searches from min_disparity / 2^l).
  void configure(int width, int height, int disparities, const hierarchy_parameters& h,
                 int min_disparity = 0) noexcept {
    width_ = width;
    height_ = height;
    disparities_ = disparities;
    min_disparity_ = min_disparity;
    hierarchy_ = h;
    largest_run_ = 0;
    for (int l = 1, n = disparities; l < Levels; ++l) {
      n = coarser_disparities(n);
      const int run = padded_disparities<std::uint8_t, A>(n);
      largest_run_ = run > largest_run_ ? run : largest_run_;
    }
  }

  // Scratch cost_row() needs per concurrent caller.
  std::size_t row_scratch_bytes() const noexcept {
    return Levels > 1 ? upsampling_scratch_bytes(largest_run_) : 0;
  }

  bool layout(workspace& ws) noexcept {
    bool ok = true;
    int w = width_, h = height_, n = disparities_;
    for (int l = 0; l < Levels; ++l) {
      if (l > 0) {
        w = coarser_size(w);
        h = coarser_size(h);
        n = coarser_disparities(n);
      }
      level& v = levels_[l];
      v.width = w;
      v.height = h;
      const int run = padded_disparities<std::uint8_t, A>(n);
      // the partner in matching orientation: transposed for the vertical pair
      const int iw = vertical() ? h : w, ih = vertical() ? w : h;
      if (l > 0) {
        v.base = make_image(ws, w, h);
        ok = ok && v.base.data;
      }
      if (vertical() || l > 0) {
        v.partner = make_image(ws, iw, ih);
        ok = ok && v.partner.data;
      }
      v.base_census = make_census(ws, w, h, 0, false);
      v.partner_census = make_census(ws, iw, ih, run, !vertical());
      ok = ok && v.base_census.data && v.partner_census.data;
      if (l > 0) {
        const std::ptrdiff_t row = static_cast<std::ptrdiff_t>(w) * run;
        // one spare vector past the last run: the upsampling reads whole vectors
        v.costs = {ws.take<std::uint8_t>(static_cast<std::size_t>(row) * h + cache_line),
                   w,
                   h,
                   n,
                   run,
                   row};
        ok = ok && v.costs.data;
      }
    }
    // census scratch for the base image and the (transposed) partner
    const int iw = vertical() ? height_ : width_, ih = vertical() ? width_ : height_;
    const std::ptrdiff_t base_stride = census_scratch_stride<base_window>(width_);
    const std::ptrdiff_t partner_stride = census_scratch_stride<window>(iw);
    const std::ptrdiff_t scratch_stride =
        base_stride > partner_stride ? base_stride : partner_stride;
    const int scratch_rows = ih > height_ ? ih : height_;
    scratch_ = image_view<std::uint8_t>(
        ws.take<std::uint8_t>(static_cast<std::size_t>(scratch_stride) * scratch_rows),
        static_cast<int>(scratch_stride), scratch_rows, scratch_stride);
    upsampling_scratch_ = Levels > 1 ? ws.take<std::uint8_t>(row_scratch_bytes()) : nullptr;
    return ok && scratch_.data && (Levels == 1 || upsampling_scratch_);
  }

  // Census codes of every level and the coarse levels' summed costs.
  template <class Executor>
  void build(image_view<const std::uint8_t> base, image_view<const std::uint8_t> partner,
             Executor& executor) noexcept {
    for (int l = 0; l < Levels; ++l) {
      level& v = levels_[l];
      image_view<const std::uint8_t> b = base, p = partner;
      if (l >
          0) {  // box filtering commutes with the transpose: downsample what the level above holds
        downsample_box(levels_[l - 1].matching_base(base), v.base);
        downsample_box(levels_[l - 1].matching_partner(partner), v.partner);
        b = v.base;
        p = v.partner;
      } else if (vertical()) {
        transpose(partner, v.partner);
        p = v.partner;
      }
      census_transform<base_window, A>(b, v.base_census, scratch_, executor);
      census_transform<window, A>(p, v.partner_census, scratch_, executor);
    }
    for (int l = 1; l < Levels; ++l) {
      const level& v = levels_[l];
      constexpr int rows_per_task = 8;
      executor.parallel_for((v.height + rows_per_task - 1) / rows_per_task, [&](int t) {
        const int y0 = t * rows_per_task,
                  rows = y0 + rows_per_task < v.height ? rows_per_task : v.height - y0;
        level_cost_rows(l, y0, rows, v.costs.row(y0), v.costs.row_stride, v.costs.pixel_stride, 0,
                        v.width);
      });
      scale_costs<A>(v.costs, hierarchy_.level_weights[l]);
    }
    for (int l = Levels - 2; l >= 1; --l)
      add_upsampled<A>(levels_[l + 1].costs, levels_[l].costs, hierarchy_.upsample,
                       upsampling_scratch_);
  }

  // Row y of the full-resolution summed costs for pixels [x0, x1), pixel x at
  // out + (x - x0) * stride (whole vectors). scratch: row_scratch_bytes() of the caller's own.
  void cost_row(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride,
                std::uint8_t* scratch) const noexcept {
    cost_rows(y, 1, x0, x1, out, 0, stride, scratch);
  }
  // Rows y0 .. y0 + rows - 1 of cost_row(), row r at out + r * row_stride (the vertical pair
  // makes them in one pass over the pixels: see vertical_cost_rows).
  void cost_rows(int y0, int rows, int x0, int x1, std::uint8_t* out, std::ptrdiff_t row_stride,
                 std::ptrdiff_t stride, std::uint8_t* scratch) const noexcept {
    level_cost_rows(0, y0, rows, out, row_stride, stride, x0, x1);
    for (int r = 0; r < rows; ++r) {
      std::uint8_t* o = out + r * row_stride;
      if (hierarchy_.level_weights[0] != 1)
        scale_bytes<A>(o, static_cast<std::ptrdiff_t>(x1 - x0) * stride,
                       hierarchy_.level_weights[0]);
      if (Levels > 1)
        add_upsampled_row<A>(levels_[1].costs, y0 + r, o, stride, width_, disparities_,
                             hierarchy_.upsample, scratch, x0, x1);
    }
  }

  int disparities() const noexcept { return disparities_; }
  int min_disparity() const noexcept { return min_disparity_; }

 private:
  struct level {
    int width = 0, height = 0;  // in base-image orientation
    image_view<std::uint8_t> base{},
        partner{};  // level > 0; the partner also when transposed (vertical)
    census_view base_census{}, partner_census{};
    cost_volume_view<std::uint8_t> costs{};  // level > 0
    image_view<const std::uint8_t> matching_base(
        image_view<const std::uint8_t> original) const noexcept {
      return base.data ? image_view<const std::uint8_t>(base) : original;
    }
    image_view<const std::uint8_t> matching_partner(
        image_view<const std::uint8_t> original) const noexcept {
      return partner.data ? image_view<const std::uint8_t>(partner) : original;
    }
  };

  static constexpr bool vertical() noexcept { return Orientation == pair_orientation::vertical; }

  // Level l's own costs of rows y0 .. y0 + rows - 1, pixels [x0, x1) (see cost_rows()).
  void level_cost_rows(int l, int y0, int rows, std::uint8_t* out, std::ptrdiff_t row_stride,
                       std::ptrdiff_t stride, int x0, int x1) const noexcept {
    const level& v = levels_[l];
    const int n = l == 0 ? disparities_ : v.costs.disparities;
    const int m = min_disparity_ / (1 << l);  // exact (see configure)
    if (vertical()) {
      vertical_cost_rows<window, A>(v.base_census, v.partner_census, y0, rows, n, out, row_stride,
                                    stride, x0, x1, m);
    } else {
      for (int r = 0; r < rows; ++r)
        horizontal_cost_row<window, A>(v.base_census, v.partner_census, y0 + r, n,
                                       out + r * row_stride, stride, x0, x1, m);
    }
  }

  static image_view<std::uint8_t> make_image(workspace& ws, int w, int h) noexcept {
    const std::ptrdiff_t stride = padded_stride<std::uint8_t>(w);
    return {ws.take<std::uint8_t>(static_cast<std::size_t>(stride) * h), w, h, stride};
  }
  static census_view make_census(workspace& ws, int w, int h, int overread,
                                 bool mirrored) noexcept {
    census_view c;
    c.width = w;
    c.height = h;
    c.planes = window::planes;
    c.stride = census_stride(w, overread);
    c.plane_stride = c.stride * h;
    c.mirrored = mirrored;
    c.data = ws.take<std::uint8_t>(census_front +
                                   static_cast<std::size_t>(c.plane_stride) * window::planes);
    if (c.data) c.data += census_front;
    return c;
  }

  int width_ = 0, height_ = 0, disparities_ = 0, min_disparity_ = 0;
  hierarchy_parameters hierarchy_{};
  level levels_[Levels]{};
  image_view<std::uint8_t> scratch_{};
  std::uint8_t* upsampling_scratch_ = nullptr;
  int largest_run_ = 0;
};

TRISTEREO_NAMESPACE_END
