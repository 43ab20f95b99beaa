#pragma once

// The realistic world's robot is not the robot of the console's kinematics (issue 29): its DH
// differs from the nominal one the console reads, as a real arm's does from its data sheet, and
// its cable-driven wrist does not turn exactly as its motors say. Drawn per arm from the seed:
//   - each joint's zero (the encoder's offset), up to joint_offset_max_rad;
//   - the lengths of the chain (the insertion's offset d3, the shaft d4, the wrist's a6, the tip
//     offset along the jaw), up to length_max_m each;
//   - the insertion's scale (the encoder's counts per metre), up to insertion_scale_max;
//   - the wrist's coupling: joints 4-6 a near-identity mix of their motors (off-diagonal terms up
//     to wrist_coupling_max), and a backlash of wrist_backlash_rad in joints 5 and 6.
// So the pose the console's FK gives is off by an amount that changes with the pose: no single
// hand-eye makes the kinematics exact, as on a real robot.

#include <array>
#include <cstdint>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm.hpp>

namespace sarpd::sim {

struct KinematicErrorOptions {
  double joint_offset_max_rad = 0.0174533;  ///< 1 degree
  double length_max_m = 0.0005;
  double insertion_scale_max = 0.005;
  double wrist_coupling_max = 0.02;
  double wrist_backlash_rad = 0.0087266;  ///< 0.5 degree of play, total
  /// Throws sarpd::Error::inOptions("KinematicErrorOptions", field, ...).
  void validate() const;
};

/// One arm's drawn errors.
struct KinematicErrors {
  std::array<double, 6> joint_offset{};  ///< true = motor + offset (rad; m for the insertion)
  double insertion_offset = 0.0;         ///< added to the arm's d3 offset (m)
  double shaft_length = 0.0;             ///< added to the tool's d4 (m)
  double wrist_length = 0.0;             ///< added to the wrist yaw's a (m)
  double tip_length = 0.0;               ///< along the tip's jaw axis (m)
  double insertion_scale = 0.0;          ///< q3_true = (1 + scale) q3
  geometry::Mat3 wrist_coupling = geometry::Mat3::Identity();  ///< joints 4-6 from their motors
  std::array<double, 3> wrist_backlash{};                      ///< joints 4-6, total play (rad)
};

/// Arm `arm`'s errors, uniform within the options' bounds, drawn from `seed` (platform
/// independent). All zero with zero bounds.
[[nodiscard]] KinematicErrors drawKinematicErrors(const KinematicErrorOptions& options,
                                                  std::uint64_t seed, std::size_t arm);

/// The robot's true kinematics: `nominal`'s chain with the drawn lengths.
[[nodiscard]] kinematics::Psm trueKinematics(const kinematics::Psm& nominal,
                                             const KinematicErrors& errors);

/// From the joints the motors are at (what the encoders measure, before their noise) to the
/// joints the links are at: offsets, the insertion's scale, the wrist's coupling and backlash.
/// Stateful (the backlash remembers where each joint's play was taken up).
class JointTransmission {
 public:
  JointTransmission(KinematicErrors errors, const kinematics::PsmJoints& motors0);
  [[nodiscard]] kinematics::PsmJoints trueJoints(const kinematics::PsmJoints& motors);
  [[nodiscard]] const KinematicErrors& errors() const { return errors_; }

 private:
  KinematicErrors errors_;
  std::array<double, 3> wrist_{};  ///< joints 4-6 after the coupling and the backlash
};

}  // namespace sarpd::sim
