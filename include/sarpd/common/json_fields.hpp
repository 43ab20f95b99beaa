#pragma once

// The JSON vocabulary of sarpd's files (the datasets of docs/datasets.md, the hand-eye capture
// sets of docs/calibration.md): poses as 4x4 row-major nested arrays, joints as arrays of 6,
// stamps as integer nanoseconds. The writer's
// numbers round-trip exactly (nlohmann::json prints the shortest text that reads back as the
// same double), so a replay sees the very values the recorder had.
//
// Readers check as they go and throw sarpd::Error "<file>: <field>: <problem>".

#include <array>
#include <cstdint>
#include <string>

#include <nlohmann/json.hpp>

#include <sarpd/geometry/types.hpp>

namespace sarpd::json_fields {

/// A PSM's six joints (kinematics::PsmJoints) and a stamp in nanoseconds (teleop::TimeNs),
/// spelled here so that this module needs neither.
using Joints6 = std::array<double, 6>;
using StampNs = std::int64_t;

using nlohmann::json;

[[nodiscard]] json fromPose(const geometry::Pose& T);
[[nodiscard]] json fromJoints(const Joints6& q);

/// Reading: `file` and `field` name the place for the error message.
struct Place {
  const std::string& file;
  std::string field;
  [[nodiscard]] Place operator/(const std::string& child) const;
  [[nodiscard]] Place operator[](std::size_t i) const;
};

/// Throws sarpd::Error "<file>: <field>: <problem>".
[[noreturn]] void fail(const Place& at, const std::string& problem);
[[nodiscard]] const json& member(const json& object, const char* key, const Place& at);
[[nodiscard]] double finiteNumber(const json& j, const Place& at);
[[nodiscard]] std::uint64_t unsignedInteger(const json& j, const Place& at);
[[nodiscard]] StampNs stamp(const json& j, const Place& at);
[[nodiscard]] bool boolean(const json& j, const Place& at);
[[nodiscard]] std::string string(const json& j, const Place& at);
[[nodiscard]] const json& array(const json& j, const Place& at, std::size_t expected_size);
[[nodiscard]] const json& anyArray(const json& j, const Place& at);
[[nodiscard]] geometry::Pose pose(const json& j, const Place& at);
[[nodiscard]] Joints6 joints(const json& j, const Place& at);
[[nodiscard]] geometry::Vec3 vec3(const json& j, const Place& at);

}  // namespace sarpd::json_fields
