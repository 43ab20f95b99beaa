#pragma once

// One servo step of the slave arm: the target pose through IK, joint limits and an optional joint
// velocity limit. The simulated slave and the predictor both call this one function, so the
// overlay shows what the slave will really do, including when it cannot follow
// (docs/architecture.md, "Prediction").

#include <array>
#include <string_view>

#include <sarpd/kinematics/ik.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/messages.hpp>

namespace sarpd::teleop {

using kinematics::PsmJoints;

struct SlaveServoOptions {
  kinematics::IkOptions ik;
  /// Per joint (rad/s, m/s for the insertion); 0 means no limit.
  std::array<double, 6> max_joint_velocity{};

  /// Throws sarpd::Error naming the field ("SlaveServoOptions.<field>: ...").
  void validate() const;
};

enum class ServoStatus {
  kOk,       ///< the target is reached
  kClamped,  ///< a joint limit (or the shaft-end distance) stops the arm short of the target
  kVelocityLimited,  ///< the arm is on its way but slower than the target moves
  kUnreachable,      ///< IK failed (non-finite or impossible target): the joints hold
};

[[nodiscard]] std::string_view servoStatusName(ServoStatus status);

struct ServoStep {
  PsmJoints q{};
  double jaw = 0.0;
  ServoStatus status = ServoStatus::kOk;
};

/// One step from (q_prev, jaw_prev) towards `target`; dt_s is the time since the previous step
/// (used by the velocity limit only; dt_s <= 0 means "no time has passed" and any limited joint
/// holds). On kUnreachable the joints and the jaw hold.
[[nodiscard]] ServoStep servoStep(const kinematics::Psm& psm, const SlaveServoOptions& options,
                                  const PsmJoints& q_prev, double jaw_prev,
                                  const SlaveTarget& target, double dt_s);

}  // namespace sarpd::teleop
