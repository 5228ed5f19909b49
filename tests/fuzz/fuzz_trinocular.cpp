// libFuzzer harness: trinocular<Census, sgm<Paths>, levels<Levels>> (every combination) with
// fuzzed sizes, strides, disparity ranges, weighting, vertical baseline ratios, parameters,
// memory blocks, executors and pixels. The checks are those of fuzz_binocular, plus: the
// structure-tensor weights lie in [0, 64].
#include "fuzz_common.hpp"

namespace {

using namespace tristereo;

template <class Census, int Paths, int Levels>
void run(fuzz::input& in) {
  using matcher = trinocular<Census, sgm<Paths>, levels<Levels>>;
  const int w = in.range(-1, 64), h = in.range(-1, 48);
  const matcher_parameters p =
      fuzz::make_parameters(in, w < h ? w : h, Paths, Census::max_cost, Levels);
  const std::size_t need = matcher::required_bytes(w, h, p);
  const matcher probe(w, h, p);
  FUZZ_CHECK(probe.state().ok() == (need > 0));
  FUZZ_CHECK(probe.state().message() != nullptr);

  fuzz::block memory;
  std::unique_ptr<matcher> m;
  errc expected = probe.state().code();
  switch (need > 0 ? in.byte() % 6 : 5) {
    case 0:
      memory.make(need, 0);
      m.reset(new matcher(w, h, p, memory.data, need));
      break;
    case 1: {
      const std::size_t less = need - 1 - static_cast<std::size_t>(in.range(0, 200)) % need;
      memory.make(less, 0);
      m.reset(new matcher(w, h, p, memory.data, less));
      expected = errc::out_of_memory;
      break;
    }
    case 2:
      memory.make(need, static_cast<std::size_t>(in.range(1, 63)));
      m.reset(new matcher(w, h, p, memory.data, need));
      expected = errc::bad_parameter;
      break;
    default:
      m.reset(new matcher(w, h, p));
      break;
  }
  FUZZ_CHECK(m->state().code() == expected);
  fuzz::note("construct", m->state());

  fuzz::buffer_image<std::uint8_t> base, right, top;
  fuzz::buffer_image<float> out;
  fuzz::make_image(in, base, w, h);
  fuzz::make_image(in, right, w, h);
  fuzz::make_image(in, top, w, h);
  fuzz::make_image(in, out, w, h);
  fuzz::fill_pixels(in, base, 255);
  fuzz::fill_partner(in, right, base, 255, false);
  fuzz::fill_partner(in, top, base, 255, true);
  const bool fit = fuzz::fits(base, w, h) && fuzz::fits(right, w, h) && fuzz::fits(top, w, h) &&
                   fuzz::fits(out, w, h);
  const status s = m->compute(base.cview(), right.cview(), top.cview(), out.view);
  FUZZ_CHECK(s.message() != nullptr);
  fuzz::note("compute", s);
  if (!m->state()) {
    FUZZ_CHECK(s.code() == errc::not_initialized);
    return;
  }
  FUZZ_CHECK(s.ok() == fit);
  if (!s) return;
  fuzz::check_disparities(out.cview(), p.disparities, p.subpixel);
  const image_view<const std::uint8_t> weights = m->weights();
  FUZZ_CHECK(weights.width == w && weights.height == h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) FUZZ_CHECK(weights(x, y) <= weight_one);

  fuzz::buffer_image<float> again;
  again.make(w, h, w, false);
  const int threads = in.flag() ? 1 : in.range(2, 4);  // (pools are slow where cores are few)
  const status t =
      threads == 1
          ? m->compute(base.cview(), right.cview(), top.cview(), again.view, serial_executor{})
          : m->compute(base.cview(), right.cview(), top.cview(), again.view, fuzz::pool(threads));
  FUZZ_CHECK(t.ok());
  FUZZ_CHECK(fuzz::same_pixels(out.cview(), again.cview()));

  fuzz::buffer_image<std::int16_t> fixed;
  fixed.make(w, h, fuzz::pick_stride(in, w), false);
  const status f = m->compute(base.cview(), right.cview(), top.cview(), fixed.view);
  FUZZ_CHECK(f.ok() == fixed.valid);
  if (f) fuzz::check_fixed(out.cview(), fixed.cview());
}

using runner = void (*)(fuzz::input&);
const runner runners[] = {
    &run<census_5x5, 4, 1>, &run<census_5x5, 4, 2>, &run<census_5x5, 4, 3>, &run<census_5x5, 8, 1>,
    &run<census_5x5, 8, 2>, &run<census_5x5, 8, 3>, &run<census_7x7, 4, 1>, &run<census_7x7, 4, 2>,
    &run<census_7x7, 4, 3>, &run<census_7x7, 8, 1>, &run<census_7x7, 8, 2>, &run<census_7x7, 8, 3>,
    &run<census_9x7, 4, 1>, &run<census_9x7, 4, 2>, &run<census_9x7, 4, 3>, &run<census_9x7, 8, 1>,
    &run<census_9x7, 8, 2>, &run<census_9x7, 8, 3>,
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  fuzz::input in(data, size);
  runners[in.byte() % (sizeof runners / sizeof runners[0])](in);
  return 0;
}
