#pragma once

// The recorded da Vinci motion as a slave trajectory: IK of every recorded end-effector pose,
// seeded frame to frame, and the frames resampled to any simulation time.

#include <cstddef>
#include <vector>

#include <sarpd/kinematics/ik.hpp>
#include <sarpd/sim/davinci_recording.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

using teleop::TimeNs;

struct DavinciReplayOptions {
  /// The rate the frames are played at. The recording has no stamps; 30 Hz (a PAL endoscope
  /// video's frame pairs were grabbed at about that rate) makes its 373 frames 12.4 s.
  double frame_rate_hz = 30.0;
  kinematics::IkOptions ik;

  /// Throws sarpd::Error::inOptions("DavinciReplayOptions", field, ...).
  void validate() const;
};

struct DavinciReplay {
  std::vector<kinematics::PsmJoints> q;      ///< per frame, IK seeded with the previous frame
  std::vector<kinematics::IkStatus> status;  ///< per frame
  std::vector<double> jaw;                   ///< per frame, clamped to the tool's jaw limits
  std::vector<Pose> T_base_tip;              ///< per frame, the recorded target
  std::size_t reachable = 0;                 ///< frames with status ok
  double worst_position_error_m = 0.0;       ///< over the frames that are not ok (0 if none)
  double frame_rate_hz = 30.0;

  [[nodiscard]] std::size_t size() const { return q.size(); }
  /// Time of the last frame; frame i plays at i / frame_rate_hz.
  [[nodiscard]] TimeNs duration() const;
  /// Joints at time t: linear between the neighbouring frames (the IK keeps the roll on the turn
  /// nearest the previous frame, so no joint wraps), held before 0 and after duration().
  /// Linear, not minimum-jerk: a minimum-jerk blend would stop the tool at every recorded frame.
  [[nodiscard]] kinematics::PsmJoints jointsAt(TimeNs t) const;
  /// The recorded target at t: position linear, rotation slerp between neighbouring frames.
  [[nodiscard]] Pose targetAt(TimeNs t) const;
  [[nodiscard]] double jawAt(TimeNs t) const;

 private:
  /// Frame index i and fraction f in [0, 1) with t between frames i and i + 1.
  [[nodiscard]] std::pair<std::size_t, double> locate(TimeNs t) const;
};

/// Runs IK over the whole recording. Per-frame failures are statuses, never exceptions.
[[nodiscard]] DavinciReplay replayDavinciRecording(const DavinciRecording& recording,
                                                   const kinematics::Psm& psm,
                                                   const DavinciReplayOptions& options = {});

}  // namespace sarpd::sim
