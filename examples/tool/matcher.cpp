#include "matcher.hpp"

#include <cstdio>

#include <tristereo/core/thread_pool.hpp>
#include <tristereo/stages/wire_triangulation.hpp>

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
            std::string("number of disparities searched (0 to N-1), at most the image width") +
                (require_disparities ? "; required" : ""),
            require_disparities ? "" : "the scene's num_disparities");
  a.add_choice("--census", {"5x5", "7x7", "9x7"}, "census window", c.census);
  a.add_choice("--paths", {"4", "8"}, "SGM aggregation paths", std::to_string(c.paths));
  a.add_int("--scales", 1, 3, "pyramid levels (the paper's hierarchy)", std::to_string(c.scales));
  a.add_int("--p1", 0, 65535, "SGM penalty for a disparity step of 1", std::to_string(p.penalties.p1));
  a.add_int("--p2", 0, 65535, "SGM penalty for larger steps; at least --p1, above 254 needs --exact-sums",
            std::to_string(p.penalties.p2));
  a.add_int("--adaptive-p2", 0, 255, "P2 scaling by the image gradient (0: constant P2)",
            std::to_string(p.penalties.adaptive_scale));
  a.add_number("--uniqueness", 0.0, 0.99, "uniqueness ratio (0: off)", "0");
  a.add_int("--lr-check", -1, 4096, "left-right check tolerance in px (-1: off)", std::to_string(p.lr_tolerance));
  a.add_int("--threads", 1, 256, "worker threads", std::to_string(c.threads));
  a.add_choice("--upsample", {"unbiased", "paper"}, "disparity upsampling between pyramid levels", "unbiased");
  a.add_choice("--spatial", {"nearest", "bilinear"}, "spatial upsampling between pyramid levels", "nearest");
  a.add_text("--level-weights", "W0,W1,W2", "cost weight per pyramid level; W0 in [1, 4], W1, W2 in [0, 4]",
             std::to_string(p.level_weights[0]) + "," + std::to_string(p.level_weights[1]) + "," +
                 std::to_string(p.level_weights[2]));
  a.add_flag("--no-subpixel", "integer disparities (no parabola fit)");
  a.add_flag("--exact-sums", "16-bit SGM path sums (needed for --p2 above 254; slower)");
  a.add_choice("--weighting", {"structure", "sum"}, "trinocular cost weighting (with a top camera)", "structure");
  a.add_int("--weight-regularization", 1, 65535, "structure-tensor weighting regularisation (trinocular)",
            std::to_string(p.weight_regularization));
  a.add_number("--vertical-ratio", 0.125, 8.0, "top baseline over right baseline (trinocular)",
               require_disparities ? "1" : "the scene's baseline_ratio");
}

void add_polar_options(arguments& a) {
  const match_config c;
  char threshold[32];
  std::snprintf(threshold, sizeof threshold, "%g", c.dolp_threshold);
  a.add_text("--polar-pattern", "A,B,C,D", "polarizer angles for (x%2, y%2) = (0,0), (1,0), (0,1), (1,1)",
             std::to_string(c.mosaic.pattern.angles[0]) + "," + std::to_string(c.mosaic.pattern.angles[1]) + "," +
                 std::to_string(c.mosaic.pattern.angles[2]) + "," + std::to_string(c.mosaic.pattern.angles[3]));
  a.add_int("--polar-bits", 8, 16, "significant bits of the mosaic samples",
            "8 for an 8-bit PNG, 12 for a 16-bit one (a scene's scene.json in eval)");
  a.add_number("--dolp-threshold", 0.01, 1.0, "degree of linear polarization that marks a specular pixel", threshold);
  a.add_int("--specular-cleanup", 0, 16, "specular mask clean-up radius in px", std::to_string(c.cleanup_radius));
  a.add_int("--span-gap", 0, 65535, "largest gap in px a specular span fill bridges (0: no span fill)",
            std::to_string(c.span_gap));
  a.add_int("--reflection-reach", 0, 4096, "reflection search reach in px (0: no reflections step)",
            std::to_string(c.reflection_reach));
  a.add_flag("--no-plane-fill", "leave specular regions as matched (no plane fill)");
}

bool read_match_config(const arguments& args, bool require_disparities, match_config& c, std::string& error) {
  if (require_disparities && !args.has("-d")) {
    error = "missing -d N (number of disparities)";
    return false;
  }
  if (args.has("-d")) c.parameters = match_config::default_parameters(static_cast<int>(args.get_int("-d", 64)));
  matcher_parameters& p = c.parameters;
  c.census = args.get("--census", c.census);
  c.paths = static_cast<int>(args.get_int("--paths", c.paths));
  c.scales = static_cast<int>(args.get_int("--scales", c.scales));
  p.upsample.disparity =
      args.get("--upsample") == "paper" ? disparity_interpolation::paper : disparity_interpolation::unbiased;
  p.upsample.spatial =
      args.get("--spatial") == "bilinear" ? spatial_interpolation::bilinear : spatial_interpolation::nearest;
  if (args.has("--level-weights")) {
    const std::string w = args.get("--level-weights");
    int a = -1, b = -1, d = -1;
    char extra = 0;
    if (std::sscanf(w.c_str(), "%d,%d,%d%c", &a, &b, &d, &extra) != 3 || a < 1 || b < 0 || d < 0 || a > 4 || b > 4 ||
        d > 4) {
      error = "--level-weights must be three integers W0,W1,W2 (W0 in [1, 4], the others in [0, 4]), got '" + w + "'";
      return false;
    }
    p.level_weights[0] = static_cast<std::uint8_t>(a);
    p.level_weights[1] = static_cast<std::uint8_t>(b);
    p.level_weights[2] = static_cast<std::uint8_t>(d);
  }
  p.penalties.p1 = static_cast<std::uint16_t>(args.get_int("--p1", p.penalties.p1));
  p.penalties.p2 = static_cast<std::uint16_t>(args.get_int("--p2", p.penalties.p2));
  p.penalties.adaptive_scale = static_cast<std::uint16_t>(args.get_int("--adaptive-p2", p.penalties.adaptive_scale));
  p.uniqueness = static_cast<float>(args.get_double("--uniqueness", p.uniqueness));
  p.lr_tolerance = static_cast<int>(args.get_int("--lr-check", p.lr_tolerance));
  c.threads = static_cast<int>(args.get_int("--threads", c.threads));
  if (args.has("--no-subpixel")) p.subpixel = false;
  if (args.has("--exact-sums")) p.exact_sums = true;
  p.weighting = args.get("--weighting") == "sum" ? trinocular_weighting::sum : trinocular_weighting::structure_tensor;
  p.weight_regularization =
      static_cast<std::uint16_t>(args.get_int("--weight-regularization", p.weight_regularization));
  p.vertical_ratio = static_cast<float>(args.get_double("--vertical-ratio", p.vertical_ratio));
  return true;
}

namespace {
int census_max_cost(const std::string& census) {
  return census == "5x5" ? census_5x5::max_cost : census == "7x7" ? census_7x7::max_cost : census_9x7::max_cost;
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
    error = "--p2 " + p2 + " is below --p1 " + std::to_string(p.penalties.p1) + ": P2 must be at least P1";
    return false;
  }
  int weight = 0;
  for (int l = 0; l < c.scales; ++l) weight += p.level_weights[l];
  const int max_cost = weight * census_max_cost(c.census);
  if (!sgm_sum_fits(c.paths, max_cost, p.penalties.p2)) {
    int most = p.penalties.p2;
    while (most > 0 && !sgm_sum_fits(c.paths, max_cost, most)) --most;
    error = "--p2 " + p2 + " would overflow 16 bits in the path sums with --census " + c.census + ", --paths " +
            std::to_string(c.paths) + " and --scales " + std::to_string(c.scales) + " (use --p2 at most " +
            std::to_string(most) + ")";
    return false;
  }
  if (!p.exact_sums && p.penalties.p2 >= 0xFF) {
    error = "--p2 " + p2 + " needs --exact-sums: the compact path sums hold P2 up to 254 (add --exact-sums, or use --p2 "
            "at most 254)";
    return false;
  }
  return true;
}

namespace {

// Pipeline: binocular<...> or trinocular<...>.
template <class Pipeline, bool Trinocular>
class pipeline_matcher final : public any_matcher {
 public:
  pipeline_matcher(int width, int height, const match_config& c)
      : matcher_(width, height, c.parameters), pool_(c.threads), bytes_(Pipeline::required_bytes(width, height, c.parameters)) {}
  status state() const { return matcher_.state(); }
  status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity) override {
    if constexpr (Trinocular)
      return matcher_.compute(base, right, top, disparity, pool_);
    else
      return matcher_.compute(base, right, disparity, pool_);
  }
  const matcher_timing& timing() const override { return matcher_.timing(); }
  std::size_t memory_bytes() const override { return bytes_; }

 private:
  Pipeline matcher_;
  thread_pool pool_;
  std::size_t bytes_;
};

template <class Census, int Paths, int Levels>
std::unique_ptr<any_matcher> build(const match_config& c, int width, int height, status& error) {
  std::unique_ptr<any_matcher> m;
  status st;
  if (c.cameras == 3) {
    auto t = std::make_unique<pipeline_matcher<trinocular<Census, sgm<Paths>, levels<Levels>>, true>>(width, height, c);
    st = t->state();
    m = std::move(t);
  } else {
    auto b = std::make_unique<pipeline_matcher<binocular<Census, sgm<Paths>, levels<Levels>>, false>>(width, height, c);
    st = b->state();
    m = std::move(b);
  }
  if (!st) {
    error = st;
    return nullptr;
  }
  return m;
}

template <class Census, int Paths>
std::unique_ptr<any_matcher> build_levels(const match_config& c, int width, int height, status& error) {
  if (c.scales == 1) return build<Census, Paths, 1>(c, width, height, error);
  if (c.scales == 2) return build<Census, Paths, 2>(c, width, height, error);
  return build<Census, Paths, 3>(c, width, height, error);
}

template <class Census>
std::unique_ptr<any_matcher> build_paths(const match_config& c, int width, int height, status& error) {
  return c.paths == 4 ? build_levels<Census, 4>(c, width, height, error) : build_levels<Census, 8>(c, width, height, error);
}

}  // namespace

namespace {

template <class Dense>
class polarized_matcher final : public any_polarized {
 public:
  polarized_matcher(int w, int h, const polarized_parameters& p, int threads) : m_(w, h, p), pool_(threads) {}
  status state() const { return m_.state(); }
  status compute(image_view<const std::uint16_t> raw, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity) override {
    if constexpr (Dense::cameras == 3)
      return m_.compute(raw, right, top, disparity, pool_);
    else
      return m_.compute(raw, right, disparity, pool_);
  }
  image_view<const float> dolp() const override { return m_.dolp(); }
  image_view<const std::uint8_t> intensity() const override { return m_.intensity(); }
  image_view<const std::uint8_t> filled() const override { return m_.filled(); }
  int regions() const override { return m_.region_count(); }
  int filled_regions() const override {
    int n = 0;
    for (int i = 0; i < m_.region_count(); ++i) n += m_.fill_results()[i].outcome == fill_outcome::filled;
    return n;
  }
  const polarized_timing& timing() const override { return m_.timing(); }

 private:
  polarized<Dense> m_;
  thread_pool pool_;
};

template <class Dense>
std::unique_ptr<any_polarized> build_polarized(const match_config& c, int w, int h, status& error) {
  polarized_parameters p;
  p.matcher = c.parameters;
  p.mosaic = c.mosaic;
  p.fill_planes = c.fill_planes;
  p.specular.dolp_threshold = c.dolp_threshold;
  p.specular.cleanup_radius = c.cleanup_radius;
  p.specular.fill_spans = c.span_gap > 0;
  if (c.span_gap > 0) p.specular.max_span_gap = c.span_gap;
  p.fill.reflection_reach = c.reflection_reach;
  auto m = std::make_unique<polarized_matcher<Dense>>(w, h, p, c.threads);
  if (!m->state()) {
    error = m->state();
    return nullptr;
  }
  return m;
}

template <template <class, class, class, class> class Pipeline, int Levels>
std::unique_ptr<any_polarized> build_polarized_levels(const match_config& c, int w, int h, status& error) {
  // the tool offers the 9x7 census with 8 or 4 paths here
  return c.paths == 4 ? build_polarized<Pipeline<census_9x7, sgm<4>, levels<Levels>, simd::default_arch>>(c, w, h, error)
                      : build_polarized<Pipeline<census_9x7, sgm<8>, levels<Levels>, simd::default_arch>>(c, w, h, error);
}

template <template <class, class, class, class> class Pipeline>
std::unique_ptr<any_polarized> build_polarized_pipeline(const match_config& c, int w, int h, status& error) {
  if (c.scales == 1) return build_polarized_levels<Pipeline, 1>(c, w, h, error);
  if (c.scales == 2) return build_polarized_levels<Pipeline, 2>(c, w, h, error);
  return build_polarized_levels<Pipeline, 3>(c, w, h, error);
}

}  // namespace

std::unique_ptr<any_polarized> make_polarized(const match_config& c, int raw_width, int raw_height, status& error) {
  if (c.census != "9x7") {
    error = {errc::bad_parameter, "the polarized pipeline in the tool uses the 9x7 census"};
    return nullptr;
  }
  return c.cameras == 3 ? build_polarized_pipeline<trinocular>(c, raw_width, raw_height, error)
                        : build_polarized_pipeline<binocular>(c, raw_width, raw_height, error);
}

status apply_wires(const match_config& c, image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                   image_view<const std::uint8_t> top, const image_view<const std::uint8_t> (&probabilities)[3],
                   image_view<float> disparity, long& wire_pixels) {
  const int cameras = top.empty() ? 2 : 3;
  wire_triangulation<> wires(base.width, base.height, c.parameters.disparities, cameras, wire_parameters{});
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
      error = "--polar-pattern must be four angles A,B,C,D for (x%2, y%2) = (0,0), (1,0), (0,1), (1,1), got '" + v + "'";
      return false;
    }
    for (int i = 0; i < 4; ++i) c.mosaic.pattern.angles[i] = a[i];
  }
  c.mosaic.bits = static_cast<int>(args.get_int("--polar-bits", 0));  // 0: the caller takes it from the file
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

std::unique_ptr<any_matcher> make_matcher(const match_config& c, int width, int height, status& error) {
  if (c.census == "5x5") return build_paths<census_5x5>(c, width, height, error);
  if (c.census == "7x7") return build_paths<census_7x7>(c, width, height, error);
  return build_paths<census_9x7>(c, width, height, error);
}

}  // namespace tool
}  // namespace tristereo
