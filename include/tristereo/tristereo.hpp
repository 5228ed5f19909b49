// tristereo: header-only SIMD stereo kernels composed into stereo pipelines.
#pragma once

#define TRISTEREO_VERSION_MAJOR 0
#define TRISTEREO_VERSION_MINOR 1
#define TRISTEREO_VERSION_PATCH 0

#include "core/executor.hpp"
#include "core/image.hpp"
#include "core/memory.hpp"
#include "core/status.hpp"
#include "core/workspace.hpp"
#include "simd/compat.hpp"
#include "simd/ops.hpp"
#include "wires/canny.hpp"
#include "stages/census_transform.hpp"
#include "stages/consistency_check.hpp"
#include "stages/cost_upsampling.hpp"
#include "stages/cost_volume.hpp"
#include "wires/edge_chains.hpp"
#include "wires/gradients.hpp"
#include "stages/path_aggregation.hpp"
#include "polarization/plane_fill.hpp"
#include "polarization/plane_fit.hpp"
#include "polarization/stokes.hpp"
#include "polarization/mosaic.hpp"
#include "stages/pyramid.hpp"
#include "wires/ridge_detector.hpp"
#include "polarization/specular_regions.hpp"
#include "stages/subpixel.hpp"
#include "stages/transpose.hpp"
#include "stages/trinocular_weights.hpp"
#include "stages/winner_takes_all.hpp"
#include "wires/wire_regions.hpp"
#include "wires/wire_triangulation.hpp"
#include "pipelines/binocular.hpp"
#include "pipelines/polarized.hpp"
#include "pipelines/trinocular.hpp"
