// sarpd_console: the master side on ROS (docs/ros.md, DESIGN §1). In: each master's pose and
// gripper (/<mtm>/measured_cp, /<mtm>/gripper/measured_js), the clutch (/console/clutch), and
// under ~feedback_ns the delayed robot side: each arm's measured_js and jaw/measured_js and the
// stereo images (/<rig>/left|right/image_raw). Out, under ~command_ns: each arm's servo_cp and
// jaw/servo_jp; and the AR display on /sarpd/left/image_ar and /sarpd/right/image_ar (stamped
// with the delayed frame's stamp), the hand-eye drawn with on /sarpd/<arm>/T_cam_base, the
// robot side's state on /sarpd/status (latched).
//
// Threads: the masters' callbacks run on a spinner of their own (a command never waits for a
// frame being drawn); images and joints are queued on the main thread, which assembles frames,
// tracks (on the tracker's worker) and draws. When no frame has come for ~link_timeout_s the
// robot side is lost: said once in the log and on /sarpd/status, and the last frame is shown
// with the loss on its HUD a few times a second; the first frame after it says how long it was
// gone, and the arms restart from the robot's measured joints.

#include <chrono>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/display_window.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/ros/ar_console.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/link_monitor.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>
#include <sarpd/ros/robot_side_inputs.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

teleop::TimeNs steadyNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

/// The latest of each master's inputs, and the problems seen, for the masters' thread.
struct MasterState {
  std::mutex mutex;
  std::vector<double> gripper;
  bool clutch = false;
  ProblemLog problems;
};

constexpr const char* kNode = "sarpd_console";

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  ConsoleWorld setup = consoleWorld(pnh);
  ArConsoleOptions options;
  options.delay_s = param<double>(pnh, "delay_s", options.delay_s);
  options.prediction = param<bool>(pnh, "prediction", options.prediction);
  // ~tracker: internal (the console tracks), external (sarpd_tracker's hand-eyes), off (the
  // calibration). ~tracking: false is ~tracker: off.
  std::string tracker = param<std::string>(pnh, "tracker", "internal");
  if (tracker != "internal" && tracker != "external" && tracker != "off")
    throw Error(
        fmt::format("parameter ~tracker: '{}', expected internal, external or off", tracker));
  if (!param<bool>(pnh, "tracking", true)) tracker = "off";
  options.tracking = tracker == "internal";
  options.tracking_rate_hz = param<double>(pnh, "tracking_rate_hz", 10.0);
  options.tracking_eyes = trackingEyes(pnh);
  const std::string feedback_ns = param<std::string>(pnh, "feedback_ns", "");
  const std::string command_ns = param<std::string>(pnh, "command_ns", "");
  const std::string rig = param<std::string>(pnh, "rig", "endoscope");
  const double link_timeout_s = param<double>(pnh, "link_timeout_s", 1.0);
  if (!(link_timeout_s > 0.0 && link_timeout_s < 60.0))
    throw Error(
        fmt::format("parameter ~link_timeout_s: must be in (0, 60), got {}", link_timeout_s));
  // A gap this long is a restart of the robot side (not a stall): the arms start again from its
  // measured joints, as dVRK's teleop engages from the current poses.
  const double resync_after_s = param<double>(pnh, "resync_after_s", 2.0);
  const std::vector<std::string> arm_names = setup.world.armNames();
  const std::vector<std::string> masters = masterNames(pnh, arm_names);
  const std::size_t arms = arm_names.size();
  const int width = setup.world.rig.left.width;
  const int height = setup.world.rig.left.height;

  // ~windows: the two eyes in two windows, as the surgeon console's two displays (the renderer's
  // context is then a hidden window, which the displays share: display_window.hpp).
  const bool windows = param<bool>(pnh, "windows", false);
  const int window_width = param<int>(pnh, "window_width", width);
  const int window_height = param<int>(pnh, "window_height", height);
  render::GlContext context(render::GlContextOptions{
      .kind = windows ? render::GlContextKind::kWindow : render::GlContextKind::kHeadless,
      .width = 2 * width,
      .height = height,
      .title = "sarpd console",
      .visible = false});
  ArConsole console(setup.world, setup.mappings, options);
  std::vector<std::unique_ptr<render::DisplayWindow>> displays;
  if (windows) {
    for (const render::OutputLayout eye :
         {render::OutputLayout::kLeftOnly, render::OutputLayout::kRightOnly})
      displays.push_back(std::make_unique<render::DisplayWindow>(
          context, render::DisplayWindowOptions{.width = window_width,
                                                .height = window_height,
                                                .title = eye == render::OutputLayout::kLeftOnly
                                                             ? "sarpd: left eye"
                                                             : "sarpd: right eye",
                                                .layout = eye}));
  }

  // Out.
  std::vector<::ros::Publisher> servo_cp;
  std::vector<::ros::Publisher> servo_jaw;
  std::vector<::ros::Publisher> handeye;
  for (const std::string& arm : arm_names) {
    servo_cp.push_back(nh.advertise<PoseStampedMsg>(joinTopic(command_ns, arm + "/servo_cp"), 20));
    servo_jaw.push_back(
        nh.advertise<JointStateMsg>(joinTopic(command_ns, arm + "/jaw/servo_jp"), 20));
    handeye.push_back(nh.advertise<PoseStampedMsg>("sarpd/" + arm + "/T_cam_base", 4));
  }
  ::ros::Publisher image_ar_left = nh.advertise<ImageMsg>("sarpd/left/image_ar", 4);
  ::ros::Publisher image_ar_right = nh.advertise<ImageMsg>("sarpd/right/image_ar", 4);
  ::ros::Publisher status = nh.advertise<StringMsg>("sarpd/status", 4, true);
  const auto say = [&status](const std::string& text) {
    StringMsg msg;
    msg.data = rosString(text);
    status.publish(msg);
  };
  say("waiting for the robot side");

  // The masters: their own queue and thread.
  ::ros::CallbackQueue master_queue;
  ::ros::NodeHandle master_nh;
  master_nh.setCallbackQueue(&master_queue);
  MasterState master_state;
  master_state.gripper.assign(arms, 0.0);
  std::vector<::ros::Subscriber> master_subs;
  const auto hints = ::ros::TransportHints().tcpNoDelay();
  for (std::size_t a = 0; a < arms; ++a) {
    const std::string pose_topic = masters[a] + "/measured_cp";
    const std::string gripper_topic = masters[a] + "/gripper/measured_js";
    master_subs.push_back(master_nh.subscribe<PoseStampedMsg>(
        pose_topic, 20,
        [&, a, pose_topic](const PoseStampedMsg::ConstPtr& msg) {
          const Checked<Pose> pose = fromPose(msg->pose);
          const std::lock_guard lock(master_state.mutex);
          if (!pose) return warnOnce(master_state.problems, kNode, pose_topic, pose.problem);
          teleop::MasterSample sample;
          sample.stamp = toNs(msg->header.stamp);
          sample.T_display_master = *pose.value;
          sample.gripper = master_state.gripper[a];
          sample.clutch_pressed = master_state.clutch;
          std::optional<teleop::MappingStatus> why;
          const std::optional<teleop::SlaveTarget> target = console.master(a, sample, &why);
          if (why && teleop::isRejected(*why))
            return warnOnce(master_state.problems, kNode, pose_topic,
                            std::string(teleop::mappingStatusName(*why)));
          if (!target) return;
          servo_cp[a].publish(
              toPoseStamped(target->T_base_tip, target->stamp, arm_names[a] + "_base"));
          servo_jaw[a].publish(toSingleJointState(target->jaw, target->stamp, "jaw"));
        },
        ::ros::VoidConstPtr(), hints));
    master_subs.push_back(master_nh.subscribe<JointStateMsg>(
        gripper_topic, 20,
        [&, a, gripper_topic](const JointStateMsg::ConstPtr& msg) {
          const Checked<double> g = fromSingleJointState(*msg);
          const std::lock_guard lock(master_state.mutex);
          if (!g) return warnOnce(master_state.problems, kNode, gripper_topic, g.problem);
          master_state.gripper[a] = *g.value;
        },
        ::ros::VoidConstPtr(), hints));
  }
  master_subs.push_back(master_nh.subscribe<JoyMsg>(
      "console/clutch", 20,
      [&](const JoyMsg::ConstPtr& msg) {
        const Checked<bool> pressed = fromPedal(*msg);
        const std::lock_guard lock(master_state.mutex);
        if (!pressed)
          return warnOnce(master_state.problems, kNode, "/console/clutch", pressed.problem);
        master_state.clutch = *pressed.value;
      },
      ::ros::VoidConstPtr(), hints));
  ::ros::AsyncSpinner master_spinner(1, &master_queue);
  master_spinner.start();

  // The delayed robot side: on the main thread's queue.
  RobotSideInputs inputs(nh, feedback_ns, rig, arm_names, width, height, "sarpd_console");

  // A tracker of its own (sarpd_tracker, maybe on another machine): its hand-eyes, on the main
  // thread's queue too.
  std::vector<::ros::Subscriber> tracker_subs;
  ProblemLog tracker_problems;
  if (tracker == "external") {
    for (std::size_t a = 0; a < arms; ++a) {
      const std::string topic = "sarpd/tracker/" + arm_names[a] + "/T_cam_base";
      tracker_subs.push_back(nh.subscribe<PoseStampedMsg>(
          topic, 4,
          [&, a, topic](const PoseStampedMsg::ConstPtr& msg) {
            const Checked<Pose> T = fromPose(msg->pose);
            if (!T) return warnOnce(tracker_problems, "sarpd_console", topic, T.problem);
            console.setHandEye(a, *T.value, "sarpd_tracker");
          },
          ::ros::VoidConstPtr(), hints));
    }
  }

  ROS_INFO("sarpd_console: %zu arms, %d x %d stereo from '%s', commands to '%s', tracker %s", arms,
           width, height, joinTopic(feedback_ns, rig).c_str(), command_ns.c_str(), tracker.c_str());
  LinkMonitor link(teleop::secondsToNs(link_timeout_s));
  double fps = 0.0;
  std::optional<teleop::TimeNs> last_shown;
  std::optional<teleop::TimeNs> shown_stamp;
  std::uint64_t shown_frames = 0;
  const teleop::TimeNs redisplay_period = 200'000'000;
  const auto publish = [&](const ArConsole::Shown& shown, teleop::TimeNs stamp) {
    for (auto& display : displays)
      display->show(console.renderer());
    image_ar_left.publish(toImage(shown.left, stamp, rig + "_left"));
    image_ar_right.publish(toImage(shown.right, stamp, rig + "_right"));
    for (std::size_t a = 0; a < arms && a < shown.T_cam_base.size(); ++a)
      handeye[a].publish(toPoseStamped(shown.T_cam_base[a], stamp, rig + "_left"));
  };
  while (::ros::ok()) {
    if (windows) {
      context.pollEvents();
      bool closed = false;
      for (auto& display : displays)
        closed = closed || display->context().shouldClose();
      if (closed) {
        ROS_INFO("sarpd_console: a display window was closed: shutting down");
        break;
      }
    }
    ::ros::getGlobalCallbackQueue()->callAvailable(::ros::WallDuration(0.002));
    const std::optional<AssembledFrame> frame = inputs.take();
    const teleop::TimeNs now = steadyNs();
    if (frame) {
      if (const auto event = link.arrived(now)) {
        if (link.lastArrival() && event->gap > 0) {
          const bool restart = teleop::nsToSeconds(event->gap) >= resync_after_s;
          ROS_WARN("sarpd_console: the robot side is back after %.2f s without a frame%s",
                   teleop::nsToSeconds(event->gap),
                   restart ? "; the arms restart from its measured joints" : "");
          if (restart) console.resync();
          say(fmt::format("robot side back after {:.2f} s", teleop::nsToSeconds(event->gap)));
        } else {
          ROS_INFO("sarpd_console: first frame from the robot side");
          say("robot side up");
        }
      }
      if (last_shown && now > *last_shown) {
        const double rate = 1e9 / static_cast<double>(now - *last_shown);
        fps = fps == 0.0 ? rate : 0.9 * fps + 0.1 * rate;
      }
      last_shown = now;
      shown_stamp = frame->stamp;
      ++shown_frames;
      publish(console.display(*frame, fps, ""), frame->stamp);
      continue;
    }
    if (const auto event = link.check(now)) {
      ROS_ERROR(
          "sarpd_console: the robot side is lost: no frame for %.2f s (the console keeps "
          "running and shows the last frame)",
          teleop::nsToSeconds(event->gap));
      say(fmt::format("robot side lost: no frame for {:.2f} s", teleop::nsToSeconds(event->gap)));
    }
    if (link.state() == LinkMonitor::State::kLost && last_shown && shown_stamp &&
        now - *last_shown >= redisplay_period) {
      last_shown = now;
      const double gone = teleop::nsToSeconds(now - link.lastArrival().value_or(now));
      if (const auto shown = console.redisplay(0.0, fmt::format("ROBOT SIDE LOST {:.1f} s", gone)))
        publish(*shown, *shown_stamp);  // the stamp of the images it shows
    }
  }
  master_spinner.stop();
  std::uint64_t dropped = inputs.problems().total() + tracker_problems.total();
  {
    const std::lock_guard lock(master_state.mutex);
    dropped += master_state.problems.total();
  }
  sayAfterShutdown(
      fmt::format("sarpd_console: {} frames shown, {} skipped (newer ones came), {} "
                  "malformed messages dropped",
                  shown_frames, inputs.framesSkipped(), dropped));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, "sarpd_console", run);
}
