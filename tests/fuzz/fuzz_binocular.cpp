// libFuzzer harness: binocular<Census, sgm<Paths>, levels<Levels>> (every combination) with
// fuzzed sizes, strides, disparity ranges, parameters, memory blocks, executors and pixels.
// Construction either succeeds or reports a status (matching validate() and required_bytes());
// compute() either succeeds or reports a status, exactly when an image does not fit; a result
// holds +inf or disparities in [-0.5, N - 0.5], is the same on a thread pool, and its fixed-point
// form agrees with it.
#include "fuzz_common.hpp"

namespace {

using namespace tristereo;

template <class Census, int Paths, int Levels>
void run(fuzz::input& in) {
  using matcher = binocular<Census, sgm<Paths>, levels<Levels>>;
  const int w = in.range(-1, 72), h = in.range(-1, 40);
  const matcher_parameters p = fuzz::make_parameters(in, w, Paths, Census::max_cost, Levels);
  const status valid = matcher::validate(w, h, p);
  const std::size_t need = matcher::required_bytes(w, h, p);
  FUZZ_CHECK(valid.ok() == (need > 0));
  FUZZ_CHECK(valid.message() != nullptr);

  // on the heap, or in caller memory: exactly enough, too little, or misaligned
  fuzz::block memory;
  std::unique_ptr<matcher> m;
  errc expected = valid.code();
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

  fuzz::buffer_image<std::uint8_t> left, right;
  fuzz::buffer_image<float> out;
  fuzz::make_image(in, left, w, h);
  fuzz::make_image(in, right, w, h);
  fuzz::make_image(in, out, w, h);
  fuzz::fill_pixels(in, left, 255);
  fuzz::fill_partner(in, right, left, 255, false);
  const bool fit = fuzz::fits(left, w, h) && fuzz::fits(right, w, h) && fuzz::fits(out, w, h);
  const status s = m->compute(left.cview(), right.cview(), out.view);
  FUZZ_CHECK(s.message() != nullptr);
  fuzz::note("compute", s);
  if (!m->state()) {
    FUZZ_CHECK(s.code() == errc::not_initialized);
    return;
  }
  FUZZ_CHECK(s.ok() == fit);
  if (!s) return;
  fuzz::check_disparities(out.cview(), p.disparities, p.subpixel);

  // bit-identical on another executor
  fuzz::buffer_image<float> again;
  again.make(w, h, w, false);
  const int threads = in.flag() ? 1 : in.range(2, 4);  // (pools are slow where cores are few)
  const status t = threads == 1
                       ? m->compute(left.cview(), right.cview(), again.view, serial_executor{})
                       : m->compute(left.cview(), right.cview(), again.view, fuzz::pool(threads));
  FUZZ_CHECK(t.ok());
  FUZZ_CHECK(fuzz::same_pixels(out.cview(), again.cview()));

  // the fixed-point output
  fuzz::buffer_image<std::int16_t> fixed;
  fixed.make(w, h, fuzz::pick_stride(in, w), false);
  const status f = m->compute(left.cview(), right.cview(), fixed.view);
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
