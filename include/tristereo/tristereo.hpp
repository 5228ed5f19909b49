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
#include "stages/canny.hpp"
#include "stages/census_transform.hpp"
#include "stages/consistency_check.hpp"
#include "stages/cost_upsampling.hpp"
#include "stages/cost_volume.hpp"
#include "stages/edge_chains.hpp"
#include "stages/gradients.hpp"
#include "stages/path_aggregation.hpp"
#include "stages/path_recurrence.hpp"
#include "stages/plane_fill.hpp"
#include "stages/polarization.hpp"
#include "stages/pyramid.hpp"
#include "stages/ridge_detector.hpp"
#include "stages/specular_regions.hpp"
#include "stages/subpixel.hpp"
#include "stages/transpose.hpp"
#include "stages/trinocular_weights.hpp"
#include "stages/wavefront.hpp"
#include "stages/winner_takes_all.hpp"
#include "stages/wire_regions.hpp"
#include "stages/wire_triangulation.hpp"
#include "pipelines/parameters.hpp"
#include "pipelines/binocular.hpp"
#include "pipelines/polarized.hpp"
#include "pipelines/trinocular.hpp"
