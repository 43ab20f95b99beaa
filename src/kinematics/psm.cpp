#include <cmath>
#include <numbers>
#include <utility>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/kinematics/psm.hpp>

#include "chain_fk.hpp"
#include "joint_check.hpp"

namespace sarpd::kinematics {

namespace {

constexpr double kPi = std::numbers::pi;

// The PSM structure ik() relies on (docs/kinematics.md): alpha of joints 1-6 and which lengths
// vanish.
constexpr std::array<double, 6> kAlpha = {kPi / 2, -kPi / 2, kPi / 2, 0.0, -kPi / 2, -kPi / 2};
constexpr std::array<JointType, 6> kType = {JointType::kRevolute,  JointType::kRevolute,
                                            JointType::kPrismatic, JointType::kRevolute,
                                            JointType::kRevolute,  JointType::kRevolute};

// A sensible shaft: at q3 = 0 the wrist pitch point within this distance of the RCM.
constexpr double kMaxShaftEndAtZero = 0.1;

std::string describe(const std::string& what, const std::string& name, const std::string& source) {
  return fmt::format("{} '{}' ({})", what, name, source.empty() ? "no source" : source);
}

void checkJoint(const DhJoint& j, std::size_t index, const std::string& owner) {
  detail::checkJointBasics(j, index, owner, kType[index], kAlpha[index],
                           "for the PSM structure that ik() solves");
  // Only the wrist yaw has a link length (a6), only the roll a fixed d (the shaft, d4); joint 3's
  // d is its insertion.
  if (index != 5 && std::abs(j.a) > detail::kStructureTol) {
    detail::failJoint(j, index, owner,
                      fmt::format("A = {}, expected 0 for the PSM structure", j.a));
  }
  if ((index == 0 || index == 1 || index == 4 || index == 5) &&
      std::abs(j.d) > detail::kStructureTol) {
    detail::failJoint(j, index, owner,
                      fmt::format("D = {}, expected 0 for the PSM structure", j.d));
  }
}

}  // namespace

Psm::Psm(ArmDefinition arm, ToolDefinition tool) : arm_(std::move(arm)), tool_(std::move(tool)) {
  const std::string arm_owner = describe("arm", arm_.name, arm_.source);
  const std::string tool_owner = describe("tool", tool_.name, tool_.source);
  chain_.joints.reserve(6);
  for (std::size_t i = 0; i < 3; ++i) {
    checkJoint(arm_.joints[i], i, arm_owner);
    chain_.joints.push_back(arm_.joints[i]);
  }
  for (std::size_t i = 0; i < 3; ++i) {
    checkJoint(tool_.joints[i], i + 3, tool_owner);
    chain_.joints.push_back(tool_.joints[i]);
  }
  chain_.T_last_tip = tool_.T_wristyaw_tip;
  if (!tool_.T_wristyaw_tip.matrix().allFinite()) {
    throw Error(fmt::format("{}: the tool-tip offset must be finite", tool_owner));
  }
  if (!(tool_.jaw_min <= tool_.jaw_max)) {  // also NaN; infinite: a file without jaw limits
    throw Error(fmt::format("{}: jaw limits [{}, {}] are not an interval", tool_owner,
                            tool_.jaw_min, tool_.jaw_max));
  }
  for (std::size_t i = 0; i < 6; ++i) {
    lower_[i] = chain_.joints[i].q_min;
    upper_[i] = chain_.joints[i].q_max;
  }
  // Shaft end = |p5| = d3_total + d4 = (D3 + offset3 + q3) + D4.
  shaft_end_at_zero_ = arm_.joints[2].d + arm_.joints[2].offset + tool_.joints[0].d;
  if (std::abs(shaft_end_at_zero_) > kMaxShaftEndAtZero || !(shaftEnd(upper_[2]) > 0.0)) {
    throw Error(fmt::format(
        "{} with {}: insertion offset {} + tool shaft d4 {} puts the wrist pitch point {:.4f} m "
        "from the RCM at q3 = 0 (expected within {} m, and beyond the RCM at full insertion): "
        "this arm and tool do not fit",
        arm_owner, tool_owner, arm_.joints[2].d + arm_.joints[2].offset, tool_.joints[0].d,
        shaft_end_at_zero_, kMaxShaftEndAtZero));
  }
}

PsmFk Psm::fk(std::span<const double> q, double jaw) const {
  if (q.size() != 6) throw Error(fmt::format("Psm::fk: expected 6 joint values, got {}", q.size()));
  PsmFk out;
  out.jaw = jaw;
  out.T_base_link[static_cast<std::size_t>(PsmLink::kTip)] =
      detail::chainForward<Mat6>(std::span<const DhJoint>(chain_.joints), chain_.T_last_tip, q,
                                 std::span<Pose>(out.T_base_link.data(), 6), nullptr);
  const Pose& T_base_tip = out.T_base_tip();
  // The jaws open about the tip's x axis (the wrist-yaw axis), symmetrically.
  const Eigen::AngleAxisd half_open(0.5 * jaw, Vec3::UnitX());
  out.T_base_link[static_cast<std::size_t>(PsmLink::kJaw1)] = T_base_tip * half_open.inverse();
  out.T_base_link[static_cast<std::size_t>(PsmLink::kJaw2)] = T_base_tip * half_open;
  const Vec3 p_jawtip_jaw(0.0, 0.0, tool_.jaw_length);
  out.p_jaw_1_tip_base = out.link(PsmLink::kJaw1) * p_jawtip_jaw;
  out.p_jaw_2_tip_base = out.link(PsmLink::kJaw2) * p_jawtip_jaw;
  return out;
}

Pose Psm::tipPose(const PsmJoints& q, Mat6* J_tip_q) const {
  std::array<Pose, 6> frames;
  return detail::chainForward(std::span<const DhJoint>(chain_.joints), chain_.T_last_tip,
                              std::span<const double>(q), std::span<Pose>(frames), J_tip_q);
}

}  // namespace sarpd::kinematics
