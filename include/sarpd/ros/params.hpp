#pragma once

// Reading a node's private parameters (~name) with the project's error rule (docs/architecture.md):
// a parameter of the wrong type is a configuration error that names it, thrown as sarpd::Error; a
// missing one takes its default.

#include <cstdint>
#include <optional>
#include <ros/ros.h>
#include <string>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/types.hpp>

namespace sarpd::ros1 {

template <typename T>
[[nodiscard]] T param(const ::ros::NodeHandle& nh, const std::string& name, const T& fallback) {
  if (!nh.hasParam(name)) return fallback;
  T value;
  if (!nh.getParam(name, value))
    throw Error(fmt::format("parameter {}/{}: has the wrong type", nh.getNamespace(), name));
  return value;
}

/// An unsigned integer parameter (ROS has int only): negative values are refused.
[[nodiscard]] std::uint64_t unsignedParam(const ::ros::NodeHandle& nh, const std::string& name,
                                          std::uint64_t fallback);
/// A list of strings; a single string is a list of one, and a string "[a, b]" (what a command
/// line's `_name:=[a, b]` gives) the list of its comma-separated items.
[[nodiscard]] std::vector<std::string> stringList(const ::ros::NodeHandle& nh,
                                                  const std::string& name,
                                                  const std::vector<std::string>& fallback);
/// A pose as [x, y, z, qx, qy, qz, qw] (metres, a unit quaternion): a list of numbers, or the
/// string "[x, y, ...]" a command line's `_name:=[...]` gives; nullopt when the parameter is not
/// set. Throws sarpd::Error naming the parameter for anything else.
[[nodiscard]] std::optional<geometry::Pose> poseParam(const ::ros::NodeHandle& nh,
                                                      const std::string& name);
/// dVRK's pairing of masters and arms: PSM1 follows MTMR, PSM2 MTML; throws sarpd::Error for an
/// arm with no default (name its master in the ~masters parameter).
[[nodiscard]] std::vector<std::string> defaultMasters(const std::vector<std::string>& arms);
/// ~masters, or defaultMasters(arms); one per arm.
[[nodiscard]] std::vector<std::string> masterNames(const ::ros::NodeHandle& nh,
                                                   const std::vector<std::string>& arms);
/// `ns` + "/" + `name`, with one slash between, none doubled ("" + "PSM1" = "/PSM1" stays
/// relative when ns is empty: "PSM1").
[[nodiscard]] std::string joinTopic(const std::string& ns, const std::string& name);

}  // namespace sarpd::ros1
