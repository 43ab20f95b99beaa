#pragma once

// A scripted surgeon doing a two-arm peg transfer at the master console. It plans each tool tip
// (and jaw) in the camera frame as minimum-jerk moves between waypoints, and turns the planned tool
// motion into master motion by inverting the teleop mapping (eq. 1-2) relative to the poses at
// engage: dp_master = R_display_base * dp_base / scale, R_master = R_display_base R_base_tip
// R_align^T. The master has a bounded workspace: when a planned move would leave it the operator
// presses the clutch (both masters, one pedal as on the da Vinci), brings the masters back towards
// home while the slaves hold, releases and goes on.

#include <array>
#include <cstdint>
#include <vector>

#include <sarpd/sim/minimum_jerk.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>
#include <sarpd/teleop/messages.hpp>

namespace sarpd::sim {

struct PegTransferOperatorOptions {
  double speed = 1.0;  ///< 1 = normal (about 30 s for the default layout); 2 = twice as fast
  /// Human-like variation: 1 = timing +-8 %, waypoints +-0.3 mm per axis, orientation +-0.6 deg;
  /// 0 = none (the nominal script). Drawn from `seed`.
  double variation = 1.0;
  std::uint64_t seed = 1;
  /// The master may move within +- this of its home along each display axis (m).
  double master_workspace_half_extent = 0.125;  ///< a 0.25 m cube
  double jaw_open = 0.8;                        ///< rad, approaching a ring
  double jaw_closed = 0.05;                     ///< rad, holding a ring
  /// From the tool tip (the wrist-yaw axis, the pose the mapping controls) along the jaws to the
  /// point where the jaws close on the rim (m).
  double grip_depth = 0.005;
  double approach_height = 0.012;  ///< above a grasp or place point before descending (m)
  double lift_clearance = 0.006;   ///< a lifted ring's centre clears the peg top by this (m)
  double sample_rate_hz = 100.0;   ///< the rate samples() produces (>= 100 Hz, docs/world.md)

  /// Throws sarpd::Error::inOptions("PegTransferOperatorOptions", field, ...).
  void validate() const;
};

/// What happens to a ring, and when: the simulated world attaches rings to jaws with these.
struct PegTransferEvent {
  enum class Kind { kGrasp, kRelease };
  Kind kind = Kind::kGrasp;
  PegArm arm = PegArm::kA;
  std::size_t ring = 0;
  TimeNs stamp = 0;                ///< the jaw has finished closing / opening
  Vec3 p_grip_cam = Vec3::Zero();  ///< the planned grip point at that moment
};

struct ClutchInterval {
  TimeNs pressed = 0;   ///< first instant with the pedal down
  TimeNs released = 0;  ///< first instant with the pedal up again
};

class PegTransferOperator {
 public:
  /// Validates both arguments (sarpd::Error) and plans the whole task.
  explicit PegTransferOperator(PegTransferSetup setup, PegTransferOperatorOptions options = {});

  /// The master sample of `arm` at time t (stamp = t); before 0 and after duration() the masters
  /// rest where they start and end.
  [[nodiscard]] teleop::MasterSample sample(PegArm arm, TimeNs t) const;
  /// All samples of `arm` at sample_rate_hz from 0 to duration() inclusive.
  [[nodiscard]] std::vector<teleop::MasterSample> samples(PegArm arm) const;
  /// The planned tool state (camera frame, through the calibrated hand-eye) at t.
  [[nodiscard]] ToolState plannedTool(PegArm arm, TimeNs t) const;
  /// The planned grip point (grip_depth along the jaws from the tip) at t.
  [[nodiscard]] Vec3 plannedGripPoint(PegArm arm, TimeNs t) const;
  /// The slave target to build the TeleopMapping with: the planned start pose in the arm's base
  /// frame through the calibrated hand-eye. Starting the slave elsewhere shifts the whole motion.
  [[nodiscard]] teleop::SlaveTarget initialTarget(PegArm arm) const;

  [[nodiscard]] TimeNs duration() const { return duration_; }
  [[nodiscard]] bool clutchPressed(TimeNs t) const;
  [[nodiscard]] const std::vector<ClutchInterval>& clutches() const { return clutches_; }
  [[nodiscard]] const std::vector<PegTransferEvent>& events() const { return events_; }
  [[nodiscard]] const PegTransferSetup& setup() const { return setup_; }
  [[nodiscard]] const PegTransferOperatorOptions& options() const { return options_; }

  /// One span of the plan: both arms move (or hold) together; in a clutch span the tools hold
  /// and the masters move. Public for the tests and the docs' numbers.
  struct Span {
    TimeNs start = 0;
    TimeNs duration = 1;
    bool clutch = false;
    TimeNs clutch_press = 0;       ///< clutch spans: pedal down from here (tools at rest before)
    TimeNs clutch_move_start = 0;  ///< clutch spans: masters move in [move_start, move_end)
    TimeNs clutch_move_end = 0;
    TimeNs clutch_release = 0;  ///< clutch spans: pedal up from here to the span's end
    std::array<ToolState, kPegArmCount> tool_from{};
    std::array<ToolState, kPegArmCount> tool_to{};
    std::array<Vec3, kPegArmCount> master_from{};  ///< clutch spans only
    std::array<Vec3, kPegArmCount> master_to{};
    /// The mapping's engage reference valid in this span (the last engage before it).
    std::array<Vec3, kPegArmCount> p_master_engage{};
    std::array<Pose, kPegArmCount> T_base_tip_engage{};
    std::array<Mat3, kPegArmCount> R_master_hold{};  ///< master rotation during a clutch span
  };
  [[nodiscard]] const std::vector<Span>& spans() const { return spans_; }

 private:
  friend class PegTransferPlanner;

  [[nodiscard]] const Span& spanAt(TimeNs t) const;

  PegTransferSetup setup_;
  PegTransferOperatorOptions options_;
  std::array<Mat3, kPegArmCount> R_base_display_{};
  std::array<Mat3, kPegArmCount> R_align_{};
  std::vector<Span> spans_;
  std::vector<ClutchInterval> clutches_;
  std::vector<PegTransferEvent> events_;
  TimeNs duration_ = 0;
};

}  // namespace sarpd::sim
