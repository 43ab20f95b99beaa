#pragma once

// The checks Psm and Ecm share on each joint of their chains. Each problem throws sarpd::Error
// "<owner>: joint <index + 1> (<name>): <problem>".

#include <cstddef>
#include <string>
#include <string_view>

#include <sarpd/kinematics/dh.hpp>

namespace sarpd::kinematics::detail {

/// Within this of the structure's value, an alpha or a vanishing length is taken as equal.
inline constexpr double kStructureTol = 1e-9;

[[noreturn]] void failJoint(const DhJoint& joint, std::size_t index, const std::string& owner,
                            const std::string& problem);

/// The joint's type, finite DH values, limits that are an interval, and the structure's alpha
/// (`structure` ends the alpha message, e.g. "for the ECM's structure").
void checkJointBasics(const DhJoint& joint, std::size_t index, const std::string& owner,
                      JointType type, double alpha, std::string_view structure);

}  // namespace sarpd::kinematics::detail
