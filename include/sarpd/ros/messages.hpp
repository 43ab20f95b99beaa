#pragma once

// The ROS message types sarpd uses, built for C++20. ROS 1's generated messages take their
// containers' allocator as `ContainerAllocator::template rebind<T>::other`, and C++20 removed
// std::allocator's rebind member, so the usual `sensor_msgs::Image` (=
// Image_<std::allocator<void>>) does not compile in C++20. The messages are templates on that
// allocator, though, and so are their serialisers and traits: with RosAllocator (std::allocator
// plus the rebind member) the same messages, byte for byte on the wire, compile. Use these aliases,
// never the ROS ones.
//
// Their strings are std::basic_string<char, std::char_traits<char>, RosAllocator<char>>: assign a
// std::string with rosString(), read one with std::string(s.c_str()) or toStdString().

#include <crtk_msgs/operating_state.h>
#include <geometry_msgs/PoseStamped.h>
#include <memory>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/JointState.h>
#include <sensor_msgs/Joy.h>
#include <std_msgs/String.h>
#include <string>

namespace sarpd::ros1 {

/// std::allocator with the rebind member that ROS 1's generated messages need.
template <typename T>
struct RosAllocator : std::allocator<T> {
  using value_type = T;
  template <typename U>
  struct rebind {
    using other = RosAllocator<U>;
  };
  RosAllocator() noexcept = default;
  template <typename U>
  RosAllocator(const RosAllocator<U>& /*other*/) noexcept {}  // NOLINT: converting, as std's
};

template <typename T, typename U>
constexpr bool operator==(const RosAllocator<T>& /*a*/, const RosAllocator<U>& /*b*/) noexcept {
  return true;
}

using RosVoidAllocator = RosAllocator<void>;
using PoseMsg = geometry_msgs::Pose_<RosVoidAllocator>;
using PoseStampedMsg = geometry_msgs::PoseStamped_<RosVoidAllocator>;
using ImageMsg = sensor_msgs::Image_<RosVoidAllocator>;
using CameraInfoMsg = sensor_msgs::CameraInfo_<RosVoidAllocator>;
using JointStateMsg = sensor_msgs::JointState_<RosVoidAllocator>;
using JoyMsg = sensor_msgs::Joy_<RosVoidAllocator>;
using StringMsg = std_msgs::String_<RosVoidAllocator>;
/// dVRK's (CRTK's) operating state, generated from src/ros/msg/crtk_msgs/operating_state.msg.
using OperatingStateMsg = crtk_msgs::operating_state_<RosVoidAllocator>;
using RosString = std::basic_string<char, std::char_traits<char>, RosAllocator<char>>;

[[nodiscard]] inline RosString rosString(const std::string& s) {
  return {s.data(), s.size()};
}
[[nodiscard]] inline std::string toStdString(const RosString& s) {
  return {s.data(), s.size()};
}

}  // namespace sarpd::ros1
