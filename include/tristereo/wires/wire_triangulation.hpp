// Semantic wire triangulation (DESIGN.md step 7, after Keller & Scherer): thin wires are too
// thin for window-based dense matching, so they are matched as edges.
//
//  1. a wire probability map per image (from any segmenter; the ridge detector by default),
//     thresholded and dilated into wire regions; Canny edges inside them are wire edge pixels;
//  2. wire edge pixels of the base image are linked into chains;
//  3. a chain pixel (x, y) gets, per disparity, the paper's gradient-weighted costs of both pairs,
//     each restricted to wire edge pixels of the partner image:
//        Cost_h = (|I_b(x,y) - I_r(x-d,y)| + |H_b(x,y) - H_r(x-d,y)|) |H_b(x,y)|
//        Cost_v = (|I_b(x,y) - I_t(x,y+d)| + |V_b(x,y) - V_t(x,y+d)|) |V_b(x,y)|
//     (H, V: Sobel gradients; a partner pixel that is no wire edge costs `missing`), summed and
//     divided by |H_b| + |V_b| + 1 so that the penalties are in grey levels;
//  4. 1-D SGM along each chain from both endpoints, winner-takes-all, the uniqueness test
//     against the best non-adjacent disparity, and the parabola fit, where the chain runs
//     straight (wires do; the outlines of leaves and texture mostly do not);
//  5. the result is merged into a dense disparity: a wire is an obstacle in front of its
//     background, so each matched chain pixel spreads its disparity over the wire region within
//     the dilation radius and the nearer (larger) of that and the dense value is kept.
// Binocular use leaves out the top image and Cost_v.
#pragma once

#include "../core/config.hpp"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/memory.hpp"
#include "../core/status.hpp"
#include "canny.hpp"
#include "edge_chains.hpp"
#include "ridge_detector.hpp"
#include "wire_regions.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct wire_parameters {
  ridge_parameters ridge{};          // the built-in detector, when no maps are given
  wire_region_parameters regions{};  // probability threshold and dilation radius
  canny_parameters canny{};
  // short chains too: the two Canny edges of a one-pixel wire meet in junctions at every step
  // of an oblique digital line, which cuts them into pieces (4 measured best, README)
  edge_chain_parameters chains{4};
  float p1 = 8.0f;  // SGM penalties along a chain, grey levels
  float p2 = 32.0f;
  // as for the dense matcher: second - best >= ratio x second. A wire value replaces the dense
  // one, so only clear matches may: 0.6 measured on the synthetic wire scenes (README)
  float uniqueness = 0.6f;
  float missing = 255.0f;  // match error of a partner pixel that is no wire edge, grey levels
  int max_chain = 4096;    // longer chains are matched in pieces of this length
  // Wires are long and smooth, the edges of foliage and texture are not: a chain pixel is
  // matched only where the chain runs straight, chord / arc length over `straight_window`
  // pixels at least `min_straightness` (a sagging wire stays near 1, a leaf's outline does not).
  int straight_window = 24;
  float min_straightness = 0.9f;
  // the disparities searched: min_disparity .. min_disparity + N - 1, as the dense matcher's
  int min_disparity = 0;
};

// The images of one frame. top empty: binocular. Wire probability maps, per image either 8-bit
// (255 = 1.0) or float in [0, 1], may be empty: the ridge detector then makes them.
struct wire_inputs {
  image_view<const std::uint8_t> base, right, top;
  image_view<const std::uint8_t> probability[3];  // base, right, top
  image_view<const float> probability_float[3];   // the same as floats
};

template <class A = simd::default_arch>
class wire_triangulation {
 public:
  static constexpr float invalid = std::numeric_limits<float>::infinity();

  // cameras: 2 (base, right) or 3 (with top). disparities: N of the dense matcher.
  wire_triangulation(int width, int height, int disparities, int cameras,
                     const wire_parameters& p) noexcept
      : width_(width),
        height_(height),
        disparities_(disparities),
        cameras_(cameras),
        params_(p),
        ridge_(width, height, p.ridge),
        regions_(width, height, p.regions),
        chains_(width, height, p.chains),
        canny_{{width, height, p.canny}, {width, height, p.canny}, {width, height, p.canny}} {
    state_ = configure();
  }
  wire_triangulation(const wire_triangulation&) = delete;
  wire_triangulation& operator=(const wire_triangulation&) = delete;

  const status& state() const noexcept { return state_; }
  const wire_parameters& parameters() const noexcept { return params_; }
  // The last frame's products: the wire disparity at matched chain pixels (+inf elsewhere), the
  // wire edge pixels of image k (0 base, 1 right, 2 top) and its probability map.
  image_view<const float> wire_disparity() const noexcept { return wire_disparity_; }
  image_view<const std::uint8_t> wire_edges(int k) const noexcept { return edges_[k]; }
  image_view<const std::uint8_t> probability(int k) const noexcept { return probability_[k]; }
  int chain_count() const noexcept { return chains_.chain_count(); }
  int matched_pixels() const noexcept { return matched_; }

  // Matches the wires and merges them into `disparity` (the dense result, +inf invalid);
  // from_wires (optional) is set to 255 where the merged value came from a wire, 0 elsewhere.
  template <class Executor = serial_executor>
  status compute(const wire_inputs& in, image_view<float> disparity,
                 image_view<std::uint8_t> from_wires = {},
                 Executor&& executor = Executor{}) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_inputs(in, disparity, from_wires); !s) return s;
    const image_view<const std::uint8_t> images[3] = {in.base, in.right, in.top};
    for (int k = 0; k < cameras_; ++k) {
      if (status s = canny_[k].compute(images[k], canny_edges_); !s) return s;
      if (!in.probability_float[k].empty()) {
        // checks the map (NaN, range) before anything is kept
        if (status s = regions_.compute(in.probability_float[k], canny_edges_, edges_[k]); !s)
          return s;
        to_bytes(in.probability_float[k], probability_[k]);
      } else {
        if (in.probability[k].empty()) {
          if (status s = ridge_.compute(images[k], probability_[k], executor); !s) return s;
        } else {
          copy(in.probability[k], probability_[k]);
        }
        if (status s = regions_.compute(image_view<const std::uint8_t>(probability_[k]),
                                        canny_edges_, edges_[k]);
            !s)
          return s;
      }
    }
    if (status s = chains_.compute(edges_[0]); !s) return s;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) wire_disparity_(x, y) = invalid;
    matched_ = 0;
    for (int c = 0; c < chains_.chain_count(); ++c) {
      const edge_chain& chain = chains_.chain(c);
      for (int start = 0; start < chain.length; start += params_.max_chain) {
        const int n =
            chain.length - start < params_.max_chain ? chain.length - start : params_.max_chain;
        match_chain(images, chains_.points() + chain.first + start, n);
      }
    }
    merge(disparity, from_wires);
    return {};
  }

 private:
  status configure() noexcept {
    if (width_ <= 0 || height_ <= 0)
      return {errc::empty_image, "wires: image size must be positive"};
    if (disparities_ < 1 || disparities_ > width_)
      return {errc::bad_disparity_range, "wires: disparities must be in [1, width]"};
    if (params_.min_disparity <= -width_ || params_.min_disparity > width_ - disparities_)
      return {errc::bad_disparity_range,
              "wires: disparity range min_disparity .. min_disparity + N - 1 must lie inside "
              "(-width, width)"};
    if (cameras_ != 2 && cameras_ != 3) return {errc::bad_parameter, "wires: 2 or 3 cameras"};
    if (!(params_.p1 >= 0 && params_.p2 >= params_.p1))
      return {errc::bad_parameter, "wires: need 0 <= P1 <= P2"};
    if (!(params_.uniqueness >= 0 && params_.uniqueness < 1))
      return {errc::bad_parameter, "wires: uniqueness must be in [0, 1)"};
    if (!(params_.missing > 0))
      return {errc::bad_parameter, "wires: the missing-partner cost must be positive"};
    if (params_.max_chain < 2)
      return {errc::bad_parameter, "wires: chains are matched in pieces of at least 2"};
    if (params_.straight_window < 2 ||
        !(params_.min_straightness >= 0 && params_.min_straightness <= 1))
      return {errc::bad_parameter,
              "wires: straightness window must be >= 2 and the threshold in [0, 1]"};
    if (!ridge_.state()) return ridge_.state();
    if (!regions_.state()) return regions_.state();
    if (!chains_.state()) return chains_.state();
    for (int k = 0; k < cameras_; ++k)
      if (!canny_[k].state()) return canny_[k].state();
    // the images of the frame, and the costs and path sums of one chain piece
    const std::size_t cells =
        static_cast<std::size_t>(params_.max_chain) * static_cast<std::size_t>(disparities_);
    const std::ptrdiff_t s8 = padded_stride<std::uint8_t>(width_),
                         sf = padded_stride<float>(width_);
    const std::size_t plane8 = static_cast<std::size_t>(s8) * height_,
                      planef = static_cast<std::size_t>(sf) * height_;
    const std::size_t bytes = 7 * plane8 + 2 * planef * sizeof(float) + 3 * cells * sizeof(float) +
                              static_cast<std::size_t>(params_.max_chain) + 16 * cache_line;
    if (!memory_.reset(bytes)) return {errc::out_of_memory, "wires: cannot allocate"};
    workspace ws(memory_.data(), memory_.size());
    auto take8 = [&] {
      return image_view<std::uint8_t>(ws.take<std::uint8_t>(plane8), width_, height_, s8);
    };
    for (int k = 0; k < 3; ++k) {
      probability_[k] = take8();
      edges_[k] = take8();
    }
    canny_edges_ = take8();
    wire_disparity_ = image_view<float>(ws.take<float>(planef), width_, height_, sf);
    painted_wires_ = image_view<float>(ws.take<float>(planef), width_, height_, sf);
    chain_costs_ = ws.take<float>(cells);
    forward_sums_ = ws.take<float>(cells);
    backward_sums_ = ws.take<float>(cells);
    straight_points_ = ws.take<std::uint8_t>(static_cast<std::size_t>(params_.max_chain));
    if (ws.overflowed()) return {errc::out_of_memory, "wires: workspace too small"};
    return {};
  }

  static void to_bytes(image_view<const float> from, image_view<std::uint8_t> to) noexcept {
    for (int y = 0; y < from.height; ++y)
      for (int x = 0; x < from.width; ++x)
        to(x, y) = static_cast<std::uint8_t>(std::lround(255.0f * from(x, y)));
  }
  template <class T>
  static void copy(image_view<const T> from, image_view<T> to) noexcept {
    for (int y = 0; y < from.height; ++y)
      std::memcpy(to.row(y), from.row(y), static_cast<std::size_t>(from.width) * sizeof(T));
  }

  status check_inputs(const wire_inputs& in, const image_view<float>& disparity,
                      const image_view<std::uint8_t>& from_wires) const noexcept {
    const image_view<const std::uint8_t> images[3] = {in.base, in.right, in.top};
    for (int k = 0; k < 3; ++k) {
      if (k == 2 && cameras_ == 2) {
        if (!in.top.empty() || !in.probability[2].empty() || !in.probability_float[2].empty())
          return {errc::bad_parameter, "wires: binocular use takes no top image"};
        continue;
      }
      if (images[k].empty()) return {errc::empty_image, "wires: empty image"};
      if (images[k].stride < images[k].width)
        return {errc::bad_stride, "wires: image stride smaller than its width"};
      if (!images[k].same_size(width_, height_))
        return {errc::size_mismatch, "wires: images differ from the configured size"};
      const image_view<const std::uint8_t>& p = in.probability[k];
      const image_view<const float>& f = in.probability_float[k];
      if (!p.empty() && !f.empty())
        return {errc::bad_parameter, "wires: give an 8-bit or a float probability map, not both"};
      if ((!p.empty() && (!p.same_size(width_, height_) || p.stride < p.width)) ||
          (!f.empty() && (!f.same_size(width_, height_) || f.stride < f.width)))
        return {errc::size_mismatch,
                "wires: a wire probability map differs in size from its image"};
    }
    if (!disparity.same_size(width_, height_) || disparity.stride < disparity.width)
      return {errc::size_mismatch, "wires: disparity image differs from the configured size"};
    if (!from_wires.empty() &&
        (!from_wires.same_size(width_, height_) || from_wires.stride < from_wires.width))
      return {errc::size_mismatch, "wires: wire flag image differs from the configured size"};
    return {};
  }

  // Costs, both 1-D SGM passes and the selection for one piece of a chain.
  void match_chain(const image_view<const std::uint8_t> (&images)[3], const chain_point* points,
                   int n) noexcept {
    const int nd = disparities_, m = params_.min_disparity;
    const image_view<const std::int16_t> hb = canny_[0].horizontal(), vb = canny_[0].vertical();
    for (int i = 0; i < n; ++i) {
      const int x = points[i].x, y = points[i].y;
      const int ib = images[0](x, y);
      const float gh = static_cast<float>(std::abs(hb(x, y))),
                  gv = cameras_ == 3 ? static_cast<float>(std::abs(vb(x, y))) : 0.0f;
      const float norm = 1.0f / (gh + gv + 1.0f);
      float* c = chain_costs_ + static_cast<std::size_t>(i) * nd;
      for (int k = 0; k < nd; ++k) {  // at disparity m + k
        float h = params_.missing;
        const int xr = x - m - k;
        if (xr >= 0 && xr < width_ && edges_[1](xr, y) != 0)
          h = static_cast<float>(std::abs(ib - images[1](xr, y)) +
                                 std::abs(hb(x, y) - canny_[1].horizontal()(xr, y)));
        float v = 0.0f;
        if (cameras_ == 3) {
          v = params_.missing;
          const int yt = y + m + k;
          if (yt >= 0 && yt < height_ && edges_[2](x, yt) != 0)
            v = static_cast<float>(std::abs(ib - images[2](x, yt)) +
                                   std::abs(vb(x, y) - canny_[2].vertical()(x, yt)));
        }
        c[k] = (h * gh + v * gv) * norm;
      }
    }
    run_paths(n, chain_costs_, forward_sums_, +1);
    run_paths(n, chain_costs_, backward_sums_, -1);
    // straight stretches: a point qualifies when some window of the chain around it is straight
    const int win = params_.straight_window < n ? params_.straight_window : n;
    for (int i = 0; i < n; ++i) straight_points_[i] = 0;
    for (int a = 0; a + win <= n; ++a) {
      const double dx = points[a + win - 1].x - points[a].x,
                   dy = points[a + win - 1].y - points[a].y;
      if (std::sqrt(dx * dx + dy * dy) >= params_.min_straightness * (win - 1))
        for (int i = a; i < a + win; ++i) straight_points_[i] = 1;
    }
    for (int i = 0; i < n; ++i) {
      if (!straight_points_[i]) continue;
      const float* f = forward_sums_ + static_cast<std::size_t>(i) * nd;
      const float* b = backward_sums_ + static_cast<std::size_t>(i) * nd;
      float* s = chain_costs_ + static_cast<std::size_t>(i) * nd;  // the costs are no longer needed
      int best = 0;
      for (int d = 0; d < nd; ++d) {
        s[d] = f[d] + b[d];
        if (s[d] < s[best]) best = d;
      }
      float second = invalid;
      for (int d = 0; d < nd; ++d)
        if ((d < best - 1 || d > best + 1) && s[d] < second) second = s[d];
      if (second != invalid && !(second - s[best] >= params_.uniqueness * second)) continue;
      float refined = static_cast<float>(best);
      if (best > 0 && best + 1 < nd) {
        const float denominator = 2.0f * (s[best - 1] - 2.0f * s[best] + s[best + 1]);
        if (denominator > 0) refined += (s[best - 1] - s[best + 1]) / denominator;
      }
      wire_disparity_(points[i].x, points[i].y) = refined + static_cast<float>(m);
      ++matched_;
    }
  }

  // L(i, d) = C(i, d) + min(L(i-1, d), L(i-1, d+-1) + P1, min_k L(i-1, k) + P2) - min_k L(i-1, k)
  void run_paths(int n, const float* c, float* l, int dir) const noexcept {
    const int nd = disparities_;
    const int first = dir > 0 ? 0 : n - 1;
    for (int i = first, step = 0; step < n; ++step, i += dir) {
      const float* ci = c + static_cast<std::size_t>(i) * nd;
      float* li = l + static_cast<std::size_t>(i) * nd;
      if (step == 0) {
        for (int d = 0; d < nd; ++d) li[d] = ci[d];
        continue;
      }
      const float* lp = l + static_cast<std::size_t>(i - dir) * nd;
      float m = lp[0];
      for (int d = 1; d < nd; ++d) m = lp[d] < m ? lp[d] : m;
      for (int d = 0; d < nd; ++d) {
        float t = lp[d];
        if (d > 0 && lp[d - 1] + params_.p1 < t) t = lp[d - 1] + params_.p1;
        if (d + 1 < nd && lp[d + 1] + params_.p1 < t) t = lp[d + 1] + params_.p1;
        if (m + params_.p2 < t) t = m + params_.p2;
        li[d] = ci[d] + t - m;
      }
    }
  }

  // Each matched chain pixel spreads its disparity over the base image's wire region within
  // the dilation radius; the nearer of that and the dense disparity is kept.
  void merge(image_view<float>& disparity, image_view<std::uint8_t>& from_wires) noexcept {
    const int r = params_.regions.dilation_radius;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) painted_wires_(x, y) = -1.0f;
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const float d = wire_disparity_(x, y);
        if (d == invalid) continue;
        for (int dy = -r; dy <= r; ++dy)
          for (int dx = -r; dx <= r; ++dx) {
            const int px = x + dx, py = y + dy;
            if (px < 0 || py < 0 || px >= width_ || py >= height_ || dx * dx + dy * dy > r * r)
              continue;
            if (!inside_wire(px, py)) continue;
            if (d > painted_wires_(px, py)) painted_wires_(px, py) = d;
          }
      }
    for (int y = 0; y < height_; ++y)
      for (int x = 0; x < width_; ++x) {
        const float w = painted_wires_(x, y);
        float& out = disparity(x, y);
        const bool use = w >= 0 && (!std::isfinite(out) || w > out);
        if (use) out = w;
        if (!from_wires.empty()) from_wires(x, y) = use ? 255 : 0;
      }
  }

  // The undilated wire region of the base image: probability at or above the threshold.
  bool inside_wire(int x, int y) const noexcept {
    return probability_[0](x, y) >= params_.regions.threshold * 255.0f - 0.5f;
  }

  int width_, height_, disparities_, cameras_;
  wire_parameters params_;
  ridge_detector<A> ridge_;
  wire_regions<A> regions_;
  edge_chains chains_;
  canny<A> canny_[3];  // one per image: the costs need all three images' gradients
  status state_{errc::not_initialized, "wires: not constructed"};
  aligned_buffer memory_;
  image_view<std::uint8_t> probability_[3]{}, edges_[3]{}, canny_edges_{};
  image_view<float> wire_disparity_{};  // at matched chain pixels, +inf elsewhere
  image_view<float> painted_wires_{};   // the wire disparities spread over the wire region
  // per chain point and disparity: the matching costs, then (once the sweeps have read them)
  // the sums of the two sweeps
  float* chain_costs_ = nullptr;
  float* forward_sums_ = nullptr;            // 1-D SGM from the chain's first point
  float* backward_sums_ = nullptr;           // and from its last
  std::uint8_t* straight_points_ = nullptr;  // per chain point: 1 where the chain runs straight
  int matched_ = 0;
};

TRISTEREO_NAMESPACE_END
