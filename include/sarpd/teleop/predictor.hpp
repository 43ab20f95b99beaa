#pragma once

// The predictor of the predictive display: j_hat[n] = IK(s_m[n]) seeded with j_hat[n-1]
// (docs/architecture.md), through the same servo step (IK, joint limits, velocity limit) as the
// slave, so the overlay shows where the slave will really be d/2 after the command leaves, and says
// when that is not where the operator asked it to go.

#include <optional>

#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/slave_response.hpp>
#include <sarpd/teleop/slave_servo.hpp>

namespace sarpd::teleop {

/// What the prediction shown is (--predictor): the paper's setpoint j_hat, or the joints the
/// slave will measure, from a model of its response learnt on-line (slave_response.hpp).
enum class PredictorModel { kSetpoint, kDynamic };

[[nodiscard]] const char* toString(PredictorModel model);

struct PredictorOptions {
  /// Must equal the slave's servo options for the prediction to be exact.
  SlaveServoOptions servo;
  PredictorModel model = PredictorModel::kSetpoint;
  /// The dynamic model's options (model kDynamic only).
  SlaveResponseOptions response;
  /// The prediction "diverges" from the target when the predicted tip is further than this...
  double divergence_position_m = 0.5e-3;
  /// ...or turned more than this.
  double divergence_rotation_rad = 0.01;

  /// Throws sarpd::Error naming the field ("PredictorOptions.<field>: ...").
  void validate() const;
};

struct Prediction {
  TimeNs stamp = 0;  ///< the master time of the target it predicts
  PsmJoints q{};     ///< j_hat[n]
  double jaw = 0.0;
  Pose T_base_tip = Pose::Identity();  ///< FK(j_hat[n])
  ServoStatus status = ServoStatus::kOk;
  /// The slave cannot follow: the predicted tip is off the target (limits, unreachable, slow).
  bool diverges = false;
  double position_error_m = 0.0;    ///< |p(j_hat) - p_target|
  double rotation_error_rad = 0.0;  ///< angle between R(j_hat) and R_target
  /// kDynamic: q and T_base_tip are the response model's (the measured joints expected); the
  /// status and divergence stay the setpoint's.
  PredictorModel model = PredictorModel::kSetpoint;
};

class Predictor {
 public:
  /// q0 / jaw0: the slave's joints when prediction starts (the first seed).
  Predictor(kinematics::Psm psm, PredictorOptions options, const PsmJoints& q0, double jaw0);

  /// Predicts for the next target. On an unreachable target the last valid prediction holds
  /// (status kUnreachable, diverges). Stamps must increase; an older target is ignored and the
  /// current prediction is returned unchanged.
  const Prediction& update(const SlaveTarget& target);

  [[nodiscard]] const Prediction& current() const { return prediction_; }
  [[nodiscard]] const kinematics::Psm& psm() const { return psm_; }

  /// Re-seeds from the slave's measured joints (e.g. after a reconnect).
  void reset(const PsmJoints& q, double jaw);

 private:
  kinematics::Psm psm_;
  PredictorOptions options_;
  Prediction prediction_;
  std::optional<TimeNs> last_stamp_;
};

}  // namespace sarpd::teleop
