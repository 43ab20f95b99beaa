#pragma once

// The simulator's robot side (docs/world.md): one SimulatedPsm per arm servoing to the targets as
// they arrive, and the stereo endoscope drawing the TRUE scene at each frame (the robot's FK, the
// TRUE hand-eye, the rings: a ring follows the jaws between the operator's grasp and release, which
// happen on the robot d/2 after the operator's time of the event). In the realistic world the
// servo step's joints are a setpoint that each arm's controller and plant follow (ArmDynamics), the
// encoders measure the plant, and the links are where the transmission and the robot's true
// kinematics put them (KinematicErrors); the frames carry the setpoints too. With interactive_task
// the rings and pegs respond to the tools instead (PegTransferTask: grasp, hand-off, place, the
// task's errors), for a person driving the simulator live.
//
// THREADING: needs a current GL context on the calling thread (the EndoscopeRenderer's).

#include <optional>
#include <vector>

#include <sarpd/sim/arm_dynamics.hpp>
#include <sarpd/sim/camera_electronics.hpp>
#include <sarpd/sim/endoscope_renderer.hpp>
#include <sarpd/sim/kinematic_errors.hpp>
#include <sarpd/sim/occlusion.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/sim/peg_transfer_task.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/world_setup.hpp>
#include <sarpd/teleop/simulated_psm.hpp>

namespace sarpd::sim {

struct SimulatedRobotOptions {
  double frame_rate_hz = 30.0;  ///< camera frames at k / frame_rate_hz
  /// The one-way delay: a ring event stamped in master time happens on the robot this much later.
  TimeNs half_delay = 0;
  std::uint64_t seed = 1;  ///< the camera's noise and tissue texture
  /// Tools hidden behind a flap of tissue for a while (robot time; occlusion.hpp).
  std::vector<OcclusionWindow> occlusions;
  OccluderShape occluder;
  /// Draw each tool's true silhouette into FrameTruth::tool_masks_left. Only the metrics read
  /// them; sarpd_sim, which publishes no truth, turns them off (a readback, a remap and a compare
  /// per tool and eye fewer each frame; bench/sim_frame_bench.cpp).
  bool silhouettes = true;
  /// The rings and pegs follow the tools through a PegTransferTask stepped at each capture with
  /// the TRUE tool states; the scripted grasp/release events are ignored. Needs a world with a
  /// peg-transfer layout (WorldSetup::peg_transfer). Off: the events move the rings, as always.
  bool interactive_task = false;
  PegTransferTaskOptions task{};  ///< the task's thresholds (interactive_task)

  /// Throws sarpd::Error::inOptions("SimulatedRobotOptions", field, ...).
  void validate() const;
};

class SimulatedRobot final : public RobotSide {
 public:
  /// `events`: the operator's grasps and releases (any order); empty when the scenario has none.
  SimulatedRobot(const WorldSetup& world, std::vector<PegTransferEvent> events,
                 SimulatedRobotOptions options);

  void command(const std::vector<teleop::SlaveTarget>& targets, TimeNs t) override;
  /// The ECM's setpoint; sarpd::Error for a world without an ECM (WorldSetup::ecm).
  void commandCamera(const kinematics::EcmJoints& q, TimeNs t) override;
  void advance(TimeNs t) override;
  [[nodiscard]] std::optional<TimeNs> nextFrameTime() const override;
  [[nodiscard]] RobotFrame capture(TimeNs t) override;

  /// The interactive task (its rings, pegs, completion), or nullptr without interactive_task.
  [[nodiscard]] const PegTransferTask* task() const { return task_ ? &*task_ : nullptr; }
  /// The task's errors and other happenings since the last call (empty without a task).
  [[nodiscard]] std::vector<TaskEvent> takeTaskEvents();
  [[nodiscard]] std::vector<TaskNotice> takeTaskNotices();
  /// Starts the interactive task afresh: rings on their start pegs, pegs upright, no errors
  /// (a new trial). Does nothing without a task.
  void resetTask();

 private:
  /// Where arm a's motors are: its plant (the realistic world) or the servo step's joints.
  [[nodiscard]] kinematics::PsmJoints motorJoints(std::size_t a) const;
  /// The scene at the exposure's instants around `t` (world_ at t in the middle), the tools
  /// moved at their joints' rates since the last frame; just world_ when the look has no motion
  /// blur, at the first frame, or when no tool tip moves 0.5 px over the exposure.
  [[nodiscard]] std::vector<SceneState> exposureInstants(
      TimeNs t, const std::vector<kinematics::PsmJoints>& q_true) const;
  /// Per ring, the arm holding it (the task's leader, or the scripted events' holder).
  [[nodiscard]] std::vector<std::optional<std::size_t>> ringHolders() const;

  SimulatedRobotOptions options_;
  std::vector<kinematics::Psm> psms_;
  std::vector<Pose> T_cam_base_true_;
  std::vector<teleop::SimulatedPsm> slaves_;
  std::vector<kinematics::Psm> true_psms_;                      ///< the robot's kinematics
  std::vector<std::optional<ArmDynamics>> dynamics_;            ///< the realistic world's
  std::vector<std::optional<JointTransmission>> transmission_;  ///< the realistic world's
  EndoscopeRenderer camera_;
  std::optional<CameraElectronics> electronics_;  ///< the realistic world's look
  SceneState world_;
  ImageMode image_mode_;                  ///< what the cameras send
  std::vector<PegTransferEvent> events_;  ///< sorted by stamp
  std::size_t next_event_ = 0;
  std::vector<std::optional<std::size_t>> ring_holder_;
  std::vector<Pose> T_tip_ring_;
  std::vector<std::array<double, 3>> wrist_offsets_;  ///< ArmSetup::wrist_offset_rad
  std::vector<std::size_t> occluded_arm_;             ///< per options_.occlusions entry
  std::uint64_t next_frame_ = 0;
  TimeNs last_t_ = 0;
  /// The last frame's true joints and jaws, and its time: the joints' rates over the exposure.
  struct LastFrame {
    TimeNs t = 0;
    std::vector<kinematics::PsmJoints> q;
    std::vector<double> jaw;
  };
  std::optional<LastFrame> last_frame_;
  double fx_px_ = 0.0;             ///< the true left camera's focal length: how far a motion blurs
  std::optional<WorldLook> look_;  ///< the realistic world's (its exposure)
  std::optional<PegTransferTask> task_;  ///< interactive_task only
  std::optional<EcmPlant> ecm_;          ///< a moving camera (WorldSetup::ecm)
};

/// Frame k's time: the nearest nanosecond to k / rate, so that a delay of a whole number of
/// frame periods maps frame k to frame k + n exactly.
[[nodiscard]] TimeNs frameTime(std::uint64_t k, double rate_hz);

}  // namespace sarpd::sim
