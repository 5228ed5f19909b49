// Compiled once per arch by tristereo_add_arch_objects (TRISTEREO_ARCH = xsimd::<arch>).
#include "dispatch_match.hpp"

#include <tristereo/pipelines/binocular.hpp>

#define TRISTEREO_PASTE2(a, b) a##b
#define TRISTEREO_PASTE(a, b) TRISTEREO_PASTE2(a, b)

int TRISTEREO_PASTE(match_, TRISTEREO_ARCH_NAME)(const match_request& r) {
  tristereo::matcher_parameters p;
  p.disparities = r.disparities;
  tristereo::binocular<tristereo::census_9x7, tristereo::sgm<8>, tristereo::levels<1>,
                       TRISTEREO_ARCH>
      m(r.width, r.height, p);
  if (!m.state()) return static_cast<int>(m.state().code());
  const tristereo::status s =
      m.compute(tristereo::image_view<const std::uint8_t>(r.left, r.width, r.height, r.stride),
                tristereo::image_view<const std::uint8_t>(r.right, r.width, r.height, r.stride),
                tristereo::image_view<float>(r.disparity, r.width, r.height, r.stride));
  return static_cast<int>(s.code());
}
