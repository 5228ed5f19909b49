#include "matcher.hpp"
#include "matcher_pipelines.hpp"

#include <cstdio>
#include <string>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/wires/wire_triangulation.hpp>

namespace tristereo {
namespace tool {

matcher_parameters match_config::default_parameters(int disparities) {
  matcher_parameters p;
  p.disparities = disparities;
  p.penalties = sgm_penalties{};  // P1 24, P2 160, adaptive scale 32
  p.uniqueness = 0.0f;
  p.lr_tolerance = -1;
  p.subpixel = true;
  return p;
}

void add_match_options(arguments& a, bool require_disparities) {
  const match_config c;
  const matcher_parameters p = match_config::default_parameters(64);
  a.add_int("-d", 1, 4096,
            std::string("number of disparities searched (M to M+N-1, M: --min-disparity), at most "
                        "the image width") +
                (require_disparities ? "; required" : ""),
            require_disparities ? "" : "the scene's num_disparities");
  a.add_int("--min-disparity", -4095, 4095,
            "smallest disparity searched (negative: converging cameras); with --scales S a "
            "multiple of 2^(S-1)",
            std::to_string(p.min_disparity));
  a.add_choice("--census", {"5x5", "7x7", "9x7"}, "census window", c.census);
  a.add_choice("--paths", {"4", "8"}, "SGM aggregation paths", std::to_string(c.paths));
  a.add_int("--scales", 1, 3, "pyramid levels (the paper's hierarchy)", std::to_string(c.scales));
  a.add_int("--p1", 0, 65535, "SGM penalty for a disparity step of 1",
            std::to_string(p.penalties.p1));
  a.add_int("--p2", 0, 65535,
            "SGM penalty for larger steps; at least --p1, above 254 needs --exact-sums",
            std::to_string(p.penalties.p2));
  a.add_int("--adaptive-p2", 0, 255, "P2 scaling by the image gradient (0: constant P2)",
            std::to_string(p.penalties.adaptive_scale));
  a.add_number("--uniqueness", 0.0, 0.99, "uniqueness ratio (0: off)", "0");
  a.add_int("--lr-check", -1, 4096, "left-right check tolerance in px (-1: off)",
            std::to_string(p.lr_tolerance));
  a.add_int("--speckle-size", 0, 1 << 24,
            "speckle filter: 4-connected regions of at most N px become invalid (0: off)",
            std::to_string(p.speckle_size));
  char range[32];
  std::snprintf(range, sizeof range, "%g", p.speckle_range);
  a.add_number("--speckle-range", 0.0, 4096.0,
               "speckle filter: largest disparity step in px within a region (with --speckle-size)",
               range);
  a.add_int("--threads", 1, 256, "worker threads", std::to_string(c.threads));
  a.add_choice("--upsample", {"unbiased", "paper"}, "disparity upsampling between pyramid levels",
               "unbiased");
  a.add_choice("--spatial", {"nearest", "bilinear"}, "spatial upsampling between pyramid levels",
               "nearest");
  a.add_text("--level-weights", "W0,W1,W2",
             "cost weight per pyramid level; W0 in [1, 4], W1, W2 in [0, 4]",
             std::to_string(p.level_weights[0]) + "," + std::to_string(p.level_weights[1]) + "," +
                 std::to_string(p.level_weights[2]));
  a.add_flag("--no-subpixel", "integer disparities (no parabola fit)");
  a.add_flag("--exact-sums", "16-bit SGM path sums (needed for --p2 above 254; slower)");
  a.add_choice("--weighting", {"structure", "sum"}, "trinocular cost weighting (with a top camera)",
               "structure");
  a.add_int("--weight-regularization", 1, 65535,
            "structure-tensor weighting regularisation (trinocular)",
            std::to_string(p.weight_regularization));
  a.add_number("--vertical-ratio", 0.125, 8.0, "top baseline over right baseline (trinocular)",
               require_disparities ? "1" : "the scene's baseline_ratio");
}

void add_polar_options(arguments& a) {
  const match_config c;
  char threshold[32];
  std::snprintf(threshold, sizeof threshold, "%g", c.dolp_threshold);
  a.add_text("--polar-pattern", "A,B,C,D",
             "polarizer angles for (x%2, y%2) = (0,0), (1,0), (0,1), (1,1)",
             std::to_string(c.mosaic.pattern.angles[0]) + "," +
                 std::to_string(c.mosaic.pattern.angles[1]) + "," +
                 std::to_string(c.mosaic.pattern.angles[2]) + "," +
                 std::to_string(c.mosaic.pattern.angles[3]));
  a.add_int("--polar-bits", 8, 16, "significant bits of the mosaic samples",
            "8 for an 8-bit PNG, 12 for a 16-bit one (a scene's scene.json in eval)");
  a.add_number("--dolp-threshold", 0.01, 1.0,
               "degree of linear polarization that marks a specular pixel", threshold);
  a.add_int("--specular-cleanup", 0, 16, "specular mask clean-up radius in px",
            std::to_string(c.cleanup_radius));
  a.add_int("--span-gap", 0, 65535,
            "largest gap in px a specular span fill bridges (0: no span fill)",
            std::to_string(c.span_gap));
  a.add_int("--reflection-reach", 0, 4096, "reflection search reach in px (0: no reflections step)",
            std::to_string(c.reflection_reach));
  a.add_flag("--no-plane-fill", "leave specular regions as matched (no plane fill)");
}

bool read_match_config(const arguments& args, bool require_disparities, match_config& c,
                       std::string& error) {
  if (require_disparities && !args.has("-d")) {
    error = "missing -d N (number of disparities)";
    return false;
  }
  if (args.has("-d"))
    c.parameters = match_config::default_parameters(static_cast<int>(args.get_int("-d", 64)));
  matcher_parameters& p = c.parameters;
  c.census = args.get("--census", c.census);
  c.paths = static_cast<int>(args.get_int("--paths", c.paths));
  c.scales = static_cast<int>(args.get_int("--scales", c.scales));
  p.upsample.disparity = args.get("--upsample") == "paper" ? disparity_interpolation::paper
                                                           : disparity_interpolation::unbiased;
  p.upsample.spatial = args.get("--spatial") == "bilinear" ? spatial_interpolation::bilinear
                                                           : spatial_interpolation::nearest;
  if (args.has("--level-weights")) {
    const std::string w = args.get("--level-weights");
    int a = -1, b = -1, d = -1;
    char extra = 0;
    if (std::sscanf(w.c_str(), "%d,%d,%d%c", &a, &b, &d, &extra) != 3 || a < 1 || b < 0 || d < 0 ||
        a > 4 || b > 4 || d > 4) {
      error =
          "--level-weights must be three integers W0,W1,W2 (W0 in [1, 4], the others in [0, 4]), "
          "got '" +
          w + "'";
      return false;
    }
    p.level_weights[0] = static_cast<std::uint8_t>(a);
    p.level_weights[1] = static_cast<std::uint8_t>(b);
    p.level_weights[2] = static_cast<std::uint8_t>(d);
  }
  p.penalties.p1 = static_cast<std::uint16_t>(args.get_int("--p1", p.penalties.p1));
  p.penalties.p2 = static_cast<std::uint16_t>(args.get_int("--p2", p.penalties.p2));
  p.penalties.adaptive_scale =
      static_cast<std::uint16_t>(args.get_int("--adaptive-p2", p.penalties.adaptive_scale));
  p.uniqueness = static_cast<float>(args.get_double("--uniqueness", p.uniqueness));
  p.lr_tolerance = static_cast<int>(args.get_int("--lr-check", p.lr_tolerance));
  p.min_disparity = static_cast<int>(args.get_int("--min-disparity", p.min_disparity));
  p.speckle_size = static_cast<int>(args.get_int("--speckle-size", p.speckle_size));
  p.speckle_range = static_cast<float>(args.get_double("--speckle-range", p.speckle_range));
  c.threads = static_cast<int>(args.get_int("--threads", c.threads));
  if (args.has("--no-subpixel")) p.subpixel = false;
  if (args.has("--exact-sums")) p.exact_sums = true;
  p.weighting = args.get("--weighting") == "sum" ? trinocular_weighting::sum
                                                 : trinocular_weighting::structure_tensor;
  p.weight_regularization =
      static_cast<std::uint16_t>(args.get_int("--weight-regularization", p.weight_regularization));
  p.vertical_ratio = static_cast<float>(args.get_double("--vertical-ratio", p.vertical_ratio));
  return true;
}

namespace {
int census_max_cost(const std::string& census) {
  return census == "5x5"   ? census_5x5::max_cost
         : census == "7x7" ? census_7x7::max_cost
                           : census_9x7::max_cost;
}
}  // namespace

bool check_match_config(const match_config& c, int width, std::string& error) {
  const matcher_parameters& p = c.parameters;
  const std::string n = std::to_string(p.disparities), p2 = std::to_string(p.penalties.p2);
  if (p.disparities > width) {
    error = "-d " + n + " exceeds the image width " + std::to_string(width) + " (use -d at most " +
            std::to_string(width) + ", or a wider image)";
    return false;
  }
  if (p.penalties.p2 < p.penalties.p1) {
    error = "--p2 " + p2 + " is below --p1 " + std::to_string(p.penalties.p1) +
            ": P2 must be at least P1";
    return false;
  }
  int weight = 0;
  for (int l = 0; l < c.scales; ++l) weight += p.level_weights[l];
  const int max_cost = weight * census_max_cost(c.census);
  if (!sgm_sum_fits(c.paths, max_cost, p.penalties.p2)) {
    int most = p.penalties.p2;
    while (most > 0 && !sgm_sum_fits(c.paths, max_cost, most)) --most;
    error = "--p2 " + p2 + " would overflow 16 bits in the path sums with --census " + c.census +
            ", --paths " + std::to_string(c.paths) + " and --scales " + std::to_string(c.scales) +
            " (use --p2 at most " + std::to_string(most) + ")";
    return false;
  }
  if (!p.exact_sums && p.penalties.p2 >= 0xFF) {
    error = "--p2 " + p2 +
            " needs --exact-sums: the compact path sums hold P2 up to 254 (add --exact-sums, or "
            "use --p2 "
            "at most 254)";
    return false;
  }
  return true;
}

status apply_wires(const match_config& c, image_view<const std::uint8_t> base,
                   image_view<const std::uint8_t> right, image_view<const std::uint8_t> top,
                   const image_view<const std::uint8_t> (&probabilities)[3],
                   image_view<float> disparity, long& wire_pixels) {
  const int cameras = top.empty() ? 2 : 3;
  wire_parameters wp;
  wp.min_disparity = c.parameters.min_disparity;
  wire_triangulation<> wires(base.width, base.height, c.parameters.disparities, cameras, wp);
  if (!wires.state()) return wires.state();
  wire_inputs in;
  in.base = base;
  in.right = right;
  if (cameras == 3) in.top = top;
  for (int k = 0; k < cameras; ++k) in.probability[k] = probabilities[k];
  image<std::uint8_t> flags(base.width, base.height);
  thread_pool pool(c.threads);
  if (status s = wires.compute(in, disparity, flags.view(), pool); !s) return s;
  wire_pixels = 0;
  for (int y = 0; y < flags.height(); ++y)
    for (int x = 0; x < flags.width(); ++x) wire_pixels += flags(x, y) != 0;
  return {};
}

bool read_polar_config(const arguments& args, match_config& c, std::string& error) {
  if (args.has("--polar-pattern")) {
    const std::string v = args.get("--polar-pattern");
    int a[4];
    char extra = 0;
    if (std::sscanf(v.c_str(), "%d,%d,%d,%d%c", &a[0], &a[1], &a[2], &a[3], &extra) != 4) {
      error =
          "--polar-pattern must be four angles A,B,C,D for (x%2, y%2) = (0,0), (1,0), (0,1), "
          "(1,1), got '" +
          v + "'";
      return false;
    }
    for (int i = 0; i < 4; ++i) c.mosaic.pattern.angles[i] = a[i];
  }
  c.mosaic.bits =
      static_cast<int>(args.get_int("--polar-bits", 0));  // 0: the caller takes it from the file
  c.dolp_threshold = static_cast<float>(args.get_double("--dolp-threshold", c.dolp_threshold));
  c.cleanup_radius = static_cast<int>(args.get_int("--specular-cleanup", c.cleanup_radius));
  c.span_gap = static_cast<int>(args.get_int("--span-gap", c.span_gap));
  c.reflection_reach = static_cast<int>(args.get_int("--reflection-reach", c.reflection_reach));
  if (args.has("--no-plane-fill")) c.fill_planes = false;
  if (status s = check_mosaic_format(c.mosaic); !s && c.mosaic.bits != 0) {
    error = std::string("--polar-pattern: ") + s.message();
    return false;
  }
  return true;
}

namespace {

// Stands for a pipeline family this build left out (TRISTEREO_TOOL_FAMILIES, e.g. make demo's).
template <class Pipeline>
std::unique_ptr<Pipeline> not_built(const match_config& c, int, int, status& error) {
  static thread_local std::string message;
  message = "this tristereo was built without the " + c.census + " census pipelines for " +
            std::to_string(c.cameras) +
            " cameras (make demo builds only the demo's); `make build` builds them all";
  error = {errc::bad_parameter, message.c_str()};
  return nullptr;
}

using dense_maker = std::unique_ptr<any_matcher> (*)(const match_config&, int, int, status&);

// make_dense<Census, Cameras, Paths> where its family is built (TRISTEREO_TOOL_HAS_<family>)
template <class Census, int Cameras, int Paths, bool Built>
constexpr dense_maker dense() {
  if constexpr (Built)
    return pipelines::make_dense<Census, Cameras, Paths>;
  else
    return not_built<any_matcher>;
}

using polarized_maker = std::unique_ptr<any_polarized> (*)(const match_config&, int, int, status&);

// make_polarized<Cameras, Paths> where the 9x7 family of Cameras is built
template <int Cameras, int Paths, bool Built>
constexpr polarized_maker polarized() {
  if constexpr (Built)
    return pipelines::make_polarized<Cameras, Paths>;
  else
    return not_built<any_polarized>;
}

}  // namespace

std::unique_ptr<any_matcher> make_matcher(const match_config& c, int width, int height,
                                          status& error) {
  // [census 5x5, 7x7, 9x7][cameras 2, 3][paths 4, 8]
  static constexpr dense_maker makers[3][2][2] = {
      {{dense<census_5x5, 2, 4, TRISTEREO_TOOL_HAS_5x5_2>(),
        dense<census_5x5, 2, 8, TRISTEREO_TOOL_HAS_5x5_2>()},
       {dense<census_5x5, 3, 4, TRISTEREO_TOOL_HAS_5x5_3>(),
        dense<census_5x5, 3, 8, TRISTEREO_TOOL_HAS_5x5_3>()}},
      {{dense<census_7x7, 2, 4, TRISTEREO_TOOL_HAS_7x7_2>(),
        dense<census_7x7, 2, 8, TRISTEREO_TOOL_HAS_7x7_2>()},
       {dense<census_7x7, 3, 4, TRISTEREO_TOOL_HAS_7x7_3>(),
        dense<census_7x7, 3, 8, TRISTEREO_TOOL_HAS_7x7_3>()}},
      {{dense<census_9x7, 2, 4, TRISTEREO_TOOL_HAS_9x7_2>(),
        dense<census_9x7, 2, 8, TRISTEREO_TOOL_HAS_9x7_2>()},
       {dense<census_9x7, 3, 4, TRISTEREO_TOOL_HAS_9x7_3>(),
        dense<census_9x7, 3, 8, TRISTEREO_TOOL_HAS_9x7_3>()}}};
  const int census = c.census == "5x5" ? 0 : c.census == "7x7" ? 1 : 2;
  return makers[census][c.cameras == 3][c.paths == 8](c, width, height, error);
}

std::unique_ptr<any_polarized> make_polarized(const match_config& c, int raw_width, int raw_height,
                                              status& error) {
  if (c.census != "9x7") {
    error = {errc::bad_parameter, "the polarized pipeline in the tool uses the 9x7 census"};
    return nullptr;
  }
  static constexpr polarized_maker makers[2][2] = {
      {polarized<2, 4, TRISTEREO_TOOL_HAS_9x7_2>(), polarized<2, 8, TRISTEREO_TOOL_HAS_9x7_2>()},
      {polarized<3, 4, TRISTEREO_TOOL_HAS_9x7_3>(), polarized<3, 8, TRISTEREO_TOOL_HAS_9x7_3>()}};
  return makers[c.cameras == 3][c.paths == 8](c, raw_width, raw_height, error);
}

}  // namespace tool
}  // namespace tristereo
