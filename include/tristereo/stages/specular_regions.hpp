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
// A specular_regions object is configured once for an image size: it takes all its memory then
// (its own, or carved from a caller's workspace) and compute() never allocates.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "../core/workspace.hpp"

TRISTEREO_NAMESPACE_BEGIN

enum class connectivity : std::uint8_t { four = 4, eight = 8 };

struct specular_parameters {
  float dolp_threshold = 0.25f;  // in (0, 1]
  int cleanup_radius = 1;        // r of the square, 0..16; 0 skips the cleanup
  int min_area = 64;             // pixels, >= 1
  connectivity neighbours = connectivity::eight;
  bool fill_spans = false;  // step 4
  int max_span_gap = 24;    // step 4 fills gaps of at most this many pixels, 1..65535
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

// Erosion (AND) or dilation (OR) of 0/1 bytes over the window [x - r, x + r] of a row, clipped
// at the ends: outside counts as set for an erosion and as unset for a dilation, so it never
// decides. pad: n + 2r bytes of scratch. Whole-row AND/OR loops, which the compiler vectorises.
inline void binary_morph_row(const std::uint8_t* src, std::uint8_t* dst, int n, int r, bool erode,
                             std::uint8_t* pad) noexcept {
  const std::size_t rs = static_cast<std::size_t>(r), ns = static_cast<std::size_t>(n);
  std::memset(pad, erode ? 1 : 0, rs);
  std::memcpy(pad + rs, src, ns);
  std::memset(pad + rs + ns, erode ? 1 : 0, rs);
  std::memcpy(dst, pad, ns);
  for (int k = 1; k <= 2 * r; ++k) {
    const std::uint8_t* p = pad + k;
    if (erode)
      for (int x = 0; x < n; ++x) dst[x] = static_cast<std::uint8_t>(dst[x] & p[x]);
    else
      for (int x = 0; x < n; ++x) dst[x] = static_cast<std::uint8_t>(dst[x] | p[x]);
  }
}

// The same along columns: row y of dst combines rows y - r .. y + r of src (clipped).
inline void binary_morph_columns(image_view<const std::uint8_t> src, image_view<std::uint8_t> dst,
                                 int r, bool erode) noexcept {
  const int w = src.width, h = src.height;
  for (int y = 0; y < h; ++y) {
    const int lo = y - r < 0 ? 0 : y - r, hi = y + r >= h ? h - 1 : y + r;
    std::uint8_t* d = dst.row(y);
    std::memcpy(d, src.row(lo), static_cast<std::size_t>(w));
    for (int yy = lo + 1; yy <= hi; ++yy) {
      const std::uint8_t* a = src.row(yy);
      if (erode)
        for (int x = 0; x < w; ++x) d[x] = static_cast<std::uint8_t>(d[x] & a[x]);
      else
        for (int x = 0; x < w; ++x) d[x] = static_cast<std::uint8_t>(d[x] | a[x]);
    }
  }
}

// Square (2r+1)^2 erosion or dilation of a 0/1 image, clipped at the border; tmp: same size,
// pad: width + 2r bytes. src and dst may be the same image.
inline void binary_morph_square(image_view<const std::uint8_t> src, image_view<std::uint8_t> dst,
                                image_view<std::uint8_t> tmp, int r, bool erode,
                                std::uint8_t* pad) noexcept {
  for (int y = 0; y < src.height; ++y)
    binary_morph_row(src.row(y), tmp.row(y), src.width, r, erode, pad);
  binary_morph_columns(tmp, dst, r, erode);
}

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
  specular_regions() noexcept = default;
  specular_regions(const specular_regions&) = delete;
  specular_regions& operator=(const specular_regions&) = delete;
  specular_regions(specular_regions&&) noexcept = default;
  specular_regions& operator=(specular_regions&&) noexcept = default;

  static status check(int width, int height, const specular_parameters& p) noexcept {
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

  // Bytes of workspace configure(..., ws) takes (0 when the arguments are invalid).
  static std::size_t workspace_bytes(int width, int height, const specular_parameters& p) noexcept {
    if (!check(width, height, p)) return 0;
    specular_regions probe;
    workspace sizing;
    probe.layout(width, height, p, sizing);
    return sizing.used();
  }

  // Checks the parameters and allocates everything compute() needs.
  status configure(int width, int height, const specular_parameters& p) noexcept {
    state_ = check(width, height, p);
    if (!state_) return state_;
    memory_.release();
    if (!memory_.reset(workspace_bytes(width, height, p)))
      return state_ = {errc::out_of_memory, "specular regions: cannot allocate"};
    workspace ws(memory_.data(), memory_.size());
    return configure(width, height, p, ws);
  }
  // The same in caller memory (ws must hold workspace_bytes()).
  status configure(int width, int height, const specular_parameters& p, workspace& ws) noexcept {
    state_ = check(width, height, p);
    if (!state_) return state_;
    if (!layout(width, height, p, ws) || ws.overflowed())
      return state_ = {errc::out_of_memory, "specular regions: workspace too small"};
    count_ = 0;
    return state_;
  }
  const status& state() const noexcept { return state_; }

  // Finds the regions of a DoLP image; labels receives 0 or the region's label per pixel.
  status compute(image_view<const float> dolp, image_view<std::int32_t> labels) noexcept {
    if (!state_) return {errc::not_initialized, "specular regions: not configured"};
    count_ = 0;
    if (status s = check_view(dolp, "specular regions: empty DoLP image",
                              "specular regions: DoLP stride smaller than width");
        !s)
      return s;
    if (!dolp.same_size(width_, height_) || !labels.same_size(width_, height_))
      return {errc::size_mismatch, "specular regions: images differ from the configured size"};
    if (labels.data == nullptr || labels.stride < labels.width)
      return {errc::bad_stride, "specular regions: label stride smaller than width"};
    const int w = width_, h = height_;
    const float t = params_.dolp_threshold;
    for (int y = 0; y < h; ++y) {
      const float* d = dolp.row(y);
      std::uint8_t* m = mask_.row(y);
      for (int x = 0; x < w; ++x) m[x] = static_cast<std::uint8_t>(d[x] >= t);
    }
    if (const int r = params_.cleanup_radius; r > 0) {
      detail::binary_morph_square(mask_, mask_, tmp_, r, true, pad_);  // opening: speckles go
      detail::binary_morph_square(mask_, mask_, tmp_, r, false, pad_);
      detail::binary_morph_square(mask_, mask_, tmp_, r, false, pad_);  // closing: holes fill
      detail::binary_morph_square(mask_, mask_, tmp_, r, true, pad_);
    }
    label_components(labels);
    if (params_.fill_spans && count_ > 0) {
      fill_spans(dolp, labels);
      for (int y = 0; y < h; ++y) {
        const std::int32_t* l = labels.row(y);
        std::uint8_t* m = mask_.row(y);
        for (int x = 0; x < w; ++x) m[x] = static_cast<std::uint8_t>(l[x] != 0);
      }
      count_ = 0;
      label_components(labels);
    }
    return {};
  }

  // The regions of the last compute(), in label order (regions()[i].label == i + 1).
  const specular_region* regions() const noexcept { return regions_; }
  int count() const noexcept { return count_; }
  // The cleaned candidate mask of the last compute() (1 = specular, before the area filter).
  image_view<const std::uint8_t> cleaned_mask() const noexcept { return mask_; }
  const specular_parameters& parameters() const noexcept { return params_; }

 private:
  bool layout(int width, int height, const specular_parameters& p, workspace& ws) noexcept {
    width_ = width;
    height_ = height;
    params_ = p;
    const std::size_t pixels = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    // a new provisional label needs a background pixel on its left: at most ceil(w / 2) per row
    labels_capacity_ =
        static_cast<std::size_t>(height) * static_cast<std::size_t>((width + 1) / 2) + 1;
    region_capacity_ = pixels / static_cast<std::size_t>(p.min_area) + 1;
    std::uint8_t* m = ws.take<std::uint8_t>(pixels);
    std::uint8_t* t = ws.take<std::uint8_t>(pixels);
    pad_ = ws.take<std::uint8_t>(static_cast<std::size_t>(width + 2 * p.cleanup_radius));
    parent_ = ws.take<std::int32_t>(labels_capacity_);
    area_ = ws.take<std::int32_t>(labels_capacity_);
    regions_ = ws.take<specular_region>(region_capacity_);
    column_label_ = ws.take<std::int32_t>(static_cast<std::size_t>(width));
    column_y_ = ws.take<std::int32_t>(static_cast<std::size_t>(width));
    column_polarized_ = ws.take<std::uint8_t>(static_cast<std::size_t>(width));
    mask_ = {m, width, height, width};
    tmp_ = {t, width, height, width};
    return m && t && pad_ && parent_ && area_ && regions_ && column_label_ && column_y_ && column_polarized_;
  }

  // Step 4 on final labels: rows first, then columns (which see the rows' fill).
  void fill_spans(image_view<const float> dolp, image_view<std::int32_t> labels) noexcept {
    const int w = width_, h = height_, gap = params_.max_span_gap;
    const float low = params_.span_min_dolp;
    for (int y = 0; y < h; ++y) {
      std::int32_t* l = labels.row(y);
      const float* d = dolp.row(y);
      int last = -1;  // the previous labelled pixel of the row
      bool polarized = true;  // every pixel since then has DoLP >= low (NaN has not)
      for (int x = 0; x < w; ++x) {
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
    for (int x = 0; x < w; ++x) {
      column_y_[x] = -1;
      column_polarized_[x] = 1;
    }
    for (int y = 0; y < h; ++y) {
      const std::int32_t* l = labels.row(y);
      const float* d = dolp.row(y);
      for (int x = 0; x < w; ++x) {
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

  void label_components(image_view<std::int32_t> labels) noexcept {
    const int w = width_, h = height_;
    const bool eight = params_.neighbours == connectivity::eight;
    std::int32_t next = 1;
    parent_[0] = 0;
    // pass 1: provisional labels, equivalences in parent_
    for (int y = 0; y < h; ++y) {
      const std::uint8_t* m = mask_.row(y);
      std::int32_t* l = labels.row(y);
      const std::int32_t* up = y > 0 ? labels.row(y - 1) : nullptr;
      for (int x = 0; x < w; ++x) {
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
            if (x + 1 < w) join(up[x + 1]);
          }
        }
        if (id == 0) {
          id = next++;
          parent_[id] = id;
        }
        l[x] = id;
      }
    }
    // resolve roots (parent <= self) and count each component's area
    for (std::int32_t i = 1; i < next; ++i) {
      parent_[i] = parent_[parent_[i]];
      area_[i] = 0;
    }
    for (int y = 0; y < h; ++y) {
      const std::int32_t* l = labels.row(y);
      for (int x = 0; x < w; ++x)
        if (l[x]) ++area_[parent_[l[x]]];
    }
    // final labels: roots in increasing order are in the raster order of their first pixel
    for (std::int32_t i = 1; i < next; ++i) {
      if (parent_[i] != i) continue;
      if (area_[i] >= params_.min_area) {
        specular_region& r = regions_[count_];
        r.label = ++count_;
        r.area = area_[i];
        r.box = {w, h, -1, -1};
        area_[i] = r.label;
      } else {
        area_[i] = 0;
      }
    }
    // pass 2: final labels and boxes
    for (int y = 0; y < h; ++y) {
      std::int32_t* l = labels.row(y);
      for (int x = 0; x < w; ++x) {
        if (!l[x]) continue;
        const std::int32_t f = area_[parent_[l[x]]];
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

  aligned_buffer memory_;
  status state_{errc::not_initialized, "specular regions: not configured"};
  specular_parameters params_;
  int width_ = 0, height_ = 0;
  std::size_t labels_capacity_ = 0, region_capacity_ = 0;
  image_view<std::uint8_t> mask_, tmp_;
  std::uint8_t* pad_ = nullptr;
  std::int32_t* parent_ = nullptr;
  std::int32_t* area_ = nullptr;
  specular_region* regions_ = nullptr;
  std::int32_t* column_label_ = nullptr;  // step 4: per column, the last labelled pixel's label
  std::int32_t* column_y_ = nullptr;      // and row (-1: none yet)
  std::uint8_t* column_polarized_ = nullptr;  // and whether the DoLP stayed >= span_min_dolp since
  int count_ = 0;
};

TRISTEREO_NAMESPACE_END
