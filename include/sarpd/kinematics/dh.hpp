#pragma once

// Modified (Craig) Denavit-Hartenberg chains, as the dVRK uses them:
//   T_{i-1,i} = RotX(alpha) * TransX(a) * RotZ(theta_total) * TransZ(d_total)
// revolute:  theta_total = theta + offset + q,  d_total = d
// prismatic: theta_total = theta,               d_total = d + offset + q
// Frame i sits on joint i's axis (its z), so joint i turns link i about z_i.

#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <sarpd/geometry/types.hpp>

namespace sarpd::kinematics {

using geometry::Mat3;
using geometry::Mat6;
using geometry::Pose;
using geometry::Vec3;
using geometry::Vec6;

enum class JointType { kRevolute, kPrismatic };

/// "revolute" or "prismatic", as dVRK's files spell them.
[[nodiscard]] std::string_view jointTypeName(JointType type);

/// One joint of a modified-DH chain. Angles in rad, lengths in m; limits apply to q (rad or m).
struct DhJoint {
  std::string name;
  JointType type = JointType::kRevolute;
  double alpha = 0.0;
  double a = 0.0;
  double theta = 0.0;
  double d = 0.0;
  double offset = 0.0;  ///< added to theta (revolute) or d (prismatic)
  double q_min = -std::numeric_limits<double>::infinity();
  double q_max = std::numeric_limits<double>::infinity();

  /// theta_total (revolute) or d_total (prismatic) minus q: the joint's constant part.
  [[nodiscard]] double constantPart() const {
    return type == JointType::kRevolute ? theta + offset : d + offset;
  }
  bool operator==(const DhJoint&) const = default;
};

/// T_{i-1,i}(q) of one joint (see the file comment).
[[nodiscard]] Pose dhTransform(const DhJoint& joint, double q);

/// Joints from the base outwards plus the fixed tool-tip offset after the last joint.
struct DhChain {
  std::vector<DhJoint> joints;
  Pose T_last_tip = Pose::Identity();
};

/// Every link frame and the tip frame, in the chain's base frame.
struct ChainFk {
  std::vector<Pose> T_base_link;  ///< T_base_link[i] is frame i+1 (joint i+1's axis is its z)
  Pose T_base_tip = Pose::Identity();
};

/// J_tip_q: 6xN, the tip's local tangent [rho; theta] per joint velocity:
///   se3Minus(T_base_tip(q + dq), T_base_tip(q)) ~ J_tip_q * dq.
using TipJacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Forward kinematics. q must have one value per joint (else sarpd::Error); NaN joints give NaN
/// poses (callers check per frame).
[[nodiscard]] ChainFk forwardKinematics(const DhChain& chain, std::span<const double> q,
                                        TipJacobian* J_tip_q = nullptr);

}  // namespace sarpd::kinematics
