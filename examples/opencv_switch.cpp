// A small OpenCV StereoSGBM program, switched to tristereo by changing one line (the matcher's
// create): it reads a rectified pair, computes the disparity of the left image and writes it
// colourised, black where invalid.
//
//     opencv_switch LEFT RIGHT OUT.png [NUM_DISPARITIES (64)]
#include <cstdio>
#include <cstdlib>

#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <tristereo/opencv.hpp>

int main(int argc, char** argv) {
  if (argc < 4 || argc > 5) {
    std::fprintf(stderr, "usage: %s LEFT RIGHT OUT.png [NUM_DISPARITIES]\n", argv[0]);
    return 2;
  }
  const int n = argc == 5 ? std::atoi(argv[4]) : 64;
  const cv::Mat left = cv::imread(argv[1]), right = cv::imread(argv[2]);
  if (left.empty() || right.empty()) {
    std::fprintf(stderr, "cannot read %s\n", left.empty() ? argv[1] : argv[2]);
    return 2;
  }

  // The one line: tristereo's penalties are for census costs (its defaults, P1 = P2 = 0 here)
  // and its census window is fixed (blockSize is ignored); the rest is StereoSGBM's interface.
  // cv::Ptr<cv::StereoMatcher> matcher = cv::StereoSGBM::create(0, n, 7, 8 * 3 * 49, 32 * 3 * 49);
  cv::Ptr<cv::StereoMatcher> matcher = tristereo::cv_stereo_sgm::create(0, n, 7);

  cv::Mat disparity;  // CV_16S, 4 fractional bits, negative where invalid
  try {
    matcher->compute(left, right, disparity);
  } catch (const cv::Exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  cv::Mat scaled, colour;
  disparity.convertTo(scaled, CV_8U, 255.0 / (16.0 * (n > 1 ? n - 1 : 1)));
  cv::applyColorMap(scaled, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar::all(0), disparity < 0);
  if (!cv::imwrite(argv[3], colour)) {
    std::fprintf(stderr, "cannot write %s\n", argv[3]);
    return 2;
  }
  std::printf("%dx%d, %d disparities: %s\n", left.cols, left.rows, n, argv[3]);
  return 0;
}
