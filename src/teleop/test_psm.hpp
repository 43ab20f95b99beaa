#pragma once

// A PSM and a few reachable poses for the teleop tests.

#include <sarpd/kinematics/builtin.hpp>
#include <sarpd/kinematics/psm.hpp>

namespace sarpd::teleop::test {

inline kinematics::Psm classicLnd() {
  return kinematics::Psm(kinematics::builtinArm("PSM-Classic"),
                         kinematics::builtinTool("LND400006"));
}

/// Well inside every limit, shaft end about 0.13 m past the RCM.
inline kinematics::PsmJoints homeJoints() {
  return {0.1, -0.15, 0.15, 0.3, 0.2, -0.1};
}

}  // namespace sarpd::teleop::test
