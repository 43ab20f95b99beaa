#pragma once

// The slave side of the simulator: a PSM that servos to each command it receives through the
// same servo step as the predictor (IK, limits, optional velocity limit) and, optionally, a
// cable-stretch-like first-order lag of the cable-driven joints behind their setpoint. The lag is
// physics the console does not know about, so with it the prediction is off by the lag, as on a
// real robot.

#include <array>
#include <optional>

#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/slave_servo.hpp>

namespace sarpd::teleop {

struct SimulatedPsmOptions {
  SlaveServoOptions servo;
  /// Time constant (s) of the lag of each joint behind its setpoint; 0 means none. Cable stretch
  /// acts on the tool's cable-driven joints 4-6, so a typical setting lags only those.
  std::array<double, 6> lag_time_constant_s{};

  /// Throws sarpd::Error naming the field ("SimulatedPsmOptions.<field>: ...").
  void validate() const;
};

class SimulatedPsm {
 public:
  SimulatedPsm(kinematics::Psm psm, SimulatedPsmOptions options, const PsmJoints& q0, double jaw0);

  /// A command arrives: the setpoint moves by one servo step towards it (dt from the previous
  /// command's stamp). Older stamps than the last command are ignored (kUnreachable-free: the
  /// previous status is returned).
  ServoStatus servo(const SlaveTarget& target);
  /// Advances the lag dynamics by dt_s (no-op without lag: the joints are the setpoint).
  void step(double dt_s);

  [[nodiscard]] const PsmJoints& measuredJoints() const { return q_measured_; }
  [[nodiscard]] double measuredJaw() const { return jaw_; }
  [[nodiscard]] Pose measuredTipPose() const { return psm_.tipPose(q_measured_); }
  [[nodiscard]] const PsmJoints& setpointJoints() const { return q_setpoint_; }
  [[nodiscard]] ServoStatus lastStatus() const { return last_status_; }
  [[nodiscard]] const kinematics::Psm& psm() const { return psm_; }

 private:
  kinematics::Psm psm_;
  SimulatedPsmOptions options_;
  PsmJoints q_setpoint_{};
  PsmJoints q_measured_{};
  double jaw_ = 0.0;
  ServoStatus last_status_ = ServoStatus::kOk;
  std::optional<TimeNs> last_stamp_;
};

}  // namespace sarpd::teleop
