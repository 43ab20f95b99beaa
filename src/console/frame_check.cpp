#include <cmath>
#include <cstring>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/frame_check.hpp>

namespace sarpd::console {

namespace {

/// 8-bit BGR, or 8-bit grey (a mono camera), of the rig's size.
bool goodImage(const cv::Mat& image, cv::Size size) {
  return !image.empty() && (image.type() == CV_8UC3 || image.type() == CV_8UC1) &&
         image.size() == size;
}

bool black(const cv::Mat& image, double max_mean) {
  // Every 8th row: a frame whose light is gone is dark everywhere, and the mean of a whole
  // large image is a few ms of the display's time. Row 8 (n - 1) is the last one sampled.
  const int n = (image.rows + 7) / 8;
  const cv::Mat every_8th_row(n, image.cols, image.type(), image.data, image.step[0] * 8);
  const cv::Scalar mean = cv::mean(every_8th_row);
  return mean[0] < max_mean && mean[1] < max_mean && mean[2] < max_mean;
}

/// Same pixels. The same buffer is the common case of a frozen capture (the driver hands out its
/// last buffer again); a copy is compared row by row, and a live frame differs from the last one
/// within its first bytes (the sensor's noise), so the comparison stops there.
bool samePixels(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  if (a.data == b.data && a.step == b.step) return true;
  const std::size_t row = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y)
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) return false;
  return true;
}

/// The arm moved between the two frames: same pixels then mean a frozen capture that would put
/// the overlay off the image. With every joint where it was, the images agree with the joints
/// whether or not the capture froze (a recorded dataset's robot at rest is one still image).
bool jointsMoved(const DelayedFrame& a, const DelayedFrame& b) {
  if (a.q.size() != b.q.size() || a.jaw.size() != b.jaw.size()) return true;
  constexpr double kStill = 1e-9;  // rad, m: the encoders' noise is far above this
  for (std::size_t k = 0; k < a.q.size(); ++k) {
    for (std::size_t i = 0; i < a.q[k].size(); ++i)
      if (std::abs(a.q[k][i] - b.q[k][i]) > kStill) return true;
    if (std::abs(a.jaw[k] - b.jaw[k]) > kStill) return true;
  }
  return false;
}

}  // namespace

std::string_view toString(FrameRejection r) {
  switch (r) {
    case FrameRejection::kNone:
      return "accepted";
    case FrameRejection::kBadImages:
      return "bad images";
    case FrameRejection::kNonFiniteJoints:
      return "non-finite joints";
    case FrameRejection::kBlack:
      return "black";
    case FrameRejection::kFrozen:
      return "frozen";
    case FrameRejection::kNotNewer:
      return "not newer";
  }
  return "unknown";
}

std::size_t RejectedInputs::total() const {
  std::size_t n = master_commands + camera_commands;
  for (const std::size_t f : frames)
    n += f;
  return n;
}

void FrameCheckOptions::validate() const {
  if (!std::isfinite(black_max_mean) || black_max_mean < 0.0 || black_max_mean > 255.0)
    throw Error::inOptions("FrameCheckOptions", "black_max_mean",
                           fmt::format("must be in [0, 255], got {}", black_max_mean));
}

FrameRejection checkFrame(const DelayedFrame& frame, const DelayedFrame* last_good,
                          std::size_t arms, cv::Size image_size, const FrameCheckOptions& options) {
  // Cheapest first: the stamp, the joints, then the pixels.
  if (last_good != nullptr && frame.stamp <= last_good->stamp) return FrameRejection::kNotNewer;
  if (frame.q.size() != arms || frame.jaw.size() != arms) return FrameRejection::kNonFiniteJoints;
  for (std::size_t a = 0; a < arms; ++a) {
    for (const double v : frame.q[a])
      if (!std::isfinite(v)) return FrameRejection::kNonFiniteJoints;
    if (!std::isfinite(frame.jaw[a])) return FrameRejection::kNonFiniteJoints;
  }
  // The setpoints are optional (a robot side may not send them), but all arms' or none.
  if (!frame.q_setpoint.empty() && frame.q_setpoint.size() != arms)
    return FrameRejection::kNonFiniteJoints;
  for (const kinematics::PsmJoints& q : frame.q_setpoint)
    for (const double v : q)
      if (!std::isfinite(v)) return FrameRejection::kNonFiniteJoints;
  if (!goodImage(frame.left, image_size) || !goodImage(frame.right, image_size) ||
      frame.left.type() != frame.right.type())
    return FrameRejection::kBadImages;
  if (black(frame.left, options.black_max_mean) || black(frame.right, options.black_max_mean))
    return FrameRejection::kBlack;
  // The joints first: comparing the pixels reads both images in full.
  if (last_good != nullptr && jointsMoved(frame, *last_good) &&
      samePixels(frame.left, last_good->left) && samePixels(frame.right, last_good->right))
    return FrameRejection::kFrozen;
  return FrameRejection::kNone;
}

}  // namespace sarpd::console
