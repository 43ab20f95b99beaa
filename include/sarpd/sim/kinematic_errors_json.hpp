#pragma once

// A realistic world's kinematic errors (kinematic_errors.hpp) in a dataset's ground_truth.json
// (docs/datasets.md): the robot's true kinematics, so that a replay scores against the tips the
// camera saw. Lengths in metres, angles in radians, the wrist's coupling as 9 numbers row-major.

#include <nlohmann/json.hpp>

#include <sarpd/common/json_fields.hpp>
#include <sarpd/sim/kinematic_errors.hpp>

namespace sarpd::sim {

[[nodiscard]] nlohmann::json kinematicErrorsJson(const KinematicErrors& e);
/// Throws sarpd::Error "<file>: <field>: ..." for a missing or non-finite entry.
[[nodiscard]] KinematicErrors readKinematicErrors(const nlohmann::json& j,
                                                  const json_fields::Place& at);

}  // namespace sarpd::sim
