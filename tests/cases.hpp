// What the per-arch test files share besides the arch (they compile as one translation unit per
// arch, see tests/CMakeLists.txt): the shape of an image size to test at, and pi.
#pragma once

#include <cstddef>

struct size_case {
  int w, h;
  std::ptrdiff_t stride;
};

inline constexpr double pi = 3.14159265358979323846;
