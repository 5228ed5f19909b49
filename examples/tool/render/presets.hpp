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
// Makes the rig unrectified, drawn from seed: the right and top cameras turned up to 3 degrees
// about each axis against the base, every camera's fx, fy 3 % off the rig's focal length and its
// principal point up to 1.5 % of the width off the centre, k1 in [-0.3, 0.1] (or k1 where it is
// finite), k2 in [-0.05, 0.05] and tangential terms below 0.001.
void make_unrectified(rig& r, std::uint64_t seed, double k1);
// The standard benchmark set: (preset, seed) pairs, written by `tristereo scene --all`.
std::vector<std::pair<std::string, std::uint64_t>> standard_set();

}  // namespace render
}  // namespace tristereo
