// Specular regions (DESIGN.md step 8): connected areas of high degree of linear polarization,
// where glass or water reflect the sky and a matcher finds the reflection's depth, not the
// surface's.
//
//   1. threshold: candidate where DoLP >= dolp_threshold (NaN is not);
//   2. cleanup with a (2r+1) x (2r+1) square: an opening (erode, dilate) removes speckles
//      narrower than the square, then a closing (dilate, erode) fills holes and cracks narrower
//      than it. The square is clipped at the image border (pixels outside do not count), so a
//      region touching the border is not eaten from there;
//   3. connected components (4- or 8-connectivity), two raster passes with union-find;
//      components of fewer than min_area pixels are dropped;
//   4. (fill_spans) each component is filled across its gaps: along every row, and then along
//      every column, runs of at most max_span_gap pixels of no component between two of its
//      pixels, all with DoLP >= span_min_dolp, join it, and the components are found again
//      (touching ones merge). Windows are convex, and glass
//      that reflects something dark or is seen face-on polarizes too little in places, which
//      leaves a window in fragments that a plane fit cannot use.
// Labels are 1..count in the raster order of each region's first pixel; 0 is not specular.
//
// A specular_regions object is built for one image size: its constructor checks the parameters
// and takes all its memory (its own, or the caller's: required_bytes()), and compute() never
// allocates.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../core/workspace.hpp"
#include "binary_morphology.hpp"

TRISTEREO_NAMESPACE_BEGIN

enum class connectivity : std::uint8_t { four = 4, eight = 8 };

struct specular_parameters {
  float dolp_threshold = 0.25f;  // in (0, 1]
  int cleanup_radius = 1;        // r of the square, 0..16; 0 skips the cleanup
  int min_area = 64;             // pixels, >= 1
  connectivity neighbours = connectivity::eight;
  bool fill_spans = false;      // step 4
  int max_span_gap = 24;        // step 4 fills gaps of at most this many pixels, 1..65535
  float span_min_dolp = 0.03f;  // whose pixels all have at least this DoLP, in [0, 1]
};

// Inclusive pixel bounds.
struct pixel_box {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
};

struct specular_region {
  std::int32_t label = 0;
  int area = 0;  // pixels
  pixel_box box;
};

namespace detail {

// Union-find over provisional labels: parent[i] <= i, so a forward pass resolves every root.
inline std::int32_t region_find_root(std::int32_t* parent, std::int32_t i) noexcept {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}
inline std::int32_t region_unite(std::int32_t* parent, std::int32_t a, std::int32_t b) noexcept {
  a = region_find_root(parent, a);
  b = region_find_root(parent, b);
  if (a < b) {
    parent[b] = a;
    return a;
  }
  parent[a] = b;
  return b;
}

}  // namespace detail

class specular_regions {
 public:
  // Checks the parameters and allocates everything compute() needs; state() says how it went.
  specular_regions(int width, int height, const specular_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::allocate_stage(*this, memory_, "specular regions: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  specular_regions(int width, int height, const specular_parameters& parameters, std::byte* memory,
                   std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::place_stage(*this, memory, bytes,
                                   "specular regions: memory smaller than required_bytes()");
  }
  specular_regions(const specular_regions&) = delete;
  specular_regions& operator=(const specular_regions&) = delete;
  // Movable: every pointer it holds points into its heap block or the caller's memory.
  specular_regions(specular_regions&&) noexcept = default;
  specular_regions& operator=(specular_regions&&) noexcept = default;

  // Bytes of caller memory the second constructor needs (0 when the arguments are invalid).
  static std::size_t required_bytes(int width, int height,
                                    const specular_parameters& parameters = {}) noexcept {
    specular_regions probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const specular_parameters& parameters) noexcept {
    specular_regions probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  const specular_parameters& parameters() const noexcept { return params_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // Finds the regions of a DoLP image; labels receives 0 or the region's label per pixel.
  status compute(image_view<const float> dolp, image_view<std::int32_t> labels) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    count_ = 0;
    if (status s = check_images(dolp, labels); !s) return s;
    threshold(dolp);
    if (const int r = params_.cleanup_radius; r > 0) clean_up(r);
    label_components(labels);
    if (params_.fill_spans && count_ > 0) {
      fill_spans(dolp, labels);
      mask_of(labels);
      count_ = 0;
      label_components(labels);
    }
    return {};
  }

  // The regions of the last compute(), in label order (regions()[i].label == i + 1).
  const specular_region* regions() const noexcept { return regions_; }
  int count() const noexcept { return count_; }
  // The cleaned candidate mask of the last compute() (1 = specular, before the area filter).
  image_view<const std::uint8_t> cleaned_mask() const noexcept { return candidates_; }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const std::size_t pixels = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    std::uint8_t* candidates = ws.take<std::uint8_t>(pixels);
    std::uint8_t* morph_scratch = ws.take<std::uint8_t>(pixels);
    morph_row_scratch_ =
        ws.take<std::uint8_t>(static_cast<std::size_t>(width_ + 2 * params_.cleanup_radius));
    parent_ = ws.take<std::int32_t>(labels_capacity_);
    area_then_label_ = ws.take<std::int32_t>(labels_capacity_);
    regions_ = ws.take<specular_region>(region_capacity_);
    column_label_ = ws.take<std::int32_t>(static_cast<std::size_t>(width_));
    column_y_ = ws.take<std::int32_t>(static_cast<std::size_t>(width_));
    column_polarized_ = ws.take<std::uint8_t>(static_cast<std::size_t>(width_));
    candidates_ = {candidates, width_, height_, width_};
    morph_scratch_ = {morph_scratch, width_, height_, width_};
    return candidates && morph_scratch && morph_row_scratch_ && parent_ && area_then_label_ &&
           regions_ && column_label_ && column_y_ && column_polarized_;
  }

 private:
  specular_regions() noexcept = default;

  status configure(int width, int height, const specular_parameters& p) noexcept {
    if (status s = check_parameters(width, height, p); !s) return s;
    width_ = width;
    height_ = height;
    params_ = p;
    // a new provisional label needs a background pixel on its left: at most ceil(w / 2) per row
    labels_capacity_ =
        static_cast<std::size_t>(height) * static_cast<std::size_t>((width + 1) / 2) + 1;
    region_capacity_ = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) /
                           static_cast<std::size_t>(p.min_area) +
                       1;
    return {};
  }
  static status check_parameters(int width, int height, const specular_parameters& p) noexcept {
    if (width < 1 || height < 1)
      return {errc::empty_image, "specular regions: image size must be positive"};
    if (!(p.dolp_threshold > 0.0f && p.dolp_threshold <= 1.0f))
      return {errc::bad_parameter, "specular regions: DoLP threshold must be in (0, 1]"};
    if (p.cleanup_radius < 0 || p.cleanup_radius > 16)
      return {errc::bad_parameter, "specular regions: cleanup radius must be 0 to 16"};
    if (p.min_area < 1)
      return {errc::bad_parameter, "specular regions: minimum area must be at least 1"};
    if (p.neighbours != connectivity::four && p.neighbours != connectivity::eight)
      return {errc::bad_parameter, "specular regions: connectivity must be 4 or 8"};
    if (p.max_span_gap < 1 || p.max_span_gap > 65535)
      return {errc::bad_parameter, "specular regions: span gap must be 1 to 65535 pixels"};
    if (!(p.span_min_dolp >= 0.0f && p.span_min_dolp <= 1.0f))
      return {errc::bad_parameter, "specular regions: span DoLP must be in [0, 1]"};
    return {};
  }

  status check_images(image_view<const float> dolp,
                      image_view<std::int32_t> labels) const noexcept {
    if (status s = check_view(dolp, "specular regions: empty DoLP image",
                              "specular regions: DoLP stride smaller than width");
        !s)
      return s;
    if (!dolp.same_size(width_, height_) || !labels.same_size(width_, height_))
      return {errc::size_mismatch, "specular regions: images differ from the configured size"};
    if (labels.data == nullptr || labels.stride < labels.width)
      return {errc::bad_stride, "specular regions: label stride smaller than width"};
    return {};
  }

  // Step 1: candidates where DoLP >= the threshold.
  void threshold(image_view<const float> dolp) noexcept {
    const float t = params_.dolp_threshold;
    for (int y = 0; y < height_; ++y) {
      const float* d = dolp.row(y);
      std::uint8_t* m = candidates_.row(y);
      for (int x = 0; x < width_; ++x) m[x] = static_cast<std::uint8_t>(d[x] >= t);
    }
  }
  // Step 2: opening (speckles go), then closing (holes fill).
  void clean_up(int r) noexcept {
    auto morph = [&](bool erode) {
      detail::binary_morph_square(candidates_, candidates_, morph_scratch_, r, erode,
                                  morph_row_scratch_);
    };
    morph(true);
    morph(false);
    morph(false);
    morph(true);
  }
  // The candidates again from labels (after step 4).
  void mask_of(image_view<const std::int32_t> labels) noexcept {
    for (int y = 0; y < height_; ++y) {
      const std::int32_t* l = labels.row(y);
      std::uint8_t* m = candidates_.row(y);
      for (int x = 0; x < width_; ++x) m[x] = static_cast<std::uint8_t>(l[x] != 0);
    }
  }

  // Step 4 on final labels: rows first, then columns (which see the rows' fill).
  void fill_spans(image_view<const float> dolp, image_view<std::int32_t> labels) noexcept {
    for (int y = 0; y < height_; ++y) fill_row_spans(dolp.row(y), labels.row(y));
    fill_column_spans(dolp, labels);
  }
  void fill_row_spans(const float* d, std::int32_t* l) const noexcept {
    const int gap = params_.max_span_gap;
    const float low = params_.span_min_dolp;
    int last = -1;          // the previous labelled pixel of the row
    bool polarized = true;  // every pixel since then has DoLP >= low (NaN has not)
    for (int x = 0; x < width_; ++x) {
      if (!l[x]) {
        polarized = polarized && d[x] >= low;
        continue;
      }
      if (last >= 0 && l[last] == l[x] && x - last - 1 <= gap && polarized)
        for (int k = last + 1; k < x; ++k) l[k] = l[x];
      last = x;
      polarized = true;
    }
  }
  void fill_column_spans(image_view<const float> dolp, image_view<std::int32_t> labels) noexcept {
    const int gap = params_.max_span_gap;
    const float low = params_.span_min_dolp;
    for (int x = 0; x < width_; ++x) {
      column_y_[x] = -1;
      column_polarized_[x] = 1;
    }
    for (int y = 0; y < height_; ++y) {
      const std::int32_t* l = labels.row(y);
      const float* d = dolp.row(y);
      for (int x = 0; x < width_; ++x) {
        if (!l[x]) {
          column_polarized_[x] = static_cast<std::uint8_t>(column_polarized_[x] && d[x] >= low);
          continue;
        }
        const int last = column_y_[x];
        if (last >= 0 && column_label_[x] == l[x] && y - last - 1 <= gap && column_polarized_[x])
          for (int k = last + 1; k < y; ++k) labels.row(k)[x] = l[x];
        column_label_[x] = l[x];
        column_y_[x] = y;
        column_polarized_[x] = 1;
      }
    }
  }

  // Step 3: pass 1 gives provisional labels, then each component's area decides its final
  // label (or 0), and pass 2 writes those and the boxes.
  void label_components(image_view<std::int32_t> labels) noexcept {
    const std::int32_t next = provisional_labels(labels);
    count_root_areas(labels, next);
    number_regions(next);
    final_labels(labels);
  }

  // Pass 1: provisional labels, their equivalences in parent_. Returns one past the last label.
  std::int32_t provisional_labels(image_view<std::int32_t> labels) noexcept {
    const bool eight = params_.neighbours == connectivity::eight;
    std::int32_t next = 1;
    parent_[0] = 0;
    for (int y = 0; y < height_; ++y) {
      const std::uint8_t* m = candidates_.row(y);
      std::int32_t* l = labels.row(y);
      const std::int32_t* up = y > 0 ? labels.row(y - 1) : nullptr;
      for (int x = 0; x < width_; ++x) {
        if (!m[x]) {
          l[x] = 0;
          continue;
        }
        std::int32_t id = 0;
        auto join = [&](std::int32_t other) {
          if (other == 0) return;
          id = id == 0 ? detail::region_find_root(parent_, other)
                       : detail::region_unite(parent_, id, other);
        };
        if (x > 0) join(l[x - 1]);
        if (up) {
          join(up[x]);
          if (eight) {
            if (x > 0) join(up[x - 1]);
            if (x + 1 < width_) join(up[x + 1]);
          }
        }
        if (id == 0) {
          id = next++;
          parent_[id] = id;
        }
        l[x] = id;
      }
    }
    return next;
  }
  // Resolves the roots (parent <= self) and counts each component's area at its root.
  void count_root_areas(image_view<const std::int32_t> labels, std::int32_t next) noexcept {
    for (std::int32_t i = 1; i < next; ++i) {
      parent_[i] = parent_[parent_[i]];
      area_then_label_[i] = 0;
    }
    for (int y = 0; y < height_; ++y) {
      const std::int32_t* l = labels.row(y);
      for (int x = 0; x < width_; ++x)
        if (l[x]) ++area_then_label_[parent_[l[x]]];
    }
  }
  // Each root's area becomes its final label (0: too small). Roots in increasing order are in
  // the raster order of their first pixel.
  void number_regions(std::int32_t next) noexcept {
    for (std::int32_t i = 1; i < next; ++i) {
      if (parent_[i] != i) continue;
      if (area_then_label_[i] >= params_.min_area) {
        specular_region& r = regions_[count_];
        r.label = ++count_;
        r.area = area_then_label_[i];
        r.box = {width_, height_, -1, -1};
        area_then_label_[i] = r.label;
      } else {
        area_then_label_[i] = 0;
      }
    }
  }
  // Pass 2: final labels and boxes.
  void final_labels(image_view<std::int32_t> labels) noexcept {
    for (int y = 0; y < height_; ++y) {
      std::int32_t* l = labels.row(y);
      for (int x = 0; x < width_; ++x) {
        if (!l[x]) continue;
        const std::int32_t f = area_then_label_[parent_[l[x]]];
        l[x] = f;
        if (f) {
          pixel_box& b = regions_[f - 1].box;
          b.x0 = x < b.x0 ? x : b.x0;
          b.x1 = x > b.x1 ? x : b.x1;
          b.y0 = y < b.y0 ? y : b.y0;
          b.y1 = y;
        }
      }
    }
  }

  status state_{errc::not_initialized, "specular regions: not constructed"};
  specular_parameters params_;
  int width_ = 0, height_ = 0;
  std::size_t labels_capacity_ = 0, region_capacity_ = 0;
  image_view<std::uint8_t> candidates_;        // steps 1, 2: 1 where specular
  image_view<std::uint8_t> morph_scratch_;     // step 2: between the row and the column pass
  std::uint8_t* morph_row_scratch_ = nullptr;  // step 2: one row with the square's reach
  std::int32_t* parent_ = nullptr;             // step 3: union-find over provisional labels
  // step 3, per provisional root: its area (pixels) while counting, then its final label
  // (0: smaller than min_area)
  std::int32_t* area_then_label_ = nullptr;
  specular_region* regions_ = nullptr;
  std::int32_t* column_label_ = nullptr;      // step 4: per column, the last labelled pixel's label
  std::int32_t* column_y_ = nullptr;          // and row (-1: none yet)
  std::uint8_t* column_polarized_ = nullptr;  // and whether the DoLP stayed >= span_min_dolp since
  int count_ = 0;
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
