// Per-stage benchmarks, compiled once per arch (tristereo_add_arch_objects): census, the
// Hamming cost row, the coarse-to-fine cost addition, one SGM sweep (4 of the 8 paths) and
// winner-takes-all, at 640x480, N = 128.
// Rates are in million disparity evaluations (cells) per second, or pixels for the census.
#include <benchmark/benchmark.h>

#include <cstring>

#include <tristereo/tristereo.hpp>

#include "bench_data.hpp"

#ifndef TRISTEREO_ARCH
#define TRISTEREO_ARCH tristereo::simd::default_arch
#define TRISTEREO_ARCH_NAME native
#endif
#define TRISTEREO_PASTE2(a, b) a##b
#define TRISTEREO_PASTE(a, b) TRISTEREO_PASTE2(a, b)

namespace {

using namespace tristereo;
using A = TRISTEREO_ARCH;
using W = census_9x7;
constexpr int width = 640, height = 480, disparities = 128;

image_view<const std::uint8_t> view(const bench::grey& g) {
  return {g.data, g.width, g.height, g.stride};
}

struct fixture {
  census_image base, partner;
  image<std::uint8_t> scratch{width + 2 * W::radius_x, height};
  aligned_buffer cost_row{static_cast<std::size_t>(width) *
                          padded_disparities<std::uint8_t, A>(disparities)};
  int n8 = padded_disparities<std::uint8_t, A>(disparities);
  fixture() {
    base.resize<W>(width, height, 0, false);
    partner.resize<W>(width, height, n8, true);
    const auto& p = bench::pair_of_size(width, height);
    census_transform<W, A>(view(p.left), base.view(), scratch.view());
    census_transform<W, A>(view(p.right), partner.view(), scratch.view());
  }
};

void rate(benchmark::State& state, double items) {
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * items));
  state.counters["MDE/s"] =
      benchmark::Counter(items * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(A::name());
}

void census_bench(benchmark::State& state) {
  fixture f;
  const auto& p = bench::pair_of_size(width, height);
  for (auto _ : state) {
    census_transform<W, A>(view(p.left), f.base.view(), f.scratch.view());
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) * width * height);
  state.counters["Mpixel/s"] =
      benchmark::Counter(width * height * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  state.SetLabel(A::name());
}

void cost_bench(benchmark::State& state) {
  fixture f;
  auto* row = reinterpret_cast<std::uint8_t*>(f.cost_row.data());
  for (auto _ : state) {
    for (int y = 0; y < height; ++y)
      horizontal_cost_row<W, A>(f.base.view(), f.partner.view(), y, disparities, row, f.n8);
    benchmark::ClobberMemory();
  }
  rate(state, double(width) * height * disparities);
}

void sgm_sweep_bench(benchmark::State& state) {
  // the forward sweep (4 of the 8 paths) over a stored cost volume; Arg 1: compact S_f
  fixture f;
  cost_volume<std::uint8_t> costs;
  costs.resize(width, height, disparities, f.n8);
  for (int y = 0; y < height; ++y)
    horizontal_cost_row<W, A>(f.base.view(), f.partner.view(), y, disparities, costs.view().row(y),
                              f.n8);
  const auto& p = bench::pair_of_size(width, height);
  const sgm_penalties pen{};
  path_aggregation<8, A> sgm;
  const bool compact = state.range(0) != 0;
  sgm.configure(width, disparities, pen, W::max_cost, 1, compact);
  aligned_buffer memory(aggregation_workspace_bytes<8, A>(width, disparities, pen, W::max_cost));
  workspace ws(memory.data(), memory.size());
  sgm.bind(ws, f.n8);
  cost_volume<std::uint16_t> sums;
  sums.resize(width, height, disparities, sgm.sum_stride());
  struct source {
    const cost_volume_view<std::uint8_t>& c;
    const bench::stereo_pair& p;
    const cost_volume_view<std::uint16_t>& s;
    void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride, int) const noexcept {
      std::memcpy(out, c.at(x0, y), static_cast<std::size_t>((x1 - x0) * stride));
    }
    const std::uint8_t* guide(int y) const noexcept { return p.left.row(y); }
    std::uint8_t* forward(int y) const noexcept {
      return reinterpret_cast<std::uint8_t*>(s.row(y));
    }
    std::uint16_t* total(int y, int) const noexcept { return s.row(y); }
    void row_done(int, int, int, int) const noexcept {}
  } src{costs.view(), p, sums.view()};
  serial_executor serial;
  for (auto _ : state) {
    sgm.sweep<+1>(height, f.n8, src, serial, 1);
    benchmark::ClobberMemory();
  }
  rate(state, double(width) * height * disparities);
}

void upsampling_bench(benchmark::State& state) {
  // adds the level-1 volume to every full-resolution cost row (what each sweep does)
  fixture f;
  auto* row = reinterpret_cast<std::uint8_t*>(f.cost_row.data());
  const int cn = coarser_disparities(disparities);
  cost_volume<std::uint8_t> coarse;
  coarse.resize(coarser_size(width), coarser_size(height), cn,
                padded_disparities<std::uint8_t, A>(cn));
  std::vector<std::uint8_t> scratch(upsampling_scratch_bytes(coarse.view().pixel_stride) + 64);
  const upsampling mode{disparity_interpolation::unbiased,
                        static_cast<spatial_interpolation>(state.range(0))};
  for (auto _ : state) {
    for (int y = 0; y < height; ++y)
      add_upsampled_row<A>(coarse, y, row, f.n8, width, disparities, mode, scratch.data());
    benchmark::ClobberMemory();
  }
  rate(state, double(width) * height * disparities);
}

void wta_bench(benchmark::State& state) {
  const std::ptrdiff_t stride = padded_disparities<std::uint16_t, A>(disparities);
  aligned_buffer sums(static_cast<std::size_t>(width) * stride * 2);
  auto* s = reinterpret_cast<std::uint16_t*>(sums.data());
  std::uint32_t v = 1;
  for (std::ptrdiff_t i = 0; i < width * stride; ++i)
    s[i] = static_cast<std::uint16_t>((v = v * 1664525u + 1013904223u) >> 20);
  std::vector<disparity_candidate> c(width);
  for (auto _ : state) {
    for (int y = 0; y < height; ++y)
      winner_takes_all_row<A>(s, width, disparities, stride, c.data());
    benchmark::ClobberMemory();
  }
  rate(state, double(width) * height * disparities);
}

}  // namespace

// Called from main only when the CPU can run this arch.
void TRISTEREO_PASTE(register_stage_benchmarks_, TRISTEREO_ARCH_NAME)() {
  const std::string a = A::name();
  benchmark::RegisterBenchmark(("stage/census_9x7/" + a).c_str(), census_bench)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage/cost_row/" + a).c_str(), cost_bench)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage/sgm_sweep_4_paths_exact/" + a).c_str(), sgm_sweep_bench)
      ->Arg(0)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage/sgm_sweep_4_paths_compact/" + a).c_str(), sgm_sweep_bench)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage/winner_takes_all/" + a).c_str(), wta_bench)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage/upsample_add_nearest/" + a).c_str(), upsampling_bench)
      ->Arg(0)
      ->Unit(benchmark::kMillisecond);
  benchmark::RegisterBenchmark(("stage/upsample_add_bilinear/" + a).c_str(), upsampling_bench)
      ->Arg(1)
      ->Unit(benchmark::kMillisecond);
}
