#pragma once

// The realistic world's slave (issue 29): each joint a PID controller, as dVRK's joint
// controllers run it (gains from sawControllersPID-PSM.json), on a plant with inertia, viscous and
// Coulomb friction, under a torque and a velocity limit, stepped at the controller's rate. dVRK's
// servo_jp gives positions only, so the derivative term acts on the measured velocity: the joint
// trails a moving setpoint by about kd / kp (tens of milliseconds) and overshoots a step when the
// plant is lightly damped. The encoders quantise what they measure and add noise.
//
// Nothing of this is known to the console: it receives the measured joints (and dVRK's setpoint
// joints) and predicts with the servo step alone.

#include <array>
#include <cstdint>
#include <filesystem>

#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

using teleop::TimeNs;

/// One joint's controller gains, as sawControllersPID-PSM.json gives them (SI: N m/rad, N/m).
struct PidGains {
  double kp = 0.0;
  double kd = 0.0;
  double ki = 0.0;
};

/// The six PSM joints' gains from a dVRK PID file ("pid": [{"index", "p_gain", "d_gain",
/// "i_gain"}, ...], `//` comments allowed): indices 0-2 the arm, 3-5 the tool's first three discs
/// (roll, wrist pitch, wrist yaw; the coupling of discs to joints is taken as the identity).
/// Throws sarpd::Error naming the file and the field.
[[nodiscard]] std::array<PidGains, 6> readDvrkPidGains(const std::filesystem::path& path);

/// The PSM's gains shipped in data/dvrk-kinematics/sawControllersPID-PSM.json.
[[nodiscard]] std::array<PidGains, 6> dvrkPsmPidGains();

struct JointPlant {
  PidGains pid;
  double inertia = 1.0;       ///< kg m^2 (revolute), kg (the insertion)
  double viscous = 0.0;       ///< N m s/rad, N s/m
  double coulomb = 0.0;       ///< N m, N: the friction that holds a joint short of its setpoint
  double max_torque = 0.0;    ///< N m, N; 0: none
  double max_velocity = 0.0;  ///< rad/s, m/s; 0: none
};

struct ArmDynamicsOptions {
  std::array<JointPlant, 6> joints{};
  double rate_hz = 1000.0;  ///< the controller's rate (dVRK's runs at about 1.5 kHz)
  /// The encoders' step (rad, m for the insertion) and noise (one standard deviation).
  std::array<double, 6> encoder_step{};
  std::array<double, 6> encoder_noise{};
  /// Throws sarpd::Error::inOptions("ArmDynamicsOptions", field, ...).
  void validate() const;
};

/// dVRK's gains on plants sized so that each joint is damped about 0.6 of critical with them
/// (yaw 0.21 kg m^2, pitch 0.15, insertion 4.6 kg, wrist 0.0009 kg m^2), with a little friction,
/// dVRK-like torque and velocity limits and encoders of 1e-5 rad (1e-6 m).
[[nodiscard]] ArmDynamicsOptions dvrkLikeArmDynamics();

class ArmDynamics {
 public:
  /// Starts at rest at q0; `seed` draws the encoders' noise.
  ArmDynamics(ArmDynamicsOptions options, const kinematics::PsmJoints& q0, std::uint64_t seed);

  /// The controller's setpoint from now on (the servo step's joints).
  void setSetpoint(const kinematics::PsmJoints& setpoint) { setpoint_ = setpoint; }
  /// Steps the controller and the plant up to time t (non-decreasing), at the controller's rate.
  void advance(TimeNs t);

  /// Where the joints are (the plant's positions): what the robot's links do.
  [[nodiscard]] const kinematics::PsmJoints& position() const { return q_; }
  [[nodiscard]] const kinematics::PsmJoints& velocity() const { return v_; }
  [[nodiscard]] const kinematics::PsmJoints& setpoint() const { return setpoint_; }
  /// What the encoders read now: the positions quantised, with their noise (a new draw each call).
  [[nodiscard]] kinematics::PsmJoints measure();

 private:
  void step(double dt_s);

  ArmDynamicsOptions options_;
  TimeNs step_ns_ = 1'000'000;
  TimeNs time_ns_ = 0;
  bool started_ = false;
  kinematics::PsmJoints q_{};
  kinematics::PsmJoints v_{};
  kinematics::PsmJoints integral_{};
  kinematics::PsmJoints setpoint_{};
  std::uint64_t seed_ = 0;
  std::uint64_t draws_ = 0;  ///< the noise's next draw (platform-independent, splitMix64)
};

}  // namespace sarpd::sim
