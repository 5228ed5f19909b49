// SGM over a whole cost volume in one call: aggregate_paths runs both sweeps of
// path_aggregation on a stored volume and writes the total S of every pixel. The pipelines do
// not store their volumes (they stream cost rows into the sweeps, pipelines/matcher_core.hpp);
// this form serves the stage's tests and benchmarks, and callers with a volume of their own.
#pragma once

#include "../core/config.hpp"

#include <cstddef>
#include <cstdint>

#include "../core/executor.hpp"
#include "../core/image.hpp"
#include "../core/workspace.hpp"
#include "cost_volume.hpp"
#include "path_aggregation.hpp"

TRISTEREO_NAMESPACE_BEGIN

// Bytes of workspace aggregate_paths needs for these arguments.
template <int Paths, class A = simd::default_arch>
inline std::size_t aggregation_workspace_bytes(int width, int disparities,
                                               const sgm_penalties& penalties, int max_cost,
                                               int threads = 1) noexcept {
  path_aggregation<Paths, A> sgm;
  if (!sgm.configure(width, disparities, penalties, max_cost, threads)) return 0;
  workspace sizing;
  sgm.bind(sizing, padded_disparities<std::uint8_t, A>(disparities));
  return sizing.used();
}

namespace detail {
// The sweep source of aggregate_paths: costs from a whole volume, exact sums, and S in the
// place of S_f.
struct volume_sweep_source {
  const cost_volume_view<const std::uint8_t>& volume;
  image_view<const std::uint8_t> guide_image;
  const cost_volume_view<std::uint16_t>& sum;
  bool adaptive;
  void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride, int) const noexcept {
    std::memcpy(out, volume.at(x0, y),
                static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(stride));
  }
  const std::uint8_t* guide(int y) const noexcept {
    return adaptive ? guide_image.row(y) : nullptr;
  }
  std::uint8_t* forward(int y) const noexcept {
    return reinterpret_cast<std::uint8_t*>(sum.row(y));
  }
  std::uint16_t* total(int y, int) const noexcept { return sum.row(y); }
  void row_done(int, int, int, int) const noexcept {}
};
}  // namespace detail

// Aggregates a whole cost volume (pixel_stride: whole uint8 vectors of A) into S (pixel_stride
// path_aggregation::sum_stride()). ws must hold aggregation_workspace_bytes() for the same
// arguments; guide is the base image.
template <int Paths, class A = simd::default_arch, class Executor = serial_executor>
inline status aggregate_paths(const cost_volume_view<const std::uint8_t>& cost,
                              image_view<const std::uint8_t> guide, const sgm_penalties& penalties,
                              int max_cost, const cost_volume_view<std::uint16_t>& sum,
                              workspace& ws, Executor&& executor = Executor{},
                              int threads = 1) noexcept {
  if (cost.width != sum.width || cost.height != sum.height || cost.disparities != sum.disparities ||
      (penalties.adaptive_scale != 0 && !guide.same_size(cost.width, cost.height)))
    return {errc::size_mismatch, "sgm: cost, guide and sum volumes differ in size"};
  path_aggregation<Paths, A> sgm;
  if (status s = sgm.configure(cost.width, cost.disparities, penalties, max_cost, threads); !s)
    return s;
  if (sum.pixel_stride != sgm.sum_stride())
    return {errc::bad_stride, "sgm: sum pixel stride must be sum_stride()"};
  if (!sgm.bind(ws, cost.pixel_stride)) return {errc::out_of_memory, "sgm: workspace too small"};
  detail::volume_sweep_source source{cost, guide, sum, penalties.adaptive_scale != 0};
  sgm.template sweep<+1>(cost.height, cost.pixel_stride, source, executor, threads);
  sgm.template sweep<-1>(cost.height, cost.pixel_stride, source, executor, threads);
  return {};
}

TRISTEREO_NAMESPACE_END
