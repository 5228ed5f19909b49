// End-to-end benchmarks, with OpenCV's StereoSGBM measured in the same run, and the per-stage
// benchmarks of every arch this CPU runs. After the runs, a table of time ratios against
// OpenCV (MODE_SGBM, same image, same N, same thread count) is printed.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>
#ifdef __linux__
#include <pthread.h>
#include <sched.h>
#endif

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "bench_archs.hpp"
#include "bench_data.hpp"
#include "median.hpp"
#include "matcher.hpp"
#include "opencv_baseline.hpp"

#define TRISTEREO_BENCH_DECLARE(arch) void register_stage_benchmarks_##arch();
TRISTEREO_BENCH_ARCH_LIST(TRISTEREO_BENCH_DECLARE)

namespace {

using namespace tristereo;

struct size2 {
  int w, h;
};
const size2 sizes[] = {{640, 480}, {1280, 720}};
const int ranges[] = {64, 128, 256};

std::string key(const char* method, size2 s, int n, int threads) {
  return std::string(method) + "/" + std::to_string(s.w) + "x" + std::to_string(s.h) +
         "/N:" + std::to_string(n) + "/threads:" + std::to_string(threads);
}

// The tool's matcher with the default parameters for N; nullptr (the benchmark skipped with
// the reason) where it cannot be made.
std::unique_ptr<tool::any_matcher> make_e2e_matcher(benchmark::State& state, size2 s, int n,
                                                    int paths, int threads, int scales,
                                                    int cameras) {
  tool::match_config c;
  c.parameters = tool::match_config::default_parameters(n);
  c.paths = paths;
  c.threads = threads;
  c.scales = scales;
  c.cameras = cameras;
  status error;
  auto m = tool::make_matcher(c, s.w, s.h, error);
  if (!m) state.SkipWithError(error.message());
  return m;
}

// cameras 3: the trinocular pipeline, with the right image standing in for the top one (the
// time of census and SGM does not depend on the content).
void tristereo_e2e(benchmark::State& state, size2 s, int n, int paths, int threads, int scales,
                   int cameras) {
  const auto& p = bench::pair_of_size(s.w, s.h);
  auto m = make_e2e_matcher(state, s, n, paths, threads, scales, cameras);
  if (!m) return;
  image<float> out(s.w, s.h);
  const image_view<const std::uint8_t> l(p.left.data, s.w, s.h, p.left.stride),
      r(p.right.data, s.w, s.h, p.right.stride);
  const image_view<const std::uint8_t> top = cameras == 3 ? r : image_view<const std::uint8_t>{};
  m->compute(l, r, top, out.view());  // first touch of the workspace
  for (auto _ : state) m->compute(l, r, top, out.view());
  state.counters["MDE/s"] = benchmark::Counter(double(s.w) * s.h * n * 1e-6,
                                               benchmark::Counter::kIsIterationInvariantRate);
  state.counters["bytes/cell"] = double(m->memory_bytes()) / (double(s.w) * s.h * n);
}

void opencv_e2e(benchmark::State& state, size2 s, int n, tool::sgbm_mode mode, int threads) {
  const auto& p = bench::pair_of_size(s.w, s.h);
  image<float> out(s.w, s.h);
  tool::opencv_result r;
  const image_view<const std::uint8_t> l(p.left.data, s.w, s.h, p.left.stride),
      rr(p.right.data, s.w, s.h, p.right.stride);
  for (auto _ : state) tool::opencv_sgbm(l, rr, n, out.view(), r, mode, threads);
  state.counters["MDE/s"] = benchmark::Counter(double(s.w) * s.h * n * 1e-6,
                                               benchmark::Counter::kIsIterationInvariantRate);
}

using bench::median;

// Rectification maps of a raw pair at size s (rotations up to 3 degrees, unequal pinholes, k1 =
// -0.25, as tests/middlebury_test.cpp's), made once per size.
struct remap_case {
  status state;  // the rectification's
  camera_rig rig;
  rectification r;
  image<std::int16_t> xy;
  image<std::uint16_t> fraction;
};

const remap_case& remap_case_of(size2 s) {
  static std::map<std::pair<int, int>, std::unique_ptr<remap_case>> cases;
  auto& c = cases[{s.w, s.h}];
  if (c) return *c;
  c = std::make_unique<remap_case>();
  camera_rig& rig = c->rig;
  const double scale = s.w / 450.0;  // the test's pinholes, for 450 px wide images
  camera_model* cams[2] = {&rig.base, &rig.right};
  const double f[2][2] = {{430, 432}, {425, 428}}, cc[2][2] = {{227, 186}, {221, 190.5}};
  const double k[2][5] = {{-0.25, 0.05, 0.0005, -0.0004, 0}, {-0.25, 0.07, -0.0006, 0.0003, 0}};
  for (int i = 0; i < 2; ++i) {
    cams[i]->width = s.w;
    cams[i]->height = s.h;
    cams[i]->fx = f[i][0] * scale;
    cams[i]->fy = f[i][1] * scale;
    cams[i]->cx = cc[i][0] * scale;
    cams[i]->cy = cc[i][1] * s.h / 375.0;
    for (int j = 0; j < 5; ++j) cams[i]->distortion[j] = k[i][j];
  }
  // Ry(3 degrees) Rx(-1.5 degrees), the right camera 0.1 m to the right
  rotation_from_angles(-1.5, 3, 0, rig.right.rotation);
  set_centre(rig.right, 0.1, 0, 0);
  c->state = rectify(rig, rectification_parameters{}, c->r);
  c->xy = image<std::int16_t>(2 * s.w, s.h);
  c->fraction = image<std::uint16_t>(s.w, s.h);
  rectification_map(rig.base, c->r.rotation[0], c->r.rectified.base, c->xy.view(),
                    c->fraction.view());
  return *c;
}

// The remap stage on the base camera's map. Counters, where OpenCV is built in: the largest
// difference from cv::remap on the same maps (grey levels), and how far this rig's maps lie
// from stereoRectify + initUndistortRectifyMap's (RMS in px over the pixels both see).
void tristereo_remap(benchmark::State& state, size2 s) {
  const auto& p = bench::pair_of_size(s.w, s.h);
  const remap_case& c = remap_case_of(s);
  if (!c.state) return state.SkipWithError(c.state.message());
  const image_view<const std::uint8_t> src(p.left.data, s.w, s.h, p.left.stride);
  image<std::uint8_t> out(s.w, s.h);
  for (auto _ : state) remap<std::uint8_t>(src, c.xy.view(), c.fraction.view(), out.view());
  state.counters["Mpx/s"] =
      benchmark::Counter(double(s.w) * s.h * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
  image<std::uint8_t> theirs(s.w, s.h);
  if (!tool::opencv_remap(src, c.xy.view(), c.fraction.view(), theirs.view())) return;
  int largest = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x) largest = std::max(largest, std::abs(out(x, y) - theirs(x, y)));
  state.counters["opencv_max_diff"] = largest;
  image<float> mx[2] = {image<float>(s.w, s.h), image<float>(s.w, s.h)},
               my[2] = {image<float>(s.w, s.h), image<float>(s.w, s.h)};
  image_view<float> vx[2] = {mx[0].view(), mx[1].view()}, vy[2] = {my[0].view(), my[1].view()};
  tool::opencv_rectification_maps(c.rig, vx, vy);
  const camera_model* raw[2] = {&c.rig.base, &c.rig.right};
  const camera_model* rect[2] = {&c.r.rectified.base, &c.r.rectified.right};
  double sum = 0;
  long count = 0;
  for (int k = 0; k < 2; ++k)
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x) {
        double u, v;
        if (!raw_position(*raw[k], c.r.rotation[k], *rect[k], x, y, u, v)) continue;
        if (u < 0 || v < 0 || u > s.w - 1 || v > s.h - 1) continue;
        sum += (u - mx[k](x, y)) * (u - mx[k](x, y)) + (v - my[k](x, y)) * (v - my[k](x, y));
        ++count;
      }
  state.counters["opencv_map_rms_px"] = std::sqrt(sum / std::max(1L, count));
}

void opencv_remap_bench(benchmark::State& state, size2 s) {
  const auto& p = bench::pair_of_size(s.w, s.h);
  const remap_case& c = remap_case_of(s);
  if (!c.state) return state.SkipWithError(c.state.message());
  const image_view<const std::uint8_t> src(p.left.data, s.w, s.h, p.left.stride);
  image<std::uint8_t> out(s.w, s.h);
  for (auto _ : state) tool::opencv_remap(src, c.xy.view(), c.fraction.view(), out.view());
  state.counters["Mpx/s"] =
      benchmark::Counter(double(s.w) * s.h * 1e-6, benchmark::Counter::kIsIterationInvariantRate);
}

// The default pipeline (8 paths, one level) and MODE_SGBM frame by frame in turn, so that both
// see the same moments of a shared, noisy host: the time of a benchmark run elsewhere drifts by
// a fifth between minutes here, which a ratio of two separate benchmarks inherits. Counters:
// the median of the frames' ratios (ours over MODE_SGBM's compute time) and each side's median.
void paired_e2e(benchmark::State& state, size2 s, int n, int threads) {
  using clock = std::chrono::steady_clock;
  const auto& p = bench::pair_of_size(s.w, s.h);
  auto m = make_e2e_matcher(state, s, n, 8, threads, 1, 2);
  if (!m) return;
  image<float> out(s.w, s.h), theirs(s.w, s.h);
  const image_view<const std::uint8_t> l(p.left.data, s.w, s.h, p.left.stride),
      r(p.right.data, s.w, s.h, p.right.stride);
  tool::opencv_result cv;
  m->compute(l, r, {}, out.view());
  tool::opencv_sgbm(l, r, n, theirs.view(), cv, tool::sgbm_mode::sgbm, threads);
  std::vector<double> ours_ms, sgbm_ms, ratios;
  for (auto _ : state) {
    const auto t0 = clock::now();
    m->compute(l, r, {}, out.view());
    const double ours = std::chrono::duration<double, std::milli>(clock::now() - t0).count();
    tool::opencv_sgbm(l, r, n, theirs.view(), cv, tool::sgbm_mode::sgbm, threads);
    state.SetIterationTime((ours + cv.milliseconds) * 1e-3);
    ours_ms.push_back(ours);
    sgbm_ms.push_back(cv.milliseconds);
    ratios.push_back(ours / cv.milliseconds);
  }
  state.counters["ratio"] = median(ratios);
  state.counters["ours_ms"] = median(ours_ms);
  state.counters["sgbm_ms"] = median(sgbm_ms);
}

// The default pipeline on one thread and on two (made, and a frame of each run), a frame at a
// time, with the times and speed-ups of the frames next() ran.
class thread_frames {
 public:
  thread_frames(benchmark::State& state, size2 s, int n)
      : one_(make_e2e_matcher(state, s, n, 8, 1, 1, 2)),
        two_(make_e2e_matcher(state, s, n, 8, 2, 1, 2)),
        out_(s.w, s.h) {
    const auto& p = bench::pair_of_size(s.w, s.h);
    left_ = image_view<const std::uint8_t>(p.left.data, s.w, s.h, p.left.stride);
    right_ = image_view<const std::uint8_t>(p.right.data, s.w, s.h, p.right.stride);
    if (!ready()) return;
    timed(*one_);
    timed(*two_);
  }
  bool ready() const { return one_ && two_; }
  // A one-thread frame, not recorded (ms).
  double one_thread() { return timed(*one_); }
  // A one-thread frame and a two-thread frame, recorded (ms).
  std::pair<double, double> next() {
    const double a = timed(*one_), b = timed(*two_);
    one_ms_.push_back(a);
    two_ms_.push_back(b);
    speedups_.push_back(a / b);
    return {a, b};
  }
  // Counters: the median speed-up (one thread's time over two threads') and each side's median.
  void report(benchmark::State& state) const {
    state.counters["ratio"] = median(speedups_);
    state.counters["one_ms"] = median(one_ms_);
    state.counters["two_ms"] = median(two_ms_);
  }

 private:
  double timed(tool::any_matcher& m) {
    const auto t0 = std::chrono::steady_clock::now();
    m.compute(left_, right_, {}, out_.view());
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  }
  std::unique_ptr<tool::any_matcher> one_, two_;
  image<float> out_;
  image_view<const std::uint8_t> left_, right_;
  std::vector<double> one_ms_, two_ms_, speedups_;
};

// The CPUs this process may run on, and pinning the calling thread to one of them or back to
// all (Linux; elsewhere none are reported and nothing is pinned).
struct cpu_pinning {
#ifdef __linux__
  cpu_set_t all{};
  std::vector<int> cpus;
  cpu_pinning() {
    if (pthread_getaffinity_np(pthread_self(), sizeof all, &all) != 0) return;
    for (int c = 0; c < CPU_SETSIZE; ++c)
      if (CPU_ISSET(c, &all)) cpus.push_back(c);
  }
  bool pin(int cpu) const {
    cpu_set_t one;
    CPU_ZERO(&one);
    CPU_SET(cpu, &one);
    return pthread_setaffinity_np(pthread_self(), sizeof one, &one) == 0;
  }
  void release() const {
    pthread_setaffinity_np(pthread_self(), sizeof all, &all);
  }
#else
  std::vector<int> cpus;
  bool pin(int) const {
    return false;
  }
  void release() const {}
#endif
};

// The default pipeline on one thread and on two, frame by frame in turn (as paired_e2e, for
// the same reason: the two-thread speed-up of separate runs here moves by a fifth either way).
// Counters: the median of the frames' speed-ups (one thread's time over two threads') and each
// side's median time. Where the process may use exactly two CPUs (`taskset -c 0,1` where it
// has more), each frame also runs one thread pinned to each of them: the vCPUs of a virtual
// machine can differ in speed by a third at the same moment (the host's other tenants), and
// then no two-thread run is twice as fast as one thread on the faster vCPU. `efficiency`: the
// median of the frames' two-thread speed over the sum of the two pinned speeds (1: all of both
// CPUs; 0.9 is a speed-up of 1.8 on equal CPUs); `bound`: the median speed-up all of both
// would give; `cpu_a_ms`, `cpu_b_ms`: the pinned medians.
void paired_threads(benchmark::State& state, size2 s, int n) {
  thread_frames frames(state, s, n);
  if (!frames.ready()) return;
  const cpu_pinning pinning;
  bool pinned = pinning.cpus.size() == 2;
  std::vector<double> cpu_ms[2], efficiencies, bounds;
  for (auto _ : state) {
    const auto [a, b] = frames.next();
    double frame = a + b;
    if (pinned) {
      double c[2];
      for (int k = 0; k < 2 && pinned; ++k) {
        pinned = pinning.pin(pinning.cpus[static_cast<std::size_t>(k)]);
        if (!pinned) break;
        frame += frames.one_thread();  // the first frame there fills that CPU's caches
        c[k] = frames.one_thread();
        frame += c[k];
        cpu_ms[k].push_back(c[k]);
      }
      pinning.release();
      if (pinned) {
        const double both = 1 / c[0] + 1 / c[1];  // frames per ms with all of both CPUs
        efficiencies.push_back(1 / b / both);
        bounds.push_back(a * both);
      }
    }
    state.SetIterationTime(frame * 1e-3);
  }
  frames.report(state);
  if (pinned) {  // every frame pinned
    state.counters["cpu_a_ms"] = median(cpu_ms[0]);
    state.counters["cpu_b_ms"] = median(cpu_ms[1]);
    state.counters["efficiency"] = median(efficiencies);
    state.counters["bound"] = median(bounds);
  }
}

// Threads that spin for as long as the object lives, one more than the CPUs this process may
// use: a host whose every core is taken, as while a build runs beside the matcher.
class busy_host {
 public:
  busy_host() {
    const std::size_t cpus = cpu_pinning().cpus.size();
    const std::size_t n = (cpus > 0 ? cpus : std::max(1u, std::thread::hardware_concurrency())) + 1;
    for (std::size_t k = 0; k < n; ++k)
      spinners_.emplace_back([this] {
        while (!stop_.load(std::memory_order_relaxed)) {
        }
      });
  }
  busy_host(const busy_host&) = delete;
  busy_host& operator=(const busy_host&) = delete;
  ~busy_host() {
    stop_.store(true);
    for (auto& t : spinners_) t.join();
  }
  int threads() const noexcept { return static_cast<int>(spinners_.size()); }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> spinners_;
};

// One thread and two, frame by frame in turn as in paired_threads, on a busy host (busy_host):
// the threads of a sweep's strips wait for each other row by row, and a thread the scheduler
// takes off its core must not stall the other. Counters: the median of the frames' speed-ups
// (one thread's time over two threads'; their fair share of the cores would give 2 (cpus + 2)
// / (cpus + 3), 1.6 on two CPUs), each side's median time, and the spinning threads. one_ms
// also moves with how much the threads slept in the frame before (the scheduler favours a
// thread that slept), so read two_ms beside the ratio.
void loaded_threads(benchmark::State& state, size2 s, int n) {
  thread_frames frames(state, s, n);
  if (!frames.ready()) return;
  const busy_host busy;
  for (auto _ : state) {
    const auto [a, b] = frames.next();
    state.SetIterationTime((a + b) * 1e-3);
  }
  frames.report(state);
  state.counters["spinners"] = busy.threads();
}

// The image's left and right halves at once, each on a thread of its own with a one-thread
// matcher of its width: the strips of a two-thread frame without their waits for each other,
// and so what the two CPUs give this work at this moment (caches, memory and the host's other
// tenants shared), the bound of any split of a frame in two. (The second thread is started for
// each frame: some 50 us, against 10 ms or more.) Frame by frame in turn with one thread and
// with two, as in paired_threads. Counters: `ratio` and the times as there; `bound`: the median
// of one thread's time over the halves' (the speed-up they give); `of_bound`: the median of the
// halves' time over two threads' (1: the strips lose nothing to each other);
// `halves_ms`: the halves' median.
void halves_threads(benchmark::State& state, size2 s, int n) {
  thread_frames frames(state, s, n);
  const int widths[2] = {s.w / 2, s.w - s.w / 2};
  std::unique_ptr<tool::any_matcher> halves[2] = {
      make_e2e_matcher(state, {widths[0], s.h}, n, 8, 1, 1, 2),
      make_e2e_matcher(state, {widths[1], s.h}, n, 8, 1, 1, 2)};
  if (!frames.ready() || !halves[0] || !halves[1]) return;
  const auto& p = bench::pair_of_size(s.w, s.h);
  image<float> out[2] = {image<float>(widths[0], s.h), image<float>(widths[1], s.h)};
  auto half = [&](int k) {
    const std::ptrdiff_t x = k * widths[0];
    halves[k]->compute({p.left.data + x, widths[k], s.h, p.left.stride},
                       {p.right.data + x, widths[k], s.h, p.right.stride}, {}, out[k].view());
  };
  half(0);
  half(1);
  std::vector<double> halves_ms, bounds, shares;
  for (auto _ : state) {
    const auto [a, b] = frames.next();
    const auto t0 = std::chrono::steady_clock::now();
    std::thread other(half, 1);
    half(0);
    other.join();
    const double h =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    state.SetIterationTime((a + b + h) * 1e-3);
    halves_ms.push_back(h);
    bounds.push_back(a / h);
    shares.push_back(h / b);
  }
  frames.report(state);
  state.counters["halves_ms"] = median(halves_ms);
  state.counters["bound"] = median(bounds);
  state.counters["of_bound"] = median(shares);
}

// Keeps the median real time and the counters of every benchmark for the ratio table.
class table_reporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      const bool single = r.run_type == Run::RT_Iteration && r.repetitions <= 1;
      if (median || single) {
        std::string name = r.run_name.str();
        for (const std::string suffix : {"/real_time", "/manual_time"})
          if (name.size() > suffix.size() &&
              name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
            name.erase(name.size() - suffix.size());
        ms_[name] = r.GetAdjustedRealTime() * (r.time_unit == benchmark::kMillisecond ? 1.0 : 1e-6);
        for (const auto& [counter, value] : r.counters) counters_[name][counter] = value.value;
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  double get(const std::string& name) const {
    auto it = ms_.find(name);
    return it == ms_.end() ? NAN : it->second;
  }
  // A counter of a benchmark (the paired ones' and loaded_threads' "ratio", paired_threads'
  // "efficiency", halves_threads' "of_bound").
  double counter(const std::string& name, const std::string& which) const {
    auto it = counters_.find(name);
    if (it == counters_.end()) return NAN;
    auto c = it->second.find(which);
    return c == it->second.end() ? NAN : c->second;
  }
  void print_ratios() const {
    std::printf(
        "\nTime ratio against OpenCV StereoSGBM MODE_SGBM in this run (median ms in brackets):\n\n"
        "| size | N | threads | SGBM | SGBM_3WAY | HH | 8 paths, 1 level | paired | 8 paths, 3 "
        "levels | 4 paths, 1 level | "
        "3 levels / 1 level | trinocular / binocular | 1 / 2 threads, paired | 2 threads / both "
        "CPUs | 2 threads / halves at once | "
        "1 / 2 threads, busy host |\n"
        "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
    for (const auto& s : sizes)
      for (int n : ranges)
        for (int t : {1, 2}) {
          const double cv = get(key("e2e/opencv_sgbm", s, n, t));
          const double t81 = get(key("e2e/tristereo_8_paths_1_levels", s, n, t));
          const double t83 = get(key("e2e/tristereo_8_paths_3_levels", s, n, t));
          const double t41 = get(key("e2e/tristereo_4_paths_1_levels", s, n, t));
          const double tri = get(key("e2e/tristereo_trinocular_8_paths_1_levels", s, n, t));
          if (std::isnan(t81)) continue;
          std::printf(
              "| %dx%d | %d | %d | (%.1f) | %.2f | %.2f | %.2f (%.1f) | %.2f | %.2f (%.1f) | %.2f "
              "(%.1f) | %.2f | %.2f | %.2f | %.2f | %.2f | %.2f |\n",
              s.w, s.h, n, t, cv, get(key("e2e/opencv_sgbm_3way", s, n, t)) / cv,
              get(key("e2e/opencv_hh", s, n, t)) / cv, t81 / cv, t81,
              counter(key("e2e/paired_vs_sgbm", s, n, t), "ratio"), t83 / cv, t83, t41 / cv, t41,
              t83 / t81, tri / t81, counter(key("e2e/paired_threads", s, n, t), "ratio"),
              counter(key("e2e/paired_threads", s, n, t), "efficiency"),
              counter(key("e2e/halves_threads", s, n, t), "of_bound"),
              counter(key("e2e/loaded_threads", s, n, t), "ratio"));
        }
  }

 private:
  std::map<std::string, double> ms_;
  std::map<std::string, std::map<std::string, double>> counters_;  // by benchmark, by counter
};

}  // namespace

int main(int argc, char** argv) {
  for (const auto& s : sizes)
    for (int n : ranges)
      for (int t : {1, 2}) {
        for (int levels : {1, 2, 3})
          for (int paths : {4, 8}) {
            const std::string name = "e2e/tristereo_" + std::to_string(paths) + "_paths_" +
                                     std::to_string(levels) + "_levels";
            benchmark::RegisterBenchmark(key(name.c_str(), s, n, t).c_str(), tristereo_e2e, s, n,
                                         paths, t, levels, 2)
                ->Unit(benchmark::kMillisecond)
                ->UseRealTime();
          }
        benchmark::RegisterBenchmark(
            key("e2e/tristereo_trinocular_8_paths_1_levels", s, n, t).c_str(), tristereo_e2e, s, n,
            8, t, 1, 3)
            ->Unit(benchmark::kMillisecond)
            ->UseRealTime();
        if (t == 2) {
          benchmark::RegisterBenchmark(key("e2e/paired_threads", s, n, t).c_str(), paired_threads,
                                       s, n)
              ->Unit(benchmark::kMillisecond)
              ->UseManualTime();
          benchmark::RegisterBenchmark(key("e2e/loaded_threads", s, n, t).c_str(), loaded_threads,
                                       s, n)
              ->Unit(benchmark::kMillisecond)
              ->UseManualTime();
          benchmark::RegisterBenchmark(key("e2e/halves_threads", s, n, t).c_str(), halves_threads,
                                       s, n)
              ->Unit(benchmark::kMillisecond)
              ->UseManualTime();
        }
        if (tool::opencv_available()) {
          benchmark::RegisterBenchmark(key("e2e/opencv_sgbm", s, n, t).c_str(), opencv_e2e, s, n,
                                       tool::sgbm_mode::sgbm, t)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
          benchmark::RegisterBenchmark(key("e2e/opencv_sgbm_3way", s, n, t).c_str(), opencv_e2e, s,
                                       n, tool::sgbm_mode::sgbm_3way, t)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
          benchmark::RegisterBenchmark(key("e2e/opencv_hh", s, n, t).c_str(), opencv_e2e, s, n,
                                       tool::sgbm_mode::hh, t)
              ->Unit(benchmark::kMillisecond)
              ->UseRealTime();
          benchmark::RegisterBenchmark(key("e2e/paired_vs_sgbm", s, n, t).c_str(), paired_e2e, s, n,
                                       t)
              ->Unit(benchmark::kMillisecond)
              ->UseManualTime();
        }
      }
  for (const auto& s : sizes) {
    const std::string size = std::to_string(s.w) + "x" + std::to_string(s.h);
    benchmark::RegisterBenchmark(("remap/tristereo/" + size).c_str(), tristereo_remap, s)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime();
    if (tool::opencv_available())
      benchmark::RegisterBenchmark(("remap/opencv/" + size).c_str(), opencv_remap_bench, s)
          ->Unit(benchmark::kMillisecond)
          ->UseRealTime();
  }
#define TRISTEREO_BENCH_REGISTER(arch)                                   \
  if (tristereo::simd::cpu_supports<TRISTEREO_BENCH_ARCH_TYPE_##arch>()) \
    register_stage_benchmarks_##arch();
  TRISTEREO_BENCH_ARCH_LIST(TRISTEREO_BENCH_REGISTER)
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  table_reporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  reporter.print_ratios();
  benchmark::Shutdown();
  return 0;
}
