#pragma once

// A session's robot side and commands, as a sarpd dataset (docs/datasets.md) that `sarpd replay`
// runs the console on, with any delay. It is given, without delay, the robot side (each arm's
// measured joints and jaw, the stereo images: put together by stamp as the console does,
// frame_assembler.hpp) and the commands as they reached the robot (each arm's servo_cp pose and
// jaw/servo_jp). servo_cp is in dVRK's base frame (base_frame.hpp): the dataset's targets are in
// the arm's kinematic base, through the base frame of measured_cp and local/measured_cp (the
// identity when those were not recorded). A command is stamped when the console sent it; it
// executed on the robot recorded_delay_s (the recorded session's one-way delay) later, which is
// its time in the dataset, where the robot side is recorded without delay. Time 0 is the first
// frame's stamp; that frame is the dataset's rest frame, and its joints each arm's start.
//
// The sources: sarpd_record_dataset (a live session's topics) and sarpd_bag_to_dataset (a bag
// read in order with rosbag's C++ API: every frame, the same dataset every time). ROS-free.
//
// Frames are written by a thread of their own while messages go on coming; the dataset is written
// by finish() and appears complete or not at all.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <exception>
#include <filesystem>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/ros/base_frame.hpp>
#include <sarpd/ros/frame_assembler.hpp>
#include <sarpd/sim/dataset.hpp>

namespace sarpd::ros1 {

struct SessionRecordingOptions {
  double recorded_delay_s = 0.0;  ///< the recorded session's one-way delay, [0, 60] s
  double frame_rate_hz = 30.0;    ///< written into the dataset's index
  double control_rate_hz = 100.0;
  sim::DatasetWriterOptions writer;
  /// Per eye, the newest images kept waiting for their joints (a bag plays faster than a frame is
  /// written now and then: 10 s of images).
  std::size_t max_images = 300;
  /// Throws sarpd::Error::inOptions("SessionRecordingOptions", field, ...).
  void validate() const;
};

struct SessionRecordingSummary {
  std::filesystem::path dir;
  std::uint64_t frames = 0;    ///< written, the rest frame included
  std::uint64_t commands = 0;  ///< written
  std::uint64_t frames_skipped = 0;
  std::uint64_t image_bytes = 0;
};

class SessionRecording {
 public:
  /// `world`: what the console knew (sim::recordedWorld); the dataset is written to `out`, which
  /// must not exist or be empty (checked when the first frame comes).
  SessionRecording(std::filesystem::path out, sim::WorldSetup world,
                   SessionRecordingOptions options);
  ~SessionRecording();
  SessionRecording(const SessionRecording&) = delete;
  SessionRecording& operator=(const SessionRecording&) = delete;

  // The robot side.
  void addLeft(TimeNs stamp, cv::Mat image) { assembler_.addLeft(stamp, std::move(image)); }
  void addRight(TimeNs stamp, cv::Mat image) { assembler_.addRight(stamp, std::move(image)); }
  void addJoints(std::size_t arm, TimeNs stamp, const kinematics::PsmJoints& q) {
    assembler_.addJoints(arm, stamp, q);
  }
  void addJaw(std::size_t arm, TimeNs stamp, double jaw) { assembler_.addJaw(arm, stamp, jaw); }
  // The commands as they reached the robot; one command per servo_cp of the first arm, with every
  // arm's newest target and jaw.
  void addServo(std::size_t arm, TimeNs stamp, const Pose& T_frame_tip);
  void addServoJaw(std::size_t arm, double jaw);
  // The arm's base frame: measured_cp and local/measured_cp.
  void addMeasuredCp(std::size_t arm, TimeNs stamp, const Pose& T_frame_tip) {
    base_frames_.at(arm).addMeasured(stamp, T_frame_tip);
  }
  void addLocalMeasuredCp(std::size_t arm, TimeNs stamp, const Pose& T_base_tip) {
    base_frames_.at(arm).addLocal(stamp, T_base_tip);
  }

  /// Hands a frame that is complete now to the writer; the problem a dropped one had, if any.
  /// Call after each message, so that every frame is taken as soon as it can be.
  [[nodiscard]] std::string poll();
  /// Writes the dataset. Throws sarpd::Error when too little came (fewer than two frames, no
  /// command while the frames came) or the writer failed.
  SessionRecordingSummary finish();

  [[nodiscard]] std::uint64_t framesTaken() const { return taken_; }

 private:
  void write();  // the writer thread

  std::filesystem::path out_;
  sim::WorldSetup world_;
  SessionRecordingOptions options_;
  FrameAssembler assembler_;
  std::vector<BaseFrameEstimate> base_frames_;
  std::vector<std::optional<teleop::SlaveTarget>> targets_;  ///< in dVRK's base frame
  std::vector<std::optional<double>> jaws_;
  /// Console stamps and dVRK's base frame, converted in finish().
  std::vector<sim::ConsoleCommand> commands_;
  std::uint64_t taken_ = 0;

  std::mutex mutex_;
  std::condition_variable ready_;
  std::deque<AssembledFrame> queue_;
  bool closed_ = false;
  std::optional<sim::DatasetWriter> writer_;
  std::optional<TimeNs> t0_;
  std::uint64_t written_ = 0;
  TimeNs duration_ = 0;  ///< the last frame's dataset time
  std::exception_ptr error_;
  std::thread writer_thread_;
};

}  // namespace sarpd::ros1
