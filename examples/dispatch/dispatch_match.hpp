// The boundary between the baseline program and the per-arch translation units: plain types
// only, since each arch TU has tristereo types of its own (include/tristereo/core/config.hpp).
#pragma once

#include <cstddef>
#include <cstdint>

struct match_request {
  const std::uint8_t* left;
  const std::uint8_t* right;
  int width, height;
  std::ptrdiff_t stride;  // of both images, in pixels
  int disparities;
  float* disparity;  // width x height, row stride `stride`
};

// One entry point per arch (match_arch.cpp compiled once for each); 0 on success, else the
// tristereo::errc value.
int match_sse2(const match_request& r);
int match_sse4_2(const match_request& r);
int match_avx2(const match_request& r);
int match_avx512bw(const match_request& r);
