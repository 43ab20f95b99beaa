#pragma once

// The endoscope camera manipulator (ECM, issue 31): dVRK's 4-joint modified-DH arm (outer yaw,
// outer pitch, insertion, roll; dVRK's share/arm/ECM.json, docs/kinematics.md) whose tip carries
// the stereo endoscope. Its base frame is centred on the remote centre of motion (RCM), like a
// PSM's: every link length is 0, so the endoscope's shaft always passes through the base origin,
// and the tip lies tipDistance(q3) from it along the shaft. The left camera sits on the tip at a
// calibrated T_tip_cam, which is not part of the arm.

#include <array>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include <sarpd/kinematics/dh.hpp>

namespace sarpd::kinematics {

/// The ECM's joints as dVRK's file gives them (names, DH values, offsets and limits).
struct EcmDefinition {
  std::string name;    ///< "ECM-Classic", or the file's stem
  std::string source;  ///< "built-in" or the file it was read from (for messages)
  std::array<DhJoint, 4> joints;
};

/// q1 outer yaw (rad), q2 outer pitch (rad), q3 insertion (m), q4 roll (rad).
using EcmJoints = std::array<double, 4>;

/// The joints' names, as dVRK's ECM.json gives them (and given to a file's unnamed joints).
inline constexpr std::array<std::string_view, 4> kEcmJointNames = {"yaw", "pitch", "insertion",
                                                                   "roll"};

/// J_tip_q of the ECM: the tip's local tangent [rho; theta] per joint velocity.
using EcmTipJacobian = Eigen::Matrix<double, 6, 4>;

/// The ECM's chain, limits and forward kinematics. Construction checks the structure (joints
/// revolute, revolute, prismatic, revolute; alpha = pi/2, -pi/2, pi/2, 0; every A = 0; D = 0 but
/// for the roll's, the endoscope's length) and that the limits are intervals; throws sarpd::Error
/// naming the arm, its source and the joint otherwise.
class Ecm {
 public:
  explicit Ecm(EcmDefinition definition);

  [[nodiscard]] const EcmDefinition& definition() const { return definition_; }
  [[nodiscard]] const DhChain& chain() const { return chain_; }
  [[nodiscard]] const EcmJoints& lowerLimits() const { return lower_; }
  [[nodiscard]] const EcmJoints& upperLimits() const { return upper_; }
  /// Every joint within its limits (NaN is not).
  [[nodiscard]] bool withinLimits(const EcmJoints& q) const;

  /// T_ecmbase_tip, the endoscope tip in the ECM's base (RCM) frame, with J_tip_q if asked.
  /// NaN joints give a NaN pose (callers check per frame).
  [[nodiscard]] Pose tipPose(const EcmJoints& q, EcmTipJacobian* J_tip_q = nullptr) const;

  /// Distance from the RCM to the tip along the shaft at insertion q3 (the tip is at
  /// tipDistance(q3) * z of the last link frame).
  [[nodiscard]] double tipDistance(double q3) const { return q3 + tip_distance_at_zero_; }

 private:
  EcmDefinition definition_;
  DhChain chain_;
  EcmJoints lower_{};
  EcmJoints upper_{};
  double tip_distance_at_zero_ = 0.0;
};

/// "ECM-Classic".
[[nodiscard]] std::vector<std::string> builtinEcmNames();
/// The values of dVRK's ECM.json (data/dvrk-kinematics/ECM.json). Throws sarpd::Error listing the
/// valid names when `name` is not one of them.
[[nodiscard]] EcmDefinition builtinEcm(std::string_view name);

}  // namespace sarpd::kinematics
