#pragma once

// One arm's master side of the console (docs/architecture.md), without GL: its master's mapping to
// slave targets (eq. 1-2), the predictor on the targets sent (the slave's own servo step), the
// checks on what comes in, and the predicted tips of the last seconds, to compare with the joints
// the robot measured once the commands have arrived. The Console holds one per arm; a recorder that
// drives the robot without a console (sim::driveWithoutDelay) uses the same class, so that
// there is one mapping of the masters to the robot in sarpd.
//
// Start: an arm with a known start (ConsoleArm::start) follows at once; otherwise from its first
// measured joints (measured()), and again after resync(). An arm the robot does not take
// commands for (setState) gets none, and starts again from its measured joints once it does.
// Refused input (non-finite, not a rotation, stamps out of order) never reaches the predictor or
// the robot: the last good target is sent again instead, stamped with the input's time.
//
// Not thread-safe: the Console guards it.

#include <deque>
#include <optional>
#include <utility>

#include <sarpd/console/console_config.hpp>
#include <sarpd/console/console_status.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/slave_response.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::console {

using geometry::Vec3;

class ArmTeleop {
 public:
  /// `history`: how long the predicted tips are kept (the round trip and a few seconds).
  ArmTeleop(const ConsoleArm& arm, const teleop::PredictorOptions& predictor, TimeNs history);

  /// A master sample (stamped on the console's clock): through the mapping and the predictor.
  ArmCommand master(const teleop::MasterSample& sample);
  /// A target from a source that is not a master (a recording of the slave, a dataset's
  /// commands): checked, predicted and sent as it is.
  ArmCommand target(const teleop::SlaveTarget& target);

  /// The joints the robot measured (a delayed frame's): an arm waiting to start starts from
  /// them. Returns true when it started now.
  bool measured(const kinematics::PsmJoints& q, double jaw);
  /// Wait for the next measured joints again (the robot side restarted).
  void resync();
  /// What the robot says of the arm; one that is not ready is resynced.
  void setState(const ArmState& state);

  [[nodiscard]] bool started() const { return mapping_.has_value(); }
  [[nodiscard]] const ArmState& state() const { return state_; }
  /// The prediction shown: the setpoint predictor's, or with PredictorModel::kDynamic and a
  /// usable fit, the joints the slave is expected to measure (Prediction::model says which).
  [[nodiscard]] const teleop::Prediction& prediction() const { return shown_; }
  /// A delayed frame's setpoints and measured joints (robot time `stamp`): what the dynamic
  /// model learns from. Ignored with PredictorModel::kSetpoint.
  void observeResponse(TimeNs stamp, const kinematics::PsmJoints& setpoint,
                       const kinematics::PsmJoints& measured);
  /// The dynamic model's fit; nullopt with PredictorModel::kSetpoint.
  [[nodiscard]] std::optional<teleop::SlaveResponseState> responseState() const;
  /// The mapping's verdict on the last master sample it took (nullopt before any, or for a
  /// source of targets): whether the arm holds for the clutch or for want of an operator.
  [[nodiscard]] const std::optional<teleop::MappingStatus>& lastMapping() const {
    return last_mapping_;
  }
  [[nodiscard]] const kinematics::Psm& psm() const { return psm_; }
  /// Inputs refused so far (faults.rejected_inputs.master_commands).
  [[nodiscard]] std::size_t refused() const { return refused_; }
  /// The round trip changed: keep the predicted tips this long from now on.
  void setHistory(TimeNs history) { history_ = history; }

  /// The tip (base frame) the prediction made for the input of time `stamp` put the arm at: the
  /// last input at or before it. Older entries are forgotten. nullopt before any input.
  [[nodiscard]] std::optional<Vec3> predictedTipAt(TimeNs stamp);

 private:
  /// Predicts for `target` and sends it; `input_time` keys the predicted tip.
  ArmCommand send(const teleop::SlaveTarget& target, TimeNs input_time, CommandStatus status,
                  std::optional<teleop::MappingStatus> mapping);
  /// The last good target again, stamped `input_time`, or nothing for an input not newer than
  /// the last one sent on.
  ArmCommand refuse(TimeNs input_time, std::optional<teleop::MappingStatus> mapping);
  void start(const ArmStart& start);

  kinematics::Psm psm_;
  teleop::TeleopMappingOptions mapping_options_;
  teleop::Predictor predictor_;
  teleop::PredictorModel model_;
  teleop::SlaveResponsePredictor response_;
  teleop::Prediction shown_;  ///< predictor_'s, or the dynamic model's
  TimeNs history_;
  std::optional<teleop::TeleopMapping> mapping_;  ///< once started
  ArmState state_;
  teleop::SlaveTarget last_good_;     ///< the last target that passed the checks
  std::optional<TimeNs> last_input_;  ///< the time of the last input that was sent on
  std::size_t refused_ = 0;
  std::optional<teleop::MappingStatus> last_mapping_;
  std::deque<std::pair<TimeNs, Vec3>> predicted_tips_;  ///< per input: its time, the tip
};

}  // namespace sarpd::console
