// OpenCV's StereoSGBM with the comparison settings of the project (issue 2): MODE_SGBM,
// blockSize 7, P1 = 8*49, P2 = 32*49, uniquenessRatio 0, speckleWindowSize 0,
// disp12MaxDiff -1. Only built when OpenCV is found (TRISTEREO_WITH_OPENCV).
#pragma once

#include <string>
#include <vector>

#include <tristereo/core/image.hpp>
#include <tristereo/geometry/rig.hpp>

namespace tristereo {
namespace tool {

enum class sgbm_mode { sgbm, sgbm_3way, hh, hh4 };

struct opencv_result {
  double milliseconds = 0;
};

// Disparity of left into out (+inf where OpenCV marks invalid); out must be allocated.
// min_disparity: StereoSGBM's minDisparity (the range searched starts there).
bool opencv_sgbm(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 int disparities, image_view<float> out, opencv_result& result,
                 sgbm_mode mode = sgbm_mode::sgbm, int threads = 1, int min_disparity = 0);
// cv::remap (INTER_LINEAR, BORDER_CONSTANT 0) on the remap stage's fixed-point maps.
bool opencv_remap(image_view<const std::uint8_t> src, image_view<const std::int16_t> xy,
                  image_view<const std::uint16_t> fraction, image_view<std::uint8_t> dst);
// OpenCV's stereoRectify (CALIB_ZERO_DISPARITY, alpha -1) and initUndistortRectifyMap (float)
// for the rig's two cameras: the raw position of every rectified pixel, camera k's in
// map_x[k], map_y[k] (the rig's size).
bool opencv_rectification_maps(const camera_rig& rig, image_view<float> (&map_x)[2],
                               image_view<float> (&map_y)[2]);
// A rig from OpenCV FileStorage files (YAML or XML), the keys of stereoCalibrate's outputs:
// M1 or K1 or cameraMatrix1, D1 or distCoeffs1, the same with 2, R and T (camera 2 against 1), and
// image_width/image_height or imageSize (else width and height). Without OpenCV: an error.
bool opencv_read_rig(const std::vector<std::string>& paths, int width, int height, camera_rig& rig,
                     std::string& error);
bool opencv_available();
std::string opencv_version();

}  // namespace tool
}  // namespace tristereo
