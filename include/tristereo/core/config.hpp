// Library-wide configuration.
//
// TRISTEREO_ARCH_NAMESPACE: when defined (tristereo_add_arch_objects defines it for every
// per-arch translation unit), all of tristereo lives in an inline namespace of that name. The
// inline functions compiled with one arch's flags then have names of their own, so the linker
// cannot merge an AVX-512 copy into the baseline code of another translation unit (xsimd issue
// #633). Code inside a translation unit still writes tristereo::... as usual.
#pragma once

#ifdef TRISTEREO_ARCH_NAMESPACE
#define TRISTEREO_NAMESPACE_BEGIN \
  namespace tristereo {           \
  inline namespace TRISTEREO_ARCH_NAMESPACE {
#define TRISTEREO_NAMESPACE_END \
  }                             \
  }
#else
#define TRISTEREO_NAMESPACE_BEGIN namespace tristereo {
#define TRISTEREO_NAMESPACE_END }
#endif
