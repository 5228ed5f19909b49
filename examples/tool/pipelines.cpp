// The tool's pipelines, one family per translation unit (see matcher_pipelines.hpp): CMake
// compiles this file once per family with TRISTEREO_TOOL_CENSUS (a census type),
// TRISTEREO_TOOL_CAMERAS (2 or 3) and TRISTEREO_TOOL_POLARIZED (1: the polarized pipeline on
// the same dense matchers) defined.
#include "matcher_pipelines.hpp"

#include <tristereo/core/thread_pool.hpp>

#if !defined(TRISTEREO_TOOL_CENSUS) || !defined(TRISTEREO_TOOL_CAMERAS) || \
    !defined(TRISTEREO_TOOL_POLARIZED)
#error "pipelines.cpp is compiled once per family by examples/CMakeLists.txt"
#endif

namespace tristereo {
namespace tool {
namespace pipelines {
namespace {

// Pipeline: binocular<...> or trinocular<...>.
template <class Pipeline, bool Trinocular>
class pipeline_matcher final : public any_matcher {
 public:
  pipeline_matcher(int width, int height, const match_config& c)
      : matcher_(width, height, c.parameters),
        pool_(c.threads),
        bytes_(Pipeline::required_bytes(width, height, c.parameters)) {}
  status state() const { return matcher_.state(); }
  status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity) override {
    if constexpr (Trinocular)
      return matcher_.compute(base, right, top, disparity, pool_);
    else
      return matcher_.compute(base, right, disparity, pool_);
  }
  status compute(image_view<const std::uint8_t> base, image_view<const std::uint8_t> right,
                 image_view<const std::uint8_t> top, image_view<float> disparity,
                 const matcher_outputs& more) override {
    if constexpr (Trinocular)
      return matcher_.compute(base, right, top, disparity, more, pool_);
    else
      return matcher_.compute(base, right, disparity, more, pool_);
  }
  const matcher_timing& timing() const override { return matcher_.timing(); }
  std::size_t memory_bytes() const override { return bytes_; }

 private:
  Pipeline matcher_;
  thread_pool pool_;
  std::size_t bytes_;
};

template <class Pipeline, bool Trinocular>
std::unique_ptr<any_matcher> build(const match_config& c, int width, int height, status& error) {
  auto m = std::make_unique<pipeline_matcher<Pipeline, Trinocular>>(width, height, c);
  if (!m->state()) {
    error = m->state();
    return nullptr;
  }
  return m;
}

template <class Census, int Cameras, int Paths, int Levels>
std::unique_ptr<any_matcher> build_dense(const match_config& c, int width, int height,
                                         status& error) {
  if constexpr (Cameras == 3)
    return build<trinocular<Census, sgm<Paths>, levels<Levels>>, true>(c, width, height, error);
  else
    return build<binocular<Census, sgm<Paths>, levels<Levels>>, false>(c, width, height, error);
}

template <class Dense>
class polarized_matcher final : public any_polarized {
 public:
  polarized_matcher(int w, int h, const polarized_parameters& p, int threads)
      : m_(w, h, p), pool_(threads) {}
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
    for (int i = 0; i < m_.region_count(); ++i)
      n += m_.fill_results()[i].outcome == fill_outcome::filled;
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

}  // namespace

template <class Census, int Cameras, int Paths>
std::unique_ptr<any_matcher> make_dense(const match_config& c, int width, int height,
                                        status& error) {
  if (c.scales == 1) return build_dense<Census, Cameras, Paths, 1>(c, width, height, error);
  if (c.scales == 2) return build_dense<Census, Cameras, Paths, 2>(c, width, height, error);
  return build_dense<Census, Cameras, Paths, 3>(c, width, height, error);
}

template <int Cameras, int Paths>
std::unique_ptr<any_polarized> make_polarized(const match_config& c, int w, int h, status& error) {
  // the same dense types as make_dense<census_9x7, Cameras, Paths>, so that the family's
  // translation unit compiles each only once
  using arch = simd::default_arch;
  if constexpr (Cameras == 3) {
    if (c.scales == 1)
      return build_polarized<trinocular<census_9x7, sgm<Paths>, levels<1>, arch>>(c, w, h, error);
    if (c.scales == 2)
      return build_polarized<trinocular<census_9x7, sgm<Paths>, levels<2>, arch>>(c, w, h, error);
    return build_polarized<trinocular<census_9x7, sgm<Paths>, levels<3>, arch>>(c, w, h, error);
  } else {
    if (c.scales == 1)
      return build_polarized<binocular<census_9x7, sgm<Paths>, levels<1>, arch>>(c, w, h, error);
    if (c.scales == 2)
      return build_polarized<binocular<census_9x7, sgm<Paths>, levels<2>, arch>>(c, w, h, error);
    return build_polarized<binocular<census_9x7, sgm<Paths>, levels<3>, arch>>(c, w, h, error);
  }
}

template std::unique_ptr<any_matcher> make_dense<TRISTEREO_TOOL_CENSUS, TRISTEREO_TOOL_CAMERAS, 4>(
    const match_config&, int, int, status&);
template std::unique_ptr<any_matcher> make_dense<TRISTEREO_TOOL_CENSUS, TRISTEREO_TOOL_CAMERAS, 8>(
    const match_config&, int, int, status&);
#if TRISTEREO_TOOL_POLARIZED
template std::unique_ptr<any_polarized> make_polarized<TRISTEREO_TOOL_CAMERAS, 4>(
    const match_config&, int, int, status&);
template std::unique_ptr<any_polarized> make_polarized<TRISTEREO_TOOL_CAMERAS, 8>(
    const match_config&, int, int, status&);
#endif

}  // namespace pipelines
}  // namespace tool
}  // namespace tristereo
