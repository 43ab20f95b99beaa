#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/robot_side_inputs.hpp>

namespace sarpd::ros1 {

RobotSideInputs::RobotSideInputs(::ros::NodeHandle& nh, const std::string& feedback_ns,
                                 const std::string& rig, const std::vector<std::string>& arms,
                                 int width, int height, const char* node, std::uint32_t image_queue)
    : node_(node),
      width_(width),
      height_(height),
      assembler_(FrameAssemblerOptions{.arms = arms.size()}) {
  const auto hints = ::ros::TransportHints().tcpNoDelay();
  for (const bool left : {true, false}) {
    const std::string topic =
        joinTopic(feedback_ns, rig + (left ? "/left" : "/right") + "/image_raw");
    subscribers_.push_back(nh.subscribe<ImageMsg>(
        topic, image_queue,
        [this, topic, left](const ImageMsg::ConstPtr& msg) {
          Checked<cv::Mat> image = fromImage(*msg, width_, height_);
          if (!image) return warnOnce(problems_, node_, topic, image.problem);
          if (left)
            assembler_.addLeft(toNs(msg->header.stamp), std::move(*image.value));
          else
            assembler_.addRight(toNs(msg->header.stamp), std::move(*image.value));
        },
        ::ros::VoidConstPtr(), hints));
  }
  // An arm's measured joints or setpoints: checked, then handed to the assembler with `add`.
  const auto subscribePsmJoints = [&](const std::string& topic, auto add) {
    subscribers_.push_back(nh.subscribe<JointStateMsg>(
        topic, 50,
        [this, topic, add](const JointStateMsg::ConstPtr& msg) {
          const Checked<kinematics::PsmJoints> q = fromPsmJointState(*msg);
          if (!q) return warnOnce(problems_, node_, topic, q.problem);
          add(toNs(msg->header.stamp), *q.value);
        },
        ::ros::VoidConstPtr(), hints));
  };
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const std::string jaw = joinTopic(feedback_ns, arms[a] + "/jaw/measured_js");
    subscribePsmJoints(
        joinTopic(feedback_ns, arms[a] + "/measured_js"),
        [this, a](TimeNs t, const kinematics::PsmJoints& q) { assembler_.addJoints(a, t, q); });
    subscribePsmJoints(
        joinTopic(feedback_ns, arms[a] + "/setpoint_js"),
        [this, a](TimeNs t, const kinematics::PsmJoints& q) { assembler_.addSetpoint(a, t, q); });
    subscribers_.push_back(nh.subscribe<JointStateMsg>(
        jaw, 50,
        [this, a, jaw](const JointStateMsg::ConstPtr& msg) {
          const Checked<double> j = fromSingleJointState(*msg);
          if (!j) return warnOnce(problems_, node_, jaw, j.problem);
          assembler_.addJaw(a, toNs(msg->header.stamp), *j.value);
        },
        ::ros::VoidConstPtr(), hints));
  }
}

std::optional<AssembledFrame> RobotSideInputs::take() {
  FrameAssembler::Taken taken = assembler_.take();
  if (!taken.problem.empty()) warnOnce(problems_, node_, "frames", taken.problem);
  return std::move(taken.frame);
}

}  // namespace sarpd::ros1
