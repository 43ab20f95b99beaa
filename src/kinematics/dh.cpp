#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/dh.hpp>

#include "chain_fk.hpp"

namespace sarpd::kinematics {

std::string_view jointTypeName(JointType type) {
  return type == JointType::kRevolute ? "revolute" : "prismatic";
}

Pose dhTransform(const DhJoint& joint, double q) {
  const bool revolute = joint.type == JointType::kRevolute;
  const double theta = revolute ? joint.theta + joint.offset + q : joint.theta;
  const double d = revolute ? joint.d : joint.d + joint.offset + q;
  const double ca = std::cos(joint.alpha);
  const double sa = std::sin(joint.alpha);
  const double ct = std::cos(theta);
  const double st = std::sin(theta);
  // RotX(alpha) * TransX(a) * RotZ(theta) * TransZ(d), multiplied out:
  //   R = RotX(alpha) RotZ(theta),  t = (a, 0, 0) + RotX(alpha) (0, 0, d) = (a, -sa d, ca d).
  Pose T;
  T.linear() << ct, -st, 0.0, st * ca, ct * ca, -sa, st * sa, ct * sa, ca;
  T.translation() << joint.a, -sa * d, ca * d;
  T.makeAffine();
  return T;
}

ChainFk forwardKinematics(const DhChain& chain, std::span<const double> q, TipJacobian* J_tip_q) {
  if (q.size() != chain.joints.size()) {
    throw Error(fmt::format("forwardKinematics: expected {} joint values, got {}",
                            chain.joints.size(), q.size()));
  }
  ChainFk out;
  out.T_base_link.resize(chain.joints.size());
  if (J_tip_q != nullptr) J_tip_q->resize(6, static_cast<Eigen::Index>(chain.joints.size()));
  out.T_base_tip = detail::chainForward(std::span<const DhJoint>(chain.joints), chain.T_last_tip, q,
                                        std::span<Pose>(out.T_base_link), J_tip_q);
  return out;
}

}  // namespace sarpd::kinematics
