// The tool's run-time choice among the compile-time pipelines, and the match options that
// `match`, `eval` and `demo` share.
#pragma once

#include <memory>
#include <string>

#include <tristereo/core/image.hpp>
#include <tristereo/pipelines/binocular.hpp>
#include <tristereo/pipelines/polarized.hpp>
#include <tristereo/pipelines/trinocular.hpp>

#include "options.hpp"

namespace tristereo {
namespace tool {

struct match_config {
  std::string census = "9x7";  // 5x5, 7x7 or 9x7
  int paths = 8;               // 4 or 8
  int scales = 1;              // pyramid levels (the paper's hierarchy), 1 to 3; see README
  int threads = 1;
  int cameras = 2;  // 2: binocular, 3: trinocular (base, right, top)
  // the polarization camera as base (--polar-raw): mosaic format, and whether to plane-fill
  mosaic_format mosaic{};
  bool fill_planes = true;
  float dolp_threshold = polarized_parameters{}.specular.dolp_threshold;
  int cleanup_radius = polarized_parameters{}.specular.cleanup_radius;
  int span_gap = polarized_parameters{}.specular.max_span_gap;          // 0: no span fill
  int reflection_reach = polarized_parameters{}.fill.reflection_reach;  // 0: no reflections step
  matcher_parameters parameters = default_parameters(64);

  // The defaults of the tool; see README ("Choosing parameters") for how they were measured.
  static matcher_parameters default_parameters(int disparities);
};

// Declares the options every matching command accepts (besides its own); -d is required when
// require_disparities (else its default is the scene's).
void add_match_options(arguments& args, bool require_disparities);
// The polarization options that match and eval share (--polar-pattern ... --no-plane-fill).
void add_polar_options(arguments& args);
// Reads them from parsed arguments; -d is required when require_disparities.
bool read_match_config(const arguments& args, bool require_disparities, match_config& config,
                       std::string& error);
// The checks of the library that a user fixes with a flag, said with the numbers and the flag:
// -d against the image width, --p2 against --p1, 16-bit path sums and --exact-sums.
bool check_match_config(const match_config& config, int width, std::string& error);

// A pipeline chosen at run time.
class any_matcher {
 public:
  virtual ~any_matcher() = default;
  // top: the third camera's image for a trinocular matcher (ignored by a binocular one)
  virtual status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                         image_view<const std::uint8_t> top, image_view<float> disparity) = 0;
  // the same, with the optional outputs (confidence, the right view: parameters.hpp)
  virtual status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                         image_view<const std::uint8_t> top, image_view<float> disparity,
                         const matcher_outputs& more) = 0;
  virtual const matcher_timing& timing() const = 0;
  virtual std::size_t memory_bytes() const = 0;
};

// Builds the pipeline for this size; on failure returns null and sets error.
std::unique_ptr<any_matcher> make_matcher(const match_config& config, int width, int height,
                                          status& error);

// A polarization-aware pipeline chosen at run time (base = the micropolarizer mosaic).
class any_polarized {
 public:
  virtual ~any_polarized() = default;
  virtual status compute(image_view<const std::uint16_t> raw, image_view<const std::uint8_t> right,
                         image_view<const std::uint8_t> top, image_view<float> disparity) = 0;
  virtual image_view<const float> dolp() const = 0;
  virtual image_view<const std::uint8_t> intensity() const = 0;
  virtual image_view<const std::uint8_t> filled() const = 0;
  virtual int regions() const = 0;
  virtual int filled_regions() const = 0;
  virtual const polarized_timing& timing() const = 0;
};
std::unique_ptr<any_polarized> make_polarized(const match_config& config, int raw_width,
                                              int raw_height, status& error);
// Semantic wire triangulation merged into a dense result (base, right, top: the matched images;
// probabilities: optional 8-bit maps per image). Returns the wire-flag image's count of pixels.
status apply_wires(const match_config& config, image_view<const std::uint8_t> base,
                   image_view<const std::uint8_t> right, image_view<const std::uint8_t> top,
                   const image_view<const std::uint8_t> (&probabilities)[3],
                   image_view<float> disparity, long& wire_pixels);

// --polar-pattern / --polar-bits / --no-plane-fill / --dolp-threshold (bits: 0 = from the file)
// (declared by add_polar_options)
bool read_polar_config(const arguments& args, match_config& config, std::string& error);

}  // namespace tool
}  // namespace tristereo
