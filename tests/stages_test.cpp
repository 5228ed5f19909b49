// Every SIMD stage against its scalar reference, bit for bit, on the arch this program is
// compiled for (one program per arch: stages_sse4_2, stages_avx2, ...), at awkward sizes.
#include <catch2/catch.hpp>

#include <cstring>
#include <string>
#include <vector>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/tristereo.hpp>

#include "arch.hpp"
#include "executors.hpp"
#include "reference/census.hpp"
#include "reference/hierarchy.hpp"
#include "reference/random.hpp"
#include "reference/selection.hpp"
#include "reference/sgm.hpp"

using namespace tristereo;
using A = test_arch;
using tristereo_test::current_item;
using tristereo_test::held_back;
using tristereo_test::one_after_another;

namespace {

struct size_case {
  int w, h;
  std::ptrdiff_t stride;
};
// 1x1, 7x3, widths no multiple of any lane count, and libSGM's 631x479 with a pitch of 640.
const size_case sizes[] = {{1, 1, 1}, {7, 3, 7}, {33, 17, 40}, {97, 5, 101}, {631, 479, 640}};

template <class Window>
census_image census_of(image_view<const std::uint8_t> img, bool mirrored, int overread = 0) {
  census_image c;
  REQUIRE(c.resize<Window>(img.width, img.height, overread, mirrored).ok());
  image<std::uint8_t> scratch(img.width + 2 * Window::radius_x, img.height);
  REQUIRE(census_transform<Window, A>(img, c.view(), scratch.view()).ok());
  return c;
}

template <class Window>
void check_census(const size_case& s, std::uint64_t seed) {
  std::vector<std::uint8_t> storage;
  const auto img = reference::random_image(storage, s.w, s.h, s.stride, seed);
  const auto expected = reference::census(img, Window::width, Window::height);
  for (bool mirrored : {false, true}) {
    const census_image c = census_of<Window>(img, mirrored);
    long mismatches = 0;
    for (int y = 0; y < s.h; ++y)
      for (int x = 0; x < s.w; ++x) mismatches += c.view().code(x, y) != expected[static_cast<std::size_t>(y) * s.w + x];
    INFO(Window::width << "x" << Window::height << " on " << s.w << "x" << s.h << (mirrored ? " mirrored" : ""));
    CHECK(mismatches == 0);
  }
}

template <class Window>
void check_cost(const size_case& s, int n, std::uint64_t seed) {
  std::vector<std::uint8_t> ls, rs;
  const auto left = reference::random_image(ls, s.w, s.h, s.stride, seed);
  const auto right = reference::random_image(rs, s.w, s.h, s.stride, seed + 1);
  const int n8 = padded_disparities<std::uint8_t, A>(n);
  const census_image base = census_of<Window>(left, false);
  const census_image partner = census_of<Window>(right, true, n8);
  cost_volume<std::uint8_t> volume;
  REQUIRE(volume.resize(s.w, s.h, n, n8).ok());
  REQUIRE(horizontal_cost<Window, A>(base.view(), partner.view(), volume.view()).ok());
  const auto expected = reference::horizontal_cost(reference::census(left, Window::width, Window::height),
                                                   reference::census(right, Window::width, Window::height), s.w, s.h, n,
                                                   Window::bits);
  long mismatches = 0;
  for (int y = 0; y < s.h; ++y)
    for (int x = 0; x < s.w; ++x)
      for (int d = 0; d < n; ++d)
        mismatches += volume.view().at(x, y)[d] != expected[(static_cast<std::size_t>(y) * s.w + x) * n + d];
  INFO(Window::width << "x" << Window::height << " on " << s.w << "x" << s.h << ", N = " << n);
  CHECK(mismatches == 0);
}

}  // namespace

TEST_CASE("simd operations equal their scalar definitions and the generic fallback", "[simd]") {
  TRISTEREO_REQUIRE_CPU();
  using b8 = simd::batch<std::uint8_t, A>;
  using b16 = simd::batch<std::uint16_t, A>;
  constexpr int n8 = static_cast<int>(simd::lanes<std::uint8_t, A>());
  constexpr int n16 = static_cast<int>(simd::lanes<std::uint16_t, A>());
  reference::rng r(7);
  for (int trial = 0; trial < 200; ++trial) {
    alignas(64) std::uint8_t bytes[128];
    alignas(64) std::uint16_t a[64], b[64], out[64], gen[64];
    for (auto& v : bytes) v = static_cast<std::uint8_t>(r.next());
    // small ranges make ties and repeated minima common
    const int range = trial % 2 ? 0xFFFF : 8;
    for (int i = 0; i < 64; ++i) {
      a[i] = static_cast<std::uint16_t>(r.uniform(0, range));
      b[i] = static_cast<std::uint16_t>(r.uniform(0, range));
    }
    // popcount8
    const b8 x = b8::load_aligned(bytes);
    simd::popcount8<A>(x).store_aligned(bytes + 64);
    for (int i = 0; i < n8; ++i) REQUIRE(bytes[64 + i] == __builtin_popcount(bytes[i]));
    simd::kernel::popcount8<A>(x, xsimd::generic{}).store_aligned(bytes + 64);
    for (int i = 0; i < n8; ++i) REQUIRE(bytes[64 + i] == __builtin_popcount(bytes[i]));
    // reduce_min and find_first
    const b16 va = b16::load_aligned(a), vb = b16::load_aligned(b);
    std::uint16_t m = a[0];
    for (int i = 0; i < n16; ++i) m = a[i] < m ? a[i] : m;
    REQUIRE(simd::reduce_min<A>(va) == m);
    REQUIRE(simd::kernel::reduce_min<A>(va, xsimd::generic{}) == m);
    // min_broadcast: the minimum in every lane (the SGM kernel's horizontal path)
    simd::min_broadcast<A>(va).store_aligned(out);
    simd::kernel::min_broadcast<A>(va, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      REQUIRE(out[i] == m);
      REQUIRE(gen[i] == m);
    }
    {
      alignas(64) std::uint8_t small[64], got8[64];
      for (auto& v : small) v = static_cast<std::uint8_t>(trial % 2 ? r.next() : 200 + r.uniform(0, 8));
      const b8 vs = b8::load_aligned(small);
      std::uint8_t m8 = small[0];
      for (int i = 0; i < n8; ++i) m8 = small[i] < m8 ? small[i] : m8;
      REQUIRE(simd::reduce_min<A>(vs) == m8);
      simd::min_broadcast<A>(vs).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == m8);
      simd::kernel::min_broadcast<A>(vs, xsimd::generic{}).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == m8);
      // lookup256 (the SGM's P2 table; every index, both halves of the table)
      std::uint8_t table[256];
      for (auto& v : table) v = static_cast<std::uint8_t>(r.next());
      simd::lookup256<A>(table, x).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == table[bytes[i]]);
      simd::kernel::lookup256<A>(table, x, xsimd::generic{}).store_aligned(got8);
      for (int i = 0; i < n8; ++i) REQUIRE(got8[i] == table[bytes[i]]);
    }
    {
      // interleave (uint16): [a0, b0, a1, b1, ...] across the whole vector
      alignas(64) std::uint16_t low[64], high[64];
      b16 lo, hi;
      for (int generic = 0; generic < 2; ++generic) {
        if (generic)
          simd::kernel::interleave<A>(va, vb, lo, hi, xsimd::generic{});
        else
          simd::interleave<A>(va, vb, lo, hi);
        lo.store_aligned(low);
        hi.store_aligned(high);
        for (int i = 0; i < n16; ++i) {
          const int j = 2 * i % n16;  // lanes 2i and 2i + 1 of [low, high]
          REQUIRE((i < n16 / 2 ? low : high)[j] == a[i]);
          REQUIRE((i < n16 / 2 ? low : high)[j + 1] == b[i]);
        }
      }
      // widening_sum: the SGM's backward sums (four byte paths plus the compact S_f times 4),
      // near the top of the range too, where the word sums wrap
      alignas(64) std::uint8_t terms[5][64];
      for (auto& t : terms)
        for (auto& v : t) v = static_cast<std::uint8_t>(trial % 3 == 0 ? 255 - r.uniform(0, 3) : r.next());
      const b8 paths[4] = {b8::load_aligned(terms[0]), b8::load_aligned(terms[1]), b8::load_aligned(terms[2]),
                           b8::load_aligned(terms[3])};
      simd::widening_sum<2>(paths, b8::load_aligned(terms[4]), lo, hi);
      lo.store_aligned(low);
      hi.store_aligned(high);
      for (int i = 0; i < n8; ++i) {
        const int sum = terms[0][i] + terms[1][i] + terms[2][i] + terms[3][i] + 4 * terms[4][i];
        REQUIRE((i < n16 ? low[i] : high[i - n16]) == sum);
      }
      const b8 two[2] = {paths[0], paths[1]};
      simd::widening_sum<0>(two, b8(std::uint8_t{0}), lo, hi);
      lo.store_aligned(low);
      hi.store_aligned(high);
      for (int i = 0; i < n8; ++i) REQUIRE((i < n16 ? low[i] : high[i - n16]) == terms[0][i] + terms[1][i]);
    }
    int first = -1;
    for (int i = 0; i < n16 && first < 0; ++i)
      if (a[i] == b[0]) first = i;
    REQUIRE(simd::find_first<A>(va, b[0]) == first);
    REQUIRE(simd::kernel::find_first<A>(va, b[0], xsimd::generic{}) == first);
    // load_widen
    simd::load_widen<A>(bytes).store_aligned(out);
    simd::kernel::load_widen<A>(bytes, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      REQUIRE(out[i] == bytes[i]);
      REQUIRE(gen[i] == bytes[i]);
    }
    // average, interleave_low and narrow
    const b8 x2 = b8::load_aligned(bytes + 64);
    alignas(64) std::uint8_t got[64], gen8[64];
    simd::average<A>(x, x2).store_aligned(got);
    simd::kernel::average<A>(x, x2, xsimd::generic{}).store_aligned(gen8);
    for (int i = 0; i < n8; ++i) {
      const int want = (bytes[i] + bytes[64 + i] + 1) >> 1;
      REQUIRE(got[i] == want);
      REQUIRE(gen8[i] == want);
    }
    simd::interleave_low<A>(x, x2).store_aligned(got);
    simd::kernel::interleave_low<A>(x, x2, xsimd::generic{}).store_aligned(gen8);
    for (int i = 0; i < n8; ++i) {
      const int want = i % 2 == 0 ? bytes[i / 2] : bytes[64 + i / 2];
      REQUIRE(got[i] == want);
      REQUIRE(gen8[i] == want);
    }
    {
      alignas(64) std::uint16_t wide[64];
      for (int i = 0; i < 64; ++i) wide[i] = static_cast<std::uint16_t>(r.uniform(0, trial % 3 == 0 ? 300 : 255));
      const b16 lo = b16::load_aligned(wide), hi = b16::load_aligned(wide + n16);
      simd::narrow<A>(lo, hi).store_aligned(got);
      simd::kernel::narrow<A>(lo, hi, xsimd::generic{}).store_aligned(gen8);
      for (int i = 0; i < 2 * n16; ++i) {
        const int want = wide[i] > 255 ? 255 : wide[i];
        REQUIRE(got[i] == want);
        REQUIRE(gen8[i] == want);
      }
    }
    // shifts across two vectors
    simd::shift_in_first(va, vb).store_aligned(out);
    simd::kernel::shift_in_first<A>(va, vb, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      const std::uint16_t want = i == 0 ? a[n16 - 1] : b[i - 1];
      REQUIRE(out[i] == want);
      REQUIRE(gen[i] == want);
    }
    simd::shift_in_last(va, vb).store_aligned(out);
    simd::kernel::shift_in_last<A>(va, vb, xsimd::generic{}).store_aligned(gen);
    for (int i = 0; i < n16; ++i) {
      const std::uint16_t want = i + 1 < n16 ? a[i + 1] : b[0];
      REQUIRE(out[i] == want);
      REQUIRE(gen[i] == want);
    }
  }
}

TEST_CASE("census transform equals the scalar reference", "[census]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 11;
  for (const auto& s : sizes) {
    check_census<census_5x5>(s, seed++);
    check_census<census_7x7>(s, seed++);
    check_census<census_9x7>(s, seed++);
  }
  // constant and two-level images: comparisons of equal values must give 0 bits
  std::vector<std::uint8_t> storage;
  const auto flat = reference::random_image(storage, 45, 13, 45, 3, 2);
  const auto expected = reference::census(flat, 9, 7);
  const census_image c = census_of<census_9x7>(flat, false);
  for (int y = 0; y < 13; ++y)
    for (int x = 0; x < 45; ++x) REQUIRE(c.view().code(x, y) == expected[static_cast<std::size_t>(y) * 45 + x]);
}

TEST_CASE("Hamming cost volume equals the scalar reference", "[cost]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 101;
  for (const auto& s : sizes) {
    for (int n : {1, 15, 16, 17, 64, 128, 256}) {
      if (n > s.w) continue;
      if (s.w * s.h > 100000 && n != 64 && n != 17) continue;  // the big image: two ranges suffice
      check_cost<census_9x7>(s, n, seed++);
    }
    check_cost<census_5x5>(s, 1, seed++);
    if (s.w >= 17) check_cost<census_7x7>(s, 17, seed++);
  }
  check_cost<census_9x7>({300, 6, 300}, 256, seed++);
  check_cost<census_5x5>({300, 6, 305}, 256, seed++);
}

namespace {

// Random costs in [0, max_cost] (sparse runs of low values so that paths have something to follow).
cost_volume<std::uint8_t> random_costs(int w, int h, int n, int max_cost, std::uint64_t seed, std::vector<int>& flat) {
  cost_volume<std::uint8_t> v;
  REQUIRE(v.resize(w, h, n, padded_disparities<std::uint8_t, A>(n)).ok());
  reference::rng r(seed);
  flat.assign(static_cast<std::size_t>(w) * h * n, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      // padding lanes get garbage: the kernels must ignore them
      for (int d = 0; d < v.view().pixel_stride; ++d) v.view().at(x, y)[d] = static_cast<std::uint8_t>(r.next());
      for (int d = 0; d < n; ++d) {
        const int c = r.uniform(0, 3) == 0 ? r.uniform(0, max_cost / 4) : r.uniform(0, max_cost);
        v.view().at(x, y)[d] = static_cast<std::uint8_t>(c);
        flat[(static_cast<std::size_t>(y) * w + x) * n + d] = c;
      }
    }
  return v;
}

template <int Paths>
void check_sgm(int w, int h, int n, int max_cost, const sgm_penalties& pen, std::uint64_t seed) {
  std::vector<int> flat;
  const auto costs = random_costs(w, h, n, max_cost, seed, flat);
  std::vector<std::uint8_t> gs;
  const auto guide = reference::random_image(gs, w, h, w, seed + 5);
  cost_volume<std::uint16_t> sum;
  path_aggregation<Paths, A> probe;
  REQUIRE(probe.configure(w, n, pen, max_cost).ok());
  REQUIRE(sum.resize(w, h, n, probe.sum_stride()).ok());
  aligned_buffer memory(aggregation_workspace_bytes<Paths, A>(w, n, pen, max_cost));
  workspace ws(memory.data(), memory.size());
  REQUIRE(aggregate_paths<Paths, A>(costs, guide, pen, max_cost, sum.view(), ws).ok());
  const auto expected = reference::sgm(flat, w, h, n, Paths, pen.p1, pen.p2, pen.adaptive_scale, guide);
  long mismatches = 0, padding = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      for (int d = 0; d < n; ++d)
        mismatches += sum.view().at(x, y)[d] != expected[(static_cast<std::size_t>(y) * w + x) * n + d];
      for (int d = n; d < sum.view().pixel_stride; ++d) padding += sum.view().at(x, y)[d] != no_cost;
    }
  INFO(Paths << " paths, " << w << "x" << h << ", N = " << n << ", P1 " << pen.p1 << ", P2 " << pen.p2 << ", adaptive "
             << pen.adaptive_scale);
  CHECK(mismatches == 0);
  CHECK(padding == 0);
}

}  // namespace

TEST_CASE("SGM path aggregation equals the scalar reference", "[sgm]") {
  TRISTEREO_REQUIRE_CPU();
  std::uint64_t seed = 1000;
  const sgm_penalties plain{10, 120, 0}, adaptive{8, 200, 20}, equal{30, 30, 0};
  for (int n : {1, 2, 3, 15, 16, 17, 33, 64}) {
    for (const auto& s : {size_case{1, 1, 1}, size_case{7, 3, 7}, size_case{70, 9, 70}}) {
      if (n > s.w && !(s.w == 1 && n == 1)) continue;
      check_sgm<8>(s.w, s.h, n, 62, plain, seed++);
      check_sgm<4>(s.w, s.h, n, 62, plain, seed++);
      check_sgm<8>(s.w, s.h, n, 62, adaptive, seed++);
    }
  }
  check_sgm<8>(41, 23, 17, 62, equal, seed++);
  // the edge of the byte path costs: max cost + P2 = 254 runs in bytes, 255 in uint16
  path_aggregation<8, A> probe;
  REQUIRE(probe.configure(50, 40, {10, 192, 0}, 62).ok());
  CHECK(probe.byte_paths());
  REQUIRE(probe.configure(50, 40, {10, 193, 0}, 62).ok());
  CHECK_FALSE(probe.byte_paths());
  check_sgm<8>(50, 7, 40, 62, {10, 192, 0}, seed++);
  check_sgm<8>(50, 7, 40, 62, {10, 193, 0}, seed++);
  check_sgm<8>(300, 4, 256, 62, plain, seed++);
  check_sgm<4>(257, 5, 128, 186, {20, 300, 0}, seed++);
  check_sgm<8>(631, 47, 64, 62, plain, seed++);
}

TEST_CASE("SGM at the worst case does not overflow 16 bits", "[sgm]") {
  TRISTEREO_REQUIRE_CPU();
  // Every cost is the largest a uint8 holds except one disparity that is free everywhere: after
  // P2 / max_cost steps each path sits at max_cost + P2 away from it, the bound of the recurrence,
  // and S reaches 8 (max_cost + P2) with the largest P2 that configure() accepts.
  const int w = 100, h = 90, n = 256, max_cost = 255, cheap = 77;
  const int p2 = 65534 / 8 - max_cost - 1;
  path_aggregation<8, A> probe;
  REQUIRE(probe.configure(w, n, {1, static_cast<std::uint16_t>(p2), 0}, max_cost).ok());
  REQUIRE_FALSE(probe.configure(w, n, {1, static_cast<std::uint16_t>(p2 + 2), 0}, max_cost).ok());
  std::vector<int> flat(static_cast<std::size_t>(w) * h * n, max_cost);
  cost_volume<std::uint8_t> costs;
  REQUIRE(costs.resize(w, h, n, padded_disparities<std::uint8_t, A>(n)).ok());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int d = 0; d < n; ++d) {
        const int c = d == cheap ? 0 : max_cost;
        costs.view().at(x, y)[d] = static_cast<std::uint8_t>(c);
        flat[(static_cast<std::size_t>(y) * w + x) * n + d] = c;
      }
  cost_volume<std::uint16_t> sum;
  REQUIRE(sum.resize(w, h, n, probe.sum_stride()).ok());
  const sgm_penalties pen{1, static_cast<std::uint16_t>(p2), 0};
  aligned_buffer memory(aggregation_workspace_bytes<8, A>(w, n, pen, max_cost));
  workspace ws(memory.data(), memory.size());
  REQUIRE(aggregate_paths<8, A>(costs, {}, pen, max_cost, sum.view(), ws).ok());
  const auto expected = reference::sgm(flat, w, h, n, 8, pen.p1, pen.p2);
  long largest = 0, mismatches = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int d = 0; d < n; ++d) {
        const long e = expected[(static_cast<std::size_t>(y) * w + x) * n + d];
        largest = e > largest ? e : largest;
        mismatches += sum.view().at(x, y)[d] != e;
      }
  CHECK(largest == 8 * (max_cost + p2));  // the bound is reached, and it is below 0xFFFF
  CHECK(largest < 0xFFFF);
  CHECK(mismatches == 0);
}

namespace {

// Random costs and a guide for the strip tests, and the reference S.
struct strip_scene {
  static constexpr int max_cost = 62;
  static constexpr int most = 8;  // strips
  int w, h, n;
  sgm_penalties pen{10, 120, 20};
  std::vector<int> flat;
  cost_volume<std::uint8_t> costs;
  std::vector<std::uint8_t> guide_storage;
  image_view<const std::uint8_t> guide;
  std::vector<long> expected;
  strip_scene(int w_, int h_, int n_, std::uint64_t seed)
      : w(w_), h(h_), n(n_), costs(random_costs(w, h, n, max_cost, seed, flat)),
        guide(reference::random_image(guide_storage, w, h, w, seed + 1)),
        expected(reference::sgm(flat, w, h, n, 8, pen.p1, pen.p2, pen.adaptive_scale, guide)) {}
  // S_f and S in one volume, and per row and strip what a test records: the pixels of the
  // backward sweep's rows (spans: x0, x1) or the item that asked for the row's costs (doer)
  struct source {
    const cost_volume_view<const std::uint8_t> costs;
    image_view<const std::uint8_t> base;
    const cost_volume_view<std::uint16_t> sum;
    std::vector<int>* spans = nullptr;  // [y][strip][2]
    std::vector<int>* doer = nullptr;   // [y][strip]
    void cost(int y, int x0, int x1, std::uint8_t* out, std::ptrdiff_t stride, int strip) const noexcept {
      if (doer) (*doer)[static_cast<std::size_t>(y) * most + strip] = current_item;
      std::memcpy(out, costs.at(x0, y), static_cast<std::size_t>(x1 - x0) * static_cast<std::size_t>(stride));
    }
    const std::uint8_t* guide(int y) const noexcept { return base.row(y); }
    std::uint8_t* forward(int y) const noexcept { return reinterpret_cast<std::uint8_t*>(sum.row(y)); }
    std::uint16_t* total(int y, int) const noexcept { return sum.row(y); }
    void row_done(int y, int x0, int x1, int strip) const noexcept {
      if (!spans) return;
      (*spans)[(static_cast<std::size_t>(y) * most + strip) * 2] = x0;
      (*spans)[(static_cast<std::size_t>(y) * most + strip) * 2 + 1] = x1;
    }
  };
  source source_for(const cost_volume<std::uint16_t>& sum) const { return {costs.view(), guide, sum.view()}; }
  // an aggregation for this many strips, bound to memory; sum sized for it and zeroed (rows
  // no strip did would keep an earlier run's values)
  void prepare(path_aggregation<8, A>& sgm, int strips, aligned_buffer& memory, cost_volume<std::uint16_t>& sum) const {
    REQUIRE(sgm.configure(w, n, pen, max_cost, strips).ok());
    REQUIRE(sgm.strips_for(strips) == strips);
    REQUIRE(memory.reset(aggregation_workspace_bytes<8, A>(w, n, pen, max_cost, strips)));
    workspace ws(memory.data(), memory.size());
    REQUIRE(sgm.bind(ws, costs.view().pixel_stride));
    REQUIRE(sum.resize(w, h, n, sgm.sum_stride()).ok());
    clear(sum);
  }
  void clear(cost_volume<std::uint16_t>& sum) const {
    for (int y = 0; y < h; ++y)
      std::memset(sum.view().row(y), 0, static_cast<std::size_t>(w) * static_cast<std::size_t>(sum.view().pixel_stride) * 2);
  }
  long mismatches(const cost_volume<std::uint16_t>& sum) const {
    long m = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int d = 0; d < n; ++d) m += sum.view().at(x, y)[d] != expected[(static_cast<std::size_t>(y) * w + x) * n + d];
    return m;
  }
};

}  // namespace

TEST_CASE("SGM in column strips on several threads equals the reference, wherever the borders go", "[sgm][threads]") {
  TRISTEREO_REQUIRE_CPU();
  // A sweep split into strips that run as a wavefront, with borders that move every row
  // (wander) or where the threads' timing puts them (adaptive): S must not change, every row
  // must be covered once by strips of at least a few pixels, and wander must move the borders.
  const strip_scene scene(400, 40, 48, 4242);
  const int w = scene.w, h = scene.h, most = strip_scene::most;
  const std::ptrdiff_t pixel_stride = scene.costs.view().pixel_stride;
  for (strip_borders borders : {strip_borders::wander, strip_borders::adaptive})
    for (int threads : {2, 3, most}) {
      path_aggregation<8, A> sgm;
      aligned_buffer memory;
      cost_volume<std::uint16_t> sum;
      scene.prepare(sgm, threads, memory, sum);
      sgm.set_borders(borders);
      const int strips = threads;
      std::vector<int> spans(static_cast<std::size_t>(h) * most * 2, -1);
      strip_scene::source src = scene.source_for(sum);
      src.spans = &spans;
      thread_pool pool(threads);
      for (int round = 0; round < 4; ++round) {  // races, if any, get several chances
        INFO((borders == strip_borders::wander ? "wander" : "adaptive") << ", " << threads << " threads, round " << round);
        sgm.sweep<+1>(h, pixel_stride, src, pool, threads);
        sgm.sweep<-1>(h, pixel_stride, src, pool, threads);
        CHECK(scene.mismatches(sum) == 0);
        // the backward sweep's strips from the right edge: strip s + 1 ends where strip s begins
        int moved = 0, gaps = 0, narrow = 0;
        for (int y = 0; y < h; ++y) {
          auto x0 = [&](int s) { return spans[(static_cast<std::size_t>(y) * most + s) * 2]; };
          auto x1 = [&](int s) { return spans[(static_cast<std::size_t>(y) * most + s) * 2 + 1]; };
          gaps += x1(0) != w || x0(strips - 1) != 0;
          for (int s = 0; s < strips; ++s) {
            if (s > 0) gaps += x1(s) != x0(s - 1);
            narrow += x1(s) - x0(s) < 4;
            if (s + 1 < strips) moved += x0(s) != w - (s + 1) * w / strips;
          }
        }
        CHECK(gaps == 0);
        CHECK(narrow == 0);
        if (borders == strip_borders::wander) CHECK(moved > (strips - 1) * h / 2);  // most rows
      }
    }
}

TEST_CASE("SGM strips finish and equal the reference when a strip's thread starts late or never", "[sgm][threads]") {
  TRISTEREO_REQUIRE_CPU();
  // A strip kept waiting does the row it waits for when no thread has begun it: to the right
  // (inside its row) and to the left (before its row). The executors below leave strips
  // without a thread of their own, so a strip's rows are done in other strips' items (counted
  // from the source's cost(), which says whose row it is), and S must not change.
  const strip_scene scene(300, 40, 32, 777);
  const int h = scene.h, most = strip_scene::most;
  const std::ptrdiff_t pixel_stride = scene.costs.view().pixel_stride;
  for (int strips : {2, 3, 4}) {
    path_aggregation<8, A> sgm;
    aligned_buffer memory;
    cost_volume<std::uint16_t> sum;
    scene.prepare(sgm, strips, memory, sum);
    std::vector<int> forward_doer(static_cast<std::size_t>(h) * most), backward_doer(forward_doer.size());
    // rows of strip s that another strip's item did, in the forward and the backward sweep
    auto done_by_others = [&](const std::vector<int>& doer, int s) {
      int rows = 0;
      for (int y = 0; y < h; ++y) rows += doer[static_cast<std::size_t>(y) * most + s] != s;
      return rows;
    };
    auto run = [&](auto& executor, const std::string& what) {
      INFO(strips << " strips, " << what);
      scene.clear(sum);
      strip_scene::source forward_src = scene.source_for(sum), backward_src = forward_src;
      forward_src.doer = &forward_doer;
      backward_src.doer = &backward_doer;
      const std::string sweeps = "SGM sweeps, " + std::to_string(strips) + " strips, " + what;
      tristereo_test::finish_within_a_minute(sweeps.c_str(), [&] {
        sgm.sweep<+1>(h, pixel_stride, forward_src, executor, strips);
        sgm.sweep<-1>(h, pixel_stride, backward_src, executor, strips);
      });
      CHECK(scene.mismatches(sum) == 0);
    };
    // in order: item 0 can finish only by doing the rows of every strip to its right that its
    // own rows wait for (all but the last strip - 1 rows of each); in reverse: the last item,
    // by doing every row of every strip to its left
    for (bool reverse : {false, true}) {
      one_after_another serial{strips, reverse};
      run(serial, reverse ? "one after another, last first" : "one after another");
      for (int s = 0; s < strips; ++s) {
        INFO("strip " << s << (reverse ? ", last first" : ""));
        const bool helped = reverse ? s + 1 < strips : s > 0;
        const int least = !helped ? 0 : (reverse ? h : h - strips);
        CHECK(done_by_others(forward_doer, s) >= least);
        CHECK(done_by_others(backward_doer, s) >= least);
      }
    }
    // on threads, with the first, a middle or the last strip's thread held back
    thread_pool pool(strips);
    for (int held : {0, strips / 2, strips - 1}) {
      held_back executor{pool, held};
      run(executor, "strip " + std::to_string(held) + " held back");
      CHECK_FALSE(executor.timed_out);
      const int least = held == 0 ? h : h - strips;
      CHECK(done_by_others(forward_doer, held) >= least);
      CHECK(done_by_others(backward_doer, held) >= least);
    }
  }
}

TEST_CASE("winner-takes-all, uniqueness, sub-pixel and left-right check equal the reference", "[selection]") {
  TRISTEREO_REQUIRE_CPU();
  reference::rng r(77);
  for (int n : {1, 2, 3, 4, 15, 16, 17, 31, 64, 100, 256}) {
    const int w = n + 13, h = 3;
    const int stride = padded_disparities<std::uint16_t, A>(n);
    std::vector<std::uint16_t, std::allocator<std::uint16_t>> raw(static_cast<std::size_t>(w) * stride * h + 64);
    auto* base = reinterpret_cast<std::uint16_t*>((reinterpret_cast<std::uintptr_t>(raw.data()) + 63) & ~std::uintptr_t{63});
    std::vector<long> flat(static_cast<std::size_t>(w) * h * n);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        for (int d = 0; d < stride; ++d) {
          // small values: ties are frequent, and the lowest disparity must win them
          const std::uint16_t v = d < n ? static_cast<std::uint16_t>(r.uniform(0, y == 0 ? 5 : 4000)) : no_cost;
          base[(static_cast<std::size_t>(y) * w + x) * stride + d] = v;
          if (d < n) flat[(static_cast<std::size_t>(y) * w + x) * n + d] = v;
        }
    for (float uniqueness : {0.0f, 0.05f, 0.3f})
      for (int lr : {-1, 0, 1})
        for (bool sub : {true, false}) {
          const auto expected = reference::select(flat, w, h, n, uniqueness, lr, sub);
          std::vector<disparity_candidate> cand(static_cast<std::size_t>(w));
          std::vector<std::uint16_t> right(static_cast<std::size_t>(w));
          for (int y = 0; y < h; ++y) {
            const std::uint16_t* row = base + static_cast<std::size_t>(y) * w * stride;
            winner_takes_all_row<A>(row, w, n, stride, cand.data(), uniqueness > 0.0f);
            right_disparity_row(row, w, n, stride, right.data());
            for (int x = 0; x < w; ++x) {
              const auto& c = cand[static_cast<std::size_t>(x)];
              const bool valid = is_unique(c, uniqueness) && (lr < 0 || is_consistent(x, c.disparity, right.data(), lr));
              const float got = valid ? (sub ? subpixel_disparity(c) : float(c.disparity)) : invalid_disparity;
              const float want = expected[static_cast<std::size_t>(y) * w + x];
              INFO("N = " << n << " x = " << x << " y = " << y << " uniqueness " << uniqueness << " lr " << lr);
              REQUIRE(std::memcmp(&got, &want, sizeof got) == 0);
            }
          }
        }
  }
}

namespace {

// The whole cost of the pipeline, by the references: each level's census costs, weighted, added
// coarse to fine.
reference::volume hierarchical_cost(const reference::grey& left, const reference::grey& right, int window_w,
                                    int window_h, int bits, int n, int levels, const matcher_parameters& p) {
  std::vector<reference::volume> v;
  reference::grey l = left, r = right;
  for (int level = 0; level < levels; ++level) {
    if (level > 0) {
      l = reference::downsample(l);
      r = reference::downsample(r);
      n = coarser_disparities(n);
    }
    reference::volume c{l.w, l.h, n, reference::horizontal_cost(reference::census(l.view(), window_w, window_h),
                                                                 reference::census(r.view(), window_w, window_h), l.w,
                                                                 l.h, n, bits)};
    for (int& e : c.c) e *= p.level_weights[level];
    v.push_back(std::move(c));
  }
  for (int level = levels - 2; level >= 0; --level)
    reference::add_upsampled(v[static_cast<std::size_t>(level) + 1], v[static_cast<std::size_t>(level)],
                             p.upsample.disparity == disparity_interpolation::paper,
                             p.upsample.spatial == spatial_interpolation::bilinear);
  return v[0];
}

template <class Window, int Paths, int Levels>
void check_pipeline(int w, int h, std::ptrdiff_t stride, const matcher_parameters& p, std::uint64_t seed) {
  // a textured random image and a shifted, re-noised copy, so that matching has a real answer
  std::vector<std::uint8_t> ls, rs;
  const auto left = reference::random_image(ls, w, h, stride, seed, 200);
  const auto right = reference::random_image(rs, w, h, stride, seed + 1, 200);
  reference::rng r(seed + 2);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int shift = x < w / 2 ? 3 : 7;
      if (x + shift < w && r.uniform(0, 9) != 0) right(x, y) = static_cast<std::uint8_t>(left(x + shift, y) + r.uniform(0, 3));
    }
  binocular<Window, sgm<Paths>, levels<Levels>, A> m(w, h, p);
  REQUIRE(m.state().ok());
  image<float> out(w, h);
  REQUIRE(m.compute(left, right, out.view()).ok());
  image<std::int16_t> fixed(w, h);
  REQUIRE(m.compute(left, right, fixed.view()).ok());

  const auto cost = hierarchical_cost(reference::to_grey(left), reference::to_grey(right), Window::width,
                                      Window::height, Window::bits, p.disparities, Levels, p);
  const auto sum = reference::sgm(cost.c, w, h, p.disparities, Paths, p.penalties.p1, p.penalties.p2,
                                  p.penalties.adaptive_scale, left, !p.exact_sums);
  const auto expected = reference::select(sum, w, h, p.disparities, p.uniqueness, p.lr_tolerance, p.subpixel);
  long mismatches = 0, fixed_mismatches = 0, valid = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float e = expected[static_cast<std::size_t>(y) * w + x];
      const float g = out(x, y);
      mismatches += std::memcmp(&e, &g, sizeof e) != 0;
      const std::int16_t fe = std::isfinite(e) ? static_cast<std::int16_t>(std::lround(e * 16)) : invalid_fixed_disparity;
      fixed_mismatches += fixed(x, y) != fe;
      valid += std::isfinite(e);
    }
  INFO(Window::width << "x" << Window::height << ", " << Paths << " paths, " << Levels << " levels, " << w << "x" << h
                     << " N = " << p.disparities);
  CHECK(mismatches == 0);
  CHECK(fixed_mismatches == 0);
  CHECK(valid > 0);
}

}  // namespace

TEST_CASE("coarse-to-fine cost upsampling equals the scalar reference", "[hierarchy]") {
  TRISTEREO_REQUIRE_CPU();
  reference::rng r(31);
  for (const auto& s : {size_case{1, 1, 1}, size_case{7, 3, 7}, size_case{33, 17, 33}, size_case{64, 9, 64}})
    for (int n : {1, 2, 15, 16, 17, 64, 129})
      for (bool paper : {false, true})
        for (bool bilinear : {false, true}) {
          const int cn = coarser_disparities(n), cw = coarser_size(s.w), ch = coarser_size(s.h);
          cost_volume<std::uint8_t> coarse, fine;
          REQUIRE(coarse.resize(cw, ch, cn, padded_disparities<std::uint8_t, A>(cn)).ok());
          REQUIRE(fine.resize(s.w, s.h, n, padded_disparities<std::uint8_t, A>(n)).ok());
          reference::volume rc{cw, ch, cn, std::vector<int>(static_cast<std::size_t>(cw) * ch * cn)};
          reference::volume rf{s.w, s.h, n, std::vector<int>(static_cast<std::size_t>(s.w) * s.h * n)};
          for (int y = 0; y < ch; ++y)
            for (int x = 0; x < cw; ++x)
              for (int d = 0; d < coarse.view().pixel_stride; ++d) {
                const int v = r.uniform(0, 124);
                coarse.view().at(x, y)[d] = static_cast<std::uint8_t>(v);
                if (d < cn) rc.at(x, y, d) = v;
              }
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x)
              for (int d = 0; d < n; ++d) {
                const int v = r.uniform(0, 62);
                fine.view().at(x, y)[d] = static_cast<std::uint8_t>(v);
                rf.at(x, y, d) = v;
              }
          std::vector<std::uint8_t> scratch(upsampling_scratch_bytes(coarse.view().pixel_stride) + 64);
          const upsampling mode{paper ? disparity_interpolation::paper : disparity_interpolation::unbiased,
                                bilinear ? spatial_interpolation::bilinear : spatial_interpolation::nearest};
          REQUIRE(add_upsampled<A>(coarse, fine.view(), mode, scratch.data()).ok());
          reference::add_upsampled(rc, rf, paper, bilinear);
          long mismatches = 0;
          for (int y = 0; y < s.h; ++y)
            for (int x = 0; x < s.w; ++x)
              for (int d = 0; d < n; ++d) mismatches += fine.view().at(x, y)[d] != rf.at(x, y, d);
          INFO(s.w << "x" << s.h << " N = " << n << (paper ? " paper" : " unbiased") << (bilinear ? " bilinear" : " nearest"));
          CHECK(mismatches == 0);
        }
}

TEST_CASE("box pyramid equals the scalar reference", "[hierarchy]") {
  for (const auto& s : sizes) {
    std::vector<std::uint8_t> storage;
    const auto img = reference::random_image(storage, s.w, s.h, s.stride, 5);
    image<std::uint8_t> coarse(coarser_size(s.w), coarser_size(s.h));
    REQUIRE(downsample_box(img, coarse.view()).ok());
    const auto expected = reference::downsample(reference::to_grey(img));
    long mismatches = 0;
    for (int y = 0; y < coarse.height(); ++y)
      for (int x = 0; x < coarse.width(); ++x) mismatches += coarse(x, y) != expected.at(x, y);
    CHECK(mismatches == 0);
  }
}

TEST_CASE("binocular pipeline equals the composed scalar references", "[pipeline]") {
  TRISTEREO_REQUIRE_CPU();
  // compact sums (the default: saturating byte paths, averaged forward sums) and exact ones
  for (bool exact : {false, true}) {
    INFO((exact ? "exact" : "compact") << " sums");
    matcher_parameters p;
    p.exact_sums = exact;
    p.disparities = 16;
    check_pipeline<census_9x7, 8, 1>(61, 29, 64, p, 1);
    check_pipeline<census_9x7, 8, 3>(61, 29, 64, p, 11);
    p.disparities = 1;
    check_pipeline<census_5x5, 4, 1>(7, 3, 7, p, 2);
    check_pipeline<census_5x5, 4, 3>(7, 3, 7, p, 12);
    p.disparities = 17;
    p.penalties = {7, 90, 16};
    p.uniqueness = 0.1f;
    p.lr_tolerance = 1;
    check_pipeline<census_7x7, 8, 2>(83, 21, 90, p, 3);
    p.upsample = {disparity_interpolation::paper, spatial_interpolation::bilinear};
    p.level_weights[1] = 2;
    check_pipeline<census_7x7, 8, 2>(83, 21, 90, p, 13);
    p.disparities = 33;
    p.subpixel = false;
    p.lr_tolerance = 0;
    p.upsample = {disparity_interpolation::unbiased, spatial_interpolation::bilinear};
    p.level_weights[0] = 2;
    p.level_weights[1] = 1;
    check_pipeline<census_9x7, 4, 3>(120, 17, 128, p, 4);
    // the sweep's pixel loops with the vector count fixed at compile time (1, 2 and 4 vectors
    // a pixel, depending on the arch) and the general one
    p = matcher_parameters{};
    p.exact_sums = exact;
    for (int n : {100, 200}) {
      p.disparities = n;
      check_pipeline<census_9x7, 8, 1>(230, 6, 256, p, 5 + static_cast<std::uint64_t>(n));
    }
  }
}
