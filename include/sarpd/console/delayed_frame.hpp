#pragma once

// A frame from the robot side as the console receives it, d/2 after it was taken: the stereo
// images and the joints measured with them, stamped together (docs/architecture.md). It carries
// nothing else: whatever a simulator knows of the scene stays on its own side of the link.

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::console {

using teleop::TimeNs;

struct DelayedFrame {
  std::uint64_t index = 0;  ///< camera frame number
  TimeNs stamp = 0;         ///< robot time the images were taken and the joints measured
  cv::Mat left;             ///< CV_8UC3 BGR, or CV_8UC1 grey (a mono camera; shown as grey)
  cv::Mat right;
  std::vector<kinematics::PsmJoints> q;  ///< measured joints, one per arm
  std::vector<double> jaw;               ///< measured jaw, one per arm
  /// The joints the robot's controllers were driving to when the frame was taken (dVRK's
  /// setpoint_js), one per arm; empty when the robot side does not send them.
  std::vector<kinematics::PsmJoints> q_setpoint;
  /// The endoscope arm's joints measured with the images (a moving camera, issue 31); nullopt
  /// from a robot side without an ECM, or a frame that came without them.
  std::optional<kinematics::EcmJoints> q_ecm;
  /// The joints the ECM's controller was driving to when the frame was taken (dVRK's
  /// ECM/setpoint_js); nullopt when the robot side does not send them.
  std::optional<kinematics::EcmJoints> q_ecm_setpoint;
};

}  // namespace sarpd::console
