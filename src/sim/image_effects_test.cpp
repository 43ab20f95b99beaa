#include <cmath>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/image_effects.hpp>

namespace sarpd::sim {
namespace {

cv::Mat flat(int value, int width = 640, int height = 480) {
  return cv::Mat(height, width, CV_8UC3, cv::Scalar(value, value, value));
}

/// Sum of squared Sobel gradients over all channels.
double gradientEnergy(const cv::Mat& image) {
  cv::Mat gx;
  cv::Mat gy;
  cv::Sobel(image, gx, CV_32F, 1, 0);
  cv::Sobel(image, gy, CV_32F, 0, 1);
  return gx.dot(gx) + gy.dot(gy);
}

TEST(ImageEffects, NoiseSigmaMatchesTheOption) {
  for (const double sigma : {2.0, 5.0, 12.0}) {
    cv::Mat image = flat(128);
    addGaussianNoise(image, sigma, 42);
    cv::Scalar mean;
    cv::Scalar stddev;
    cv::meanStdDev(image.reshape(1), mean, stddev);
    // Rounding to integers adds a uniform error of variance 1/12.
    const double expected = std::sqrt(sigma * sigma + 1.0 / 12.0);
    EXPECT_NEAR(stddev[0], expected, 0.02 * expected) << "sigma " << sigma;
    EXPECT_NEAR(mean[0], 128.0, 0.05) << "sigma " << sigma;
  }
}

TEST(ImageEffects, NoiseIsIndependentPerChannel) {
  cv::Mat image = flat(128);
  addGaussianNoise(image, 6.0, 7);
  cv::Mat f;
  image.reshape(1, image.rows * image.cols).convertTo(f, CV_64F);
  f -= 128.0;
  const double c01 =
      f.col(0).dot(f.col(1)) / std::sqrt(f.col(0).dot(f.col(0)) * f.col(1).dot(f.col(1)));
  EXPECT_LT(std::abs(c01), 0.01);
}

TEST(ImageEffects, NoiseIsDeterministicPerSeed) {
  cv::Mat a = flat(100);
  cv::Mat b = flat(100);
  cv::Mat c = flat(100);
  addGaussianNoise(a, 4.0, 9);
  addGaussianNoise(b, 4.0, 9);
  addGaussianNoise(c, 4.0, 10);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, c, cv::NORM_L1), 0.0);
}

TEST(ImageEffects, ZeroNoiseAndZeroBlurLeaveTheImage) {
  cv::Mat image(50, 60, CV_8UC3);
  cv::randu(image, 0, 256);
  cv::Mat copy = image.clone();
  addGaussianNoise(image, 0.0, 3);
  applyBlur(image, 0.0);
  applyVignetting(image, 0.0);
  EXPECT_EQ(cv::norm(image, copy, cv::NORM_INF), 0.0);
}

TEST(ImageEffects, VignettingDarkensTheCornersByTheStrength) {
  const double strength = 0.45;
  cv::Mat image = flat(200, 641, 481);  // odd sizes: a pixel sits exactly on the centre
  applyVignetting(image, strength);
  // Hand computation: the centre keeps 200, each corner gets 200 * (1 - 0.45) = 110.
  EXPECT_EQ(image.at<cv::Vec3b>(240, 320)[0], 200);
  for (const cv::Point corner :
       {cv::Point(0, 0), cv::Point(640, 0), cv::Point(0, 480), cv::Point(640, 480)}) {
    const cv::Vec3b px = image.at<cv::Vec3b>(corner);
    for (int c = 0; c < 3; ++c)
      EXPECT_EQ(px[c], 110) << corner;
  }
  // Half-way along the diagonal the radius is half: 200 * (1 - 0.45 / 4) = 177.5.
  EXPECT_NEAR(image.at<cv::Vec3b>(120, 160)[1], 177.5, 0.51);
  // Darker and darker towards the corner.
  for (int i = 1; i < 240; ++i)
    EXPECT_LE(image.at<cv::Vec3b>(240 - i, 320 - i * 4 / 3)[2],
              image.at<cv::Vec3b>(240 - i + 1, 320 - (i - 1) * 4 / 3)[2]);
}

TEST(ImageEffects, BlurLowersGradientEnergyAndKeepsTheMean) {
  cv::Mat image(240, 320, CV_8UC3);
  cv::randu(image, 0, 256);
  const double before = gradientEnergy(image);
  const cv::Scalar mean_before = cv::mean(image);
  cv::Mat once = image.clone();
  applyBlur(once, 0.8);
  cv::Mat twice = image.clone();
  applyBlur(twice, 2.0);
  EXPECT_LT(gradientEnergy(once), 0.5 * before);
  EXPECT_LT(gradientEnergy(twice), 0.5 * gradientEnergy(once));
  const cv::Scalar mean_after = cv::mean(twice);
  for (int c = 0; c < 3; ++c)
    EXPECT_NEAR(mean_after[c], mean_before[c], 1.0);
}

TEST(ImageEffects, BlurMatchesAnIndependentSeparableKernel) {
  // Reference: the sampled Gaussian of sigma 1.3, normalised, applied by hand at one pixel.
  cv::Mat image(41, 41, CV_8UC3, cv::Scalar::all(0));
  image.at<cv::Vec3b>(20, 20) = cv::Vec3b(255, 255, 255);
  const double sigma = 1.3;
  applyBlur(image, sigma);
  double norm = 0.0;
  for (int k = -4; k <= 4; ++k)
    norm += std::exp(-0.5 * k * k / (sigma * sigma));
  for (const int dx : {0, 1, 2}) {
    const double w = std::exp(-0.5 * dx * dx / (sigma * sigma)) / norm;
    const double w0 = 1.0 / norm;
    EXPECT_NEAR(image.at<cv::Vec3b>(20, 20 + dx)[0], 255.0 * w * w0, 1.0) << dx;
  }
}

TEST(ImageEffects, BadArgumentsThrow) {
  cv::Mat image = flat(10, 8, 8);
  EXPECT_THROW(applyBlur(image, -1.0), Error);
  EXPECT_THROW(applyBlur(image, std::nan("")), Error);
  EXPECT_THROW(addGaussianNoise(image, -0.5, 1), Error);
  EXPECT_THROW(applyVignetting(image, 1.5), Error);
  EXPECT_THROW(applyVignetting(image, -0.1), Error);
  cv::Mat grey(8, 8, CV_8UC1, cv::Scalar(0));
  EXPECT_THROW(applyBlur(grey, 1.0), Error);
  cv::Mat empty;
  EXPECT_THROW(addGaussianNoise(empty, 1.0, 1), Error);
}

TEST(ImageEffects, MixedSeedsDifferPerFrameAndEye) {
  EXPECT_NE(mixSeed(1, 0, 0), mixSeed(1, 1, 0));
  EXPECT_NE(mixSeed(1, 0, 0), mixSeed(1, 0, 1));
  EXPECT_NE(mixSeed(1, 0, 0), mixSeed(2, 0, 0));
  EXPECT_EQ(mixSeed(5, 3, 1), mixSeed(5, 3, 1));
}

}  // namespace
}  // namespace sarpd::sim
