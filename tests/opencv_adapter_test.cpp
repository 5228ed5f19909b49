// The OpenCV adapter (tristereo/opencv.hpp) against the native API: the same CV_16S bits on a
// Middlebury scene in grey, BGR, 16 bit (read back as the tool reads such a file) and ROI views;
// the parameters through the StereoSGBM setters and getters; bad input as cv::Exception.
#include <catch2/catch.hpp>

#include <cstdint>
#include <string>

#include <opencv2/imgcodecs.hpp>
#include <tristereo/opencv.hpp>

#include "image_io.hpp"

using namespace tristereo;
using Catch::Matchers::Contains;

namespace {

const std::string scene = std::string(TRISTEREO_TEST_DATA) + "/middlebury/tsukuba/";

cv::Mat read(const std::string& file) {
  const cv::Mat m = cv::imread(scene + file, cv::IMREAD_COLOR);
  REQUIRE(!m.empty());
  return m;
}
cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}
image_view<const std::uint8_t> view(const cv::Mat& m) {
  REQUIRE(m.type() == CV_8UC1);
  return {m.ptr<std::uint8_t>(), m.cols, m.rows, static_cast<std::ptrdiff_t>(m.step)};
}

// The native API's fixed-point disparities (binocular<>, the adapter's pipeline).
cv::Mat native(image_view<const std::uint8_t> left, image_view<const std::uint8_t> right,
               const matcher_parameters& p) {
  binocular<> m(left.width, left.height, p);
  REQUIRE(m.state().ok());
  cv::Mat out(left.height, left.width, CV_16S);
  const image_view<std::int16_t> d(out.ptr<std::int16_t>(), out.cols, out.rows,
                                   static_cast<std::ptrdiff_t>(out.step1()));
  REQUIRE(m.compute(left, right, d).ok());
  return out;
}
cv::Mat native(const cv::Mat& left, const cv::Mat& right, const matcher_parameters& p) {
  return native(view(left), view(right), p);
}

bool same(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == CV_16SC1 && b.type() == CV_16SC1 && a.size() == b.size() &&
         cv::countNonZero(a != b) == 0;
}
int invalid(const cv::Mat& d) {
  return cv::countNonZero(d == invalid_fixed_disparity);
}

// A 16-bit image as the tool reads it from a PNG file (tool::load_grey8).
cv::Mat tool_grey8(const cv::Mat& grey16, const std::string& name) {
  const std::string path = std::string(TRISTEREO_TEST_BINARY_DIR) + "/opencv_adapter_" + name;
  REQUIRE(cv::imwrite(path, grey16));
  image<std::uint8_t> g;
  REQUIRE(tool::load_grey8(path, g).ok());
  return cv::Mat(g.height(), g.width(), CV_8UC1, g.data(), static_cast<std::size_t>(g.stride()))
      .clone();
}

}  // namespace

TEST_CASE("the adapter gives the native API's disparities in grey, BGR and ROI views", "[opencv]") {
  const cv::Mat left = read("left.png"), right = read("right.png");
  const cv::Mat left_grey = grey(left), right_grey = grey(right);
  cv::Ptr<cv_stereo_sgm> sgm = cv_stereo_sgm::create(0, 16);
  const cv::Mat expected = native(left_grey, right_grey, sgm->parameters());

  cv::Mat d;
  sgm->compute(left_grey, right_grey, d);
  CHECK(same(d, expected));
  const cv_stereo_sgm::matcher_type* built = sgm->matcher();
  sgm->compute(left, right, d);  // BGR, converted as cv::cvtColor(BGR2GRAY) does
  CHECK(same(d, expected));
  CHECK(sgm->matcher() == built);  // same size and parameters: kept

  // ROI views (rows that do not follow each other), in and out
  const cv::Rect roi(7, 5, 301, 250);
  REQUIRE(!left_grey(roi).isContinuous());
  const cv::Mat expected_roi = native(left_grey(roi), right_grey(roi), sgm->parameters());
  sgm->compute(left_grey(roi), right_grey(roi), d);
  CHECK(same(d, expected_roi));
  CHECK(sgm->matcher()->width() == roi.width);
  cv::Mat frame(300, 400, CV_16S, cv::Scalar(1234));
  cv::Mat inside = frame(cv::Rect(3, 2, roi.width, roi.height));
  sgm->compute(left(roi), right(roi), inside);
  CHECK(inside.ptr<std::int16_t>() == frame.ptr<std::int16_t>(2) + 3);  // written in place
  CHECK(same(inside, expected_roi));
  CHECK(cv::countNonZero(frame.row(0) != 1234) == 0);
  CHECK(cv::countNonZero(frame.col(2) != 1234) == 0);

  // the size back: rebuilt, the same numbers on one thread as on OpenCV's default (above:
  // cv::getNumThreads(), the cores)
  const int threads = cv::getNumThreads();
  INFO("OpenCV threads: " << threads);
  cv::setNumThreads(1);
  sgm->compute(left, right, d);
  cv::setNumThreads(threads);
  CHECK(sgm->matcher()->width() == left.cols);
  CHECK(same(d, expected));
}

TEST_CASE("16-bit input is scaled to 8 bits as the tool reads a 16-bit file", "[opencv]") {
  const cv::Mat left = read("left.png"), right = read("right.png");
  cv::Ptr<cv_stereo_sgm> sgm = cv_stereo_sgm::create(0, 16);
  cv::Mat d;
  // grey, 10 significant bits (shifted by 2) on the left, 16 on the right (by 8)
  cv::Mat left16, right16;
  grey(left).convertTo(left16, CV_16U, 4.0);
  grey(right).convertTo(right16, CV_16U, 257.0);
  sgm->compute(left16, right16, d);
  CHECK(same(d, native(tool_grey8(left16, "left16.png"), tool_grey8(right16, "right16.png"),
                       sgm->parameters())));
  // BGR: to 16-bit grey as cv::cvtColor does, then as the tool
  cv::Mat left_bgr16, right_bgr16;
  left.convertTo(left_bgr16, CV_16U, 64.0);
  right.convertTo(right_bgr16, CV_16U, 64.0);
  sgm->compute(left_bgr16, right_bgr16, d);
  cv::Mat left_grey16, right_grey16;
  cv::cvtColor(left_bgr16, left_grey16, cv::COLOR_BGR2GRAY);
  cv::cvtColor(right_bgr16, right_grey16, cv::COLOR_BGR2GRAY);
  CHECK(same(d, native(tool_grey8(left_grey16, "left_grey16.png"),
                       tool_grey8(right_grey16, "right_grey16.png"), sgm->parameters())));
}

TEST_CASE("StereoSGBM's parameters map to matcher_parameters and round-trip", "[opencv]") {
  cv::Ptr<cv::StereoSGBM> as_sgbm =
      cv_stereo_sgm::create(0, 32, 5, 20, 140, 1, 31, 10, 50, 2, cv::StereoSGBM::MODE_HH);
  CHECK(as_sgbm->getMinDisparity() == 0);
  CHECK(as_sgbm->getNumDisparities() == 32);
  CHECK(as_sgbm->getBlockSize() == 5);
  CHECK(as_sgbm->getP1() == 20);
  CHECK(as_sgbm->getP2() == 140);
  CHECK(as_sgbm->getDisp12MaxDiff() == 1);
  CHECK(as_sgbm->getPreFilterCap() == 31);
  CHECK(as_sgbm->getUniquenessRatio() == 10);
  CHECK(as_sgbm->getSpeckleWindowSize() == 50);
  CHECK(as_sgbm->getSpeckleRange() == 2);
  CHECK(as_sgbm->getMode() == cv::StereoSGBM::MODE_HH);
  auto* sgm = dynamic_cast<cv_stereo_sgm*>(as_sgbm.get());
  REQUIRE(sgm != nullptr);
  matcher_parameters p = sgm->parameters();
  CHECK(p.disparities == 32);
  CHECK(p.penalties.p1 == 20);
  CHECK(p.penalties.p2 == 140);
  CHECK(p.lr_tolerance == 1);
  CHECK(p.uniqueness == 0.10f);
  CHECK(p.speckle_size == 50);
  CHECK(p.speckle_range == 2.0f);

  // with every post-filter on: the native result, bit for bit, with invalid pixels
  const cv::Mat left = grey(read("left.png")), right = grey(read("right.png"));
  cv::Mat d;
  as_sgbm->compute(left, right, d);
  const cv::Mat expected = native(left, right, p);
  CHECK(same(d, expected));
  CHECK(invalid(expected) > 1000);

  // setters, then getters
  cv::Ptr<cv::StereoMatcher> matcher = as_sgbm;
  matcher->setNumDisparities(48);
  matcher->setBlockSize(7);
  matcher->setDisp12MaxDiff(-1);
  matcher->setSpeckleWindowSize(0);
  matcher->setSpeckleRange(3);
  as_sgbm->setP1(0);
  as_sgbm->setP2(0);
  as_sgbm->setUniquenessRatio(15);
  as_sgbm->setPreFilterCap(63);
  as_sgbm->setMode(cv::StereoSGBM::MODE_SGBM_3WAY);
  CHECK(matcher->getNumDisparities() == 48);
  CHECK(matcher->getBlockSize() == 7);
  CHECK(matcher->getDisp12MaxDiff() == -1);
  CHECK(matcher->getSpeckleWindowSize() == 0);
  CHECK(matcher->getSpeckleRange() == 3);
  CHECK(as_sgbm->getP1() == 0);
  CHECK(as_sgbm->getP2() == 0);
  CHECK(as_sgbm->getUniquenessRatio() == 15);
  CHECK(as_sgbm->getPreFilterCap() == 63);
  CHECK(as_sgbm->getMode() == cv::StereoSGBM::MODE_SGBM_3WAY);
  p = sgm->parameters();
  const matcher_parameters defaults;
  CHECK(p.disparities == 48);
  CHECK(p.penalties.p1 == defaults.penalties.p1);  // P1, P2 <= 0: the base parameters'
  CHECK(p.penalties.p2 == defaults.penalties.p2);
  CHECK(p.lr_tolerance == -1);
  CHECK(p.uniqueness == 0.15f);
  CHECK(p.speckle_size == 0);
  CHECK(p.speckle_range == defaults.speckle_range);  // filter off: the base parameters'

  // the base parameters for what StereoSGBM does not name
  matcher_parameters base;
  base.exact_sums = true;
  base.subpixel = false;
  base.penalties.p1 = 30;
  base.penalties.p2 = 400;  // needs exact_sums
  sgm->set_parameters(base);
  p = sgm->parameters();
  CHECK(p.exact_sums);
  CHECK(!p.subpixel);
  CHECK(p.penalties.p1 == 30);
  CHECK(p.penalties.p2 == 400);
  CHECK(p.disparities == 48);  // StereoSGBM's value, not the base's 64
  as_sgbm->compute(left, right, d);
  CHECK(same(d, native(left, right, p)));
  CHECK(sgm->matcher()->parameters().exact_sums);
}

TEST_CASE("minDisparity: the native API's range, and StereoSGBM's invalid value", "[opencv]") {
  const cv::Mat left = grey(read("left.png")), right = grey(read("right.png"));
  for (int m : {-8, 5}) {
    INFO("minDisparity " << m);
    cv::Ptr<cv_stereo_sgm> sgm = cv_stereo_sgm::create(m, 24);
    sgm->setDisp12MaxDiff(1);  // so that some pixels are invalid
    const matcher_parameters p = sgm->parameters();
    CHECK(p.min_disparity == m);
    cv::Mat d;
    sgm->compute(left, right, d);
    cv::Mat expected = native(left, right, p);
    // StereoSGBM's invalid value is (minDisparity - 1) * 16 for every minDisparity; tristereo's
    // is -16 where that lies below the range
    const auto opencv_invalid = static_cast<std::int16_t>((m - 1) * 16);
    CHECK(invalid(expected) + cv::countNonZero(expected == opencv_invalid) > 1000);
    expected.setTo(opencv_invalid, expected == invalid_fixed_disparity_for(m));
    CHECK(same(d, expected));
    double lo = 0, hi = 0;
    cv::minMaxLoc(d, &lo, &hi, nullptr, nullptr, d != opencv_invalid);
    CHECK(lo >= m * 16);
    CHECK(hi <= (m + 23) * 16);
  }
}

TEST_CASE("bad input and parameters raise cv::Exception with the reason", "[opencv]") {
  cv::Mat left(40, 60, CV_8UC1), right(40, 60, CV_8UC1), d;
  cv::randu(left, 0, 256);
  cv::randu(right, 0, 256);
  cv::Ptr<cv_stereo_sgm> sgm = cv_stereo_sgm::create(0, 16);
  sgm->compute(left, right, d);

  CHECK_THROWS_WITH(sgm->compute(cv::Mat(), right, d), Contains("tristereo: empty image"));
  CHECK_THROWS_WITH(sgm->compute(left, cv::Mat(), d), Contains("empty image"));
  for (int type : {CV_16SC1, CV_32FC1, CV_8UC2, CV_8UC4, CV_16UC4}) {
    const cv::Mat bad(40, 60, type, cv::Scalar::all(0));
    CHECK_THROWS_WITH(sgm->compute(bad, bad, d), Contains("must be CV_8U or CV_16U"));
  }
  cv::Mat right16;
  right.convertTo(right16, CV_16U);
  CHECK_THROWS_WITH(sgm->compute(left, right16, d), Contains("differ in type"));
  CHECK_THROWS_WITH(sgm->compute(left, right(cv::Rect(0, 0, 59, 40)), d),
                    Contains("left image is 60x40, right image 59x40"));

  // a parameter at a time (each fixed again before the next)
  sgm->setNumDisparities(0);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("at least 1"));
  sgm->setNumDisparities(61);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("exceeds the image width"));
  sgm->setNumDisparities(16);
  sgm->setMinDisparity(50);  // 50 .. 65 passes the width of 60
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("must lie inside (-width, width)"));
  sgm->setMinDisparity(0);
  sgm->setP1(200);
  sgm->setP2(100);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("P2 must be at least P1"));
  sgm->setP1(0);
  sgm->setP2(300);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("P2 < 255"));
  sgm->setP2(70000);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("P2 70000 exceeds 65535"));
  sgm->setP2(0);
  sgm->setUniquenessRatio(100);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("uniquenessRatio 100"));
  sgm->setUniquenessRatio(5);
  sgm->setSpeckleWindowSize(20);
  sgm->setSpeckleRange(-1);
  CHECK_THROWS_WITH(sgm->compute(left, right, d), Contains("speckle range"));
  CHECK_THROWS_AS(sgm->compute(left, right, d), cv::Exception);
  sgm->setSpeckleRange(1);

  // and then it works again
  d.release();
  sgm->compute(left, right, d);
  CHECK(same(d, native(left, right, sgm->parameters())));
}
