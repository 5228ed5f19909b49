#include "opencv_baseline.hpp"

#include <chrono>
#include <limits>

#if TRISTEREO_WITH_OPENCV
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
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
bool opencv_remap(image_view<const std::uint8_t> src, image_view<const std::int16_t> xy,
                  image_view<const std::uint16_t> fraction, image_view<std::uint8_t> dst) {
  const cv::Mat s(src.height, src.width, CV_8UC1, const_cast<std::uint8_t*>(src.data),
                  static_cast<std::size_t>(src.stride));
  const cv::Mat m1(xy.height, xy.width / 2, CV_16SC2, const_cast<std::int16_t*>(xy.data),
                   static_cast<std::size_t>(xy.stride) * sizeof(std::int16_t));
  const cv::Mat m2(fraction.height, fraction.width, CV_16UC1,
                   const_cast<std::uint16_t*>(fraction.data),
                   static_cast<std::size_t>(fraction.stride) * sizeof(std::uint16_t));
  cv::Mat d(dst.height, dst.width, CV_8UC1, dst.data, static_cast<std::size_t>(dst.stride));
  cv::remap(s, d, m1, m2, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  return true;
}

bool opencv_rectification_maps(const camera_rig& rig, image_view<float> (&map_x)[2],
                               image_view<float> (&map_y)[2]) {
  const camera_model* cams[2] = {&rig.base, &rig.right};
  cv::Mat k[2], d[2];
  for (int i = 0; i < 2; ++i) {
    k[i] = (cv::Mat_<double>(3, 3) << cams[i]->fx, 0, cams[i]->cx, 0, cams[i]->fy, cams[i]->cy, 0,
            0, 1);
    d[i] = cv::Mat(1, 5, CV_64F, const_cast<double*>(cams[i]->distortion)).clone();
  }
  const cv::Mat r = cv::Mat(3, 3, CV_64F, const_cast<double*>(rig.right.rotation)).clone();
  const cv::Mat t = cv::Mat(3, 1, CV_64F, const_cast<double*>(rig.right.translation)).clone();
  const cv::Size size(rig.base.width, rig.base.height);
  cv::Mat r1, r2, p1, p2, q;
  cv::stereoRectify(k[0], d[0], k[1], d[1], size, r, t, r1, r2, p1, p2, q, cv::CALIB_ZERO_DISPARITY,
                    -1, size);
  for (int i = 0; i < 2; ++i) {
    cv::Mat mx(size, CV_32FC1, map_x[i].data, static_cast<std::size_t>(map_x[i].stride) * 4),
        my(size, CV_32FC1, map_y[i].data, static_cast<std::size_t>(map_y[i].stride) * 4);
    cv::initUndistortRectifyMap(k[i], d[i], i == 0 ? r1 : r2, i == 0 ? p1 : p2, size, CV_32FC1, mx,
                                my);
  }
  return true;
}
#else
bool opencv_remap(image_view<const std::uint8_t>, image_view<const std::int16_t>,
                  image_view<const std::uint16_t>, image_view<std::uint8_t>) {
  return false;
}
bool opencv_rectification_maps(const camera_rig&, image_view<float> (&)[2],
                               image_view<float> (&)[2]) {
  return false;
}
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
