#include "opencv_baseline.hpp"

#include <algorithm>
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
bool opencv_read_rig(const std::vector<std::string>& paths, int width, int height, camera_rig& rig,
                     std::string& error) {
  std::vector<cv::FileStorage> files;
  try {
    for (const std::string& p : paths) {
      files.emplace_back(p, cv::FileStorage::READ);
      if (!files.back().isOpened()) {
        error = "OpenCV cannot read '" + p + "'";
        return false;
      }
    }
    // the first of the names any file holds
    auto node = [&](std::initializer_list<const char*> names) {
      for (const char* name : names)
        for (auto& f : files)
          if (!f[name].empty()) return f[name];
      return cv::FileNode();
    };
    // at least least and at most most numbers of the first matrix found under names
    auto matrix = [&](std::initializer_list<const char*> names, int least, int most, double* out) {
      cv::Mat m;
      const cv::FileNode n = node(names);
      if (!n.empty()) n >> m;
      if (m.empty() || static_cast<int>(m.total()) < least) return false;
      m.convertTo(m, CV_64F);
      const double* v = m.ptr<double>();
      for (int i = 0; i < std::min(most, static_cast<int>(m.total())); ++i) out[i] = v[i];
      return true;
    };
    double k[2][9], d[2][5] = {{0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
    if (!matrix({"M1", "K1", "cameraMatrix1"}, 9, 9, k[0]) ||
        !matrix({"M2", "K2", "cameraMatrix2"}, 9, 9, k[1]) ||
        !matrix({"R", "R_12"}, 9, 9, rig.right.rotation) ||
        !matrix({"T", "T_12"}, 3, 3, rig.right.translation)) {
      error = "the OpenCV calibration needs M1 (or K1), M2 (or K2), R and T";
      return false;
    }
    matrix({"D1", "distCoeffs1"}, 4, 5, d[0]);  // k1 k2 p1 p2 (k3); more are not modelled
    matrix({"D2", "distCoeffs2"}, 4, 5, d[1]);
    int size[2] = {width, height};
    if (!node({"image_width"}).empty()) {
      size[0] = static_cast<int>(node({"image_width"}));
      size[1] = static_cast<int>(node({"image_height"}));
    } else if (!node({"imageSize"}).empty()) {
      std::vector<int> v;
      node({"imageSize"}) >> v;
      if (v.size() == 2) {
        size[0] = v[0];
        size[1] = v[1];
      }
    }
    camera_model* cams[2] = {&rig.base, &rig.right};
    for (int i = 0; i < 2; ++i) {
      cams[i]->width = size[0];
      cams[i]->height = size[1];
      cams[i]->fx = k[i][0];
      cams[i]->cx = k[i][2];
      cams[i]->fy = k[i][4];
      cams[i]->cy = k[i][5];
      for (int j = 0; j < 5; ++j) cams[i]->distortion[j] = d[i][j];
    }
    rig.has_top = false;
    return true;
  } catch (const cv::Exception& e) {
    error = std::string("OpenCV: ") + e.what();
    return false;
  }
}
#else
bool opencv_read_rig(const std::vector<std::string>&, int, int, camera_rig&, std::string& error) {
  error = "this tristereo was built without OpenCV, which reads OpenCV's YAML and XML";
  return false;
}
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
