#include "opencv_baseline.hpp"

#include <chrono>
#include <limits>

#if TRISTEREO_WITH_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#endif

namespace tristereo {
namespace tool {

#if TRISTEREO_WITH_OPENCV
bool opencv_available() {
  return true;
}
std::string opencv_version() {
  return CV_VERSION;
}

bool opencv_sgbm(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
                 int disparities, image_view<float> out, opencv_result& result, sgbm_mode mode,
                 int threads, int min_disparity) {
  // numDisparities must be a multiple of 16 for OpenCV
  const int n = (disparities + 15) / 16 * 16;
  const int opencv_mode = mode == sgbm_mode::sgbm        ? cv::StereoSGBM::MODE_SGBM
                          : mode == sgbm_mode::sgbm_3way ? cv::StereoSGBM::MODE_SGBM_3WAY
                          : mode == sgbm_mode::hh        ? cv::StereoSGBM::MODE_HH
                                                         : cv::StereoSGBM::MODE_HH4;
  cv::setNumThreads(threads);
  auto sgbm =
      cv::StereoSGBM::create(min_disparity, n, 7, 8 * 49, 32 * 49, -1, 0, 0, 0, 0, opencv_mode);
  const cv::Mat l(left.height, left.width, CV_8UC1, const_cast<std::uint8_t*>(left.data),
                  static_cast<std::size_t>(left.stride));
  const cv::Mat r(right.height, right.width, CV_8UC1, const_cast<std::uint8_t*>(right.data),
                  static_cast<std::size_t>(right.stride));
  cv::Mat d;
  const auto t0 = std::chrono::steady_clock::now();
  sgbm->compute(l, r, d);
  result.milliseconds =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  for (int y = 0; y < out.height; ++y) {
    const short* s = d.ptr<short>(y);
    for (int x = 0; x < out.width; ++x)
      out(x, y) = s[x] < min_disparity * 16 ? std::numeric_limits<float>::infinity()
                                            : static_cast<float>(s[x]) / 16.0f;
  }
  return true;
}
#else
bool opencv_available() {
  return false;
}
std::string opencv_version() {
  return "not built";
}
bool opencv_sgbm(image_view<const std::uint8_t>, image_view<const std::uint8_t>, int,
                 image_view<float>, opencv_result&, sgbm_mode, int, int) {
  return false;
}
#endif

}  // namespace tool
}  // namespace tristereo
