// sarpd_tracker: the tracker (docs/tracking.md) as a node of its own, so that tracking can run on
// another machine than the console's display (docs/ros.md). It knows what the console knows (the
// same world parameters: simulated, or a real dVRK's files), reads the same delayed robot side
// under ~feedback_ns, tracks the newest frame it has each time it is free, and publishes each
// arm's corrected hand-eye on /sarpd/tracker/<arm>/T_cam_base (stamped with the frame tracked,
// frame_id the left camera) and, per frame, "<arm>: <status> <confidence>%" lines on
// /sarpd/tracker/status. A console with ~tracker: external draws with them.

#include <chrono>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/robot_side_inputs.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  const console::ConsoleConfig config = consoleConfig(pnh);
  console::ConsoleOptions options;
  options.tracking_eyes = trackingEyes(pnh);
  options.asynchronous_tracking = true;  // on the wall clock, as the console's own worker
  const std::string feedback_ns = param<std::string>(pnh, "feedback_ns", "");
  const std::string rig = param<std::string>(pnh, "rig", "endoscope");
  const std::vector<std::string> arm_names = config.armNames();
  std::vector<kinematics::Psm> psms;
  std::vector<tracking::TrackerTool> tools;
  for (const console::ConsoleArm& arm : config.arms) {
    psms.push_back(arm.psm());
    tools.push_back(tracking::makeTrackerTool(arm.name, psms.back().tool().geometry,
                                              arm.T_cam_base_calibrated));
  }
  tracking::HandEyeTracker tracker(config.rig, std::move(tools), options.trackerOptions());
  RobotSideInputs inputs(nh, feedback_ns, rig, arm_names, config.rig.left.width,
                         config.rig.left.height, "sarpd_tracker");
  std::vector<::ros::Publisher> handeye;
  for (const std::string& arm : arm_names)
    handeye.push_back(nh.advertise<PoseStampedMsg>("sarpd/tracker/" + arm + "/T_cam_base", 4));
  ::ros::Publisher status = nh.advertise<StringMsg>("sarpd/tracker/status", 4);
  ROS_INFO("sarpd_tracker: %zu arms, %s, frames from '%s'", arm_names.size(),
           options.tracking_eyes == tracking::TrackingEyes::kMono ? "mono" : "stereo",
           joinTopic(feedback_ns, rig).c_str());

  std::uint64_t tracked = 0;
  double track_s = 0.0;
  while (::ros::ok()) {
    ::ros::getGlobalCallbackQueue()->callAvailable(::ros::WallDuration(0.005));
    const std::optional<AssembledFrame> frame = inputs.take();
    if (!frame) continue;
    std::vector<tracking::ToolObservation> observed;
    for (std::size_t a = 0; a < psms.size(); ++a)
      observed.push_back({psms[a].fk(frame->q[a], frame->jaw[a])});
    const auto start = std::chrono::steady_clock::now();
    const std::vector<tracking::ToolTrackResult> results =
        tracker.track(frame->stamp, frame->left, frame->right, observed);
    track_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ++tracked;
    StringMsg line;
    std::string text;
    for (std::size_t a = 0; a < results.size(); ++a) {
      handeye[a].publish(toPoseStamped(results[a].T_cam_base, frame->stamp, rig + "_left"));
      text += fmt::format("{}{}: {} {:.0f}%", a ? "; " : "", arm_names[a],
                          tracking::toString(results[a].status), 100.0 * results[a].confidence);
    }
    line.data = rosString(text);
    status.publish(line);
  }
  sayAfterShutdown(
      fmt::format("sarpd_tracker: {} frames tracked ({:.1f} ms each), {} skipped, {} "
                  "malformed messages dropped",
                  tracked, tracked ? 1e3 * track_s / static_cast<double>(tracked) : 0.0,
                  inputs.framesSkipped(), inputs.problems().total()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, "sarpd_tracker", run);
}
