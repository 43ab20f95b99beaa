#include "joint_check.hpp"

#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>

namespace sarpd::kinematics::detail {

void failJoint(const DhJoint& joint, std::size_t index, const std::string& owner,
               const std::string& problem) {
  throw Error(fmt::format("{}: joint {} ({}): {}", owner, index + 1, joint.name, problem));
}

void checkJointBasics(const DhJoint& joint, std::size_t index, const std::string& owner,
                      JointType type, double alpha, std::string_view structure) {
  if (joint.type != type) {
    failJoint(
        joint, index, owner,
        fmt::format("expected a {} joint, got {}", jointTypeName(type), jointTypeName(joint.type)));
  }
  for (const double v : {joint.alpha, joint.a, joint.theta, joint.d, joint.offset}) {
    if (!std::isfinite(v)) failJoint(joint, index, owner, "DH values must be finite");
  }
  if (std::isnan(joint.q_min) || std::isnan(joint.q_max) || !(joint.q_min <= joint.q_max)) {
    failJoint(joint, index, owner,
              fmt::format("limits [{}, {}] are not an interval", joint.q_min, joint.q_max));
  }
  if (std::abs(joint.alpha - alpha) > kStructureTol) {
    failJoint(joint, index, owner,
              fmt::format("alpha = {}, expected {} {}", joint.alpha, alpha, structure));
  }
}

}  // namespace sarpd::kinematics::detail
