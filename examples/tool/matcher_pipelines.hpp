// The tool's compile-time pipelines behind make_matcher and make_polarized (matcher.hpp).
//
// Each pipeline is a template instantiation that takes seconds to compile, and the tool offers
// dozens (census x cameras x paths x levels). pipelines.cpp defines these function templates;
// CMake compiles it once per family (a census window and a camera count: every path and level
// count of it, and for the 9x7 census the polarized pipeline on the same dense matchers),
// each with an explicit instantiation, so that the families compile in parallel and nothing is
// compiled twice.
#pragma once

#include <memory>

#include "matcher.hpp"

namespace tristereo {
namespace tool {
namespace pipelines {

// binocular (Cameras 2) or trinocular (3) with Census and sgm<Paths>, c.scales levels
template <class Census, int Cameras, int Paths>
std::unique_ptr<any_matcher> make_dense(const match_config& c, int width, int height,
                                        status& error);

// polarized over the 9x7 census's dense matcher of Cameras and Paths, c.scales levels
template <int Cameras, int Paths>
std::unique_ptr<any_polarized> make_polarized(const match_config& c, int raw_width, int raw_height,
                                              status& error);

}  // namespace pipelines
}  // namespace tool
}  // namespace tristereo
