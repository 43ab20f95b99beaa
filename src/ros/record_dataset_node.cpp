// sarpd_record_dataset: a live session's robot side and the commands that reached the robot,
// written as a sarpd dataset (session_recording.hpp) that `sarpd replay` runs the console on,
// with any delay. A bag is converted by sarpd_bag_to_dataset instead, which reads it in order.
//
// It hears, without delay, the robot side (/<arm>/measured_js, /<arm>/jaw/measured_js, the arm's
// base frame from /<arm>/measured_cp and /<arm>/local/measured_cp, and the stereo images
// /<rig>/left|right/image_raw) and the commands as they reach the robot (/<arm>/servo_cp and
// /<arm>/jaw/servo_jp), which executed ~recorded_delay_s (the one-way delay of the recorded
// session: sim.launch's delay / 2, 0 for a dVRK without relays) after their stamps.
//
// A real robot's recording has no ground truth: the dataset is a "recorded" one, and replay
// computes no accuracy metric on it. The world (arms, kinematics, calibrated hand-eyes, rig)
// comes from the console's parameters (console_world.hpp). The masters are not recorded (replay
// does not re-run the teleop mapping). The dataset is finished at shutdown.

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>
#include <sarpd/ros/session_recording.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/dataset.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

constexpr const char* kNode = "sarpd_record_dataset";

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  const std::string out = param<std::string>(pnh, "out", "");
  if (out.empty()) throw Error("parameter ~out: the dataset folder to write is required");
  const std::string rig = param<std::string>(pnh, "rig", "endoscope");
  const SessionRecordingOptions options = recordingOptions(pnh);
  // What the console knew: the arms, their calibrated hand-eyes, the rig (a dataset without
  // ground truth keeps nothing else of the world).
  const sim::WorldSetup world = sim::recordedWorld(consoleConfig(pnh));
  const std::vector<std::string> arm_names = world.armNames();
  SessionRecording recording(out, world, options);

  ProblemLog problems;
  std::vector<::ros::Subscriber> subscribers;
  const auto hints = ::ros::TransportHints().tcpNoDelay();
  const auto warn = [&problems](const std::string& topic, const std::string& problem) {
    warnOnce(problems, kNode, topic, problem);
  };
  for (const bool left : {true, false}) {
    const std::string topic = rig + (left ? "/left" : "/right") + "/image_raw";
    subscribers.push_back(nh.subscribe<ImageMsg>(
        topic, 300,
        [&, topic, left](const ImageMsg::ConstPtr& msg) {
          Checked<cv::Mat> image = fromImage(*msg, world.rig.left.width, world.rig.left.height);
          if (!image) return warn(topic, image.problem);
          if (left)
            recording.addLeft(toNs(msg->header.stamp), std::move(*image.value));
          else
            recording.addRight(toNs(msg->header.stamp), std::move(*image.value));
        },
        ::ros::VoidConstPtr(), hints));
  }
  for (std::size_t a = 0; a < arm_names.size(); ++a) {
    const std::string& arm = arm_names[a];
    subscribers.push_back(nh.subscribe<JointStateMsg>(
        arm + "/measured_js", 1000,
        [&, a, arm](const JointStateMsg::ConstPtr& msg) {
          const Checked<kinematics::PsmJoints> q = fromPsmJointState(*msg);
          if (!q) return warn(arm + "/measured_js", q.problem);
          recording.addJoints(a, toNs(msg->header.stamp), *q.value);
        },
        ::ros::VoidConstPtr(), hints));
    for (const bool servo : {false, true}) {
      const std::string topic = arm + (servo ? "/jaw/servo_jp" : "/jaw/measured_js");
      subscribers.push_back(nh.subscribe<JointStateMsg>(
          topic, 1000,
          [&, a, topic, servo](const JointStateMsg::ConstPtr& msg) {
            const Checked<double> j = fromSingleJointState(*msg);
            if (!j) return warn(topic, j.problem);
            if (servo)
              recording.addServoJaw(a, *j.value);
            else
              recording.addJaw(a, toNs(msg->header.stamp), *j.value);
          },
          ::ros::VoidConstPtr(), hints));
    }
    for (const char* kind : {"/servo_cp", "/measured_cp", "/local/measured_cp"}) {
      const std::string topic = arm + kind;
      subscribers.push_back(nh.subscribe<PoseStampedMsg>(
          topic, 1000,
          [&, a, topic](const PoseStampedMsg::ConstPtr& msg) {
            const Checked<Pose> pose = fromPose(msg->pose);
            if (!pose) return warn(topic, pose.problem);
            const TimeNs stamp = toNs(msg->header.stamp);
            if (topic.ends_with("/servo_cp"))
              recording.addServo(a, stamp, *pose.value);
            else if (topic.ends_with("/local/measured_cp"))
              recording.addLocalMeasuredCp(a, stamp, *pose.value);
            else
              recording.addMeasuredCp(a, stamp, *pose.value);
          },
          ::ros::VoidConstPtr(), hints));
    }
  }
  ROS_INFO(
      "sarpd_record_dataset: %zu arms, frames from /%s, into %s (commands executed %.3f s "
      "after their stamps)",
      arm_names.size(), rig.c_str(), out.c_str(), options.recorded_delay_s);
  ::ros::CallbackQueue& callbacks = *::ros::getGlobalCallbackQueue();
  while (::ros::ok()) {
    // One message at a time, so that each frame is taken as soon as it is complete.
    callbacks.callOne(::ros::WallDuration(0.005));
    if (const std::string problem = recording.poll(); !problem.empty()) warn("frames", problem);
  }
  const SessionRecordingSummary done = recording.finish();
  sayAfterShutdown(fmt::format(
      "sarpd_record_dataset: {} frames and {} commands written to {} ({:.1f} MB of images; {} "
      "frames skipped by the assembler, {} malformed messages dropped)",
      done.frames, done.commands, done.dir.string(), 1e-6 * static_cast<double>(done.image_bytes),
      done.frames_skipped, problems.total()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, "sarpd_record_dataset", run);
}
