// The binocular pipeline on analytic scenes, and its handling of bad input.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "executors.hpp"
#include "reference/scenes.hpp"

using namespace tristereo;

namespace {
matcher_parameters params(int n) {
  matcher_parameters p;
  p.disparities = n;
  return p;
}
}  // namespace

TEST_CASE("a fronto-parallel textured plane gives its disparity away from the borders",
          "[sgm][analytic]") {
  // One level: every pixel within half a pixel (the sub-pixel fit never crosses to a neighbour).
  // Three levels: within a pixel; the coarse terms flatten the cost curve around the minimum.
  for (double d : {0.0, 5.0, 11.0, 23.0}) {
    image<std::uint8_t> left, right;
    reference::plane_pair(left, right, 160, 90, d, 42);
    for (int variant : {0, 1, 2}) {
      image<float> out(160, 90);
      if (variant == 0) {
        binocular<census_9x7, sgm<8>, levels<1>> m(160, 90, params(32));
        REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
      } else if (variant == 1) {
        binocular<census_5x5, sgm<4>, levels<1>> m(160, 90, params(32));
        REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
      } else {
        binocular<census_9x7, sgm<8>, levels<3>> m(160, 90, params(32));
        REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
      }
      const double tolerance = variant == 2 ? 1.0 : 0.5;
      long wrong = 0;
      double worst = 0;
      for (int y = 4; y < 86; ++y)
        for (int x = static_cast<int>(d) + 5; x < 155; ++x) {
          const double e = std::fabs(out(x, y) - d);
          worst = std::max(worst, std::isfinite(out(x, y)) ? e : 1e9);
          wrong += !(e < tolerance);
        }
      INFO("d = " << d << ", variant " << variant << ", worst error " << worst);
      CHECK(wrong == 0);
    }
  }
}

namespace {
// A matcher's errors on a plane away from the borders: the mean |error| (capped at 1 px) and
// the share of pixels off by more than a quarter pixel, percent (invalid ones count as off).
struct subpixel_errors {
  double mean = 0, over_quarter = 0;
};
template <class M>
subpixel_errors plane_errors(const image<std::uint8_t>& left, const image<std::uint8_t>& right,
                             const reference::slanted_plane& d, bool subpixel) {
  matcher_parameters p = params(48);
  p.subpixel = subpixel;
  M m(left.width(), left.height(), p);
  image<float> out(left.width(), left.height());
  REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
  double sum = 0;
  long over = 0, total = 0;
  for (int y = 5; y < left.height() - 5; ++y)
    for (int x = 48; x < left.width() - 5; ++x, ++total) {
      const double e = std::isfinite(out(x, y)) ? std::fabs(out(x, y) - d.at(x, y)) : 1.0;
      sum += std::min(e, 1.0);
      over += !(e <= 0.25);
    }
  return {sum / total, 100.0 * over / total};
}
}  // namespace

TEST_CASE("slanted planes and fractional disparities are found to a fraction of a pixel",
          "[sgm][analytic][subpixel]") {
  // Bounds: the worst of seeds 31 and 32 plus a small margin. The same matchers without the
  // parabola fit (subpixel = false) measure mean errors of 0.25-0.31 px and 49-53 % over a
  // quarter pixel on the slanted planes, 0.5 px and 100 % at 7.5, and must fail them.
  // A flat plane at 20.3 is left out: the costs lock to the whole pixel there (0.25 px with the
  // fit against 0.30 without).
  struct plane_case {
    reference::slanted_plane d;
    int variant;  // 0: 9x7 8 paths 1 level; 1: 5x5 4 paths 1 level; 2: 9x7 8 paths 3 levels
    double mean, over_quarter;  // measured worst: mean |error| px, share over 0.25 px %
  };
  const reference::slanted_plane flat{7.5, 0, 0}, rising{20.3, 0.07, 0}, falling{40.6, -0.08, 0},
      tilted{11.2, 0.05, 0.06};
  const plane_case cases[] = {
      {flat, 0, 0.134, 11.9},   {flat, 1, 0.182, 28.1},    {rising, 0, 0.080, 2.1},
      {rising, 1, 0.117, 6.7},  {rising, 2, 0.190, 30.0},  {falling, 0, 0.078, 1.5},
      {falling, 1, 0.130, 8.7}, {falling, 2, 0.189, 30.4}, {tilted, 0, 0.078, 1.7},
      {tilted, 1, 0.084, 2.1},  {tilted, 2, 0.187, 29.6},
  };
  for (const plane_case& c : cases)
    for (std::uint64_t seed : {31, 32}) {
      image<std::uint8_t> left, right;
      reference::slanted_pair(left, right, 200, 90, c.d, seed);
      subpixel_errors fit, whole;
      for (bool subpixel : {true, false}) {
        subpixel_errors& e = subpixel ? fit : whole;
        if (c.variant == 0)
          e = plane_errors<binocular<census_9x7, sgm<8>, levels<1>>>(left, right, c.d, subpixel);
        else if (c.variant == 1)
          e = plane_errors<binocular<census_5x5, sgm<4>, levels<1>>>(left, right, c.d, subpixel);
        else
          e = plane_errors<binocular<census_9x7, sgm<8>, levels<3>>>(left, right, c.d, subpixel);
      }
      const double mean_bound = c.mean + 0.01, over_bound = c.over_quarter + 2.0;
      INFO("d = " << c.d.c << " + " << c.d.a << " x + " << c.d.b << " y, variant " << c.variant
                  << ", seed " << seed << ": mean error " << fit.mean << " px, " << fit.over_quarter
                  << " % over 0.25 px; without the fit " << whole.mean << " px, "
                  << whole.over_quarter << " %");
      CHECK(fit.mean < mean_bound);
      CHECK(fit.over_quarter < over_bound);
      // the control: whole-pixel disparities fail the same bounds
      CHECK_FALSE(whole.mean < mean_bound);
      CHECK_FALSE(whole.over_quarter < over_bound);
    }
}

TEST_CASE("a step edge lands within a pixel", "[sgm][analytic]") {
  // Foreground over columns [begin, end). Its right edge has no half-occlusion: every pixel more
  // than two pixels away from it must be right, and at two pixels all but a few rows. Its left edge
  // hides a strip of background from the right camera; there the edge row by row lands within a
  // pixel at the median, and the edge of any row stays within the census window's radius of the
  // truth. The left-right check invalidates most of the hidden strip (measured 601-653 of its 700
  // pixels over the seeds; none without the check) and none of the visible background beside it
  // (measured 0 of 980).
  const int w = 240, h = 80, begin = 80, end = 170, fg = 14, bg = 4;
  for (std::uint64_t seed : {7, 8, 9}) {
    image<std::uint8_t> left, right;
    reference::step_pair(left, right, w, h, begin, end, fg, bg, seed);
    matcher_parameters p = params(32);
    p.lr_tolerance = 1;  // invalidates most of the half-occluded strip
    binocular<census_9x7, sgm<8>, levels<1>> m(w, h, p);
    image<float> out(w, h);
    REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
    long misplaced = 0, off_by_two = 0, hidden_invalid = 0, visible_invalid = 0;
    std::vector<int> edges;
    for (int y = 5; y < h - 5; ++y) {
      for (int x = end - 20; x < end + 20; ++x) {
        if (std::abs(x - end) <= 1) continue;
        const bool wrong = !(std::fabs(out(x, y) - (x < end ? fg : bg)) <= 1.0f);
        if (std::abs(x - end) == 2)
          off_by_two += wrong;
        else
          misplaced += wrong;
      }
      int edge = begin + 10;  // the leftmost column from which every valid pixel is foreground
      for (int x = begin + 10; x >= begin - 25; --x) {
        const float d = out(x, y);
        if (!std::isfinite(d)) continue;
        if (std::fabs(d - fg) > 1.0f) break;
        edge = x;
      }
      edges.push_back(edge);
      for (int x = begin - 25; x < begin - (fg - bg) - 1;
           ++x) {  // visible background left of the strip
        misplaced += std::isfinite(out(x, y)) && !(std::fabs(out(x, y) - bg) <= 1.0f);
        visible_invalid += !std::isfinite(out(x, y));
      }
      for (int x = begin - (fg - bg); x < begin; ++x) hidden_invalid += !std::isfinite(out(x, y));
    }
    std::sort(edges.begin(), edges.end());
    INFO("seed " << seed << ": occluding edge from " << edges.front() << " to " << edges.back()
                 << ", true " << begin << "; invalid: " << hidden_invalid
                 << " hidden pixels of 700, " << visible_invalid << " visible of 980");
    CHECK(misplaced == 0);
    CHECK(off_by_two <= 2);        // of 140 pixels two columns from the edge
    CHECK(hidden_invalid >= 560);  // 80 % of the (h - 10) x (fg - bg) hidden pixels
    CHECK(visible_invalid <= 10);  // 1 %
    CHECK(std::abs(edges[edges.size() / 2] - begin) <= 1);
    CHECK(edges.front() >= begin - census_9x7::radius_x);
    CHECK(edges.back() <= begin + census_9x7::radius_x);
  }
}

namespace {
template <int Levels>
double periodic_bad1(const image<std::uint8_t>& left, const image<std::uint8_t>& right, double d,
                     int n) {
  binocular<census_9x7, sgm<8>, levels<Levels>> m(left.width(), left.height(), params(n));
  image<float> out(left.width(), left.height());
  REQUIRE(m.compute(left.view(), right.view(), out.view()).ok());
  long bad = 0, total = 0;
  for (int y = 8; y < left.height() - 8; ++y)
    for (int x = n; x < left.width() - 8; ++x, ++total) bad += !(std::fabs(out(x, y) - d) <= 1.0f);
  return 100.0 * bad / total;
}
}  // namespace

TEST_CASE("the hierarchy resolves a repeating pattern that one level cannot",
          "[hierarchy][analytic]") {
  // stripes of period 4 and 8 px (search range 48): at full resolution every period is a match
  for (int period : {4, 8})
    for (std::uint64_t seed : {1, 2, 3}) {
      image<std::uint8_t> left, right;
      reference::periodic_pair(left, right, 200, 120, 13.0, period, seed);
      const double one = periodic_bad1<1>(left, right, 13.0, 48),
                   three = periodic_bad1<3>(left, right, 13.0, 48);
      INFO("period " << period << ", seed " << seed << ": bad-1 " << one << " % with 1 level, "
                     << three << " % with 3");
      CHECK(one > 35.0);
      CHECK(three < 10.0);
      CHECK(three < one / 4);
    }
}

TEST_CASE("horizontal stripes defeat the binocular pair and not the trinocular one",
          "[trinocular][analytic]") {
  const int w = 160, h = 120, d = 9;
  image<std::uint8_t> base, right, top;
  reference::stripes_triple(base, right, top, w, h, d, 4);
  auto bad1 = [&](const image<float>& out) {
    long bad = 0, total = 0;
    for (int y = 5; y < h - 32; ++y)  // the top camera needs rows y + d below
      for (int x = 32; x < w - 5; ++x, ++total) bad += !(std::fabs(out(x, y) - d) <= 1.0f);
    return 100.0 * bad / total;
  };
  image<float> bin(w, h), tri(w, h), sum(w, h);
  binocular<census_9x7, sgm<8>, levels<1>> b(w, h, params(32));
  REQUIRE(b.compute(base.view(), right.view(), bin.view()).ok());
  trinocular<census_9x7, sgm<8>, levels<1>> t(w, h, params(32));
  REQUIRE(t.compute(base.view(), right.view(), top.view(), tri.view()).ok());
  matcher_parameters p = params(32);
  p.weighting = trinocular_weighting::sum;
  trinocular<census_9x7, sgm<8>, levels<1>> s(w, h, p);
  REQUIRE(s.compute(base.view(), right.view(), top.view(), sum.view()).ok());
  INFO("bad-1: binocular " << bad1(bin) << " %, trinocular weighted " << bad1(tri) << " %, summed "
                           << bad1(sum) << " %");
  CHECK(bad1(bin) > 50.0);
  CHECK(bad1(tri) < 1.0);
  CHECK(bad1(sum) < 5.0);
  // the weights hand these pixels to the vertical pair: w_h near 0 (8/64 with the default
  // regularization on this low-contrast profile)
  CHECK(t.weights()(80, 60) <= 8);
}

TEST_CASE("trinocular rejects images and ranges that do not fit", "[trinocular][errors]") {
  image<std::uint8_t> a(40, 30), b(40, 30), c(40, 30), small(40, 29);
  image<float> out(40, 30);
  trinocular<> t(40, 30, params(16));
  REQUIRE(t.state().ok());
  CHECK(t.compute(a.view(), b.view(), c.view(), out.view()).ok());
  CHECK(t.compute(a.view(), b.view(), small.view(), out.view()).code() == errc::size_mismatch);
  CHECK(t.compute(a.view(), b.view(), image_view<const std::uint8_t>{}, out.view()).code() ==
        errc::empty_image);
  CHECK(trinocular<>(40, 30, params(31)).state().code() ==
        errc::bad_disparity_range);  // N > height
  matcher_parameters p = params(16);
  p.vertical_ratio = 2.0f;  // the top camera then needs 32 rows of range
  CHECK(trinocular<>(40, 30, p).state().code() == errc::bad_disparity_range);
  p.vertical_ratio = 0.0f;
  CHECK(trinocular<>(40, 30, p).state().code() == errc::bad_parameter);
}

TEST_CASE("invalid parameters are rejected at construction", "[errors]") {
  CHECK(binocular<>(0, 10, params(4)).state().code() == errc::empty_image);
  CHECK(binocular<>(10, -1, params(4)).state().code() == errc::empty_image);
  CHECK(binocular<>(10, 10, params(0)).state().code() == errc::bad_disparity_range);
  CHECK(binocular<>(10, 10, params(11)).state().code() == errc::bad_disparity_range);
  CHECK(binocular<>(10, 10, params(10)).state().ok());
  matcher_parameters p = params(8);
  p.uniqueness = 1.0f;
  CHECK(binocular<>(10, 10, p).state().code() == errc::bad_parameter);
  p.uniqueness = -0.1f;
  CHECK(binocular<>(10, 10, p).state().code() == errc::bad_parameter);
  p.uniqueness = NAN;
  CHECK(binocular<>(10, 10, p).state().code() == errc::bad_parameter);
  p = params(8);
  p.penalties = {50, 20, 0};
  CHECK(binocular<>(10, 10, p).state().code() == errc::bad_parameter);
  p.penalties = {10, 255, 0};  // compact sums: saturating byte paths need P2 < 255
  CHECK(binocular<>(10, 10, p).state().code() == errc::bad_parameter);
  p.exact_sums = true;
  CHECK(binocular<>(10, 10, p).state().ok());
  p.penalties = {10, 8200, 0};  // 8 paths x (62 + 8200) > 65535
  CHECK(binocular<>(10, 10, p).state().code() == errc::bad_parameter);
  CHECK(binocular<census_9x7, sgm<4>>(10, 10, p).state().ok());  // 4 x (62 + 8200) fits
  p = params(8);
  p.level_weights[0] = 0;
  CHECK(binocular<census_9x7, sgm<8>, levels<3>>(10, 10, p).state().code() == errc::bad_parameter);
  p.level_weights[0] = 3;  // 62 x (3 + 1 + 1) > 255
  CHECK(binocular<census_9x7, sgm<8>, levels<3>>(10, 10, p).state().code() == errc::bad_parameter);
  CHECK(binocular<census_9x7, sgm<8>, levels<1>>(10, 10, p).state().ok());  // only level 0 counts
  // every message is a readable sentence
  CHECK(std::string(binocular<>(10, 10, params(11)).state().message()).find("width") !=
        std::string::npos);
}

TEST_CASE("compute rejects images that do not fit", "[errors]") {
  binocular<> m(40, 30, params(16));
  REQUIRE(m.state().ok());
  image<std::uint8_t> a(40, 30), b(40, 30), small(39, 30);
  image<float> out(40, 30);
  image<float> out_small(40, 29);
  CHECK(m.compute(a.view(), b.view(), out.view()).ok());
  CHECK(m.compute(a.view(), small.view(), out.view()).code() == errc::size_mismatch);
  CHECK(m.compute(small.view(), a.view(), out.view()).code() == errc::size_mismatch);
  CHECK(m.compute(a.view(), b.view(), out_small.view()).code() == errc::size_mismatch);
  CHECK(m.compute(image_view<const std::uint8_t>{}, b.view(), out.view()).code() ==
        errc::empty_image);
  image_view<const std::uint8_t> narrow(a.data(), 40, 30, 39);
  CHECK(m.compute(narrow, b.view(), out.view()).code() == errc::bad_stride);
  // a failed construction makes compute fail cleanly, not crash
  binocular<> broken(40, 30, params(0));
  CHECK(broken.compute(a.view(), b.view(), out.view()).code() == errc::not_initialized);
}

TEST_CASE("any stride at least the width works, and gives the same answer", "[stride]") {
  image<std::uint8_t> left, right;
  reference::plane_pair(left, right, 97, 41, 6.0, 3);
  binocular<> m(97, 41, params(16));
  image<float> ref(97, 41);
  REQUIRE(m.compute(left.view(), right.view(), ref.view()).ok());
  for (std::ptrdiff_t stride : {97, 98, 101, 128}) {
    std::vector<std::uint8_t> l(static_cast<std::size_t>(stride) * 41), r(l.size());
    std::vector<float> o(static_cast<std::size_t>(stride) * 41);
    for (int y = 0; y < 41; ++y)
      for (int x = 0; x < 97; ++x) {
        l[y * stride + x] = left(x, y);
        r[y * stride + x] = right(x, y);
      }
    REQUIRE(m.compute(image_view<const std::uint8_t>(l.data(), 97, 41, stride),
                      image_view<const std::uint8_t>(r.data(), 97, 41, stride),
                      image_view<float>(o.data(), 97, 41, stride))
                .ok());
    long diff = 0;
    for (int y = 0; y < 41; ++y)
      for (int x = 0; x < 97; ++x)
        diff += std::memcmp(&o[y * stride + x], &ref(x, y), sizeof(float)) != 0;
    INFO("stride " << stride);
    CHECK(diff == 0);
  }
}

TEST_CASE("the matcher runs in caller memory", "[memory]") {
  const matcher_parameters p = params(32);
  const std::size_t bytes = binocular<>::required_bytes(120, 50, p);
  REQUIRE(bytes > 0);
  CHECK(binocular<>::required_bytes(120, 50, params(121)) == 0);
  aligned_buffer block(bytes + 64);
  image<std::uint8_t> left, right;
  reference::plane_pair(left, right, 120, 50, 9.0, 5);
  image<float> own(120, 50), theirs(120, 50);
  binocular<> a(120, 50, p);
  binocular<> b(120, 50, p, block.data(), bytes);
  REQUIRE(b.state().ok());
  REQUIRE(a.compute(left.view(), right.view(), own.view()).ok());
  REQUIRE(b.compute(left.view(), right.view(), theirs.view()).ok());
  CHECK(std::memcmp(own.row(0), theirs.row(0),
                    static_cast<std::size_t>(own.stride()) * 50 * sizeof(float)) == 0);
  CHECK(binocular<>(120, 50, p, block.data(), bytes - 1).state().code() == errc::out_of_memory);
  CHECK(binocular<>(120, 50, p, block.data() + 8, bytes).state().code() == errc::bad_parameter);
  // at VGA size the workspace is about a byte per (pixel, disparity) cell, the compact forward
  // sums, two with exact sums, and the coarse levels add a quarter to a third (their runs are
  // padded to whole vectors: N/2 + 2 -> N), planned for one thread; each more thread adds a row
  // of path state and a cost row
  const double cells = 640.0 * 480 * 128;
  matcher_parameters one = params(128);
  one.max_threads = 1;
  CHECK(
      static_cast<double>(binocular<census_9x7, sgm<8>, levels<1>>::required_bytes(640, 480, one)) /
          cells <
      1.25);
  CHECK(
      static_cast<double>(binocular<census_9x7, sgm<8>, levels<3>>::required_bytes(640, 480, one)) /
          cells <
      1.6);
  CHECK(static_cast<double>(
            binocular<census_9x7, sgm<8>, levels<1>>::required_bytes(640, 480, params(128))) /
            cells <
        1.35);
  one.exact_sums = true;
  CHECK(
      static_cast<double>(binocular<census_9x7, sgm<8>, levels<1>>::required_bytes(640, 480, one)) /
          cells <
      2.25);
  CHECK(
      static_cast<double>(binocular<census_9x7, sgm<8>, levels<3>>::required_bytes(640, 480, one)) /
          cells <
      2.6);
}

TEST_CASE("workspaces of 4 MiB and more start on a huge page and ask for huge pages", "[memory]") {
  const auto address = [](const aligned_buffer& b) {
    return reinterpret_cast<std::uintptr_t>(b.data());
  };
  aligned_buffer small(100);
  REQUIRE(!small.empty());
  CHECK(small.size() == 128);
  CHECK(address(small) % cache_line == 0);
  aligned_buffer large(huge_block + 1);
  REQUIRE(!large.empty());
  CHECK(large.size() == huge_block + cache_line);
  CHECK(address(large) % huge_page == 0);
  // blocks come zeroed (for the huge ones that is the touch that takes the page faults)
  const auto zero = [](const aligned_buffer& b) {
    return std::all_of(b.data(), b.data() + b.size(),
                       [](std::byte v) { return v == std::byte{0}; });
  };
  CHECK(zero(small));
  CHECK(zero(large));
  // blocks made again where dirty ones were freed: the heap may hand a freed block back as it
  // was (glibc does, for some of these rounds), and under ASan (make check-sanitize) every new
  // block up to 4 KiB comes filled with 0xBE, so that there a missing memset fails for certain
  for (const std::size_t bytes : {std::size_t{100}, std::size_t{4096}, std::size_t{64} << 10})
    for (int round = 0; round < 4; ++round) {
      aligned_buffer dirty(bytes);
      REQUIRE(!dirty.empty());
      std::memset(dirty.data(), 0xFF, dirty.size());
      REQUIRE(dirty.reset(bytes));
      CHECK(zero(dirty));
    }
  std::memset(large.data(), 1, large.size());  // all of it is ours (ASan checks the bounds)
  // a move keeps the block and its alignment (the sanitizer build checks the aligned delete)
  aligned_buffer moved(std::move(large));
  CHECK(large.empty());
  CHECK(address(moved) % huge_page == 0);
  small = std::move(moved);
  CHECK(address(small) % huge_page == 0);
  CHECK(small.size() == huge_block + cache_line);
#if defined(__linux__) && !defined(TRISTEREO_TEST_EMULATED)
  // the hint is on the mapping ("hg" in its VmFlags) wherever the kernel has transparent huge
  // pages (not under qemu-user, the cross build's runner: it does not pass madvise on)
  if (std::ifstream("/sys/kernel/mm/transparent_hugepage/enabled")) {
    std::ifstream maps("/proc/self/smaps");
    const std::uintptr_t a = address(small);
    std::string line;
    bool inside = false, advised = false;
    while (std::getline(maps, line)) {
      unsigned long lo = 0, hi = 0;
      if (std::sscanf(line.c_str(), "%lx-%lx ", &lo, &hi) == 2)  // a mapping's first line
        inside = lo <= a && a < hi;
      else if (inside && line.rfind("VmFlags:", 0) == 0)
        advised = line.find(" hg") != std::string::npos;
    }
    CHECK(advised);
  }
  // and a fresh one is resident before anything writes to it: the page faults were taken here
  aligned_buffer fresh(huge_block);
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE));
  std::vector<unsigned char> resident(huge_block / page);
  REQUIRE(mincore(fresh.data(), huge_block, resident.data()) == 0);
  CHECK(
      std::all_of(resident.begin(), resident.end(), [](unsigned char r) { return (r & 1) != 0; }));
#endif
}

TEST_CASE("thread counts give bit-identical results", "[threads]") {
  image<std::uint8_t> left, right;
  reference::step_pair(left, right, 150, 70, 60, 120, 12, 3, 9);
  // with and without the left-right check (each strip selects its own pixels; with the check
  // the strip that completes a row selects it from a ring of rows), compact and exact sums;
  // the strips' borders where the host's timing puts them (adaptive), and moved at random
  // every row (wander), with one level and with three (whose cost rows add upsampled coarse
  // costs for the strip's pixels); on pools, and on executors that leave a strip without a
  // thread of its own
  auto check = [&](auto& m, const char* what) {
    image<float> one(150, 70), many(150, 70);
    REQUIRE(m.compute(left.view(), right.view(), one.view()).ok());
    // (many is poisoned before each run: see executors.hpp)
    for (int threads : {2, 3, 8}) {
      INFO(what << ", threads " << threads);
      thread_pool pool(threads);
      tristereo_test::poison(many);
      REQUIRE(m.compute(left.view(), right.view(), many.view(), pool).ok());
      CHECK(std::memcmp(one.row(0), many.row(0),
                        static_cast<std::size_t>(one.stride()) * 70 * sizeof(float)) == 0);
    }
    // three strips with one of them held back until the others are done, or whose items run
    // one after another: strips do each other's rows (the ring of totals included)
    {
      thread_pool pool(3);
      tristereo_test::held_back late{pool, 1};
      INFO(what << ", strip 1 held back");
      tristereo_test::poison(many);
      REQUIRE(m.compute(left.view(), right.view(), many.view(), late).ok());
      CHECK_FALSE(late.timed_out);
      CHECK(std::memcmp(one.row(0), many.row(0),
                        static_cast<std::size_t>(one.stride()) * 70 * sizeof(float)) == 0);
    }
    for (bool reverse : {false, true}) {
      INFO(what << ", one after another" << (reverse ? ", last first" : ""));
      tristereo_test::one_after_another serial{3, reverse};
      tristereo_test::poison(many);
      status done;
      tristereo_test::finish_within_a_minute("binocular, strips one after another", [&] {
        done = m.compute(left.view(), right.view(), many.view(), serial);
      });
      REQUIRE(done.ok());
      CHECK(std::memcmp(one.row(0), many.row(0),
                        static_cast<std::size_t>(one.stride()) * 70 * sizeof(float)) == 0);
    }
  };
  for (strip_borders borders : {strip_borders::adaptive, strip_borders::wander})
    for (int lr : {-1, 1})
      for (bool exact : {false, true}) {
        matcher_parameters p = params(32);
        p.lr_tolerance = lr;
        p.exact_sums = exact;
        p.borders = borders;
        const std::string what =
            std::string(borders == strip_borders::wander ? "wander" : "adaptive") + ", lr " +
            std::to_string(lr) + ", exact " + std::to_string(exact);
        binocular<> m(150, 70, p);
        check(m, (what + ", 1 level").c_str());
        if (lr < 0) {
          binocular<census_9x7, sgm<8>, levels<3>> m3(150, 70, p);
          check(m3, (what + ", 3 levels").c_str());
        }
      }
}

TEST_CASE("the speckle filter after selection is the stage on the pipelines' output", "[speckle]") {
  const int w = 120, h = 60;
  image<std::uint8_t> left, right;
  reference::plane_pair(left, right, w, h, 7.0, 17);
  // noise in a patch of the right image: mismatches there, many of them small regions
  std::uint32_t noise = 12345;
  for (int y = 20; y < 45; ++y)
    for (int x = 40; x < 90; ++x) {
      noise = noise * 1664525u + 1013904223u;
      right(x, y) = static_cast<std::uint8_t>(noise >> 24);
    }
  matcher_parameters off = params(24), on = off;
  on.speckle_size = 20;
  on.speckle_range = 1.0f;
  speckle_filter stage(w, h, {on.speckle_size, on.speckle_range});
  REQUIRE(stage.state().ok());
  auto same = [&](const image<float>& a, const image<float>& b) {
    return std::memcmp(a.row(0), b.row(0),
                       static_cast<std::size_t>(a.stride()) * h * sizeof(float)) == 0;
  };
  {
    binocular<> a(w, h, off), b(w, h, on);
    image<float> plain(w, h), filtered(w, h), threaded(w, h);
    REQUIRE(a.compute(left.view(), right.view(), plain.view()).ok());
    REQUIRE(b.compute(left.view(), right.view(), filtered.view()).ok());
    thread_pool pool(3);
    REQUIRE(b.compute(left.view(), right.view(), threaded.view(), pool).ok());
    REQUIRE(stage.compute(plain.view()).ok());
    CHECK(stage.removed() > 20);
    CHECK(same(plain, filtered));
    CHECK(same(threaded, filtered));
  }
  {
    image<std::uint8_t> top(w, h);  // the base image again: a vertical pair at disparity 0
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) top(x, y) = left(x, y);
    trinocular<> a(w, h, off), b(w, h, on);
    image<float> plain(w, h), filtered(w, h);
    REQUIRE(a.compute(left.view(), right.view(), top.view(), plain.view()).ok());
    REQUIRE(b.compute(left.view(), right.view(), top.view(), filtered.view()).ok());
    REQUIRE(stage.compute(plain.view()).ok());
    CHECK(stage.removed() > 0);  // else a trinocular that skipped the filter would pass
    CHECK(same(plain, filtered));
  }
  // its memory, 8 bytes a pixel, is in the block; off, the block is what it was
  CHECK(binocular<>::required_bytes(w, h, on) >=
        binocular<>::required_bytes(w, h, off) + 8u * w * h);
  matcher_parameters zero = off;
  zero.speckle_range = 7.0f;  // unused when off
  CHECK(binocular<>::required_bytes(w, h, zero) == binocular<>::required_bytes(w, h, off));
}

TEST_CASE("speckle parameters out of range are rejected", "[speckle][errors]") {
  matcher_parameters p = params(8);
  p.speckle_size = -1;
  CHECK(binocular<>::validate(10, 10, p).code() == errc::bad_parameter);
  CHECK(std::string(binocular<>::validate(10, 10, p).message()).find("speckle size") !=
        std::string::npos);
  CHECK(trinocular<>(10, 10, p).state().code() == errc::bad_parameter);
  p.speckle_size = 0;
  p.speckle_range = NAN;
  CHECK(binocular<>::validate(10, 10, p).code() == errc::bad_parameter);
  p.speckle_size = 50;
  CHECK(binocular<>::validate(10, 10, p).code() == errc::bad_parameter);
  CHECK(std::string(binocular<>::validate(10, 10, p).message()).find("speckle range") !=
        std::string::npos);
  p.speckle_range = -0.5f;
  CHECK(binocular<>::validate(10, 10, p).code() == errc::bad_parameter);
  CHECK(binocular<>::required_bytes(10, 10, p) == 0);
  p.speckle_range = INFINITY;
  CHECK(binocular<>(10, 10, p).state().ok());
  p.speckle_range = 0.0f;
  CHECK(binocular<>(10, 10, p).state().ok());
  // the filter's labels are int32
  CHECK(binocular<>::validate(1 << 16, 1 << 15, p).code() == errc::bad_parameter);
  CHECK(std::string(binocular<>::validate(1 << 16, 1 << 15, p).message()).find("speckle") !=
        std::string::npos);
}
