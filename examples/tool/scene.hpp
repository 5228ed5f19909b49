// Scene folders (DESIGN.md): left.png, right.png, optional top.png and polar_raw.png, gt.pfm,
// optional masks (nonocc.png, mask_*.png; 255 = inside) and scene.json.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <tristereo/core/image.hpp>
#include <tristereo/geometry/rig.hpp>

namespace tristereo {
namespace tool {

struct scene {
  std::string name;
  std::string folder;
  image<std::uint8_t> left, right, top;  // top: empty when the folder has no top.png
  image<std::uint16_t> polar_raw;        // empty when the folder has no polar_raw.png
  int polar_bits = 0;                    // scene.json "polarization": "bits" (0: unknown)
  int polar_pattern[4] = {90, 45, 135, 0};
  image<float> truth;  // empty when the folder has no gt.pfm
  std::vector<std::pair<std::string, image<std::uint8_t>>> masks;  // "nonocc", "wire", ...
  int disparities =
      0;  // from scene.json ("num_disparities") or the dataset's scenes.tsv; 0 if unknown
  double baseline_ratio = 1.0;  // scene.json "baseline_ratio": vertical over horizontal baseline
  // the raw images of an unrectified scene (scene.json "calibration") were rectified on loading
  // (polar_raw is then left empty: a mosaic is not resampled)
  bool rectified_here = false;
  // the rectified geometry where scene.json gives the rig (eval's depth errors)
  bool has_geometry = false;
  stereo_geometry geometry;
};

// Loads one scene folder; error names the file that failed.
bool load_scene(const std::string& folder, scene& s, std::string& error);
// dir itself when it is a scene folder (holds a left.png), else the scene folders directly
// under it, sorted by name.
std::vector<std::string> list_scenes(const std::string& dir);

}  // namespace tool
}  // namespace tristereo
