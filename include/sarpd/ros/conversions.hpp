#pragma once

// sarpd's value types to and from the ROS messages of the dVRK's CRTK topics (docs/kinematics.md).
// Every reader checks what a sender can get wrong (lengths, encodings, sizes, NaN, a non-unit
// quaternion) and says what, in words a log line can carry: a bad message is dropped, never
// trusted, never a crash (docs/architecture.md).

#include <optional>
#include <string>

#include <opencv2/core.hpp>

#include <sarpd/camera/camera_info.hpp>
#include <sarpd/console/console_status.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::ros1 {

using geometry::Pose;
using teleop::TimeNs;

/// A value read from a message, or why it could not be.
template <typename T>
struct Checked {
  std::optional<T> value;
  std::string problem;  ///< set when value is empty
  [[nodiscard]] explicit operator bool() const { return value.has_value(); }
};

[[nodiscard]] TimeNs toNs(const ::ros::Time& stamp);
[[nodiscard]] ::ros::Time toRosTime(TimeNs t);

[[nodiscard]] PoseStampedMsg toPoseStamped(const Pose& T, TimeNs stamp,
                                           const std::string& frame_id);
/// Finite position, finite quaternion of norm within 1e-3 of 1 (normalised).
[[nodiscard]] Checked<Pose> fromPose(const PoseMsg& msg);

/// A PSM's six joints (dVRK's measured_js, metres for the insertion), named as dVRK 2.3 and
/// later name them: yaw, pitch, insertion, roll, wrist_pitch, wrist_yaw.
[[nodiscard]] JointStateMsg toJointState(const kinematics::PsmJoints& q, TimeNs stamp);
/// The six positions in joint order. Named joints are taken by name, with dVRK 2.3's names or
/// dVRK 2.2's (outer_yaw, outer_pitch, outer_insertion, outer_roll, outer_wrist_pitch,
/// outer_wrist_yaw), in any order; without names, in the order given.
[[nodiscard]] Checked<kinematics::PsmJoints> fromPsmJointState(const JointStateMsg& msg);
/// One position: the jaw (jaw/measured_js, jaw/servo_jp) or the MTM's gripper.
[[nodiscard]] JointStateMsg toSingleJointState(double position, TimeNs stamp,
                                               const std::string& name);
[[nodiscard]] Checked<double> fromSingleJointState(const JointStateMsg& msg);

/// A BGR (CV_8UC3) or grey (CV_8UC1) image as sensor_msgs/Image (bgr8 or mono8), copied;
/// sarpd::Error for another type.
[[nodiscard]] ImageMsg toImage(const cv::Mat& image, TimeNs stamp, const std::string& frame_id);
/// An image of exactly width x height (copied): CV_8UC3 BGR from bgr8 or rgb8, CV_8UC1 from mono8
/// (a grey camera). The size, encoding, step and data length are checked before a byte is read.
[[nodiscard]] Checked<cv::Mat> fromImage(const ImageMsg& msg, int width, int height);

[[nodiscard]] CameraInfoMsg toCameraInfoMsg(const camera::CameraInfo& info, TimeNs stamp,
                                            const std::string& frame_id);

/// A pedal of dVRK's console (/console/clutch, /console/operator_present, /console/camera):
/// buttons[0] is 1 when it is pressed, 0 when it is released, and 2 when it was clicked (a quick
/// tap, pressed and released again).
enum class Pedal { kReleased, kPressed, kClicked };
[[nodiscard]] Checked<Pedal> fromPedal(const JoyMsg& msg);
/// Whether the pedal is down after the event: a click has been released already.
[[nodiscard]] constexpr bool isDown(Pedal pedal) {
  return pedal == Pedal::kPressed;
}
[[nodiscard]] JoyMsg toPedal(Pedal pedal, TimeNs stamp);

/// dVRK's operating state of an arm (crtk_msgs/operating_state): DISABLED, ENABLED, PAUSED or
/// FAULT (anything else, e.g. cisst's UNDEFINED, is unknown) and whether it is homed.
[[nodiscard]] console::ArmState fromOperatingState(const OperatingStateMsg& msg);
[[nodiscard]] OperatingStateMsg toOperatingState(const console::ArmState& state, TimeNs stamp);

}  // namespace sarpd::ros1
