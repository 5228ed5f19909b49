// One binary for many CPUs: this file is compiled for the x86-64 baseline; the matcher is
// compiled once per arch (match_arch.cpp) and xsimd::dispatch picks the best one the CPU runs.
//   dispatch_example          matches a synthetic pair, prints the arch and checks the result
#include <cmath>
#include <cstdio>
#include <vector>

#include <xsimd/xsimd.hpp>

#include "dispatch_match.hpp"

namespace {

struct match_functor {
  int operator()(xsimd::avx512bw, const match_request& r) const { return match_avx512bw(r); }
  int operator()(xsimd::avx2, const match_request& r) const { return match_avx2(r); }
  int operator()(xsimd::sse4_2, const match_request& r) const { return match_sse4_2(r); }
  int operator()(xsimd::sse2, const match_request& r) const { return match_sse2(r); }
};

const char* best_arch_name() {
  const auto a = xsimd::available_architectures();
  if (a.best >= xsimd::avx512bw::version()) return "avx512bw";
  if (a.best >= xsimd::avx2::version()) return "avx2";
  if (a.best >= xsimd::sse4_2::version()) return "sse4.2";
  return "sse2";
}

}  // namespace

int main() {
  // a textured plane at disparity 7
  const int w = 160, h = 96, shift = 7;
  std::vector<std::uint8_t> left(static_cast<std::size_t>(w) * h), right(left.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      auto texture = [&](int u) {
        return static_cast<std::uint8_t>((u * 37 + y * 91 + (u * u * y) % 61) % 251);
      };
      left[static_cast<std::size_t>(y) * w + x] = texture(x);
      right[static_cast<std::size_t>(y) * w + x] = texture(x + shift);
    }
  std::vector<float> disparity(left.size());
  const match_request r{left.data(), right.data(), w, h, w, 32, disparity.data()};
  auto dispatched =
      xsimd::dispatch<xsimd::arch_list<xsimd::avx512bw, xsimd::avx2, xsimd::sse4_2, xsimd::sse2>>(
          match_functor{});
  const int error = dispatched(r);
  if (error != 0) {
    std::fprintf(stderr, "dispatch_example: matching failed (error %d)\n", error);
    return 1;
  }
  int right_answers = 0, counted = 0;
  for (int y = 5; y < h - 5; ++y)
    for (int x = 40; x < w - 5; ++x, ++counted)
      right_answers += std::fabs(disparity[static_cast<std::size_t>(y) * w + x] - shift) < 0.5f;
  std::printf("dispatch_example: ran the %s kernels; %d of %d pixels at disparity %d\n",
              best_arch_name(), right_answers, counted, shift);
  return right_answers > counted * 9 / 10 ? 0 : 1;
}
