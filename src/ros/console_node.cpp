// sarpd_console: the console (console::Console) on ROS (docs/ros.md, docs/real-dvrk.md). In: each
// master's pose and gripper and the console's pedals (master_inputs.hpp), and under ~feedback_ns
// the delayed robot side: each arm's measured_js and jaw/measured_js, the stereo images
// (/<rig>/left|right/image_raw), its operating_state and its base frame (arm_state_inputs.hpp).
// Out, under ~command_ns: each arm's servo_cp (in dVRK's base frame) and jaw/servo_jp, only to an
// arm that is ENABLED and homed; the AR display on /sarpd/left/image_ar and /sarpd/right/image_ar
// (stamped with the delayed frame's stamp) and in two windows on chosen monitors, the hand-eye
// drawn with on /sarpd/<arm>/T_cam_base, and the console's state on /sarpd/status (latched; with
// ~predictor dynamic, each arm's fit whenever its usable joints change).
//
// Threads: the masters' callbacks run on a spinner of their own (a command never waits for a
// frame being drawn); images, joints and the arms' states are queued on the main thread, which
// assembles frames, tracks (on the tracker's worker) and draws. When no frame has come for
// ~link_timeout_s the robot side is lost: said once in the log and on /sarpd/status, and the last
// frame is shown with the loss on its HUD a few times a second; the first frame after it says how
// long it was gone, and after a long gap the arms restart from the robot's measured joints.

#include <chrono>
#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/console.hpp>
#include <sarpd/render/display_window.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/ros/arm_state_inputs.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/link_monitor.hpp>
#include <sarpd/ros/master_inputs.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>
#include <sarpd/ros/robot_side_inputs.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

constexpr const char* kNode = "sarpd_console";

/// ~tracker: internal (the console tracks), external (sarpd_tracker's hand-eyes), off (the
/// calibration); ~tracking: false is ~tracker: off.
std::string trackerMode(const ::ros::NodeHandle& pnh) {
  std::string tracker = param<std::string>(pnh, "tracker", "internal");
  if (tracker != "internal" && tracker != "external" && tracker != "off")
    throw Error(
        fmt::format("parameter ~tracker: '{}', expected internal, external or off", tracker));
  if (!param<bool>(pnh, "tracking", true)) tracker = "off";
  return tracker;
}

console::ConsoleOptions consoleOptions(const ::ros::NodeHandle& pnh, const std::string& tracker) {
  console::ConsoleOptions o;
  o.delay_s = param<double>(pnh, "delay_s", o.delay_s);
  o.prediction = param<bool>(pnh, "prediction", o.prediction);
  o.tracking = tracker == "internal";
  o.tracking_rate_hz = param<double>(pnh, "tracking_rate_hz", 10.0);
  o.tracking_eyes = trackingEyes(pnh);
  o.asynchronous_tracking = true;
  o.stale_after_s = param<double>(pnh, "stale_after_s", o.stale_after_s);
  // ~tissue_depth: what lies in front of the predicted tools, from the delayed stereo pair
  // (docs/tissue.md).
  o.tissue.enabled = param<bool>(pnh, "tissue_depth", o.tissue.enabled);
  // ~predictor: setpoint (the paper's) or dynamic (the joints the slave will measure, learnt
  // from the delayed setpoint_js / measured_js pairs; docs/prediction.md).
  const std::string predictor = param<std::string>(pnh, "predictor", "setpoint");
  if (predictor == "dynamic")
    o.predictor.model = teleop::PredictorModel::kDynamic;
  else if (predictor != "setpoint")
    throw Error(fmt::format("parameter ~predictor: '{}', expected setpoint or dynamic", predictor));
  return o;
}

/// The two eyes on two windows, as the surgeon console's two displays (~windows), each on the
/// monitor ~left_monitor / ~right_monitor names (an index or a monitor's name), full screen
/// with ~fullscreen.
std::vector<std::unique_ptr<render::DisplayWindow>> openDisplays(const ::ros::NodeHandle& pnh,
                                                                 render::GlContext& context,
                                                                 int width, int height) {
  std::vector<std::unique_ptr<render::DisplayWindow>> displays;
  const int window_width = param<int>(pnh, "window_width", width);
  const int window_height = param<int>(pnh, "window_height", height);
  const bool fullscreen = param<bool>(pnh, "fullscreen", false);
  for (const render::OutputLayout eye :
       {render::OutputLayout::kLeftOnly, render::OutputLayout::kRightOnly}) {
    const bool left = eye == render::OutputLayout::kLeftOnly;
    render::DisplayWindowOptions o{.width = window_width,
                                   .height = window_height,
                                   .title = left ? "sarpd: left eye" : "sarpd: right eye",
                                   .layout = eye};
    o.monitor = param<std::string>(pnh, left ? "left_monitor" : "right_monitor", "");
    o.fullscreen = fullscreen;
    displays.push_back(std::make_unique<render::DisplayWindow>(context, o));
  }
  return displays;
}

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  console::ConsoleConfig config = consoleConfig(pnh);
  const std::string tracker = trackerMode(pnh);
  config.options = consoleOptions(pnh, tracker);
  config.validate();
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
  const std::string base_frame = param<std::string>(pnh, "base_frame", "measured");
  if (base_frame != "measured" && base_frame != "identity")
    throw Error(
        fmt::format("parameter ~base_frame: '{}', expected measured (from measured_cp and "
                    "local/measured_cp) or identity",
                    base_frame));
  const ArmStateInputsOptions arm_state_options{
      .require_operating_state = param<bool>(pnh, "require_operating_state", true),
      .estimate_base_frame = base_frame == "measured"};
  const bool require_operator = param<bool>(pnh, "require_operator_present", true);
  const std::vector<std::string> arm_names = config.armNames();
  const std::vector<std::string> masters = masterNames(pnh, arm_names);
  const std::size_t arms = arm_names.size();
  const int width = config.rig.left.width;
  const int height = config.rig.left.height;

  // ~windows: the renderer's context is then a hidden window, which the displays share.
  const bool windows = param<bool>(pnh, "windows", false);
  render::GlContext context(render::GlContextOptions{
      .kind = windows ? render::GlContextKind::kWindow : render::GlContextKind::kHeadless,
      .width = 2 * width,
      .height = height,
      .title = "sarpd console",
      .visible = false});
  console::Console console(config);
  std::vector<std::unique_ptr<render::DisplayWindow>> displays;
  if (windows) displays = openDisplays(pnh, context, width, height);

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

  // The delayed robot side and the arms' states: on the main thread's queue.
  RobotSideInputs inputs(nh, feedback_ns, rig, arm_names, width, height, kNode);
  ArmStateInputs arm_states(nh, feedback_ns, arm_names, arm_state_options, kNode);

  // The masters: their own queue and thread. A command goes out in dVRK's base frame; without one
  // yet (no measured_cp and local/measured_cp of one moment), nothing goes out.
  ::ros::CallbackQueue master_queue;
  ::ros::NodeHandle master_nh;
  master_nh.setCallbackQueue(&master_queue);
  std::mutex master_mutex;
  ProblemLog master_problems;
  MasterInputs master_inputs(
      master_nh, masters, require_operator, kNode,
      [&](std::size_t a, const teleop::MasterSample& sample) {
        const console::ArmCommand c = console.master(a, sample);
        if (!c.target) return;
        const std::optional<Pose> T_frame_base = arm_states.T_frame_base(a);
        if (!T_frame_base) {
          const std::lock_guard lock(master_mutex);
          return warnOnce(master_problems, kNode, arm_names[a] + "/servo_cp",
                          "no base frame yet (measured_cp and local/measured_cp of one moment): "
                          "command not sent");
        }
        servo_cp[a].publish(toPoseStamped(*T_frame_base * c.target->T_base_tip, c.target->stamp,
                                          arm_names[a] + "_base"));
        servo_jaw[a].publish(toSingleJointState(c.target->jaw, c.target->stamp, "jaw"));
      });
  ::ros::AsyncSpinner master_spinner(1, &master_queue);
  master_spinner.start();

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
            if (!T) return warnOnce(tracker_problems, kNode, topic, T.problem);
            console.setHandEye(a, *T.value, "sarpd_tracker");
          },
          ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay()));
    }
  }

  ROS_INFO("sarpd_console: %zu arms, %d x %d stereo from '%s', commands to '%s', tracker %s", arms,
           width, height, joinTopic(feedback_ns, rig).c_str(), command_ns.c_str(), tracker.c_str());
  LinkMonitor link(teleop::secondsToNs(link_timeout_s));
  std::optional<teleop::TimeNs> last_shown;
  std::uint64_t shown_frames = 0;
  std::vector<console::ArmState> said_states(arms);
  // The dynamic predictor's fit, said on /sarpd/status whenever an arm's usable joints change.
  std::vector<std::optional<std::size_t>> said_usable(arms);
  const teleop::TimeNs redisplay_period = 200'000'000;
  const auto publish = [&](const console::DisplayRecord& shown) {
    for (auto& display : displays)
      display->show(console.renderer());
    image_ar_left.publish(
        toImage(console.readEye(render::Eye::kLeft), shown.frame_stamp, rig + "_left"));
    image_ar_right.publish(
        toImage(console.readEye(render::Eye::kRight), shown.frame_stamp, rig + "_right"));
    for (std::size_t a = 0; a < arms; ++a)
      handeye[a].publish(
          toPoseStamped(shown.tools[a].T_cam_base, shown.frame_stamp, rig + "_left"));
    for (std::size_t a = 0; a < arms; ++a) {
      const std::optional<teleop::SlaveResponseState>& fit = shown.tools[a].response;
      if (!fit || said_usable[a] == fit->joints_usable) continue;
      said_usable[a] = fit->joints_usable;
      const std::string text = arm_names[a] + " predictor: " + console::responseText(*fit);
      ROS_INFO("sarpd_console: %s", text.c_str());
      say(text);
    }
  };
  ProblemLog event_problems;  // the main thread's
  const auto logEvents = [&] {
    for (const console::ConsoleEvent& e : console.takeEvents()) {
      switch (e.kind) {
        case console::ConsoleEventKind::kInputRefused:
          warnOnce(event_problems, kNode, "masters", e.text);
          break;
        case console::ConsoleEventKind::kFrameRejected:
          warnOnce(event_problems, kNode, "frames", e.text.substr(e.text.find(':') + 2));
          break;
        case console::ConsoleEventKind::kArmNotReady:
        case console::ConsoleEventKind::kTrackerFailed:
          ROS_WARN("sarpd_console: %s", e.text.c_str());
          say(e.text);
          break;
        default:
          ROS_INFO("sarpd_console: %s", e.text.c_str());
          break;
      }
    }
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
    const teleop::TimeNs now = toNs(::ros::Time::now());
    for (std::size_t a = 0; a < arms; ++a) {
      const console::ArmState s = arm_states.state(a);
      if (s.state != said_states[a].state || s.homed != said_states[a].homed) {
        said_states[a] = s;
        console.setArmState(a, s, now);
      }
    }
    const std::optional<AssembledFrame> frame = inputs.take();
    const teleop::TimeNs wall = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                    std::chrono::steady_clock::now().time_since_epoch())
                                    .count();
    if (frame) {
      if (const auto event = link.arrived(wall)) {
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
      if (console.receive(*frame, now) == console::FrameRejection::kNone) {
        last_shown = wall;
        ++shown_frames;
        publish(console.display(now));
      }
      logEvents();
      continue;
    }
    if (const auto event = link.check(wall)) {
      ROS_ERROR(
          "sarpd_console: the robot side is lost: no frame for %.2f s (the console keeps "
          "running and shows the last frame)",
          teleop::nsToSeconds(event->gap));
      say(fmt::format("robot side lost: no frame for {:.2f} s", teleop::nsToSeconds(event->gap)));
    }
    if (link.state() == LinkMonitor::State::kLost && last_shown && console.hasFrame() &&
        wall - *last_shown >= redisplay_period) {
      last_shown = wall;
      const double gone = teleop::nsToSeconds(wall - link.lastArrival().value_or(wall));
      const std::string alert = fmt::format("ROBOT SIDE LOST {:.1f} s", gone);
      publish(console.display(now, std::span<const std::string>(&alert, 1)));
    }
    logEvents();
  }
  master_spinner.stop();
  std::uint64_t dropped = inputs.problems().total() + tracker_problems.total() +
                          master_inputs.problems() + arm_states.problems() + event_problems.total();
  {
    const std::lock_guard lock(master_mutex);
    dropped += master_problems.total();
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
