// Named synthetic scenes. Each preset is a function of a seed: the seed moves the camera,
// the sun, the buildings, trees and wires, the textures and the camera radiometry.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "renderer.hpp"

namespace tristereo {
namespace render {

struct preset_info {
  const char* name;
  const char* description;
};

// All presets, in listing order.
const std::vector<preset_info>& presets();
// Builds the scene; false (and error) for an unknown name. width/height of 0 keep the preset's
// size (640 x 480); the focal length scales with the width so the field of view stays.
bool make_preset(const std::string& name, std::uint64_t seed, int width, int height,
                 scene_setup& out, std::string& error);
// The standard benchmark set: (preset, seed) pairs, written by `tristereo scene --all`.
std::vector<std::pair<std::string, std::uint64_t>> standard_set();

}  // namespace render
}  // namespace tristereo
