// libFuzzer harness: polarized<Dense> over binocular and trinocular matchers, with 8- and 16-bit
// mosaics of fuzzed size, pattern, bit depth, demosaic mode, specular-region and plane-fill
// parameters, strides and pixels (some with a strongly polarized patch, so that regions are found
// and filled). Construction and compute() either succeed or report a status; compute() fails
// exactly when an image does not fit or a sample exceeds the bit depth. A result holds +inf, a
// dense disparity in [-0.5, N - 0.5] or a plane-filled one >= 0; DoLP lies in [0, 1]; labels
// are those of the regions; and all of it is the same on a thread pool.
#include "fuzz_common.hpp"

namespace {

using namespace tristereo;

mosaic_pattern make_pattern(fuzz::input& in) {
  mosaic_pattern m;
  if (in.byte() % 16 == 0) {  // anything, mostly invalid
    const int choices[] = {0, 45, 90, 135, 30, 180, -45};
    for (int& a : m.angles) a = choices[in.byte() % 7];
    return m;
  }
  int angles[4] = {0, 45, 90, 135};
  for (int i = 3; i > 0; --i) {  // a permutation
    const int j = in.range(0, i);
    const int t = angles[i];
    angles[i] = angles[j];
    angles[j] = t;
  }
  for (int i = 0; i < 4; ++i) m.angles[i] = angles[i];
  return m;
}

polarized_parameters make_parameters(fuzz::input& in, int width, int paths, int census_bits,
                                     int levels, bool eight_bit) {
  polarized_parameters p;
  p.matcher = fuzz::make_parameters(in, width, paths, census_bits, levels);
  p.mosaic.pattern = make_pattern(in);
  p.mosaic.bits = in.byte() % 8 == 0 ? in.range(6, 17) : (eight_bit ? 8 : in.range(8, 16));
  p.demosaic = static_cast<demosaic_mode>(in.byte() % 5 == 0 ? 2 : in.byte() % 2);
  specular_parameters& s = p.specular;
  if (in.byte() % 2) {
    s.dolp_threshold = in.any_float({0.1f, 0.25f, 0.01f, 1.0f, 0.0f, -1.0f, fuzz::nan, 1.5f});
    s.cleanup_radius = in.byte() % 8 == 0 ? in.range(-1, 17) : in.range(0, 2);
    s.min_area = in.byte() % 8 == 0 ? in.range(-1, 5000) : in.range(1, 40);
    s.neighbours = static_cast<connectivity>(in.byte() % 8 == 0 ? in.byte() : (in.flag() ? 4 : 8));
    s.fill_spans = in.flag();
    s.max_span_gap = in.byte() % 8 == 0 ? in.range(-1, 70000) : in.range(1, 64);
    s.span_min_dolp = in.any_float({0.03f, 0.0f, 1.0f, -0.1f, fuzz::nan, 0.5f});
  }
  plane_fill_parameters& f = p.fill;
  if (in.byte() % 2) {
    f.ring_width = in.byte() % 8 == 0 ? in.range(0, 33) : in.range(1, 4);
    f.ring_max_dolp = in.any_float({0.15f, 0.5f, 1.0f, 0.0f, fuzz::nan});
    f.min_ring_pixels = in.range(2, 40);
    f.min_ring_per_perimeter = in.any_float({0.5f, 0.0f, 2.0f, -1.0f, fuzz::nan});
    f.max_ring_points = in.byte() % 8 == 0 ? in.range(2, 9000) : in.range(3, 64);
    f.min_inlier_share = in.any_float({0.5f, 0.0f, 1.0f, 1.1f, fuzz::nan});
    f.max_rms = in.any_float({0.5f, 0.0f, 100.0f, -1.0f, fuzz::nan});
    const int iterations[] = {0, -1, 1000001};
    f.ransac.iterations = in.byte() % 16 == 0 ? iterations[in.byte() % 3] : in.range(1, 48);
    f.ransac.inlier_threshold = in.any_float({1.0f, 0.25f, 0.0f, -1.0f, fuzz::nan, 1e30f});
    f.ransac.min_spread = in.any_float({2.0f, 0.0f, -1.0f, fuzz::nan, 1e6f});
    f.ransac.seed = in.u64();
    f.keep_in_front = in.any_float({1.0f, -1.0f, 0.0f, 100.0f, fuzz::nan, fuzz::inf});
    f.reflection_reach = in.byte() % 8 == 0 ? in.range(-1, 5000) : in.range(0, 32);
    f.reflection_margin = in.any_float({2.0f, 0.5f, 0.0f, -1.0f, fuzz::nan, fuzz::inf});
    f.reflection_support = in.any_float({0.6f, 0.0f, 1.0f, 1.5f, fuzz::nan});
  }
  p.fill_planes = in.byte() % 4 != 0;
  return p;
}

// A mosaic: fuzz_common's patterns, or a texture with a rectangle behind which the 0-degree
// filter sees much more than the 90-degree one (a high DoLP there).
template <class T>
void fill_mosaic(fuzz::input& in, fuzz::buffer_image<T>& raw, const mosaic_pattern& pattern,
                 unsigned max_value) {
  const auto& v = raw.view;
  if (in.byte() % 2 || !raw.valid) {
    fuzz::fill_pixels(in, raw, max_value);
    return;
  }
  const int x0 = in.range(0, v.width), x1 = in.range(0, v.width), y0 = in.range(0, v.height),
            y1 = in.range(0, v.height);
  for (int y = 0; y < v.height; ++y)
    for (int x = 0; x < v.width; ++x) {
      const unsigned texture =
          static_cast<unsigned>(((x / 2) * 37 + (y / 2) * 91 + ((x / 2) * (x / 2) * (y / 2)) % 61) %
                                97) +
          40;
      unsigned value = texture * max_value / 160;
      if (x >= x0 && x < x1 && y >= y0 && y < y1) {
        const int angle = pattern.angles[(y % 2) * 2 + x % 2];
        value = angle == 0 ? value * 3 / 2 : (angle == 90 ? value / 4 : value);
      }
      raw.data[static_cast<std::ptrdiff_t>(y) * v.stride + x] =
          static_cast<T>(value > max_value ? max_value : value);
    }
}

template <class T>
bool samples_within(const fuzz::buffer_image<T>& raw, int bits) {
  for (int y = 0; y < raw.view.height; ++y)
    for (int x = 0; x < raw.view.width; ++x)
      if (bits < 16 && (static_cast<unsigned>(raw.view(x, y)) >> bits) != 0) return false;
  return true;
}

template <class Dense, class T>
void run(fuzz::input& in) {
  constexpr bool eight_bit = sizeof(T) == 1;
  // even sizes, mostly (a mosaic is whole 2x2 superpixels)
  const bool odd = in.byte() % 16 == 0;
  const int rw = 2 * in.range(0, 40) - (odd ? in.range(0, 1) : 0),
            rh = 2 * in.range(0, 28) - (odd ? in.range(0, 1) : 0);
  const polarized_parameters p = make_parameters(in, rw, Dense::paths, Dense::census_type::max_cost,
                                                 Dense::level_count, eight_bit);
  polarized<Dense> m(rw, rh, p);
  FUZZ_CHECK(m.state().message() != nullptr);
  fuzz::note("construct", m.state());
  const int w = m.width(), h = m.height();

  fuzz::buffer_image<T> raw;
  fuzz::buffer_image<std::uint8_t> right, top;
  fuzz::buffer_image<float> out;
  fuzz::make_image(in, raw, rw, rh);
  fuzz::make_image(in, right, w, h);
  fuzz::make_image(in, top, w, h);
  fuzz::make_image(in, out, w, h);
  const int bits = p.mosaic.bits >= 8 && p.mosaic.bits <= 16 ? p.mosaic.bits : 12;
  const unsigned max_value = in.byte() % 8 == 0 ? (eight_bit ? 255u : 65535u) : (1u << bits) - 1u;
  fill_mosaic(in, raw, p.mosaic.pattern, max_value);
  fuzz::fill_pixels(in, right, 255);
  fuzz::fill_pixels(in, top, 255);

  status s;
  if constexpr (Dense::cameras == 3)
    s = m.compute(raw.cview(), right.cview(), top.cview(), out.view);
  else
    s = m.compute(raw.cview(), right.cview(), out.view);
  FUZZ_CHECK(s.message() != nullptr);
  fuzz::note("compute", s);
  if (!m.state()) {
    FUZZ_CHECK(s.code() == errc::not_initialized);
    return;
  }
  const bool fit = fuzz::fits(raw, rw, rh) && fuzz::fits(right, w, h) &&
                   (Dense::cameras == 2 || fuzz::fits(top, w, h)) && fuzz::fits(out, w, h) &&
                   (!eight_bit || p.mosaic.bits == 8) && samples_within(raw, p.mosaic.bits);
  FUZZ_CHECK(s.ok() == fit);
  if (!s) return;

  const int n = p.matcher.disparities;
  const image_view<const std::uint8_t> filled = m.filled();
  const image_view<const float> dolp = m.dolp();
  const image_view<const std::int32_t> labels = m.labels();
  long outside = 0;  // filled pixels of no region: the reflections step's
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const float d = out.view(x, y);
      FUZZ_CHECK(filled(x, y) == 0 || filled(x, y) == 255);
      if (filled(x, y) == 255) {
        FUZZ_CHECK(p.fill_planes && std::isfinite(d) && d >= 0.0f &&
                   (labels(x, y) > 0 || p.fill.reflection_reach > 0));
        outside += labels(x, y) == 0;
      } else if (d != fuzz::inf) {
        FUZZ_CHECK(std::isfinite(d) && d >= -0.5f && d <= static_cast<float>(n) - 0.5f);
      }
      FUZZ_CHECK(dolp(x, y) >= 0.0f && dolp(x, y) <= 1.0f);
      FUZZ_CHECK(labels(x, y) >= 0 && labels(x, y) <= m.region_count());
    }
  long reflections = 0;
  for (int i = 0; i < m.region_count(); ++i) {
    FUZZ_CHECK(m.regions()[i].label == i + 1);
    if (p.fill_planes) FUZZ_CHECK(m.fill_results()[i].label == i + 1);
    if (p.fill_planes) reflections += m.fill_results()[i].reflection_pixels;
  }
  FUZZ_CHECK(outside == reflections);

  // the same on a thread pool
  fuzz::buffer_image<float> again;
  again.make(w, h, w, false);
  fuzz::buffer_image<float> first_dolp;
  first_dolp.make(w, h, w, false);
  for (int y = 0; y < h; ++y)
    std::memcpy(first_dolp.view.row(y), dolp.row(y), sizeof(float) * static_cast<std::size_t>(w));
  const int threads = in.range(2, 4);
  status t;
  if constexpr (Dense::cameras == 3)
    t = m.compute(raw.cview(), right.cview(), top.cview(), again.view, fuzz::pool(threads));
  else
    t = m.compute(raw.cview(), right.cview(), again.view, fuzz::pool(threads));
  FUZZ_CHECK(t.ok());
  FUZZ_CHECK(fuzz::same_pixels(out.cview(), again.cview()));
  FUZZ_CHECK(fuzz::same_pixels(first_dolp.cview(), m.dolp()));
}

using bin1 = binocular<census_9x7, sgm<8>, levels<1>>;
using bin3 = binocular<census_5x5, sgm<4>, levels<3>>;
using tri1 = trinocular<census_9x7, sgm<8>, levels<1>>;
using tri2 = trinocular<census_7x7, sgm<4>, levels<2>>;

using runner = void (*)(fuzz::input&);
const runner runners[] = {
    &run<bin1, std::uint16_t>, &run<bin1, std::uint8_t>,  &run<bin3, std::uint16_t>,
    &run<bin3, std::uint8_t>,  &run<tri1, std::uint16_t>, &run<tri1, std::uint8_t>,
    &run<tri2, std::uint16_t>, &run<tri2, std::uint8_t>,
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  runners[in.byte() % (sizeof runners / sizeof runners[0])](in);
  return 0;
}
