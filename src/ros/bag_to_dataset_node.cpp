// sarpd_bag_to_dataset: a recorded session's bag (sim.launch record:=true, or a real dVRK's of
// the same topics) into a sarpd dataset for `sarpd replay` (docs/ros.md, docs/datasets.md). The
// bag is read with rosbag's C++ API, message after message in the bag's order, each put into the
// recording (session_recording.hpp) and every frame taken as soon as it is complete: no real
// time, no frame dropped for want of time, the same dataset every time. The world is what the
// console knew (console_world.hpp's parameters: a simulated one's ~scenario and ~seed, or a real
// dVRK's files). Parameters: ~bag, ~out, ~rig, ~recorded_delay_s, ~image_format, and the
// console's. It needs no robot: only the parameter server of a roscore.

#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>
#include <sarpd/ros/session_recording.hpp>
#include <sarpd/sim/console_setup.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

constexpr const char* kNode = "sarpd_bag_to_dataset";

/// What one topic of the bag is to the recording.
struct Route {
  enum class Kind { kLeft, kRight, kJoints, kJaw, kServo, kServoJaw, kMeasuredCp, kLocalCp };
  Kind kind;
  std::size_t arm = 0;
};

int run() {
  ::ros::NodeHandle pnh("~");
  const std::string bag_file = param<std::string>(pnh, "bag", "");
  if (bag_file.empty()) throw Error("parameter ~bag: the bag to convert is required");
  const std::string out = param<std::string>(pnh, "out", "");
  if (out.empty()) throw Error("parameter ~out: the dataset folder to write is required");
  const std::string rig = param<std::string>(pnh, "rig", "endoscope");
  const SessionRecordingOptions options = recordingOptions(pnh);
  const sim::WorldSetup world = sim::recordedWorld(consoleConfig(pnh));
  const std::vector<std::string> arm_names = world.armNames();

  std::map<std::string, Route> routes;
  routes["/" + rig + "/left/image_raw"] = {Route::Kind::kLeft};
  routes["/" + rig + "/right/image_raw"] = {Route::Kind::kRight};
  for (std::size_t a = 0; a < arm_names.size(); ++a) {
    const std::string arm = "/" + arm_names[a];
    routes[arm + "/measured_js"] = {Route::Kind::kJoints, a};
    routes[arm + "/jaw/measured_js"] = {Route::Kind::kJaw, a};
    routes[arm + "/servo_cp"] = {Route::Kind::kServo, a};
    routes[arm + "/jaw/servo_jp"] = {Route::Kind::kServoJaw, a};
    routes[arm + "/measured_cp"] = {Route::Kind::kMeasuredCp, a};
    routes[arm + "/local/measured_cp"] = {Route::Kind::kLocalCp, a};
  }
  rosbag::Bag bag;
  try {
    bag.open(bag_file, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw Error(fmt::format("parameter ~bag: {}: {}", bag_file, e.what()));
  }
  std::vector<std::string> topics;
  for (const auto& [topic, route] : routes)
    topics.push_back(topic);
  rosbag::View view(bag, rosbag::TopicQuery(topics));
  ROS_INFO("sarpd_bag_to_dataset: %u messages of %zu topics in %s, into %s", view.size(),
           topics.size(), bag_file.c_str(), out.c_str());

  SessionRecording recording(out, world, options);
  ProblemLog problems;
  const int width = world.rig.left.width;
  const int height = world.rig.left.height;
  std::uint64_t messages = 0;
  for (const rosbag::MessageInstance& m : view) {
    if (!::ros::ok()) break;
    const auto it = routes.find(m.getTopic());
    if (it == routes.end()) continue;
    const Route& r = it->second;
    const std::string& topic = m.getTopic();
    try {
      switch (r.kind) {
        case Route::Kind::kLeft:
        case Route::Kind::kRight: {
          const auto msg = m.instantiate<ImageMsg>();
          if (!msg) throw std::runtime_error("not a sensor_msgs/Image");
          Checked<cv::Mat> image = fromImage(*msg, width, height);
          if (!image) {
            warnOnce(problems, kNode, topic, image.problem);
            break;
          }
          if (r.kind == Route::Kind::kLeft)
            recording.addLeft(toNs(msg->header.stamp), std::move(*image.value));
          else
            recording.addRight(toNs(msg->header.stamp), std::move(*image.value));
          break;
        }
        case Route::Kind::kJoints: {
          const auto msg = m.instantiate<JointStateMsg>();
          if (!msg) throw std::runtime_error("not a sensor_msgs/JointState");
          const Checked<kinematics::PsmJoints> q = fromPsmJointState(*msg);
          if (!q) {
            warnOnce(problems, kNode, topic, q.problem);
            break;
          }
          recording.addJoints(r.arm, toNs(msg->header.stamp), *q.value);
          break;
        }
        case Route::Kind::kJaw:
        case Route::Kind::kServoJaw: {
          const auto msg = m.instantiate<JointStateMsg>();
          if (!msg) throw std::runtime_error("not a sensor_msgs/JointState");
          const Checked<double> j = fromSingleJointState(*msg);
          if (!j) {
            warnOnce(problems, kNode, topic, j.problem);
            break;
          }
          if (r.kind == Route::Kind::kJaw)
            recording.addJaw(r.arm, toNs(msg->header.stamp), *j.value);
          else
            recording.addServoJaw(r.arm, *j.value);
          break;
        }
        case Route::Kind::kServo:
        case Route::Kind::kMeasuredCp:
        case Route::Kind::kLocalCp: {
          const auto msg = m.instantiate<PoseStampedMsg>();
          if (!msg) throw std::runtime_error("not a geometry_msgs/PoseStamped");
          const Checked<Pose> pose = fromPose(msg->pose);
          if (!pose) {
            warnOnce(problems, kNode, topic, pose.problem);
            break;
          }
          const TimeNs stamp = toNs(msg->header.stamp);
          if (r.kind == Route::Kind::kServo)
            recording.addServo(r.arm, stamp, *pose.value);
          else if (r.kind == Route::Kind::kMeasuredCp)
            recording.addMeasuredCp(r.arm, stamp, *pose.value);
          else
            recording.addLocalMeasuredCp(r.arm, stamp, *pose.value);
          break;
        }
      }
    } catch (const std::exception& e) {
      // A topic of another type than expected, or a message the bag cannot decode.
      warnOnce(problems, kNode, topic, e.what());
    }
    if (const std::string problem = recording.poll(); !problem.empty())
      warnOnce(problems, kNode, "frames", problem);
    ++messages;
  }
  bag.close();
  const SessionRecordingSummary done = recording.finish();
  sayAfterShutdown(fmt::format(
      "sarpd_bag_to_dataset: {} messages read; {} frames and {} commands written to {} ({:.1f} MB "
      "of images; {} frames skipped by the assembler, {} malformed messages dropped)",
      messages, done.frames, done.commands, done.dir.string(),
      1e-6 * static_cast<double>(done.image_bytes), done.frames_skipped, problems.total()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, kNode, run);
}
