#pragma once

// The surgeon console's inputs as dVRK 2.x publishes them (docs/ros.md, docs/real-dvrk.md): each
// master's pose and gripper (/<mtm>/measured_cp, /<mtm>/gripper/measured_js) and the console's
// pedals (/console/clutch, /console/operator_present: sensor_msgs/Joy, buttons[0] 1 pressed, 0
// released, 2 clicked). Each master pose becomes a teleop::MasterSample with the newest gripper,
// clutch and presence, handed to a callback on the thread that spins the node handle's queue.
//
// The clutch is down while pressed; a click (a quick tap) leaves it up. Without an operator the
// arms do not follow: presence is unknown, so absent, until /console/operator_present says
// otherwise (dVRK's console publishes it when it changes), unless the node is told that nobody
// reports it (`require_operator` false: the operator is taken as present).
//
// Bad messages are logged once per topic and kind and dropped (conversions.hpp).

#include <functional>
#include <mutex>
#include <ros/ros.h>
#include <string>
#include <vector>

#include <sarpd/ros/problem_log.hpp>
#include <sarpd/teleop/messages.hpp>

namespace sarpd::ros1 {

class MasterInputs {
 public:
  using Callback = std::function<void(std::size_t arm, const teleop::MasterSample& sample)>;

  /// `masters`: one per arm, e.g. {"MTMR", "MTML"}; `node`: the node's name for its log lines.
  MasterInputs(::ros::NodeHandle& nh, const std::vector<std::string>& masters,
               bool require_operator, const char* node, Callback on_sample);
  MasterInputs(const MasterInputs&) = delete;
  MasterInputs& operator=(const MasterInputs&) = delete;

  [[nodiscard]] bool clutchDown() const;
  [[nodiscard]] bool operatorPresent() const;
  [[nodiscard]] std::uint64_t problems() const;

 private:
  const char* node_;
  Callback on_sample_;
  mutable std::mutex mutex_;
  std::vector<double> gripper_;
  bool clutch_ = false;
  bool present_ = false;
  ProblemLog problems_;
  std::vector<::ros::Subscriber> subscribers_;
};

}  // namespace sarpd::ros1
