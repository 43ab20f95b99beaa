#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/camera_electronics.hpp>

namespace sarpd::sim {
namespace {

WorldLook plainLook() {
  WorldLook look;
  look.haze_density = 0.0;
  look.jpeg_quality = 0;
  look.auto_exposure = false;
  return look;
}

double meanGrey(const cv::Mat& bgr) {
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  return cv::mean(grey)[0];
}

TEST(CameraElectronics, WithEverythingOffTheImagesPassUnchanged) {
  CameraElectronics e(plainLook(), 1);
  cv::Mat left(48, 64, CV_8UC3, cv::Scalar(10, 100, 200));
  cv::Mat right = left.clone();
  const cv::Mat before = left.clone();
  e.process(left, right, 0);
  EXPECT_EQ(cv::norm(left, before, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(right, before, cv::NORM_INF), 0.0);
  EXPECT_EQ(e.gain(), 1.0);
}

TEST(CameraElectronics, AutoExposureBringsADarkSceneTowardItsTarget) {
  WorldLook look = plainLook();
  look.auto_exposure = true;
  look.auto_exposure_target = 0.42;
  CameraElectronics e(look, 1);
  const cv::Mat dark(60, 80, CV_8UC3, cv::Scalar(50, 50, 50));
  double first = 0.0;
  double last = 0.0;
  for (std::uint64_t k = 0; k < 40; ++k) {
    cv::Mat left = dark.clone();
    cv::Mat right = dark.clone();
    e.process(left, right, k);
    if (k == 0) first = meanGrey(left);
    last = meanGrey(left);
    EXPECT_EQ(cv::norm(left, right, cv::NORM_INF), 0.0);  // one gain for both eyes
  }
  EXPECT_NEAR(first, 50.0, 1.0);         // the first frame is taken at gain 1
  EXPECT_NEAR(last, 0.42 * 255.0, 3.0);  // converged (gain 2.14, within the range)
  EXPECT_NEAR(e.gain(), 0.42 * 255.0 / 50.0, 0.05);
  // A very dark scene stops at the gain's maximum.
  CameraElectronics capped(look, 1);
  for (std::uint64_t k = 0; k < 60; ++k) {
    cv::Mat left(60, 80, CV_8UC3, cv::Scalar(5, 5, 5));
    cv::Mat right;
    capped.process(left, right, k);
  }
  EXPECT_DOUBLE_EQ(capped.gain(), ExposureControl{}.max_gain);
}

TEST(CameraElectronics, HazeVeilsTheImageByItsDensityAndIsTheSameInBothEyes) {
  WorldLook look = plainLook();
  look.haze_density = 0.2;
  CameraElectronics e(look, 7);
  cv::Mat left(90, 120, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat right = left.clone();
  e.process(left, right, 0);
  EXPECT_EQ(cv::norm(left, right, cv::NORM_INF), 0.0);
  double lo = 255.0;
  double hi = 0.0;
  cv::Mat grey;
  cv::cvtColor(left, grey, cv::COLOR_BGR2GRAY);
  cv::minMaxLoc(grey, &lo, &hi);
  // Black under a veil of 200 grey levels at densities 0.3 * 0.2 .. 0.2: within 12 .. 40, and
  // uneven (the two fields blended half and half at frame 0 reach neither end).
  EXPECT_GE(lo, 11.0);
  EXPECT_LE(hi, 41.0);
  EXPECT_GT(hi - lo, 10.0);
  // It drifts: a quarter of its period later the veil has another shape.
  cv::Mat later(90, 120, CV_8UC3, cv::Scalar(0, 0, 0));
  cv::Mat none;
  e.process(later, none, 75);
  EXPECT_GT(cv::norm(later, left, cv::NORM_INF), 3.0);
}

TEST(CameraElectronics, JpegAddsBlockArtefactsByQuality) {
  cv::Mat image(64, 64, CV_8UC3);
  cv::RNG rng(3);
  rng.fill(image, cv::RNG::UNIFORM, 0, 256);
  cv::GaussianBlur(image, image, cv::Size(0, 0), 2.0);
  std::vector<double> errors;
  for (const int q : {95, 70, 20}) {
    cv::Mat copy = image.clone();
    applyJpeg(copy, q);
    ASSERT_EQ(copy.type(), CV_8UC3);
    ASSERT_EQ(copy.size(), image.size());
    errors.push_back(cv::norm(copy, image, cv::NORM_L2) / std::sqrt(64.0 * 64.0 * 3.0));
  }
  EXPECT_GT(errors[0], 0.0);
  EXPECT_LT(errors[0], errors[1]);
  EXPECT_LT(errors[1], errors[2]);
  EXPECT_THROW(applyJpeg(image, 0), Error);
}

TEST(CameraElectronics, RefusesOtherImagesAndBadControls) {
  CameraElectronics e(plainLook(), 1);
  cv::Mat grey(10, 10, CV_8UC1, cv::Scalar(0));
  cv::Mat none;
  EXPECT_THROW(e.process(grey, none, 0), Error);
  cv::Mat left(10, 10, CV_8UC3);
  cv::Mat small(5, 5, CV_8UC3);
  EXPECT_THROW(e.process(left, small, 0), Error);
  ExposureControl bad;
  bad.rate = 0.0;
  EXPECT_THROW(CameraElectronics(plainLook(), 1, bad), Error);
}

}  // namespace
}  // namespace sarpd::sim
