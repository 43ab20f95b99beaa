#pragma once

// A da Vinci patient-side manipulator: an arm (joints 1-3: outer yaw, outer pitch, insertion,
// whose axes meet at the remote centre of motion, the base origin) and a tool (joints 4-6: roll,
// wrist pitch, wrist yaw, plus the tool-tip offset and the jaw), as dVRK splits them into
// share/kinematic/*.json and share/tool/*.json.

#include <array>
#include <span>
#include <string>

#include <sarpd/kinematics/dh.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/kinematics/tool_geometry.hpp>

namespace sarpd::kinematics {

/// Joints 1-3 of a PSM.
struct ArmDefinition {
  std::string name;    ///< "PSM-Classic", or the file's stem
  std::string source;  ///< "built-in" or the file it was read from (for messages)
  std::array<DhJoint, 3> joints;
};

/// Joints 4-6 of a PSM, the tool-tip offset after joint 6, the jaw and the tool's look.
struct ToolDefinition {
  std::string name;
  std::string source;
  std::array<DhJoint, 3> joints;
  Pose T_wristyaw_tip = Pose::Identity();  ///< dVRK's "tooltip-offset"
  double jaw_min = 0.0;                    ///< jaw opening limits (rad)
  double jaw_max = 0.0;
  double jaw_length = 0.0102;  ///< yaw axis to jaw tip along each jaw's z (m)
  ToolGeometry geometry;
};

using PsmJoints = std::array<double, 6>;

/// An arm with a tool: the 6-joint chain, its limits and FK. Construction checks that the chain
/// has the PSM structure that ik() solves in closed form (modified DH with alpha = pi/2, -pi/2,
/// pi/2, 0, -pi/2, -pi/2; a = 0 but for the wrist yaw; joint 3 prismatic) and that the arm's
/// insertion offset and the tool's shaft length d4 give a sensible shaft: at q3 = 0 the wrist
/// pitch point must lie within 0.1 m of the RCM, and it must pass beyond the RCM at full
/// insertion. Mixing Classic and Si parts is allowed within that. Throws sarpd::Error otherwise.
class Psm {
 public:
  Psm(ArmDefinition arm, ToolDefinition tool);

  [[nodiscard]] const ArmDefinition& arm() const { return arm_; }
  [[nodiscard]] const ToolDefinition& tool() const { return tool_; }
  [[nodiscard]] const DhChain& chain() const { return chain_; }
  [[nodiscard]] const PsmJoints& lowerLimits() const { return lower_; }
  [[nodiscard]] const PsmJoints& upperLimits() const { return upper_; }

  /// Every named frame and the jaw tips; q has 6 values (else sarpd::Error).
  [[nodiscard]] PsmFk fk(std::span<const double> q, double jaw = 0.0) const;
  /// T_base_tip alone (the fast path for IK), with the 6x6 tip Jacobian J_tip_q if asked.
  [[nodiscard]] Pose tipPose(const PsmJoints& q, Mat6* J_tip_q = nullptr) const;

  /// Distance from the RCM to the wrist pitch point (the shaft end) at insertion q3: the pitch
  /// point is at shaftEnd(q3) * z3.
  [[nodiscard]] double shaftEnd(double q3) const { return q3 + shaft_end_at_zero_; }
  /// The insertion q3 that puts the shaft end at distance L from the RCM.
  [[nodiscard]] double insertionForShaftEnd(double L) const { return L - shaft_end_at_zero_; }

 private:
  ArmDefinition arm_;
  ToolDefinition tool_;
  DhChain chain_;
  PsmJoints lower_{};
  PsmJoints upper_{};
  double shaft_end_at_zero_ = 0.0;
};

}  // namespace sarpd::kinematics
