#pragma once

// The JSON vocabulary shared by the dataset reader and writer (docs/datasets.md): poses as 4x4
// row-major nested arrays, joints as arrays of 6, stamps as integer nanoseconds. The writer's
// numbers round-trip exactly (nlohmann::json prints the shortest text that reads back as the
// same double), so a replay sees the very values the recorder had.
//
// Readers check as they go and throw sarpd::Error "<file>: <field>: <problem>".

#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim::dataset_json {

using nlohmann::json;

[[nodiscard]] json fromPose(const geometry::Pose& T);
[[nodiscard]] json fromJoints(const kinematics::PsmJoints& q);

/// Reading: `file` and `field` name the place for the error message.
struct Place {
  const std::string& file;
  std::string field;
  [[nodiscard]] Place operator/(const std::string& child) const;
  [[nodiscard]] Place operator[](std::size_t i) const;
};

[[nodiscard]] const json& member(const json& object, const char* key, const Place& at);
[[nodiscard]] double finiteNumber(const json& j, const Place& at);
[[nodiscard]] std::uint64_t unsignedInteger(const json& j, const Place& at);
[[nodiscard]] teleop::TimeNs stamp(const json& j, const Place& at);
[[nodiscard]] bool boolean(const json& j, const Place& at);
[[nodiscard]] std::string string(const json& j, const Place& at);
[[nodiscard]] const json& array(const json& j, const Place& at, std::size_t expected_size);
[[nodiscard]] const json& anyArray(const json& j, const Place& at);
[[nodiscard]] geometry::Pose pose(const json& j, const Place& at);
[[nodiscard]] kinematics::PsmJoints joints(const json& j, const Place& at);
[[nodiscard]] geometry::Vec3 vec3(const json& j, const Place& at);

}  // namespace sarpd::sim::dataset_json
