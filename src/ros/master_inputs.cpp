#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/master_inputs.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>

namespace sarpd::ros1 {

MasterInputs::MasterInputs(::ros::NodeHandle& nh, const std::vector<std::string>& masters,
                           bool require_operator, const char* node, Callback on_sample)
    : node_(node),
      on_sample_(std::move(on_sample)),
      gripper_(masters.size(), 0.0),
      present_(!require_operator) {
  const auto hints = ::ros::TransportHints().tcpNoDelay();
  for (std::size_t a = 0; a < masters.size(); ++a) {
    const std::string pose_topic = masters[a] + "/measured_cp";
    const std::string gripper_topic = masters[a] + "/gripper/measured_js";
    subscribers_.push_back(nh.subscribe<PoseStampedMsg>(
        pose_topic, 20,
        [this, a, pose_topic](const PoseStampedMsg::ConstPtr& msg) {
          const Checked<Pose> pose = fromPose(msg->pose);
          teleop::MasterSample sample;
          {
            const std::lock_guard lock(mutex_);
            if (!pose) return warnOnce(problems_, node_, pose_topic, pose.problem);
            sample.stamp = toNs(msg->header.stamp);
            sample.T_display_master = *pose.value;
            sample.gripper = gripper_[a];
            sample.clutch_pressed = clutch_;
            sample.operator_present = present_;
          }
          on_sample_(a, sample);
        },
        ::ros::VoidConstPtr(), hints));
    subscribers_.push_back(nh.subscribe<JointStateMsg>(
        gripper_topic, 20,
        [this, a, gripper_topic](const JointStateMsg::ConstPtr& msg) {
          const Checked<double> g = fromSingleJointState(*msg);
          const std::lock_guard lock(mutex_);
          if (!g) return warnOnce(problems_, node_, gripper_topic, g.problem);
          gripper_[a] = *g.value;
        },
        ::ros::VoidConstPtr(), hints));
  }
  const auto pedal = [this, &nh, hints](const std::string& topic, bool MasterInputs::*down) {
    subscribers_.push_back(nh.subscribe<JoyMsg>(
        topic, 20,
        [this, topic, down](const JoyMsg::ConstPtr& msg) {
          const Checked<Pedal> p = fromPedal(*msg);
          const std::lock_guard lock(mutex_);
          if (!p) return warnOnce(problems_, node_, topic, p.problem);
          this->*down = isDown(*p.value);
        },
        ::ros::VoidConstPtr(), hints));
  };
  pedal("console/clutch", &MasterInputs::clutch_);
  pedal("console/operator_present", &MasterInputs::present_);
}

bool MasterInputs::clutchDown() const {
  const std::lock_guard lock(mutex_);
  return clutch_;
}

bool MasterInputs::operatorPresent() const {
  const std::lock_guard lock(mutex_);
  return present_;
}

std::uint64_t MasterInputs::problems() const {
  const std::lock_guard lock(mutex_);
  return problems_.total();
}

}  // namespace sarpd::ros1
