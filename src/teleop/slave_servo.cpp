#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/slave_servo.hpp>

namespace sarpd::teleop {

void SlaveServoOptions::validate() const {
  ik.validate();
  for (std::size_t i = 0; i < max_joint_velocity.size(); ++i) {
    const double v = max_joint_velocity[i];
    if (!std::isfinite(v) || v < 0.0) {
      throw Error::inOptions("SlaveServoOptions", fmt::format("max_joint_velocity[{}]", i),
                             fmt::format("must be finite and >= 0 (0: no limit), got {}", v));
    }
  }
}

std::string_view servoStatusName(ServoStatus status) {
  switch (status) {
    case ServoStatus::kOk:
      return "ok";
    case ServoStatus::kClamped:
      return "clamped";
    case ServoStatus::kVelocityLimited:
      return "velocity-limited";
    case ServoStatus::kUnreachable:
      return "unreachable";
  }
  return "unknown";
}

ServoStep servoStep(const kinematics::Psm& psm, const SlaveServoOptions& options,
                    const PsmJoints& q_prev, double jaw_prev, const SlaveTarget& target,
                    double dt_s) {
  ServoStep step;
  step.q = q_prev;
  step.jaw = jaw_prev;
  const double jaw_lo = psm.tool().jaw_min;
  const double jaw_hi = psm.tool().jaw_max;
  if (!std::isfinite(target.jaw) || !target.T_base_tip.matrix().allFinite()) {
    step.status = ServoStatus::kUnreachable;
    return step;
  }
  const kinematics::IkResult ik = kinematics::ik(psm, target.T_base_tip, q_prev, options.ik);
  if (ik.status == kinematics::IkStatus::kUnreachable) {
    step.status = ServoStatus::kUnreachable;
    return step;
  }
  step.jaw = std::clamp(target.jaw, jaw_lo, jaw_hi);
  step.q = ik.q;
  step.status =
      ik.status == kinematics::IkStatus::kClamped ? ServoStatus::kClamped : ServoStatus::kOk;

  bool limited = false;
  for (std::size_t i = 0; i < step.q.size(); ++i) {
    const double v = options.max_joint_velocity[i];
    if (v <= 0.0) continue;
    const double max_step = dt_s > 0.0 ? v * dt_s : 0.0;
    const double wanted = step.q[i] - q_prev[i];
    if (std::abs(wanted) > max_step) {
      step.q[i] = q_prev[i] + std::copysign(max_step, wanted);
      limited = true;
    }
  }
  if (limited && step.status == ServoStatus::kOk) step.status = ServoStatus::kVelocityLimited;
  return step;
}

}  // namespace sarpd::teleop
