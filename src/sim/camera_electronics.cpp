#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include <fmt/format.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/camera_electronics.hpp>
#include <sarpd/sim/image_effects.hpp>

namespace sarpd::sim {

namespace {

/// A smooth random field in [0, 1] of `size`, with features about a sixth of the image across.
cv::Mat lowFrequencyField(cv::Size size, std::uint64_t seed) {
  cv::Mat coarse(6, 8, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(coarse, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::Mat field;
  cv::resize(coarse, field, size, 0.0, 0.0, cv::INTER_CUBIC);
  cv::GaussianBlur(field, field, cv::Size(0, 0), 0.05 * size.width);
  cv::normalize(field, field, 0.0, 1.0, cv::NORM_MINMAX);
  return field;
}

}  // namespace

CameraElectronics::CameraElectronics(const WorldLook& look, std::uint64_t seed,
                                     ExposureControl control)
    : look_(look), seed_(seed), control_(control) {
  if (!std::isfinite(control.rate) || control.rate <= 0.0 || control.rate > 1.0)
    throw Error::inOptions("ExposureControl", "rate",
                           fmt::format("must be in (0, 1], got {}", control.rate));
  if (!std::isfinite(control.min_gain) || !std::isfinite(control.max_gain) ||
      control.min_gain <= 0.0 || control.min_gain > 1.0 || control.max_gain < 1.0)
    throw Error::inOptions("ExposureControl", "min_gain",
                           fmt::format("needs 0 < min_gain <= 1 <= max_gain, got {} and {}",
                                       control.min_gain, control.max_gain));
}

cv::Mat CameraElectronics::hazeDensity(cv::Size size, std::uint64_t frame_index) {
  if (haze_a_.size() != size) {
    haze_a_ = lowFrequencyField(size, mixSeed(seed_, 0x68617a65, 0));
    haze_b_ = lowFrequencyField(size, mixSeed(seed_, 0x68617a65, 1));
  }
  // The smoke drifts between its two shapes over about ten seconds at 30 Hz.
  const double phase = 2.0 * std::numbers::pi * static_cast<double>(frame_index) / 300.0;
  const double w = 0.5 + 0.5 * std::sin(phase);
  cv::Mat density;
  cv::addWeighted(haze_a_, 1.0 - w, haze_b_, w, 0.0, density);
  // Thin everywhere, thickest in the field's peaks.
  density = look_.haze_density * (0.3 + 0.7 * density);
  return density;
}

void CameraElectronics::applyHaze(cv::Mat& image, const cv::Mat& density) const {
  // The smoke scatters the light: a veil of the light's colour at a fair brightness.
  const Eigen::Vector3f veil = 200.0F * look_.light_colour;
  const cv::Vec3f veil_bgr(veil.z(), veil.y(), veil.x());
  cv::parallel_for_(cv::Range(0, image.rows), [&](const cv::Range& rows) {
    for (int y = rows.start; y < rows.end; ++y) {
      auto* p = image.ptr<cv::Vec3b>(y);
      const float* d = density.ptr<float>(y);
      for (int x = 0; x < image.cols; ++x)
        for (int c = 0; c < 3; ++c)
          p[x][c] = cv::saturate_cast<uchar>((1.0F - d[x]) * p[x][c] + d[x] * veil_bgr[c]);
    }
  });
}

void CameraElectronics::updateGain(const cv::Mat& left) {
  // The controller meters the middle of the view, where the surgeon looks.
  const cv::Rect centre(left.cols / 4, left.rows / 4, left.cols / 2, left.rows / 2);
  cv::Mat grey;
  cv::cvtColor(left(centre), grey, cv::COLOR_BGR2GRAY);
  const double mean = std::max(1.0, cv::mean(grey)[0]) / 255.0;
  const double wanted = gain_ * look_.auto_exposure_target / mean;
  const double next = std::exp((1.0 - control_.rate) * std::log(gain_) +
                               control_.rate * std::log(std::max(wanted, 1e-6)));
  gain_ = std::clamp(next, control_.min_gain, control_.max_gain);
}

void CameraElectronics::process(cv::Mat& left, cv::Mat& right, std::uint64_t frame_index) {
  if (left.empty() || left.type() != CV_8UC3 ||
      (!right.empty() && (right.type() != CV_8UC3 || right.size() != left.size())))
    throw Error("CameraElectronics: needs CV_8UC3 images of one size (right may be empty)");
  if (look_.haze_density > 0.0) {
    const cv::Mat density = hazeDensity(left.size(), frame_index);
    applyHaze(left, density);
    if (!right.empty()) applyHaze(right, density);
  }
  if (look_.auto_exposure) {
    // The gain set from the last frames exposes this one; then this one's brightness updates it.
    const double gain = gain_;
    left.convertTo(left, CV_8UC3, gain);
    if (!right.empty()) right.convertTo(right, CV_8UC3, gain);
    updateGain(left);
  }
  if (look_.jpeg_quality > 0) {
    applyJpeg(left, look_.jpeg_quality);
    if (!right.empty()) applyJpeg(right, look_.jpeg_quality);
  }
}

void applyJpeg(cv::Mat& image, int quality) {
  if (quality < 1 || quality > 100)
    throw Error(fmt::format("applyJpeg: quality must be in [1, 100], got {}", quality));
  std::vector<uchar> bytes;
  if (!cv::imencode(".jpg", image, bytes, {cv::IMWRITE_JPEG_QUALITY, quality}))
    throw Error("applyJpeg: OpenCV could not encode the image");
  cv::Mat decoded = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  if (decoded.empty() || decoded.type() != image.type())
    throw Error("applyJpeg: OpenCV could not decode its own JPEG");
  image = decoded;
}

}  // namespace sarpd::sim
