#pragma once

// Faults injected into a simulated run (issue 10, `sarpd demo --faults storm`): what the link,
// the endoscope, the robot's encoders and the master may do wrong, and when. The pipeline
// drivers apply them (RobotFaults on the robot's frames, FaultyCommands on the master's commands,
// the windows of teleop::DelayChannel on each direction of the link, occlusions through the
// simulated endoscope); the console has to cope without knowing the schedule. Only the metrics
// read it, to time the recovery after each fault (fault_metrics.hpp).
//
// Times are seconds of the clock of the side where the fault happens: robot time for the camera,
// the encoders, the occlusions and the link towards the console (by send time); console time for
// the master and the link towards the robot (by send time).

#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/occlusion.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

/// A half-open stretch [start_s, end_s) of one side's clock.
struct FaultWindow {
  double start_s = 0.0;
  double end_s = 0.0;
  [[nodiscard]] bool contains(double t_s) const { return t_s >= start_s && t_s < end_s; }
};

enum class CameraFaultKind {
  kFrozen,   ///< the images of the last good frame again, with new stamps and joints
  kBlack,    ///< all-zero images
  kDropped,  ///< no frame is sent
};
[[nodiscard]] std::string_view toString(CameraFaultKind kind);

struct CameraFault {
  FaultWindow window;  ///< robot time
  CameraFaultKind kind = CameraFaultKind::kFrozen;
};

struct FaultSchedule {
  std::string name;  ///< "storm"; empty: no faults
  /// The link's conditions by send time, per direction (DelayChannelOptions::windows).
  std::vector<teleop::LinkWindow> to_robot;    ///< console time
  std::vector<teleop::LinkWindow> to_console;  ///< robot time
  std::vector<CameraFault> camera;             ///< robot time
  /// Every measured joint and jaw value of the frames taken in these windows is NaN (robot time),
  /// the ECM's too.
  std::vector<FaultWindow> joint_nan;
  /// The frames taken in these windows come without the ECM's joints (a moving endoscope; robot
  /// time).
  std::vector<FaultWindow> ecm_missing;
  /// The master's commands of these windows are NaN, every target of every arm (console time).
  std::vector<FaultWindow> master_nan;
  /// Tools hidden behind tissue (robot time); the drivers add them to the run's occlusions.
  std::vector<OcclusionWindow> occlusions;

  [[nodiscard]] bool empty() const {
    return to_robot.empty() && to_console.empty() && camera.empty() && joint_nan.empty() &&
           ecm_missing.empty() && master_nan.empty() && occlusions.empty();
  }
  /// The latest end of any fault (0 for none), in seconds of its own clock.
  [[nodiscard]] double lastEnd() const;
  /// Throws sarpd::Error::inOptions("FaultSchedule", "<list>[i].<field>", ...) for a window that
  /// is not finite, starts before 0 or ends at or before its start, or overlaps the one before
  /// it in the same list; the link windows by DelayChannelOptions' rules.
  void validate() const;
};

/// The names scheduleByName knows: "none", "storm".
[[nodiscard]] std::vector<std::string> faultScheduleNames();

/// The storm of issue 10 (docs/faults.md): jitter up to 200 ms, 10 % loss and reordering both
/// ways, a 3 s outage in each direction, black, frozen and dropped frames, a burst of NaN joint
/// values from the robot and one from the master, and one tool hidden for 2 s (`occluded_arm`;
/// empty: the world's first arm, resolved by makePipelineParts); one fault at a time with time
/// to recover between them, the last ending at 27 s.
[[nodiscard]] FaultSchedule stormSchedule(const std::string& occluded_arm = "");

/// "none" (an empty schedule) or "storm"; sarpd::Error naming the known ones otherwise.
[[nodiscard]] FaultSchedule scheduleByName(std::string_view name);

/// One fault as the console meets it: when its last effect reaches the console (console time),
/// from which its recovery is timed (fault_metrics.hpp).
struct FaultEvent {
  std::string kind;      ///< "link jitter/loss to robot", "outage to console", "frozen frames", ...
  double start_s = 0.0;  ///< in the clock of its side
  double end_s = 0.0;
  /// Console time from which the display can be right again: the end for faults of the
  /// console's side (its master, its link towards the robot: a prediction shown after it is made
  /// of commands that reach the robot), the end + d/2 for the robot's side (the first frame
  /// taken after it arrives then).
  double settles_at_s = 0.0;
};

/// The schedule's faults in time order of settles_at_s. `half_delay_s`: d/2.
[[nodiscard]] std::vector<FaultEvent> faultEvents(const FaultSchedule& schedule,
                                                  double half_delay_s);

/// The robot's side of the schedule, applied to each frame before it is sent to the console.
/// Stateful (a frozen camera repeats the last good images), one per run.
class RobotFaults {
 public:
  explicit RobotFaults(FaultSchedule schedule);
  /// The frame as the console is to get it, or nothing when the camera drops it. The images of
  /// a faulted frame are new buffers (or the earlier frame's): `frame`'s own are never written.
  [[nodiscard]] std::optional<RobotFrame> apply(RobotFrame frame);

 private:
  FaultSchedule schedule_;
  cv::Mat last_left_;  ///< the last frame's images that were not faulted
  cv::Mat last_right_;
};

/// The master's side: a command source whose master samples (or, for a source without masters,
/// targets) are NaN in the schedule's master_nan windows (a broken input device or a corrupted
/// message from it).
class FaultyCommands final : public CommandSource {
 public:
  FaultyCommands(std::unique_ptr<CommandSource> inner, std::vector<FaultWindow> nan_windows);
  [[nodiscard]] ConsoleCommand at(TimeNs t) override;

 private:
  std::unique_ptr<CommandSource> inner_;
  std::vector<FaultWindow> nan_windows_;
};

/// Non-finite numbers in a command's targets (poses and jaws): what `faults.nan_in_commands`
/// counts over everything the console sends.
[[nodiscard]] std::size_t nonFiniteValues(const std::vector<teleop::SlaveTarget>& targets);

}  // namespace sarpd::sim
