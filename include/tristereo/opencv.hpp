// OpenCV adapter: tristereo's binocular matcher behind OpenCV's cv::StereoSGBM interface (and so
// cv::StereoMatcher), so that a program written for StereoSGBM switches by changing the line that
// creates it:
//
//     cv::Ptr<cv::StereoSGBM> matcher = tristereo::cv_stereo_sgm::create(0, 64);
//     matcher->compute(left, right, disparity);  // CV_16S, 4 fractional bits, -16 where invalid
//
// The only tristereo header that needs OpenCV (4.x: core, imgproc, calib3d); no other includes
// it, and the tristereo::tristereo target does not link it. Errors are cv::Exception, with
// tristereo's status message where tristereo found them. docs/DESIGN.md ("The OpenCV adapter")
// maps each StereoSGBM parameter to matcher_parameters.
#pragma once

#include "core/config.hpp"

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include "pipelines/binocular.hpp"

TRISTEREO_NAMESPACE_BEGIN

namespace detail {

// The executor contract (core/executor.hpp) on OpenCV's threads, so that cv::setNumThreads
// governs the adapter as it governs OpenCV (the result is the same for every thread count).
struct opencv_executor {
  template <class F>
  void parallel_for(int count, const F& f) const {
    cv::parallel_for_(
        cv::Range(0, count),
        [&f](const cv::Range& r) {
          for (int i = r.start; i < r.end; ++i) f(i);
        },
        count);
  }
  int concurrency() const { return cv::getNumThreads(); }
};

[[noreturn]] inline void opencv_fail(int code, const std::string& message) {
  CV_Error(code, "tristereo: " + message);
}
[[noreturn]] inline void opencv_fail(const status& s) {
  int code = cv::Error::StsError;
  switch (s.code()) {
    case errc::empty_image:
    case errc::size_mismatch:
      code = cv::Error::StsBadSize;
      break;
    case errc::bad_disparity_range:
    case errc::bad_parameter:
      code = cv::Error::StsOutOfRange;
      break;
    case errc::out_of_memory:
      code = cv::Error::StsNoMem;
      break;
    default:
      break;
  }
  opencv_fail(code, s.message());
}

// An image as the matcher reads it, 8-bit grey: CV_8UC1 as it is (no copy, any row step);
// colour as cv::cvtColor(BGR2GRAY) makes it; 16-bit samples shifted down so that the image's
// largest keeps its top 8 bits, as the tristereo tool reads a 16-bit file (load_grey8 in
// examples/tool/image_io.cpp: each image on its own; census needs only the order of
// intensities). grey and grey16 hold the conversions between calls.
inline image_view<const std::uint8_t> opencv_grey8(const cv::Mat& in, cv::Mat& grey,
                                                   cv::Mat& grey16) {
  cv::Mat src = in;
  if (in.channels() == 3) {
    cv::Mat& g = in.depth() == CV_8U ? grey : grey16;
    cv::cvtColor(in, g, cv::COLOR_BGR2GRAY);
    src = g;
  }
  if (src.depth() == CV_16U) {
    double largest = 0;
    cv::minMaxLoc(src, nullptr, &largest);
    int bits = 0;
    while ((static_cast<unsigned>(largest) >> bits) != 0) ++bits;
    const int shift = bits > 8 ? bits - 8 : 0;
    grey.create(src.size(), CV_8UC1);
    for (int y = 0; y < src.rows; ++y) {
      const std::uint16_t* s = src.ptr<std::uint16_t>(y);
      std::uint8_t* g = grey.ptr<std::uint8_t>(y);
      for (int x = 0; x < src.cols; ++x) g[x] = static_cast<std::uint8_t>(s[x] >> shift);
    }
    src = grey;
  }
  return {src.ptr<std::uint8_t>(), src.cols, src.rows, static_cast<std::ptrdiff_t>(src.step)};
}

}  // namespace detail

// binocular<Census, Aggregation, Hierarchy> as a cv::StereoSGBM. The pipeline is fixed at
// compile time (the tool's default: 9x7 census, 8 paths, one level); the matcher is built on
// the first compute() and rebuilt only when the image size or a parameter changes.
//
// compute() takes CV_8U or CV_16U images, grey or BGR, of any size and row step (ROI views
// too), left and right of one size and type, and writes CV_16S disparities of the left image
// as StereoSGBM does: 4 fractional bits, (minDisparity - 1) * 16 where invalid (-16 with
// minDisparity 0).
//
// The StereoSGBM parameters, as set (the getters return them) and as mapped to
// matcher_parameters (parameters() gives the result):
//   minDisparity       min_disparity: minDisparity .. minDisparity + N - 1 are searched
//                      (negative allowed; a multiple of 2^(levels - 1) with a hierarchy)
//   numDisparities     disparities: any N from 1 to the image width
//                      (OpenCV's multiple of 16 is not needed)
//   blockSize          ignored: the census window is the Census parameter (census_5x5,
//                      census_7x7 or census_9x7)
//   P1, P2             penalties.p1, p2 in census-cost units (a pixel's cost is the Hamming
//                      distance of its codes, at most 62 for 9x7), not OpenCV's 8 x blockSize^2
//                      scale; <= 0 keeps the base parameters' (24 and 160 by default). P2 needs
//                      P1 <= P2 < 255, or exact_sums in set_parameters() for a larger one
//   disp12MaxDiff      lr_tolerance: px; < 0 turns the left-right check off (as StereoBM; the
//                      default here), 0 demands equality
//   preFilterCap       ignored (census needs no prefilter)
//   uniquenessRatio    uniqueness = uniquenessRatio / 100, in [0, 100): the same test as
//                      StereoSGBM's, against the best non-adjacent disparity
//   speckleWindowSize  speckle_size; <= 0 turns the speckle filter off
//   speckleRange       speckle_range, px (StereoSGBM's filter compares 16 x speckleRange on its
//                      CV_16S output, as tristereo's does on its own)
//   mode               ignored: the paths are the Aggregation parameter
// Not done: StereoSGBM's 3x3 median filter of its output.
template <class Census = census_9x7, class Aggregation = sgm<8>, class Hierarchy = levels<1>>
class basic_cv_stereo_sgm : public cv::StereoSGBM {
 public:
  using matcher_type = binocular<Census, Aggregation, Hierarchy>;

  // StereoSGBM::create's arguments, in its order and with its defaults, except that the
  // left-right check is off unless disp12_max_diff >= 0 (StereoSGBM checks by default).
  static cv::Ptr<basic_cv_stereo_sgm> create(int min_disparity = 0, int num_disparities = 16,
                                             int block_size = 3, int p1 = 0, int p2 = 0,
                                             int disp12_max_diff = -1, int pre_filter_cap = 0,
                                             int uniqueness_ratio = 0, int speckle_window_size = 0,
                                             int speckle_range = 0,
                                             int mode = cv::StereoSGBM::MODE_SGBM) {
    cv::Ptr<basic_cv_stereo_sgm> m = cv::makePtr<basic_cv_stereo_sgm>();
    opencv_settings& s = m->settings_;
    s.min_disparity = min_disparity;
    s.num_disparities = num_disparities;
    s.block_size = block_size;
    s.p1 = p1;
    s.p2 = p2;
    s.disp12_max_diff = disp12_max_diff;
    s.pre_filter_cap = pre_filter_cap;
    s.uniqueness_ratio = uniqueness_ratio;
    s.speckle_window_size = speckle_window_size;
    s.speckle_range = speckle_range;
    s.mode = mode;
    return m;
  }

  void compute(cv::InputArray left, cv::InputArray right, cv::OutputArray disparity) override {
    const cv::Mat l = left.getMat(), r = right.getMat();
    if (l.empty() || r.empty()) detail::opencv_fail({errc::empty_image, "empty image"});
    if ((l.depth() != CV_8U && l.depth() != CV_16U) || (l.channels() != 1 && l.channels() != 3))
      detail::opencv_fail(cv::Error::StsUnsupportedFormat,
                          "images must be CV_8U or CV_16U, with 1 (grey) or 3 (BGR) channels");
    if (r.type() != l.type())
      detail::opencv_fail(cv::Error::StsUnmatchedFormats, "left and right images differ in type");
    if (r.size() != l.size())
      detail::opencv_fail(
          cv::Error::StsUnmatchedSizes,
          cv::format("left image is %dx%d, right image %dx%d", l.cols, l.rows, r.cols, r.rows));
    if (!matcher_ || changed_ || matcher_->width() != l.cols || matcher_->height() != l.rows) {
      const matcher_parameters p = parameters();
      matcher_.reset();  // free the old one's memory first
      auto m = std::make_unique<matcher_type>(l.cols, l.rows, p);
      if (!m->state()) detail::opencv_fail(m->state());
      matcher_ = std::move(m);
      changed_ = false;
    }
    const image_view<const std::uint8_t> base = detail::opencv_grey8(l, left_[0], left_[1]);
    const image_view<const std::uint8_t> other = detail::opencv_grey8(r, right_[0], right_[1]);
    disparity.create(l.size(), CV_16S);
    cv::Mat d = disparity.getMat();
    const image_view<std::int16_t> out(d.ptr<std::int16_t>(), d.cols, d.rows,
                                       static_cast<std::ptrdiff_t>(d.step1()));
    if (status s = matcher_->compute(base, other, out, detail::opencv_executor{}); !s)
      detail::opencv_fail(s);
    // tristereo marks invalid pixels with -16 unless the range reaches below 0
    // (invalid_fixed_disparity_for); StereoSGBM always with (minDisparity - 1) * 16
    const int m = matcher_->parameters().min_disparity;
    if (m > 0) {
      const auto invalid = static_cast<std::int16_t>((m - 1) * (1 << disparity_fraction_bits));
      for (int y = 0; y < out.height; ++y)
        for (std::int16_t& v : cv::Mat_<std::int16_t>(d.row(y)))
          if (v == invalid_fixed_disparity) v = invalid;
    }
  }

  // The matcher_parameters compute() uses: the base ones (set_parameters) with the values that
  // StereoSGBM names mapped in (see the class comment). Throws where one cannot be mapped; the
  // matcher's own checks (N against the width, P1 <= P2, ...) come in compute().
  matcher_parameters parameters() const {
    const opencv_settings& s = settings_;
    matcher_parameters p = base_;
    p.min_disparity = s.min_disparity;
    p.disparities = s.num_disparities;
    if (s.p1 > 0) p.penalties.p1 = penalty(s.p1, "P1");
    if (s.p2 > 0) p.penalties.p2 = penalty(s.p2, "P2");
    if (s.uniqueness_ratio < 0 || s.uniqueness_ratio >= 100)
      detail::opencv_fail(
          cv::Error::StsOutOfRange,
          cv::format("uniquenessRatio %d is not in [0, 100) percent", s.uniqueness_ratio));
    p.uniqueness = static_cast<float>(s.uniqueness_ratio) / 100.0f;
    p.lr_tolerance = s.disp12_max_diff < 0 ? -1 : s.disp12_max_diff;
    p.speckle_size = s.speckle_window_size > 0 ? s.speckle_window_size : 0;
    if (s.speckle_window_size > 0) p.speckle_range = static_cast<float>(s.speckle_range);
    return p;
  }
  // The tristereo parameters StereoSGBM has no name for (exact_sums, subpixel, the adaptive P2
  // scale, max_threads, ...). The fields it names are taken from its setters instead
  // (disparities, uniqueness, lr_tolerance, and penalties.p1 / p2 and the speckle filter's
  // unless P1 / P2 / speckleWindowSize <= 0).
  void set_parameters(const matcher_parameters& base) {
    base_ = base;
    changed_ = true;
  }
  // The matcher of the last compute() (its timing(); null before the first).
  const matcher_type* matcher() const noexcept { return matcher_.get(); }

  int getMinDisparity() const override { return settings_.min_disparity; }
  void setMinDisparity(int v) override { set(settings_.min_disparity, v); }
  int getNumDisparities() const override { return settings_.num_disparities; }
  void setNumDisparities(int v) override { set(settings_.num_disparities, v); }
  int getBlockSize() const override { return settings_.block_size; }
  void setBlockSize(int v) override { settings_.block_size = v; }
  int getSpeckleWindowSize() const override { return settings_.speckle_window_size; }
  void setSpeckleWindowSize(int v) override { set(settings_.speckle_window_size, v); }
  int getSpeckleRange() const override { return settings_.speckle_range; }
  void setSpeckleRange(int v) override { set(settings_.speckle_range, v); }
  int getDisp12MaxDiff() const override { return settings_.disp12_max_diff; }
  void setDisp12MaxDiff(int v) override { set(settings_.disp12_max_diff, v); }
  int getPreFilterCap() const override { return settings_.pre_filter_cap; }
  void setPreFilterCap(int v) override { settings_.pre_filter_cap = v; }
  int getUniquenessRatio() const override { return settings_.uniqueness_ratio; }
  void setUniquenessRatio(int v) override { set(settings_.uniqueness_ratio, v); }
  int getP1() const override { return settings_.p1; }
  void setP1(int v) override { set(settings_.p1, v); }
  int getP2() const override { return settings_.p2; }
  void setP2(int v) override { set(settings_.p2, v); }
  int getMode() const override { return settings_.mode; }
  void setMode(int v) override { settings_.mode = v; }

 private:
  // StereoSGBM's parameters as set.
  struct opencv_settings {
    int min_disparity = 0, num_disparities = 16, block_size = 3, p1 = 0, p2 = 0;
    int disp12_max_diff = -1, pre_filter_cap = 0, uniqueness_ratio = 0;
    int speckle_window_size = 0, speckle_range = 0, mode = cv::StereoSGBM::MODE_SGBM;
  };

  void set(int& field, int v) {
    changed_ = changed_ || field != v;
    field = v;
  }
  static std::uint16_t penalty(int v, const char* name) {
    if (v > 0xFFFF)
      detail::opencv_fail(cv::Error::StsOutOfRange, cv::format("%s %d exceeds 65535", name, v));
    return static_cast<std::uint16_t>(v);
  }

  opencv_settings settings_{};
  matcher_parameters base_{};
  bool changed_ = true;
  std::unique_ptr<matcher_type> matcher_;
  cv::Mat left_[2], right_[2];  // grey conversions (8 and 16 bit) kept between calls
};

using cv_stereo_sgm = basic_cv_stereo_sgm<>;

TRISTEREO_NAMESPACE_END
