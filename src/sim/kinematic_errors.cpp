#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/kinematic_errors.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

namespace {

/// A uniform draw in [-max, max] for draw number `k` of arm `arm`, the same on every platform.
double uniform(std::uint64_t seed, std::size_t arm, std::uint64_t k, double max) {
  // Another stream than the hand-eye's and the wrist offsets' (scenario.cpp): tag 0x6b696e.
  const std::uint64_t state = teleop::detail::splitMix64At(seed ^ 0x6b696e0000000000ULL, arm);
  return max * (2.0 * teleop::detail::unitInterval(teleop::detail::splitMix64At(state, k)) - 1.0);
}

}  // namespace

void KinematicErrorOptions::validate() const {
  const auto check = [](double v, double hi, const char* field, const char* unit) {
    if (!std::isfinite(v) || v < 0.0 || v > hi)
      throw Error::inOptions("KinematicErrorOptions", field,
                             fmt::format("must be in [0, {}] {}, got {}", hi, unit, v));
  };
  check(joint_offset_max_rad, 0.2, "joint_offset_max_rad", "rad");
  check(length_max_m, 0.01, "length_max_m", "m");
  check(insertion_scale_max, 0.1, "insertion_scale_max", "");
  check(wrist_coupling_max, 0.2, "wrist_coupling_max", "");
  check(wrist_backlash_rad, 0.2, "wrist_backlash_rad", "rad");
}

KinematicErrors drawKinematicErrors(const KinematicErrorOptions& o, std::uint64_t seed,
                                    std::size_t arm) {
  o.validate();
  KinematicErrors e;
  std::uint64_t k = 0;
  for (std::size_t j = 0; j < e.joint_offset.size(); ++j) {
    // The insertion's zero is a length: the same bound as the other lengths.
    e.joint_offset[j] = uniform(seed, arm, k++, j == 2 ? o.length_max_m : o.joint_offset_max_rad);
  }
  e.insertion_offset = uniform(seed, arm, k++, o.length_max_m);
  e.shaft_length = uniform(seed, arm, k++, o.length_max_m);
  e.wrist_length = uniform(seed, arm, k++, o.length_max_m);
  e.tip_length = uniform(seed, arm, k++, o.length_max_m);
  e.insertion_scale = uniform(seed, arm, k++, o.insertion_scale_max);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      if (r != c) e.wrist_coupling(r, c) = uniform(seed, arm, k++, o.wrist_coupling_max);
  // No play in the roll (a shaft turned by one cable pair); the wrist's two cable pairs each.
  e.wrist_backlash = {0.0, o.wrist_backlash_rad, o.wrist_backlash_rad};
  return e;
}

kinematics::Psm trueKinematics(const kinematics::Psm& nominal, const KinematicErrors& e) {
  kinematics::ArmDefinition arm = nominal.arm();
  kinematics::ToolDefinition tool = nominal.tool();
  arm.joints[2].offset += e.insertion_offset;
  tool.joints[0].d += e.shaft_length;
  tool.joints[2].a += e.wrist_length;
  tool.T_wristyaw_tip.translation() += tool.T_wristyaw_tip.linear().col(2) * e.tip_length;
  arm.source = nominal.arm().source + " (with the world's errors)";
  tool.source = nominal.tool().source + " (with the world's errors)";
  return {std::move(arm), std::move(tool)};
}

JointTransmission::JointTransmission(KinematicErrors errors, const kinematics::PsmJoints& motors0)
    : errors_(std::move(errors)) {
  const geometry::Vec3 w =
      errors_.wrist_coupling * geometry::Vec3(motors0[3], motors0[4], motors0[5]);
  wrist_ = {w.x(), w.y(), w.z()};
}

kinematics::PsmJoints JointTransmission::trueJoints(const kinematics::PsmJoints& m) {
  kinematics::PsmJoints q{};
  q[0] = m[0];
  q[1] = m[1];
  q[2] = (1.0 + errors_.insertion_scale) * m[2];
  const geometry::Vec3 w = errors_.wrist_coupling * geometry::Vec3(m[3], m[4], m[5]);
  for (std::size_t k = 0; k < 3; ++k) {
    // Play: the link stays until the motor has taken up half the backlash on either side.
    const double half = 0.5 * errors_.wrist_backlash[k];
    wrist_[k] = std::clamp(wrist_[k], w[static_cast<Eigen::Index>(k)] - half,
                           w[static_cast<Eigen::Index>(k)] + half);
    q[3 + k] = wrist_[k];
  }
  for (std::size_t k = 0; k < q.size(); ++k)
    q[k] += errors_.joint_offset[k];
  return q;
}

}  // namespace sarpd::sim
