#include <cmath>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/image_effects.hpp>

namespace sarpd::sim {
namespace {

void requireBgr(const cv::Mat& image, const char* what) {
  if (image.empty() || image.type() != CV_8UC3)
    throw Error(fmt::format("{}: needs a non-empty CV_8UC3 image", what));
}

void requireSigma(double sigma, const char* what) {
  if (!std::isfinite(sigma) || sigma < 0.0)
    throw Error(fmt::format("{}: sigma must be finite and >= 0, got {}", what, sigma));
}

std::uint64_t splitmix64(std::uint64_t x) {
  x += 0x9e3779b97f4a7c15ULL;
  x = (x ^ (x >> 30U)) * 0xbf58476d1ce4e5b9ULL;
  x = (x ^ (x >> 27U)) * 0x94d049bb133111ebULL;
  return x ^ (x >> 31U);
}

}  // namespace

void applyBlur(cv::Mat& image, double sigma_px) {
  requireBgr(image, "applyBlur");
  requireSigma(sigma_px, "applyBlur");
  if (sigma_px == 0.0) return;
  const int half = static_cast<int>(std::ceil(3.0 * sigma_px));
  cv::GaussianBlur(image, image, cv::Size(2 * half + 1, 2 * half + 1), sigma_px, sigma_px,
                   cv::BORDER_REFLECT_101);
}

double vignettingFactor(int x, int y, int width, int height, double strength) {
  // Pixel centres: the image centre is at ((w - 1) / 2, (h - 1) / 2), a corner pixel at r_corner.
  const double cx = 0.5 * (width - 1);
  const double cy = 0.5 * (height - 1);
  const double r2_corner = cx * cx + cy * cy;
  if (r2_corner <= 0.0) return 1.0;
  const double dx = x - cx;
  const double dy = y - cy;
  return 1.0 - strength * (dx * dx + dy * dy) / r2_corner;
}

void applyVignetting(cv::Mat& image, double strength) {
  requireBgr(image, "applyVignetting");
  if (!std::isfinite(strength) || strength < 0.0 || strength > 1.0)
    throw Error(fmt::format("applyVignetting: strength must be in [0, 1], got {}", strength));
  if (strength == 0.0) return;
  const int w = image.cols;
  const int h = image.rows;
  cv::parallel_for_(cv::Range(0, h), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      auto* p = image.ptr<cv::Vec3b>(y);
      for (int x = 0; x < w; ++x) {
        const auto f = static_cast<float>(vignettingFactor(x, y, w, h, strength));
        for (int c = 0; c < 3; ++c)
          p[x][c] = cv::saturate_cast<uchar>(f * p[x][c]);
      }
    }
  });
}

void addGaussianNoise(cv::Mat& image, double sigma_grey, std::uint64_t seed) {
  requireBgr(image, "addGaussianNoise");
  requireSigma(sigma_grey, "addGaussianNoise");
  if (sigma_grey == 0.0) return;
  cv::Mat noise(image.size(), CV_32FC3);
  cv::RNG rng(seed);
  rng.fill(noise, cv::RNG::NORMAL, 0.0, sigma_grey);
  // 8-bit plus float, rounded and saturated back to 8 bits.
  cv::add(image, noise, image, cv::noArray(), CV_8U);
}

std::uint64_t mixSeed(std::uint64_t seed, std::uint64_t a, std::uint64_t b) {
  return splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b);
}

}  // namespace sarpd::sim
