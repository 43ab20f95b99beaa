#include <sarpd/ros/arm_state_inputs.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>

namespace sarpd::ros1 {

ArmStateInputs::ArmStateInputs(::ros::NodeHandle& nh, const std::string& feedback_ns,
                               const std::vector<std::string>& arms, ArmStateInputsOptions options,
                               const char* node)
    : node_(node), options_(options), base_frames_(arms.size()) {
  const console::ArmState unknown{.state = console::OperatingState::kUnknown, .homed = false};
  states_.assign(arms.size(), options_.require_operating_state ? unknown : console::ArmState{});
  const auto hints = ::ros::TransportHints().tcpNoDelay();
  for (std::size_t a = 0; a < arms.size(); ++a) {
    if (options_.require_operating_state) {
      const std::string topic = joinTopic(feedback_ns, arms[a] + "/operating_state");
      subscribers_.push_back(nh.subscribe<OperatingStateMsg>(
          topic, 10,
          [this, a](const OperatingStateMsg::ConstPtr& msg) {
            const std::lock_guard lock(mutex_);
            states_[a] = fromOperatingState(*msg);
          },
          ::ros::VoidConstPtr(), hints));
    }
    if (!options_.estimate_base_frame) continue;
    for (const bool local : {false, true}) {
      const std::string topic =
          joinTopic(feedback_ns, arms[a] + (local ? "/local/measured_cp" : "/measured_cp"));
      subscribers_.push_back(nh.subscribe<PoseStampedMsg>(
          topic, 20,
          [this, a, local, topic](const PoseStampedMsg::ConstPtr& msg) {
            const Checked<Pose> T = fromPose(msg->pose);
            const std::lock_guard lock(mutex_);
            if (!T) return warnOnce(problems_, node_, topic, T.problem);
            if (local)
              base_frames_[a].addLocal(toNs(msg->header.stamp), *T.value);
            else
              base_frames_[a].addMeasured(toNs(msg->header.stamp), *T.value);
          },
          ::ros::VoidConstPtr(), hints));
    }
  }
}

console::ArmState ArmStateInputs::state(std::size_t arm) const {
  const std::lock_guard lock(mutex_);
  return states_.at(arm);
}

std::optional<Pose> ArmStateInputs::T_frame_base(std::size_t arm) const {
  if (!options_.estimate_base_frame) return Pose::Identity();
  const std::lock_guard lock(mutex_);
  return base_frames_.at(arm).T_frame_base();
}

std::uint64_t ArmStateInputs::problems() const {
  const std::lock_guard lock(mutex_);
  return problems_.total();
}

}  // namespace sarpd::ros1
