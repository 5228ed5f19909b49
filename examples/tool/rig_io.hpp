// Rig files for the tool (`match --rig`) and what it writes in metres: depth images and point
// clouds. DESIGN.md ("Rig files") documents the formats.
#pragma once

#include <string>

#include <tristereo/core/image.hpp>
#include <tristereo/geometry/rectification.hpp>
#include <tristereo/geometry/rig.hpp>

namespace tristereo {
namespace tool {

// Reads a rig by content: tristereo's rig JSON ({"format": "tristereo-rig", ...}), a scene
// folder's scene.json (the renderer's focal_px, principal_point, baseline_m,
// baseline_vertical_m), Middlebury 2014's calib.txt (cam0, cam1, doffs, baseline in mm, width,
// height), KITTI's calib_cam_to_cam.txt (cameras 00, 01 and 02 as base, right and top) or, where
// the tool is built with OpenCV, OpenCV's YAML or XML (stereoCalibrate's M1/K1, D1, M2/K2, D2, R,
// T; "intrinsics.yml,extrinsics.yml" for two files; width and height: the images' size where the
// files give none). top: whether the top camera is used (else it is dropped, unchecked). On
// failure returns false with error (the path not included).
bool load_rig(const std::string& path, camera_rig& rig, std::string& error, bool top = true,
              int width = 0, int height = 0);

// The rig as tristereo's rig JSON.
std::string rig_json(const camera_rig& rig);

// The depth of disparity as a 16-bit PNG in millimetres (rounded from double precision): 0
// where there is none and beyond 65.535 m.
std::string depth_png_mm(image_view<const float> disparity, const stereo_geometry& g);

// The valid pixels of disparity as points (metres), a binary little-endian PLY with x, y, z
// (float) and the base image's intensity (uchar): in the rectified base camera's frame, or
// turned by rotation (row-major, rectified -> raw base frame) where it is given.
std::string point_cloud_ply(image_view<const float> disparity, image_view<const std::uint8_t> base,
                            const stereo_geometry& g, const double* rotation = nullptr);

// The rig formats load_rig reads, as the tool's help names them.
constexpr const char* rig_formats =
    "tristereo rig JSON, a scene folder's scene.json, Middlebury 2014's calib.txt, KITTI's "
    "calib_cam_to_cam.txt or OpenCV's YAML/XML (intrinsics.yml,extrinsics.yml); DESIGN.md";

// Rectifies raw rig's images in place: the first `cameras` of base, right, top (rig.has_top for
// the third), through the maps of rectify(raw) with the default parameters, which r receives.
status rectify_images(const camera_rig& raw, int cameras, image<std::uint8_t>* const (&images)[3],
                      rectification& r);

// Camera k's image (k: 0 base, 1 right, 2 top) through its rectification map.
status rectify_image(const camera_rig& raw, const rectification& r, int k,
                     image_view<const std::uint8_t> src, image<std::uint8_t>& dst);
status rectify_image(const camera_rig& raw, const rectification& r, int k,
                     image_view<const std::uint16_t> src, image<std::uint16_t>& dst);

}  // namespace tool
}  // namespace tristereo
