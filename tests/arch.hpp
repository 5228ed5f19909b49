// The arch a per-arch test program checks (TRISTEREO_TEST_ARCH, set by CMake), and the guard
// that skips its tests on a CPU that cannot run it (Catch2 v2 has no SKIP: WARN and return).
#pragma once

#include <tristereo/simd/compat.hpp>

#ifndef TRISTEREO_TEST_ARCH
#define TRISTEREO_TEST_ARCH tristereo::simd::default_arch
#endif

using test_arch = TRISTEREO_TEST_ARCH;

#define TRISTEREO_REQUIRE_CPU()                                              \
  do {                                                                       \
    if (!tristereo::simd::cpu_supports<test_arch>()) {                       \
      WARN("this CPU cannot run " << test_arch::name() << "; test skipped"); \
      return;                                                                \
    }                                                                        \
  } while (false)
