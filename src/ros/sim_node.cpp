// sarpd_sim: the simulator as a dVRK stand-in on ROS (docs/ros.md, docs/kinematics.md,
// docs/world.md). The robot side of the simulated world (SimulatedRobot: the PSMs servoing to what
// arrives on servo_cp and jaw/servo_jp, the endoscope drawing the TRUE scene) and, as the dVRK
// console would, the scripted surgeon's masters. Publishes with dVRK 2.3's CRTK names:
//   /<arm>/measured_js, /<arm>/setpoint_js, /<arm>/jaw/measured_js, /<arm>/measured_cp,
//   /<arm>/local/measured_cp,
//   /<arm>/setpoint_cp, /<arm>/operating_state                                         (per frame)
//   /<rig>/left|right/image_raw, /<rig>/left|right/camera_info                          (per frame)
//   /<mtm>/measured_cp, /<mtm>/gripper/measured_js, /console/clutch,
//   /console/operator_present                                                   (~master_rate_hz)
// and subscribes /<arm>/servo_cp (PoseStamped, in the arm's base frame as dVRK reads it) and
// /<arm>/jaw/servo_jp (JointState). Every message of one camera frame has the frame's stamp (ROS
// wall time). ~base_frame_<arm>: [x, y, z, qx, qy, qz, qw], the arm's dVRK base frame (identity
// by default); ~disabled_arms: arms whose operating_state says DISABLED (they ignore servo_cp);
// ~publish_masters: false publishes no masters and pedals (a test drives the console's masters).
//
// The script waits ~script_start_s with the masters at rest before it moves, so that a console
// started with it engages (from the measured joints that reach it d/2 later) before the surgeon
// moves; the rings' grasps happen ~delay_s (one way) after the surgeon's, as in `sarpd demo`.

#include <atomic>
#include <chrono>
#include <mutex>
#include <ros/ros.h>
#include <thread>

#include <fmt/format.h>

#include <sarpd/camera/camera_info.hpp>
#include <sarpd/common/error.hpp>
#include <sarpd/render/gl_context.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/simulated_robot.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

struct ArmTopics {
  ::ros::Publisher measured_js, setpoint_js, jaw_measured_js, measured_cp, local_measured_cp,
      setpoint_cp, operating_state;
  ::ros::Subscriber servo_cp, jaw_servo_jp;
};

struct MasterTopics {
  ::ros::Publisher measured_cp, gripper;
};

/// What the command callbacks leave for the robot's loop.
struct Inbox {
  std::mutex mutex;
  std::vector<teleop::SlaveTarget> targets;  ///< the latest per arm
  std::vector<double> jaws;
  bool fresh = false;
  ProblemLog problems;
};

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  const sim::ScenarioOptions scenario_options =
      scenarioOptions(pnh, param<std::string>(pnh, "scenario", "peg-transfer"));
  if (scenario_options.name != "peg-transfer")
    throw Error(
        fmt::format("parameter ~scenario: '{}' has no surgeon at the masters; sarpd_sim "
                    "runs peg-transfer",
                    scenario_options.name));
  const sim::Scenario scenario = sim::makeScenario(scenario_options);
  const sim::WorldSetup& world = scenario.world;
  const std::size_t arms = world.arms.size();
  const double one_way_s = param<double>(pnh, "delay_s", 0.5);
  const double frame_rate_hz = param<double>(pnh, "frame_rate_hz", 30.0);
  const double master_rate_hz = param<double>(pnh, "master_rate_hz", 100.0);
  const double script_start_s = param<double>(pnh, "script_start_s", 3.0);
  const std::string rig = param<std::string>(pnh, "rig", "endoscope");
  const std::vector<std::string> masters = masterNames(pnh, world.armNames());
  const std::vector<std::string> disabled = stringList(pnh, "disabled_arms", {});
  std::vector<Pose> base_frames;  // T_frame_base per arm
  std::vector<console::ArmState> arm_states;
  for (const sim::ArmSetup& arm : world.arms) {
    // ~base_frame_<arm>: the arm's dVRK base frame; the identity when not set.
    base_frames.push_back(poseParam(pnh, "base_frame_" + arm.name).value_or(Pose::Identity()));
    const bool off = std::find(disabled.begin(), disabled.end(), arm.name) != disabled.end();
    arm_states.push_back(
        {.state = off ? console::OperatingState::kDisabled : console::OperatingState::kEnabled,
         .homed = true});
  }
  for (const std::string& name : disabled) {
    const std::vector<std::string> names = world.armNames();
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw Error(fmt::format("parameter ~disabled_arms: no arm '{}'", name));
  }
  if (!(master_rate_hz > 0.0 && master_rate_hz <= 1000.0))
    throw Error(
        fmt::format("parameter ~master_rate_hz: must be in (0, 1000], got {}", master_rate_hz));
  if (!(script_start_s >= 0.0 && script_start_s < 3600.0))
    throw Error(
        fmt::format("parameter ~script_start_s: must be in [0, 3600), got {}", script_start_s));

  const teleop::TimeNs script_start = teleop::secondsToNs(script_start_s);
  // The grasps and releases, in the robot's time (which starts with the node, the script later).
  std::vector<sim::PegTransferEvent> events = scenario.events;
  for (sim::PegTransferEvent& e : events)
    e.stamp += script_start;
  sim::SimulatedRobotOptions robot_options;
  robot_options.frame_rate_hz = frame_rate_hz;
  robot_options.half_delay = teleop::secondsToNs(one_way_s);
  robot_options.seed = scenario_options.seed;
  robot_options.silhouettes = false;  // truth is never published
  robot_options.validate();

  const int width = world.rig.left.width;
  const int height = world.rig.left.height;
  render::GlContext context(render::GlContextOptions{.width = 2 * width, .height = height});
  sim::SimulatedRobot robot(world, events, robot_options);
  const std::vector<kinematics::Psm> psms = world.psms();

  // Where the targets start: the slaves' own start poses.
  Inbox inbox;
  for (std::size_t a = 0; a < arms; ++a) {
    teleop::SlaveTarget t;
    t.T_base_tip = psms[a].tipPose(world.arms[a].q0);
    t.jaw = world.arms[a].jaw0;
    inbox.targets.push_back(t);
    inbox.jaws.push_back(world.arms[a].jaw0);
  }

  const auto [left_info, right_info] =
      camera::cameraInfosFromStereoRig(world.rig_calibrated, rig + "_left", rig + "_right");
  ::ros::Publisher left_image = nh.advertise<ImageMsg>(rig + "/left/image_raw", 4);
  ::ros::Publisher right_image = nh.advertise<ImageMsg>(rig + "/right/image_raw", 4);
  ::ros::Publisher left_camera = nh.advertise<CameraInfoMsg>(rig + "/left/camera_info", 4);
  ::ros::Publisher right_camera = nh.advertise<CameraInfoMsg>(rig + "/right/camera_info", 4);
  std::vector<ArmTopics> arm_topics(arms);
  for (std::size_t a = 0; a < arms; ++a) {
    const std::string& name = world.arms[a].name;
    ArmTopics& t = arm_topics[a];
    t.measured_js = nh.advertise<JointStateMsg>(name + "/measured_js", 10);
    t.setpoint_js = nh.advertise<JointStateMsg>(name + "/setpoint_js", 10);
    t.jaw_measured_js = nh.advertise<JointStateMsg>(name + "/jaw/measured_js", 10);
    t.measured_cp = nh.advertise<PoseStampedMsg>(name + "/measured_cp", 10);
    t.local_measured_cp = nh.advertise<PoseStampedMsg>(name + "/local/measured_cp", 10);
    t.setpoint_cp = nh.advertise<PoseStampedMsg>(name + "/setpoint_cp", 10);
    t.operating_state = nh.advertise<OperatingStateMsg>(name + "/operating_state", 10, true);
    const Pose T_base_frame = base_frames[a].inverse();
    const bool enabled = arm_states[a].ready();
    t.servo_cp = nh.subscribe<PoseStampedMsg>(
        name + "/servo_cp", 20,
        [&inbox, a, name, T_base_frame, enabled](const PoseStampedMsg::ConstPtr& msg) {
          const Checked<Pose> pose = fromPose(msg->pose);
          const std::lock_guard lock(inbox.mutex);
          if (!pose) {
            if (inbox.problems.first(name + "/servo_cp"))
              ROS_WARN("sarpd_sim: %s/servo_cp: %s: dropped (said once; more are counted)",
                       name.c_str(), pose.problem.c_str());
            return;
          }
          if (!enabled) {
            if (inbox.problems.first(name + "/servo_cp disabled"))
              ROS_WARN("sarpd_sim: %s/servo_cp while the arm is DISABLED: ignored", name.c_str());
            return;
          }
          inbox.targets[a].stamp = toNs(msg->header.stamp);
          // dVRK reads servo_cp in the base frame, as it reports measured_cp.
          inbox.targets[a].T_base_tip = T_base_frame * *pose.value;
          inbox.targets[a].jaw = inbox.jaws[a];
          inbox.fresh = true;
        },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
    t.jaw_servo_jp = nh.subscribe<JointStateMsg>(
        name + "/jaw/servo_jp", 20,
        [&inbox, a, name](const JointStateMsg::ConstPtr& msg) {
          const Checked<double> jaw = fromSingleJointState(*msg);
          const std::lock_guard lock(inbox.mutex);
          if (!jaw) {
            if (inbox.problems.first(name + "/jaw/servo_jp"))
              ROS_WARN("sarpd_sim: %s/jaw/servo_jp: %s: dropped (said once; more are counted)",
                       name.c_str(), jaw.problem.c_str());
            return;
          }
          inbox.jaws[a] = *jaw.value;
        },
        ::ros::VoidConstPtr(), ::ros::TransportHints().tcpNoDelay());
  }

  // ROS wall time at the node's start: every stamp is start + robot time.
  const teleop::TimeNs start_stamp = toNs(::ros::Time::now());
  const teleop::WallClock clock;

  // The masters on their own thread, so that a frame being drawn never holds them up.
  std::atomic<bool> stop{false};
  // ~publish_masters: false leaves the masters and pedals to someone else (a test at the
  // console).
  const bool publish_masters = param<bool>(pnh, "publish_masters", true);
  std::thread master_thread([&] {
    if (!publish_masters) return;
    sim::PegTransferCommands surgeon(*scenario.peg_transfer);
    std::vector<MasterTopics> topics(arms);
    for (std::size_t a = 0; a < arms; ++a) {
      topics[a].measured_cp = nh.advertise<PoseStampedMsg>(masters[a] + "/measured_cp", 10);
      topics[a].gripper = nh.advertise<JointStateMsg>(masters[a] + "/gripper/measured_js", 10);
    }
    ::ros::Publisher clutch = nh.advertise<JoyMsg>("console/clutch", 10);
    ::ros::Publisher operator_present = nh.advertise<JoyMsg>("console/operator_present", 10);
    const teleop::TimeNs period = teleop::secondsToNs(1.0 / master_rate_hz);
    teleop::TimeNs next = 0;
    while (!stop && ::ros::ok()) {
      const teleop::TimeNs now = clock.now();
      if (now < next) {
        std::this_thread::sleep_for(std::chrono::nanoseconds(next - now));
        continue;
      }
      // Before the script starts the masters rest where it begins (its sample at time 0).
      const sim::ConsoleCommand c = surgeon.at(std::max<teleop::TimeNs>(0, now - script_start));
      const teleop::TimeNs stamp = start_stamp + now;
      for (std::size_t a = 0; a < arms && a < c.master.size(); ++a) {
        topics[a].measured_cp.publish(
            toPoseStamped(c.master[a].T_display_master, stamp, masters[a] + "_base"));
        topics[a].gripper.publish(toSingleJointState(c.master[a].gripper, stamp, "gripper"));
      }
      if (!c.master.empty()) {
        clutch.publish(
            toPedal(c.master[0].clutch_pressed ? Pedal::kPressed : Pedal::kReleased, stamp));
        operator_present.publish(
            toPedal(c.master[0].operator_present ? Pedal::kPressed : Pedal::kReleased, stamp));
      }
      next = (now / period + 1) * period;
    }
  });

  ROS_INFO(
      "sarpd_sim: %zu arms, %d x %d stereo at %.0f Hz on /%s, masters at %.0f Hz, the "
      "script starts after %.1f s",
      arms, width, height, frame_rate_hz, rig.c_str(), master_rate_hz, script_start_s);
  ::ros::AsyncSpinner spinner(1);
  spinner.start();
  std::uint64_t frames = 0;
  double capture_s = 0.0;  // drawing the frame (SimulatedRobot::capture)
  double publish_s = 0.0;  // converting and publishing its messages
  try {
    while (::ros::ok()) {
      const teleop::TimeNs now = clock.now();
      {
        const std::lock_guard lock(inbox.mutex);
        if (inbox.fresh) robot.command(inbox.targets, now);
        inbox.fresh = false;
      }
      robot.advance(now);
      const std::optional<teleop::TimeNs> due = robot.nextFrameTime();
      if (!due) break;
      if (*due > now) {
        std::this_thread::sleep_for(
            std::chrono::nanoseconds(std::min<teleop::TimeNs>(*due - now, 2'000'000)));
        continue;
      }
      const auto capture_start = std::chrono::steady_clock::now();
      const sim::RobotFrame frame = robot.capture(now);
      const auto publish_start = std::chrono::steady_clock::now();
      capture_s += std::chrono::duration<double>(publish_start - capture_start).count();
      const teleop::TimeNs stamp = start_stamp + frame.stamp;
      for (std::size_t a = 0; a < arms; ++a) {
        arm_topics[a].measured_js.publish(toJointState(frame.q[a], stamp));
        // The realistic world's controller follows a setpoint (the nominal world's measured
        // joints are the setpoint, and dVRK publishes both).
        arm_topics[a].setpoint_js.publish(
            toJointState(frame.q_setpoint.empty() ? frame.q[a] : frame.q_setpoint[a], stamp));
        arm_topics[a].jaw_measured_js.publish(toSingleJointState(frame.jaw[a], stamp, "jaw"));
        const Pose T_base_tip = psms[a].tipPose(frame.q[a]);
        const std::string frame_id = world.arms[a].name + "_base";
        arm_topics[a].measured_cp.publish(
            toPoseStamped(base_frames[a] * T_base_tip, stamp, frame_id));
        arm_topics[a].local_measured_cp.publish(toPoseStamped(T_base_tip, stamp, frame_id));
        teleop::SlaveTarget setpoint;
        {
          const std::lock_guard lock(inbox.mutex);
          setpoint = inbox.targets[a];
        }
        arm_topics[a].setpoint_cp.publish(
            toPoseStamped(base_frames[a] * setpoint.T_base_tip, stamp, frame_id));
        if (frames % 30 == 0)
          arm_topics[a].operating_state.publish(toOperatingState(arm_states[a], stamp));
      }
      left_camera.publish(toCameraInfoMsg(left_info, stamp, rig + "_left"));
      right_camera.publish(toCameraInfoMsg(right_info, stamp, rig + "_right"));
      left_image.publish(toImage(frame.left, stamp, rig + "_left"));
      right_image.publish(toImage(frame.right, stamp, rig + "_right"));
      publish_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - publish_start).count();
      ++frames;
    }
  } catch (...) {
    stop = true;
    master_thread.join();
    throw;
  }
  stop = true;
  master_thread.join();
  const double n = std::max<double>(1.0, static_cast<double>(frames));
  sayAfterShutdown(
      fmt::format("sarpd_sim: {} frames published; per frame {:.1f} ms drawing, "
                  "{:.1f} ms publishing",
                  frames, 1e3 * capture_s / n, 1e3 * publish_s / n));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, "sarpd_sim", run);
}
