#pragma once

// The seam between the console and whatever stands for the robot (docs/architecture.md: the
// simulator or a recorded dataset; ROS later). The console sends slave targets through the delay;
// the robot side servos to them and, at each camera frame, gives back the stereo images and the
// joints measured with them, stamped together. The lock-step and real-time pipelines drive it the
// same way.
//
// Each frame also carries the ground truth the metrics need (true silhouettes, true tips, the
// scene the camera saw). The console never reads it (it takes a console::DelayedFrame); only the
// scorer does.

#include <cstdint>
#include <optional>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/console/delayed_frame.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/scene_state.hpp>

namespace sarpd::sim {

struct FrameTruth {
  /// The true joints and jaws, one per arm: the simulator's true wrist joints differ from the
  /// measured ones by ArmSetup::wrist_offset_rad; a dataset stores both.
  std::vector<kinematics::PsmJoints> q;
  std::vector<double> jaw;
  /// CV_8UC1 0/255, each tool's visible silhouette, left; empty from a SimulatedRobot told not to
  /// draw them (SimulatedRobotOptions::silhouettes).
  std::vector<cv::Mat> tool_masks_left;
  std::vector<Vec3> p_tip_cam;  ///< true tool tips in the left camera, m
  /// Per arm: a flap of tissue hides the tool in this frame (occlusion.hpp); empty when the
  /// robot side knows of none.
  std::vector<bool> occluded;
  /// What the camera saw (tools at their true joints and hand-eye, the rings where they were):
  /// the predicted silhouettes are drawn in this scene so that occlusions agree.
  SceneState scene;
};

/// What the simulated robot side gives back at a camera frame: the frame as the console receives
/// it (console::DelayedFrame: images and measured joints, stamped together) and, beside it, the
/// truth the metrics need. The console takes the DelayedFrame part only (console::Console::
/// receive); the truth reaches the scorer (run_scorer.hpp) on a channel of its own.
struct RobotFrame : console::DelayedFrame {
  FrameTruth truth;
};

class RobotSide {
 public:
  RobotSide() = default;
  RobotSide(const RobotSide&) = delete;
  RobotSide& operator=(const RobotSide&) = delete;
  virtual ~RobotSide() = default;

  /// Slave targets (one per arm) that reached the robot at robot time t, in send order.
  virtual void command(const std::vector<teleop::SlaveTarget>& targets, TimeNs t) = 0;
  /// A camera command (the ECM's joints) that reached the robot at robot time t. A robot side
  /// without an ECM throws sarpd::Error: sending it one is a set-up error.
  virtual void commandCamera(const kinematics::EcmJoints& q, TimeNs t);
  /// Moves the robot's dynamics to time t (non-decreasing).
  virtual void advance(TimeNs t) = 0;
  /// When the next camera frame is due, or nothing when no more will come.
  [[nodiscard]] virtual std::optional<TimeNs> nextFrameTime() const = 0;
  /// The camera frame at t >= nextFrameTime(); frames due before t are skipped (real time).
  [[nodiscard]] virtual RobotFrame capture(TimeNs t) = 0;
};

}  // namespace sarpd::sim
