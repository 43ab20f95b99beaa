#pragma once

// The predictor's model of the slave (--predictor dynamic, docs/prediction.md): where the slave
// will *measure* its joints when the commands in flight arrive, not only where it is told to go.
// One JointResponseModel per joint learns from the delayed frames' (setpoint, measured) pairs,
// on the frames' own grid; a prediction runs each usable joint's model over the setpoint
// predictions (j_hat) of the last horizon, sampled on the same grid and ending at the newest
// command. A joint whose model is not usable (too few samples, unstable, not better than its
// setpoint) is predicted at its setpoint, as the paper's predictor does.

#include <array>
#include <cstddef>
#include <deque>
#include <optional>
#include <utility>
#include <vector>

#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/clock.hpp>
#include <sarpd/teleop/joint_response.hpp>

namespace sarpd::teleop {

struct SlaveResponseOptions {
  JointResponseOptions joint;
  /// The grid the models learn and predict on (s). 0: the median of the first frames' periods.
  double sample_period_s = 0.0;
  /// Two frames further apart than the period by more than this share break the chain.
  double gap_tolerance = 0.5;

  /// Throws sarpd::Error::inOptions("SlaveResponseOptions", field, ...).
  void validate() const;
};

/// What the HUD and metrics.json say of the fit.
struct SlaveResponseState {
  std::size_t joints_usable = 0;  ///< of `joints`
  std::size_t joints = 0;         ///< the arm's
  std::size_t updates = 0;        ///< the fewest samples any joint has learnt from
  /// The lag behind the setpoint, the mean over the usable joints (ms); nullopt with none.
  std::optional<double> lag_ms;
  std::optional<double> sample_period_s;  ///< nullopt until it is known
};

/// One arm's joints (`Joints`: a std::array of its joints): a PSM's (SlaveResponsePredictor) or
/// the endoscope's (EcmResponsePredictor, whose lag moves the camera, docs/moving-camera.md).
template <typename Joints>
class JointsResponsePredictor {
 public:
  explicit JointsResponsePredictor(SlaveResponseOptions options = {});

  /// A delayed frame's joints: the setpoints the robot was driving to and the joints it
  /// measured, at robot time `stamp` (frames in order; an older one is ignored).
  void observe(TimeNs stamp, const Joints& setpoint, const Joints& measured);
  /// The setpoint prediction j_hat for the command of input time `stamp` (in order).
  void command(TimeNs stamp, const Joints& q_setpoint);
  /// Forget every command (the predictor was re-seeded), keeping what the models learnt.
  void clearCommands();

  /// The joints the slave will measure when the newest command has been executed; nullopt
  /// before any command or while no joint's model is usable.
  [[nodiscard]] std::optional<Joints> predict() const;
  [[nodiscard]] SlaveResponseState state() const;
  [[nodiscard]] const JointResponseModel& joint(std::size_t j) const { return joints_.at(j); }

 private:
  [[nodiscard]] std::vector<double> setpointsOnGrid(std::size_t joint, TimeNs period) const;
  void learnPeriod(TimeNs gap);

  SlaveResponseOptions options_;
  std::vector<JointResponseModel> joints_;
  std::optional<TimeNs> period_;
  std::vector<TimeNs> first_gaps_;  ///< until the period is known
  std::optional<TimeNs> last_frame_;
  std::deque<std::pair<TimeNs, Joints>> commands_;  ///< by input time
};

using SlaveResponsePredictor = JointsResponsePredictor<kinematics::PsmJoints>;
using EcmResponsePredictor = JointsResponsePredictor<kinematics::EcmJoints>;
extern template class JointsResponsePredictor<kinematics::PsmJoints>;
extern template class JointsResponsePredictor<kinematics::EcmJoints>;

}  // namespace sarpd::teleop
