// Edge linking (DESIGN.md step 7): edge pixels into 8-connected chains, the paths that 1-D SGM
// runs along.
//
//   links     two edge pixels are linked when they are 4-neighbours, or diagonal neighbours
//             with no edge pixel on either of the two 4-neighbours they share (m-adjacency):
//             a staircase is then one chain, not a tangle of three-pixel triangles. The test
//             looks at the edge map as given, so removing junctions adds no links.
//   junctions edge pixels with three or more links. They belong to no chain: the chains that
//             meet there end on the pixel next to them.
//   chains    the other edge pixels have at most two links among themselves, so each group is
//             a path or a loop. A path is listed from the endpoint that comes first in raster
//             order to the other; a loop starts at its first pixel in raster order and goes
//             first to its first neighbour in the order E, S, W, N, SE, SW, NW, NE (loops are
//             marked closed). Chains shorter than min_length pixels are dropped.
//   order     paths in the raster order of their first pixel, then loops in the same order:
//             the output depends on the edge map only.
//
// One allocation at construction (or caller memory): the pixel states with a one-pixel border,
// room for every pixel as a point, and for width x height / min_length + 1 chains.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstring>

#include "../core/workspace.hpp"
#include "gradients.hpp"

TRISTEREO_NAMESPACE_BEGIN

struct chain_point {
  std::int32_t x = 0, y = 0;
};

struct edge_chain {
  std::int32_t first = 0;   // index of the first point
  std::int32_t length = 0;  // points
  bool closed = false;      // a loop (its last point is linked to its first)
};

struct edge_chain_parameters {
  int min_length = 8;  // pixels, >= 1
};

class edge_chains {
 public:
  edge_chains(int width, int height, const edge_chain_parameters& parameters = {}) noexcept {
    state_ = configure(width, height, parameters);
    if (state_) state_ = detail::allocate_stage(*this, memory_, "edge chains: cannot allocate");
  }
  // Runs in caller memory (at least required_bytes(), cache-line aligned).
  edge_chains(int width, int height, const edge_chain_parameters& parameters, std::byte* memory,
              std::size_t bytes) noexcept {
    state_ = configure(width, height, parameters);
    if (state_)
      state_ = detail::place_stage(*this, memory, bytes,
                                   "edge chains: memory smaller than required_bytes()");
  }
  edge_chains(const edge_chains&) = delete;
  edge_chains& operator=(const edge_chains&) = delete;

  static std::size_t required_bytes(int width, int height,
                                    const edge_chain_parameters& parameters = {}) noexcept {
    edge_chains probe;
    if (!probe.configure(width, height, parameters)) return 0;
    workspace sizing;
    probe.layout(sizing);
    return sizing.used();
  }
  static status validate(int width, int height, const edge_chain_parameters& parameters) noexcept {
    edge_chains probe;
    return probe.configure(width, height, parameters);
  }

  const status& state() const noexcept { return state_; }
  int width() const noexcept { return width_; }
  int height() const noexcept { return height_; }

  // Links the edge pixels (nonzero) of edges; replaces the previous chains.
  status compute(image_view<const std::uint8_t> edges) noexcept {
    if (!state_) return {errc::not_initialized, state_.message()};
    if (status s = check_view(edges, "edge chains: empty edge map",
                              "edge chains: stride smaller than width");
        !s)
      return s;
    if (!edges.same_size(width_, height_))
      return {errc::size_mismatch, "edge chains: edge map differs from the configured size"};
    chain_count_ = 0;
    point_count_ = 0;
    for (int y = 0; y < height_; ++y) {
      const std::uint8_t* e = edges.row(y);
      std::uint8_t* s = state_row(y);
      for (int x = 0; x < width_; ++x) s[x] = e[x] != 0 ? unvisited : none;
    }
    for (int y = 0; y < height_; ++y) {
      std::uint8_t* s = state_row(y);
      for (int x = 0; x < width_; ++x)
        if (s[x] != none && links(s + x, any_edge) >= 3) s[x] = junction;
    }
    // paths from their first endpoint, then what is left: loops
    for (int pass = 0; pass < 2; ++pass)
      for (int y = 0; y < height_; ++y) {
        std::uint8_t* s = state_row(y);
        for (int x = 0; x < width_; ++x)
          if (s[x] == unvisited && (pass == 1 || links(s + x, chain_pixel) <= 1))
            trace(s + x, pass == 1);
      }
    return {};
  }

  int chain_count() const noexcept { return chain_count_; }
  const edge_chain& chain(int i) const noexcept { return chains_[i]; }
  const edge_chain* chains() const noexcept { return chains_; }
  // Points of all chains, chain after chain (chain(i).first ... + length).
  const chain_point* points() const noexcept { return points_; }
  int point_count() const noexcept { return point_count_; }
  const chain_point* begin(int i) const noexcept { return points_ + chains_[i].first; }
  const chain_point* end(int i) const noexcept {
    return points_ + chains_[i].first + chains_[i].length;
  }

  // For detail::allocate_stage / place_stage.
  bool layout(workspace& ws) noexcept {
    const std::size_t cells = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
    auto* st = ws.take<std::uint8_t>(static_cast<std::size_t>(stride_) * (height_ + 2));
    auto* pts = ws.take<chain_point>(cells);
    auto* ch = ws.take<edge_chain>(chain_capacity_);
    if (ws.sizing() || ws.overflowed()) return false;
    states_ = st;
    points_ = pts;
    chains_ = ch;
    std::memset(states_, 0,
                static_cast<std::size_t>(stride_) * (height_ + 2));  // the border stays `none`
    return true;
  }

 private:
  static constexpr std::uint8_t none = 0, unvisited = 1, visited = 2, junction = 3;
  enum which : std::uint8_t { any_edge, chain_pixel, unvisited_pixel };

  edge_chains() noexcept = default;

  status configure(int width, int height, const edge_chain_parameters& p) noexcept {
    if (width <= 0 || height <= 0)
      return {errc::empty_image, "edge chains: image size must be positive"};
    if (p.min_length < 1)
      return {errc::bad_parameter, "edge chains: min_length must be at least 1"};
    if (static_cast<double>(width) * height > 2.0e9)
      return {errc::bad_parameter, "edge chains: image too large"};
    width_ = width;
    height_ = height;
    parameters_ = p;
    stride_ = width + 2;
    chain_capacity_ = static_cast<std::size_t>(width) * static_cast<std::size_t>(height) /
                          static_cast<std::size_t>(p.min_length) +
                      1;
    return {};
  }

  std::uint8_t* state_row(int y) const noexcept { return states_ + (y + 1) * stride_ + 1; }

  // Neighbour offsets in the documented order: E, S, W, N, then SE, SW, NW, NE. For a diagonal,
  // the two 4-neighbours it shares with the centre are at offsets dx and dy (index 4 + k uses
  // 4-neighbours corner[k][0] and corner[k][1]).
  std::ptrdiff_t offset(int k) const noexcept {
    const std::ptrdiff_t s = stride_;
    const std::ptrdiff_t o[8] = {1, s, -1, -s, s + 1, s - 1, -s - 1, -s + 1};
    return o[k];
  }
  static constexpr int corner[4][2] = {{0, 1}, {2, 1}, {2, 3}, {0, 3}};

  static bool matches(std::uint8_t v, which w) noexcept {
    switch (w) {
      case any_edge:
        return v != none;
      case chain_pixel:
        return v == unvisited || v == visited;
      case unvisited_pixel:
        return v == unvisited;
    }
    return false;
  }
  // Whether neighbour k of p is linked to p (the neighbour itself any edge pixel).
  bool linked(const std::uint8_t* p, int k) const noexcept {
    if (p[offset(k)] == none) return false;
    if (k < 4) return true;
    return p[offset(corner[k - 4][0])] == none && p[offset(corner[k - 4][1])] == none;
  }
  int links(const std::uint8_t* p, which w) const noexcept {
    int count = 0;
    for (int k = 0; k < 8; ++k) count += linked(p, k) && matches(p[offset(k)], w);
    return count;
  }

  void trace(std::uint8_t* start, bool closed) noexcept {
    const std::int32_t first = point_count_;
    std::uint8_t* p = start;
    while (p != nullptr) {
      *p = visited;
      const std::ptrdiff_t at = p - states_;
      points_[point_count_++] = {static_cast<std::int32_t>(at % stride_ - 1),
                                 static_cast<std::int32_t>(at / stride_ - 1)};
      std::uint8_t* next = nullptr;
      for (int k = 0; k < 8 && next == nullptr; ++k)
        if (linked(p, k) && p[offset(k)] == unvisited) next = p + offset(k);
      p = next;
    }
    const std::int32_t length = point_count_ - first;
    if (length < parameters_.min_length) {
      point_count_ = first;  // dropped; its pixels stay visited
      return;
    }
    chains_[chain_count_++] = {first, length, closed};
  }

  status state_{errc::not_initialized, "edge chains not constructed"};
  edge_chain_parameters parameters_{};
  int width_ = 0, height_ = 0;
  std::ptrdiff_t stride_ = 0;
  std::size_t chain_capacity_ = 0;
  std::uint8_t* states_ = nullptr;
  chain_point* points_ = nullptr;
  edge_chain* chains_ = nullptr;
  std::int32_t point_count_ = 0;
  int chain_count_ = 0;
  aligned_buffer memory_{};
};

TRISTEREO_NAMESPACE_END
