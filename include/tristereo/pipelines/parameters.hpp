// The public parameters of the SGM pipelines (binocular, trinocular, polarized): the
// compile-time tags that shape a matcher, the runtime parameters it checks once at
// construction and the timing of its last compute() (the disparity encodings of its output are
// in stages/disparity_encoding.hpp).
#pragma once

#include "../core/config.hpp"

#include <cstdint>
#include <type_traits>

#include "../core/image.hpp"

#include "../stages/cost_upsampling.hpp"     // upsampling
#include "../stages/disparity_encoding.hpp"  // invalid_disparity, invalid_fixed_disparity
#include "../stages/path_aggregation.hpp"    // sgm_penalties
#include "../stages/trinocular_weights.hpp"  // trinocular_weighting
#include "../stages/wavefront.hpp"           // strip_borders
#include "stereo_pair.hpp"                   // hierarchy_parameters

TRISTEREO_NAMESPACE_BEGIN

// Aggregation tag: semi-global matching over 4 or 8 paths.
template <int Paths>
struct sgm {
  static_assert(Paths == 4 || Paths == 8, "SGM aggregates 4 or 8 paths");
  static constexpr int paths = Paths;
};

// Hierarchy tag: the number of pyramid levels whose costs are summed (1 = no hierarchy).
template <int Levels>
struct levels {
  static_assert(Levels >= 1 && Levels <= 3, "1 to 3 pyramid levels");
  static constexpr int count = Levels;
};

struct matcher_parameters {
  int disparities = 64;  // N: disparities min_disparity .. min_disparity + N - 1 are searched
  // the smallest disparity searched (OpenCV's minDisparity, libSGM's min_disp): negative for
  // converging cameras; with L pyramid levels a multiple of 2^(L - 1). Fixed-point outputs mark
  // invalid pixels with invalid_fixed_disparity_for(min_disparity).
  int min_disparity = 0;
  sgm_penalties penalties{};  // P1, P2 and the adaptive P2 scale
  float uniqueness = 0.0f;    // in [0, 1): see is_unique()
  int lr_tolerance = -1;      // left-right check tolerance in pixels; < 0 turns it off
  bool subpixel = true;       // parabola fit; false gives integer disparities
  // speckle filter after selection (stages/speckle_filter.hpp; OpenCV's speckleWindowSize and
  // speckleRange): 4-connected regions of at most speckle_size pixels whose neighbours differ
  // by at most speckle_range px become invalid. speckle_size 0 (the default) turns it off.
  int speckle_size = 0;        // pixels, >= 0
  float speckle_range = 2.0f;  // px, >= 0
  upsampling upsample{};       // hierarchy: disparity and spatial interpolation
  // hierarchy: the weight of each level's own costs (full resolution first; unused levels are
  // ignored) in w0 C0 + up(w1 C1 + up(w2 C2)); the sum must fit a byte: census bits x
  // (sum of the used weights) <= 255, and w0 >= 1
  std::uint8_t level_weights[3] = {1, 1, 1};
  // trinocular only: how the two pairs' costs are combined, the vertical baseline over the
  // horizontal one (the top camera's disparity is ratio x d), and the regularization e of the
  // structure-tensor weights per window pixel (trinocular_weights.hpp)
  trinocular_weighting weighting = trinocular_weighting::structure_tensor;
  float vertical_ratio = 1.0f;
  std::uint16_t weight_regularization = 256;
  // the most threads compute() will use (the row state is sized for them); an executor with
  // fewer uses fewer, one with more is held to this
  int max_threads = 8;
  // SGM storage (path_aggregation.hpp): false keeps the forward path sums compact, a byte per
  // (pixel, disparity) cell, with saturating byte path costs (needs P2 < 255); true keeps them
  // exact in uint16, twice the memory, and the hierarchy's path costs in uint16
  bool exact_sums = false;
  // where the SGM sweeps' column strips meet when several threads run them: adaptive moves
  // them towards the thread the host holds back (the numbers are the same for every choice;
  // binocular only: the trinocular pipeline makes its vertical costs for fixed strips)
  strip_borders borders = strip_borders::adaptive;
  // compute() may also write the right image's disparity (matcher_outputs): with several
  // threads, selection then works on whole rows of S, as the left-right check does (a ring of
  // rows: more memory)
  bool right_view = false;

  hierarchy_parameters hierarchy() const noexcept {
    hierarchy_parameters h;
    h.upsample = upsample;
    for (int i = 0; i < 3; ++i) h.level_weights[i] = level_weights[i];
    return h;
  }
};

// What compute() can write beside the base image's disparity; an empty view is not written.
// confidence: per base pixel in [0, 1], the aggregated cost's margin (second - best) / second,
// the best non-adjacent disparity's cost against the best one's (1 where there is no other), 0
// where the disparity is invalid. right_disparity: the right image's disparity (+inf where
// invalid) from the same aggregated costs along their diagonal, D_R(xr) = argmin_d S(xr + d, d),
// with the uniqueness test, the sub-pixel fit and, with the left-right check, its mirror
// (|D_R(xr) - D_L(xr + D_R(xr))| within the tolerance); needs matcher_parameters::right_view.
// Both are the base image's size.
struct matcher_outputs {
  image_view<float> confidence{};
  image_view<float> right_disparity{};
};

namespace detail {
// The compute() overloads without matcher_outputs take any executor but those.
template <class Executor>
using not_outputs =
    std::enable_if_t<!std::is_same<std::decay_t<Executor>, matcher_outputs>::value, int>;
}  // namespace detail

// Milliseconds spent in each part of the last compute().
struct matcher_timing {
  double census = 0, hierarchy = 0, forward = 0, backward = 0, speckle = 0, total = 0;
};

TRISTEREO_NAMESPACE_END
