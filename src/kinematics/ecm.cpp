#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/ecm.hpp>

#include "chain_fk.hpp"
#include "joint_check.hpp"

namespace sarpd::kinematics {

namespace {

constexpr double kPi = std::numbers::pi;

// The ECM's structure (dVRK's ECM.json): an RCM mechanism like the PSM's first four joints.
constexpr std::array<double, 4> kAlpha = {kPi / 2, -kPi / 2, kPi / 2, 0.0};
constexpr std::array<JointType, 4> kType = {JointType::kRevolute, JointType::kRevolute,
                                            JointType::kPrismatic, JointType::kRevolute};

void checkJoint(const DhJoint& j, std::size_t index, const std::string& owner) {
  detail::checkJointBasics(j, index, owner, kType[index], kAlpha[index], "for the ECM's structure");
  if (std::abs(j.a) > detail::kStructureTol) {
    detail::failJoint(j, index, owner,
                      fmt::format("A = {}, expected 0: the shaft must pass through the RCM", j.a));
  }
  // Joint 3's D is its insertion, joint 4's the endoscope's length.
  if (index < 2 && std::abs(j.d) > detail::kStructureTol) {
    detail::failJoint(j, index, owner,
                      fmt::format("D = {}, expected 0: the shaft must pass through the RCM", j.d));
  }
}

DhJoint joint(std::string_view name, JointType type, double alpha, double d, double offset,
              double lo, double hi) {
  return DhJoint{std::string(name), type, alpha, 0.0, 0.0, d, offset, lo, hi};
}

}  // namespace

Ecm::Ecm(EcmDefinition definition) : definition_(std::move(definition)) {
  const std::string owner =
      fmt::format("ECM '{}' ({})", definition_.name,
                  definition_.source.empty() ? "no source" : definition_.source);
  chain_.joints.reserve(4);
  for (std::size_t i = 0; i < 4; ++i) {
    checkJoint(definition_.joints[i], i, owner);
    chain_.joints.push_back(definition_.joints[i]);
    lower_[i] = definition_.joints[i].q_min;
    upper_[i] = definition_.joints[i].q_max;
  }
  // The insertion's offset and the roll's D: where the tip is at q3 = 0.
  tip_distance_at_zero_ =
      definition_.joints[2].d + definition_.joints[2].offset + definition_.joints[3].d;
}

bool Ecm::withinLimits(const EcmJoints& q) const {
  for (std::size_t i = 0; i < 4; ++i)
    if (!(q[i] >= lower_[i] && q[i] <= upper_[i])) return false;
  return true;
}

Pose Ecm::tipPose(const EcmJoints& q, EcmTipJacobian* J_tip_q) const {
  std::array<Pose, 4> links;
  return detail::chainForward(chain_.joints, chain_.T_last_tip, q, links, J_tip_q);
}

std::vector<std::string> builtinEcmNames() {
  return {"ECM-Classic"};
}

EcmDefinition builtinEcm(std::string_view name) {
  if (name != "ECM-Classic") {
    throw Error(fmt::format("unknown ECM '{}'; built-in ECMs: {}", name,
                            fmt::join(builtinEcmNames(), ", ")));
  }
  // dVRK's ECM.json (data/dvrk-kinematics/ECM.json): its alphas and offsets of 1.5708 snapped to
  // pi/2, as dVRK's parser (and readDvrkEcmJson) does; limits as written.
  EcmDefinition e;
  e.name = "ECM-Classic";
  e.source = "built-in";
  e.joints[0] =
      joint(kEcmJointNames[0], JointType::kRevolute, kPi / 2, 0.0, kPi / 2, -1.5708, 1.5708);
  e.joints[1] =
      joint(kEcmJointNames[1], JointType::kRevolute, -kPi / 2, 0.0, -kPi / 2, -0.76794, 1.1344);
  e.joints[2] = joint(kEcmJointNames[2], JointType::kPrismatic, kPi / 2, 0.0, -0.3822, 0.0, 0.255);
  e.joints[3] = joint(kEcmJointNames[3], JointType::kRevolute, 0.0, 0.3829, 0.0, -1.552, 1.552);
  return e;
}

}  // namespace sarpd::kinematics
