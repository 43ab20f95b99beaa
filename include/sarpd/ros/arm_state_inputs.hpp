#pragma once

// What the robot says of each arm besides its joints (docs/real-dvrk.md), under the node's
// feedback namespace: dVRK's operating state (/<arm>/operating_state, crtk_msgs/operating_state:
// commands go only to an arm that is ENABLED and homed) and its base frame, from
// /<arm>/measured_cp and /<arm>/local/measured_cp (base_frame.hpp), which servo_cp must be
// given in. The callbacks run on whichever thread spins the node handle's queue; the getters may
// be called from any thread.

#include <mutex>
#include <optional>
#include <ros/ros.h>
#include <string>
#include <vector>

#include <sarpd/console/console_status.hpp>
#include <sarpd/ros/base_frame.hpp>
#include <sarpd/ros/problem_log.hpp>

namespace sarpd::ros1 {

struct ArmStateInputsOptions {
  /// false: nobody publishes operating_state (an older robot side): every arm counts as ready.
  bool require_operating_state = true;
  /// false: the base frame is the identity (measured_cp is not read).
  bool estimate_base_frame = true;
};

class ArmStateInputs {
 public:
  ArmStateInputs(::ros::NodeHandle& nh, const std::string& feedback_ns,
                 const std::vector<std::string>& arms, ArmStateInputsOptions options,
                 const char* node);
  ArmStateInputs(const ArmStateInputs&) = delete;
  ArmStateInputs& operator=(const ArmStateInputs&) = delete;

  /// Arm `arm`'s state: the last operating_state heard (kUnknown before any), or enabled and
  /// homed when it is not required.
  [[nodiscard]] console::ArmState state(std::size_t arm) const;
  /// The base frame servo_cp is given in (T_frame_base); nullopt until measured_cp and
  /// local/measured_cp of one moment have come. The identity when it is not estimated.
  [[nodiscard]] std::optional<Pose> T_frame_base(std::size_t arm) const;
  [[nodiscard]] std::uint64_t problems() const;

 private:
  const char* node_;
  ArmStateInputsOptions options_;
  mutable std::mutex mutex_;
  std::vector<console::ArmState> states_;
  std::vector<BaseFrameEstimate> base_frames_;
  ProblemLog problems_;
  std::vector<::ros::Subscriber> subscribers_;
};

}  // namespace sarpd::ros1
