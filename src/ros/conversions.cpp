#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/ros/conversions.hpp>

namespace sarpd::ros1 {

namespace {

template <typename T>
Checked<T> problem(std::string why) {
  return Checked<T>{std::nullopt, std::move(why)};
}

}  // namespace

TimeNs toNs(const ::ros::Time& stamp) {
  return static_cast<TimeNs>(stamp.sec) * 1'000'000'000 + static_cast<TimeNs>(stamp.nsec);
}

::ros::Time toRosTime(TimeNs t) {
  ::ros::Time stamp;
  stamp.fromNSec(static_cast<std::uint64_t>(std::max<TimeNs>(t, 0)));
  return stamp;
}

PoseStampedMsg toPoseStamped(const Pose& T, TimeNs stamp, const std::string& frame_id) {
  PoseStampedMsg msg;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = rosString(frame_id);
  msg.pose.position.x = T.translation().x();
  msg.pose.position.y = T.translation().y();
  msg.pose.position.z = T.translation().z();
  const Eigen::Quaterniond q(T.linear());
  msg.pose.orientation.x = q.x();
  msg.pose.orientation.y = q.y();
  msg.pose.orientation.z = q.z();
  msg.pose.orientation.w = q.w();
  return msg;
}

Checked<Pose> fromPose(const PoseMsg& msg) {
  const Eigen::Vector3d p(msg.position.x, msg.position.y, msg.position.z);
  Eigen::Quaterniond q(msg.orientation.w, msg.orientation.x, msg.orientation.y, msg.orientation.z);
  if (!p.allFinite()) return problem<Pose>("the position is not finite");
  if (!q.coeffs().allFinite()) return problem<Pose>("the orientation is not finite");
  if (std::abs(q.norm() - 1.0) > 1e-3)
    return problem<Pose>(
        fmt::format("the orientation is not a unit quaternion (norm {})", q.norm()));
  q.normalize();
  Pose T = Pose::Identity();
  T.linear() = q.toRotationMatrix();
  T.translation() = p;
  return {T, {}};
}

namespace {

/// dVRK's PSM joint names: 2.3 and later, and 2.2 and earlier.
constexpr std::array<const char*, 6> kPsmJoints = {"yaw",  "pitch",       "insertion",
                                                   "roll", "wrist_pitch", "wrist_yaw"};
constexpr std::array<const char*, 6> kPsmJointsOuter = {"outer_yaw",         "outer_pitch",
                                                        "outer_insertion",   "outer_roll",
                                                        "outer_wrist_pitch", "outer_wrist_yaw"};

/// Where each joint is in msg.name under one naming; nullopt when a name is missing.
std::optional<std::array<std::size_t, 6>> jointOrder(const JointStateMsg& msg,
                                                     const std::array<const char*, 6>& names) {
  std::array<std::size_t, 6> at{};
  for (std::size_t j = 0; j < names.size(); ++j) {
    const auto it = std::find_if(msg.name.begin(), msg.name.end(),
                                 [&](const RosString& n) { return n == names[j]; });
    if (it == msg.name.end()) return std::nullopt;
    at[j] = static_cast<std::size_t>(it - msg.name.begin());
  }
  return at;
}

}  // namespace

JointStateMsg toJointState(const kinematics::PsmJoints& q, TimeNs stamp) {
  JointStateMsg msg;
  msg.header.stamp = toRosTime(stamp);
  for (const char* name : kPsmJoints)
    msg.name.push_back(name);
  msg.position.assign(q.begin(), q.end());
  return msg;
}

Checked<kinematics::PsmJoints> fromPsmJointState(const JointStateMsg& msg) {
  kinematics::PsmJoints q{};
  if (msg.position.size() != q.size())
    return problem<kinematics::PsmJoints>(
        fmt::format("{} joint positions, a PSM has {}", msg.position.size(), q.size()));
  std::array<std::size_t, 6> at{0, 1, 2, 3, 4, 5};
  if (!msg.name.empty()) {
    const auto order = jointOrder(msg, kPsmJoints);
    const auto outer = order ? std::nullopt : jointOrder(msg, kPsmJointsOuter);
    if (!order && !outer) {
      std::string names;
      for (const RosString& n : msg.name)
        names += (names.empty() ? "" : ", ") + toStdString(n);
      return problem<kinematics::PsmJoints>(fmt::format(
          "joint names [{}] are neither dVRK 2.3's (yaw, pitch, insertion, roll, wrist_pitch, "
          "wrist_yaw) nor 2.2's (outer_yaw, ...)",
          names));
    }
    at = order ? *order : *outer;
  }
  for (std::size_t i = 0; i < q.size(); ++i) {
    const double v = msg.position[at[i]];
    if (!std::isfinite(v))
      return problem<kinematics::PsmJoints>(fmt::format("joint {} is not finite", i + 1));
    q[i] = v;
  }
  return {q, {}};
}

JointStateMsg toSingleJointState(double position, TimeNs stamp, const std::string& name) {
  JointStateMsg msg;
  msg.header.stamp = toRosTime(stamp);
  msg.name = {rosString(name)};
  msg.position = {position};
  return msg;
}

Checked<double> fromSingleJointState(const JointStateMsg& msg) {
  if (msg.position.size() != 1)
    return problem<double>(fmt::format("{} positions, expected 1", msg.position.size()));
  if (!std::isfinite(msg.position[0])) return problem<double>("the position is not finite");
  return {msg.position[0], {}};
}

ImageMsg toImage(const cv::Mat& image, TimeNs stamp, const std::string& frame_id) {
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    throw Error("toImage: the image must be 8-bit BGR (bgr8) or grey (mono8)");
  ImageMsg msg;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = rosString(frame_id);
  msg.height = static_cast<std::uint32_t>(image.rows);
  msg.width = static_cast<std::uint32_t>(image.cols);
  msg.encoding = image.channels() == 3 ? "bgr8" : "mono8";
  msg.is_bigendian = 0;
  msg.step = static_cast<std::uint32_t>(image.cols * image.channels());
  msg.data.resize(static_cast<std::size_t>(msg.step) * msg.height);
  for (int r = 0; r < image.rows; ++r)
    std::memcpy(&msg.data[static_cast<std::size_t>(r) * msg.step], image.ptr(r), msg.step);
  return msg;
}

Checked<cv::Mat> fromImage(const ImageMsg& msg, int width, int height) {
  const std::string encoding = toStdString(msg.encoding);
  const bool bgr = encoding == "bgr8";
  const bool mono = encoding == "mono8";
  if (!bgr && !mono && encoding != "rgb8")
    return problem<cv::Mat>(fmt::format("encoding '{}', expected bgr8, rgb8 or mono8", encoding));
  if (static_cast<int>(msg.width) != width || static_cast<int>(msg.height) != height)
    return problem<cv::Mat>(fmt::format("{} x {} pixels, the calibration's camera has {} x {}",
                                        msg.width, msg.height, width, height));
  const int channels = mono ? 1 : 3;
  const std::size_t row = static_cast<std::size_t>(msg.width) * channels;
  if (msg.step < row)
    return problem<cv::Mat>(
        fmt::format("step {} is shorter than a row of {} bytes", msg.step, row));
  if (msg.data.size() < static_cast<std::size_t>(msg.step) * msg.height)
    return problem<cv::Mat>(fmt::format("{} bytes of data for {} rows of step {}", msg.data.size(),
                                        msg.height, msg.step));
  // The message's buffer wrapped, then copied (and swapped to BGR) into an image we own; a grey
  // camera's image stays grey (CV_8UC1): the console takes it as it is.
  const cv::Mat wrapped(height, width, mono ? CV_8UC1 : CV_8UC3,
                        const_cast<std::uint8_t*>(msg.data.data()), msg.step);
  cv::Mat out;
  if (bgr || mono)
    wrapped.copyTo(out);
  else
    cv::cvtColor(wrapped, out, cv::COLOR_RGB2BGR);
  return {out, {}};
}

CameraInfoMsg toCameraInfoMsg(const camera::CameraInfo& info, TimeNs stamp,
                              const std::string& frame_id) {
  CameraInfoMsg msg;
  msg.header.stamp = toRosTime(stamp);
  msg.header.frame_id = rosString(frame_id);
  msg.width = static_cast<std::uint32_t>(info.image_width);
  msg.height = static_cast<std::uint32_t>(info.image_height);
  msg.distortion_model = info.distortion_model == camera::DistortionModel::kRationalPolynomial
                             ? "rational_polynomial"
                             : "plumb_bob";
  msg.D.assign(info.distortion_coefficients.data(),
               info.distortion_coefficients.data() + info.distortion_coefficients.size());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      msg.K[static_cast<std::size_t>(3 * r + c)] = info.camera_matrix(r, c);
      msg.R[static_cast<std::size_t>(3 * r + c)] = info.rectification_matrix(r, c);
    }
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c)
      msg.P[static_cast<std::size_t>(4 * r + c)] = info.projection_matrix(r, c);
  return msg;
}

Checked<Pedal> fromPedal(const JoyMsg& msg) {
  if (msg.buttons.empty())
    return problem<Pedal>("no buttons (expected buttons[0]: 1 pressed, 0 released, 2 clicked)");
  switch (msg.buttons[0]) {
    case 0:
      return {Pedal::kReleased, {}};
    case 1:
      return {Pedal::kPressed, {}};
    case 2:
      return {Pedal::kClicked, {}};
    default:
      return problem<Pedal>(fmt::format(
          "buttons[0] is {}, expected 1 (pressed), 0 (released) or 2 (clicked)", msg.buttons[0]));
  }
}

JoyMsg toPedal(Pedal pedal, TimeNs stamp) {
  JoyMsg msg;
  msg.header.stamp = toRosTime(stamp);
  msg.buttons = {pedal == Pedal::kPressed ? 1 : pedal == Pedal::kClicked ? 2 : 0};
  return msg;
}

console::ArmState fromOperatingState(const OperatingStateMsg& msg) {
  const std::string s = toStdString(msg.state);
  console::ArmState out;
  out.state = s == "ENABLED"    ? console::OperatingState::kEnabled
              : s == "DISABLED" ? console::OperatingState::kDisabled
              : s == "PAUSED"   ? console::OperatingState::kPaused
              : s == "FAULT"    ? console::OperatingState::kFault
                                : console::OperatingState::kUnknown;
  out.homed = msg.is_homed;
  return out;
}

OperatingStateMsg toOperatingState(const console::ArmState& state, TimeNs stamp) {
  OperatingStateMsg msg;
  msg.header.stamp = toRosTime(stamp);
  msg.state = rosString(std::string(console::toString(state.state)));
  msg.is_homed = state.homed;
  msg.is_busy = false;
  return msg;
}

}  // namespace sarpd::ros1
