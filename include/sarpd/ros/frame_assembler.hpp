#pragma once

// Puts the robot side's messages back together into the frames the console draws over
// (docs/architecture.md, data flow: the tracker and the display need the images and the joints that
// belong together). The robot side publishes the left and right images and each arm's joints and
// jaw as separate messages; they arrive in any order, over a relay or a network.
//
// A stereo pair is the left and right image whose stamps are within stereo_tolerance (equal for
// the simulator; two frame grabbers on a real endoscope are not). Each arm's joints and jaw are
// the samples nearest to the left image's stamp, within joint_tolerance; the nearest is known once
// a sample at or after that stamp has come (samples arrive in stamp order: dVRK publishes its
// joints far more often than its video, the simulator with the same stamp as the images). A pair
// whose joints are too far off is dropped, and said so (take()'s problem); one taken before the
// arm's first joints (the console started mid-stream) is dropped silently. The setpoints
// (setpoint_js) are optional: a frame carries them when every arm has one within joint_tolerance
// already (the dynamic predictor learns from them), and is never held back or dropped for them.
//
// ROS-free (plain values), so that its rules are tested without a master.

#include <cstddef>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/console/delayed_frame.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::ros1 {

using teleop::TimeNs;

struct FrameAssemblerOptions {
  std::size_t arms = 2;
  double stereo_tolerance_s = 0.005;    ///< left and right stamps at most this far apart
  double joint_tolerance_s = 0.02;      ///< the joints' stamp at most this far from the images'
  std::size_t max_images = 8;           ///< per eye, the newest kept waiting for their joints
  std::size_t max_joint_samples = 512;  ///< per arm (5 s of dVRK's 100 Hz)
  /// Throws sarpd::Error::inOptions("FrameAssemblerOptions", field, ...).
  void validate() const;
};

/// A delayed frame as the console receives it: the images and the joints measured with them,
/// numbered in the order the assembler completed them.
using AssembledFrame = console::DelayedFrame;

class FrameAssembler {
 public:
  explicit FrameAssembler(FrameAssemblerOptions options);

  /// A left image at or before the stamp of a pair already done with (shown or dropped) comes
  /// too late to be shown (the display never goes back in time): it is dropped and counted.
  void addLeft(TimeNs stamp, cv::Mat image);
  void addRight(TimeNs stamp, cv::Mat image);
  void addJoints(std::size_t arm, TimeNs stamp, const kinematics::PsmJoints& q);
  void addJaw(std::size_t arm, TimeNs stamp, double jaw);
  /// The joints the robot's controller was sent (dVRK's setpoint_js): optional.
  void addSetpoint(std::size_t arm, TimeNs stamp, const kinematics::PsmJoints& q);

  struct Taken {
    std::optional<AssembledFrame> frame;  ///< the newest complete one, older ones dropped
    std::string problem;  ///< why a pair was dropped (joints too far off), empty otherwise
  };
  /// The newest complete frame, if one is; pairs older than it are dropped (the console shows
  /// the newest only).
  [[nodiscard]] Taken take();

  /// Forgets everything (the robot side restarted: its old stamps mean nothing now).
  void clear();

  [[nodiscard]] std::uint64_t framesDropped() const { return dropped_; }

 private:
  struct Image {
    TimeNs stamp;
    cv::Mat image;
  };
  template <typename T>
  struct Sample {
    TimeNs stamp;
    T value;
  };
  /// kNoneBefore: the arm's first sample is after the stamp and too far: its joints started
  /// after this frame was taken (a node subscribing mid-stream), not a fault.
  enum class Found { kYes, kNotYet, kTooFar, kNoneBefore };
  template <typename T>
  [[nodiscard]] Found nearest(const std::deque<Sample<T>>& samples, TimeNs stamp, T& out) const;
  template <typename T>
  void addSample(std::deque<Sample<T>>& samples, TimeNs stamp, const T& value);
  static void addImage(std::deque<Image>& images, TimeNs stamp, cv::Mat image, std::size_t max);

  FrameAssemblerOptions options_;
  TimeNs stereo_tolerance_ = 0;
  TimeNs joint_tolerance_ = 0;
  std::deque<Image> left_;
  std::deque<Image> right_;
  std::vector<std::deque<Sample<kinematics::PsmJoints>>> joints_;
  std::vector<std::deque<Sample<double>>> jaws_;
  std::vector<std::deque<Sample<kinematics::PsmJoints>>> setpoints_;
  std::uint64_t dropped_ = 0;
  std::uint64_t assembled_ = 0;       ///< frames completed so far: the next one's index
  std::optional<TimeNs> done_until_;  ///< the newest left stamp done with, since clear()
};

}  // namespace sarpd::ros1
