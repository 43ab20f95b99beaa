// sarpd_record_dataset: writes what a session's robot side showed and what reached the robot as a
// sarpd dataset (docs/datasets.md) that `sarpd replay` runs the console on, with any delay. It
// converts a bag (launch/bag_to_dataset.launch plays one into it) or records a live session.
//
// It hears, without delay, the robot side (/<arm>/measured_js, /<arm>/jaw/measured_js and the
// stereo images /<rig>/left|right/image_raw, put together by stamp as the console does,
// frame_assembler.hpp) and the commands as they reach the robot (/<arm>/servo_cp and
// /<arm>/jaw/servo_jp). A command is stamped when the console sent it; it executed on the robot
// ~recorded_delay_s (the one-way delay of the recorded session: sim.launch's delay / 2, 0 for a
// dVRK without relays) later, which is its time in the dataset, where the robot side is recorded
// without delay. Time 0 is the first frame's stamp; that frame is the dataset's rest frame.
//
// A real robot's recording has no ground truth: the dataset is a "recorded" one, and replay
// computes no accuracy metric on it. The world (arms, kinematics, calibrated hand-eyes, rig)
// comes from the console's parameters (console_world.hpp); each arm's start joints are the rest
// frame's. The masters are not recorded (replay does not re-run the teleop mapping).
//
// Frames are written by a thread of their own while the callbacks go on; the dataset is finished
// at shutdown (the end of the bag: roslaunch stops the node), and appears complete or not at all.

#include <condition_variable>
#include <deque>
#include <mutex>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <thread>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/ros/conversions.hpp>
#include <sarpd/ros/messages.hpp>
#include <sarpd/ros/node_main.hpp>
#include <sarpd/ros/params.hpp>
#include <sarpd/ros/problem_log.hpp>
#include <sarpd/ros/robot_side_inputs.hpp>
#include <sarpd/sim/console_setup.hpp>
#include <sarpd/sim/dataset.hpp>

#include "console_world.hpp"

namespace {

using namespace sarpd;
using namespace sarpd::ros1;

/// Frames handed from the callbacks to the writing thread.
class FrameQueue {
 public:
  void push(AssembledFrame frame) {
    {
      const std::lock_guard lock(mutex_);
      frames_.push_back(std::move(frame));
    }
    ready_.notify_one();
  }
  void close() {
    {
      const std::lock_guard lock(mutex_);
      closed_ = true;
    }
    ready_.notify_one();
  }
  /// The next frame; nullopt once closed and empty.
  std::optional<AssembledFrame> pop() {
    std::unique_lock lock(mutex_);
    ready_.wait(lock, [this] { return closed_ || !frames_.empty(); });
    if (frames_.empty()) return std::nullopt;
    AssembledFrame f = std::move(frames_.front());
    frames_.pop_front();
    return f;
  }

 private:
  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<AssembledFrame> frames_;
  bool closed_ = false;
};

sim::RobotFrame robotFrame(const AssembledFrame& f, TimeNs t0, std::uint64_t index) {
  sim::RobotFrame out;
  out.index = index;
  out.stamp = f.stamp - t0;
  out.left = f.left;
  out.right = f.right;
  out.q = f.q;
  out.jaw = f.jaw;
  return out;  // no FrameTruth: a real robot's frame
}

int run() {
  ::ros::NodeHandle nh;
  ::ros::NodeHandle pnh("~");
  const std::string out = param<std::string>(pnh, "out", "");
  if (out.empty()) throw Error("parameter ~out: the dataset folder to write is required");
  const double recorded_delay_s = param<double>(pnh, "recorded_delay_s", 0.0);
  if (!(recorded_delay_s >= 0.0 && recorded_delay_s <= 60.0))
    throw Error(
        fmt::format("parameter ~recorded_delay_s: must be in [0, 60] s, got {}", recorded_delay_s));
  sim::DatasetWriterOptions writer_options;
  writer_options.image_format = param<std::string>(pnh, "image_format", "png");
  writer_options.validate();
  const std::string rig = param<std::string>(pnh, "rig", "endoscope");
  const double frame_rate_hz = param<double>(pnh, "frame_rate_hz", 30.0);
  const double control_rate_hz = param<double>(pnh, "control_rate_hz", 100.0);

  // What the console knew: the arms, their calibrated hand-eyes, the rig (a dataset without
  // ground truth keeps nothing else of the world).
  sim::WorldSetup world = sim::recordedWorld(consoleConfig(pnh));
  const std::vector<std::string> arm_names = world.armNames();
  const std::size_t arms = arm_names.size();
  const sim::DatasetInfo info{.scenario = sim::kRecordedScenario,
                              .seed = 0,
                              .frame_rate_hz = frame_rate_hz,
                              .control_rate_hz = control_rate_hz,
                              .handeye_error_mm = 0.0,
                              .handeye_error_deg = 0.0,
                              .ground_truth = false};

  // A bag plays faster than a frame is written now and then: room for 10 s of images.
  RobotSideInputs inputs(nh, "", rig, arm_names, world.rig.left.width, world.rig.left.height,
                         "sarpd_record_dataset", 300);
  // The commands as they reach the robot: the newest target and jaw of each arm.
  std::vector<std::optional<teleop::SlaveTarget>> targets(arms);
  std::vector<std::optional<double>> jaws(arms);
  std::vector<sim::ConsoleCommand> commands;  // console stamps, converted at the end
  ProblemLog problems;
  std::vector<::ros::Subscriber> subscribers;
  const auto hints = ::ros::TransportHints().tcpNoDelay();
  for (std::size_t a = 0; a < arms; ++a) {
    const std::string servo = arm_names[a] + "/servo_cp";
    const std::string jaw = arm_names[a] + "/jaw/servo_jp";
    subscribers.push_back(nh.subscribe<PoseStampedMsg>(
        servo, 1000,
        [&, a, servo](const PoseStampedMsg::ConstPtr& msg) {
          const Checked<Pose> pose = fromPose(msg->pose);
          if (!pose) return warnOnce(problems, "sarpd_record_dataset", servo, pose.problem);
          teleop::SlaveTarget t;
          t.stamp = toNs(msg->header.stamp);
          t.T_base_tip = *pose.value;
          targets[a] = t;
          // One command per sample of the first arm, with every arm's newest.
          if (a != 0) return;
          sim::ConsoleCommand c;
          c.stamp = t.stamp;
          for (std::size_t b = 0; b < arms; ++b) {
            if (!targets[b] || !jaws[b]) return;
            teleop::SlaveTarget target = *targets[b];
            target.jaw = *jaws[b];
            c.targets.push_back(target);
          }
          if (!commands.empty() && c.stamp <= commands.back().stamp) return;
          commands.push_back(std::move(c));
        },
        ::ros::VoidConstPtr(), hints));
    subscribers.push_back(nh.subscribe<JointStateMsg>(
        jaw, 1000,
        [&, a, jaw](const JointStateMsg::ConstPtr& msg) {
          const Checked<double> j = fromSingleJointState(*msg);
          if (!j) return warnOnce(problems, "sarpd_record_dataset", jaw, j.problem);
          jaws[a] = *j.value;
        },
        ::ros::VoidConstPtr(), hints));
  }

  // The writer: created with the first frame (its joints are the arms' start), on its thread.
  FrameQueue queue;
  std::optional<sim::DatasetWriter> writer;
  std::optional<TimeNs> t0;
  std::uint64_t written = 0;
  TimeNs duration = 0;  // the last frame's dataset time
  std::exception_ptr writer_error;
  std::thread writing([&] {
    try {
      while (std::optional<AssembledFrame> f = queue.pop()) {
        if (!writer) {
          t0 = f->stamp;
          for (std::size_t a = 0; a < arms; ++a) {
            world.arms[a].q0 = f->q[a];
            world.arms[a].jaw0 = f->jaw[a];
          }
          writer.emplace(out, info, world, writer_options);
          writer->addRestFrame(robotFrame(*f, *t0, 0));
          continue;
        }
        const sim::RobotFrame frame = robotFrame(*f, *t0, ++written);
        duration = frame.stamp;
        writer->addFrame(frame);
      }
    } catch (...) {
      writer_error = std::current_exception();
    }
  });
  ROS_INFO(
      "sarpd_record_dataset: %zu arms, frames from /%s, into %s (commands executed %.3f s "
      "after their stamps)",
      arms, rig.c_str(), out.c_str(), recorded_delay_s);

  std::uint64_t taken = 0;
  ::ros::CallbackQueue& callbacks = *::ros::getGlobalCallbackQueue();
  while (::ros::ok() && !writer_error) {
    // One message at a time, so that each frame is taken as soon as it is complete (take()
    // keeps the newest only).
    callbacks.callOne(::ros::WallDuration(0.005));
    if (std::optional<AssembledFrame> f = inputs.take()) {
      queue.push(std::move(*f));
      ++taken;
    }
  }
  queue.close();
  writing.join();
  if (writer_error) std::rethrow_exception(writer_error);
  if (!writer || written == 0)
    throw Error(
        fmt::format("sarpd_record_dataset: {} frames heard, a dataset needs two: nothing "
                    "written to {}",
                    taken, out));

  // Commands in dataset time: executed recorded_delay_s after they were sent.
  const TimeNs shift = teleop::secondsToNs(recorded_delay_s) - *t0;
  std::size_t kept = 0;
  for (sim::ConsoleCommand& c : commands) {
    c.stamp += shift;
    if (c.stamp < 0 || c.stamp > duration) continue;  // executed before or after the frames
    for (teleop::SlaveTarget& t : c.targets)
      t.stamp = c.stamp;
    writer->addCommand(c);
    ++kept;
  }
  if (kept == 0)
    throw Error(fmt::format(
        "sarpd_record_dataset: no command on /<arm>/servo_cp with /<arm>/jaw/servo_jp for all "
        "{} arms while the frames came: nothing written to {}",
        arms, out));
  const std::filesystem::path dir = writer->finish(duration);
  sayAfterShutdown(
      fmt::format("sarpd_record_dataset: {} frames and {} commands written to {} "
                  "({:.1f} MB of images; {} frames skipped by the assembler)",
                  written + 1, kept, dir.string(), 1e-6 * static_cast<double>(writer->imageBytes()),
                  inputs.framesSkipped()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  return sarpd::ros1::runNode(argc, argv, "sarpd_record_dataset", run);
}
