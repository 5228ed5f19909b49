// Scene folders on disk (DESIGN.md, "Scene folders"): the files of a rendered scene, its
// scene.json, and whole-or-nothing writing (into DIR.partial, then renamed to DIR).
#pragma once

#include <string>
#include <vector>

#include "renderer.hpp"

namespace tristereo {
namespace render {

struct named_file {
  std::string name;
  std::string bytes;
};

// scene.json: preset, seed, size, intrinsics, baselines, search range, radiometry, mosaic.
std::string scene_json(const scene_setup& setup, const render_output& out);
// Every file of the folder, encoded (left.png ... scene.json); empty bytes mean an encoder failed.
std::vector<named_file> encode_scene(const scene_setup& setup, const render_output& out);

// Writes folders (a map from sub-folder name, "" = the top folder itself, to its files) into
// dir.partial and renames that to dir. An existing dir is replaced only when it holds
// `marker` (a folder this tool wrote) or is empty. On failure nothing is left behind.
struct folder_content {
  std::string subfolder;
  std::vector<named_file> files;
};
bool write_folders(const std::string& dir, const std::vector<folder_content>& content,
                   const std::string& marker, std::string& error);

}  // namespace render
}  // namespace tristereo
