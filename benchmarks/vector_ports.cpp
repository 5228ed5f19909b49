// What this CPU's AVX-512 units give per second, for the back-of-envelope limits of the
// README's stage table: independent 512-bit byte ops of the kinds the stages use (12 chains, so
// that latency does not bind) and 512-bit loads from L1, as rates rather than per cycle: a VM
// does not tell its clock. Medians of 7 rounds.
// Not a test and not Google Benchmark: a dozen instructions in a loop, nothing to compare.
#include <immintrin.h>

#include <chrono>
#include <cstdio>
#include <vector>

#include "median.hpp"

namespace {

#define TRISTEREO_AVX512 __attribute__((target("avx512f,avx512bw,avx512bitalg")))

double now_ns() {
  return std::chrono::duration<double, std::nano>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

#define TRISTEREO_12(X) X(0) X(1) X(2) X(3) X(4) X(5) X(6) X(7) X(8) X(9) X(10) X(11)

// G ops per second of `op` on 12 independent registers (the empty asm keeps each in a register
// and each op in the loop).
template <class Op>
TRISTEREO_AVX512 double ops_per_ns(Op op, long rounds) {
#define TRISTEREO_DECL(k) __m512i v##k = _mm512_set1_epi8(k);
  TRISTEREO_12(TRISTEREO_DECL)
  const double t0 = now_ns();
  for (long i = 0; i < rounds; ++i) {
#define TRISTEREO_STEP(k) \
  v##k = op(v##k);        \
  asm volatile("" : "+v"(v##k));
    TRISTEREO_12(TRISTEREO_STEP)
  }
  const double t1 = now_ns();
#define TRISTEREO_SINK(k) asm volatile("" ::"v"(v##k));
  TRISTEREO_12(TRISTEREO_SINK)
  return 12.0 * rounds / (t1 - t0);
}

alignas(64) unsigned char l1_block[16 * 1024];

TRISTEREO_AVX512 double loads_per_ns(long rounds) {
#define TRISTEREO_ACC(k) __m512i s##k = _mm512_setzero_si512();
  TRISTEREO_12(TRISTEREO_ACC)
  constexpr int per_pass = sizeof(l1_block) / (12 * 64);
  const double t0 = now_ns();
  for (long i = 0; i < rounds; ++i)
    for (int j = 0; j < per_pass; ++j) {
      const unsigned char* p = l1_block + j * 12 * 64;
#define TRISTEREO_LOAD(k) s##k = _mm512_xor_si512(s##k, _mm512_load_si512(p + 64 * (k)));
      TRISTEREO_12(TRISTEREO_LOAD)
    }
  const double t1 = now_ns();
#define TRISTEREO_SINK_S(k) asm volatile("" ::"v"(s##k));
  TRISTEREO_12(TRISTEREO_SINK_S)
  return 12.0 * per_pass * rounds / (t1 - t0);
}

template <class F>
double median_of_7(F f) {
  std::vector<double> r;
  for (int i = 0; i < 7; ++i) r.push_back(f());
  return bench::median(r);
}

// The ops, as types (a lambda would not inherit the target attribute).
struct add_op {
  TRISTEREO_AVX512 __m512i operator()(__m512i v) const {
    return _mm512_add_epi8(v, _mm512_set1_epi8(3));
  }
};
struct min_op {
  TRISTEREO_AVX512 __m512i operator()(__m512i v) const {
    return _mm512_min_epu8(v, _mm512_set1_epi8(3));
  }
};
struct xor_op {
  TRISTEREO_AVX512 __m512i operator()(__m512i v) const {
    return _mm512_xor_si512(v, _mm512_set1_epi8(3));
  }
};
struct adds_op {
  TRISTEREO_AVX512 __m512i operator()(__m512i v) const {
    return _mm512_adds_epu8(v, _mm512_set1_epi8(3));
  }
};
struct popcnt_op {
  TRISTEREO_AVX512 __m512i operator()(__m512i v) const { return _mm512_popcnt_epi8(v); }
};

int run() {
  const long n = 20'000'000;
  struct row {
    const char* what;
    double g;
  };
  const row rows[] = {
      {"vpaddb (add)", median_of_7([&] { return ops_per_ns(add_op{}, n); })},
      {"vpminub (min)", median_of_7([&] { return ops_per_ns(min_op{}, n); })},
      {"vpxorq (xor)", median_of_7([&] { return ops_per_ns(xor_op{}, n); })},
      {"vpaddusb (saturating add)", median_of_7([&] { return ops_per_ns(adds_op{}, n); })},
      {"vpopcntb (popcount)", median_of_7([&] { return ops_per_ns(popcnt_op{}, n); })},
      {"vmovdqa64 load from L1", median_of_7([&] { return loads_per_ns(n / 20); })},
  };
  for (const row& r : rows) std::printf("%-28s %6.2f G/s\n", r.what, r.g);
  return 0;
}

}  // namespace

int main() {
  if (!__builtin_cpu_supports("avx512bw") || !__builtin_cpu_supports("avx512bitalg")) {
    std::fprintf(
        stderr, "tristereo_vector_ports: this CPU lacks AVX-512BW or BITALG; nothing to measure\n");
    return 1;
  }
  return run();
}
