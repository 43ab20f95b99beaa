#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/simulated_psm.hpp>

namespace sarpd::teleop {

void SimulatedPsmOptions::validate() const {
  servo.validate();
  for (std::size_t i = 0; i < lag_time_constant_s.size(); ++i) {
    const double tau = lag_time_constant_s[i];
    if (!std::isfinite(tau) || tau < 0.0) {
      throw Error::inOptions("SimulatedPsmOptions", fmt::format("lag_time_constant_s[{}]", i),
                             fmt::format("must be finite and >= 0 (0: no lag), got {}", tau));
    }
  }
}

SimulatedPsm::SimulatedPsm(kinematics::Psm psm, SimulatedPsmOptions options, const PsmJoints& q0,
                           double jaw0)
    : psm_(std::move(psm)),
      options_(std::move(options)),
      q_setpoint_(q0),
      q_measured_(q0),
      jaw_(jaw0) {
  options_.validate();
  for (const double v : q0) {
    if (!std::isfinite(v)) throw Error("SimulatedPsm: the initial joints must be finite");
  }
  if (!std::isfinite(jaw0)) throw Error("SimulatedPsm: the initial jaw must be finite");
}

ServoStatus SimulatedPsm::servo(const SlaveTarget& target) {
  if (last_stamp_ && target.stamp <= *last_stamp_) return last_status_;
  const double dt_s = last_stamp_ ? static_cast<double>(target.stamp - *last_stamp_) * 1e-9 : 0.0;
  last_stamp_ = target.stamp;
  const ServoStep s = servoStep(psm_, options_.servo, q_setpoint_, jaw_, target, dt_s);
  q_setpoint_ = s.q;
  jaw_ = s.jaw;
  last_status_ = s.status;
  for (std::size_t i = 0; i < q_measured_.size(); ++i) {
    if (options_.lag_time_constant_s[i] == 0.0) q_measured_[i] = q_setpoint_[i];
  }
  return last_status_;
}

void SimulatedPsm::step(double dt_s) {
  if (!(dt_s > 0.0)) return;
  for (std::size_t i = 0; i < q_measured_.size(); ++i) {
    const double tau = options_.lag_time_constant_s[i];
    if (tau == 0.0) {
      q_measured_[i] = q_setpoint_[i];
    } else {
      // Exact discretisation of dq/dt = (q_set - q) / tau over dt: stable for any step.
      q_measured_[i] += (q_setpoint_[i] - q_measured_[i]) * (1.0 - std::exp(-dt_s / tau));
    }
  }
}

}  // namespace sarpd::teleop
