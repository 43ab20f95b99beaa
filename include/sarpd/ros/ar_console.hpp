#pragma once

// The console's work on a real link (DESIGN §1), without the simulator's ground truth: the
// dVRK-style mapping of each master sample to a slave target (eq. 1-2), the predictor on those
// targets, the tracker on the delayed frames, and the stereo AR display of the predicted tools
// through the tracker's hand-eye over the delayed images (opacity of eq. 7-8, HUD). The ROS
// console node feeds it messages and publishes what it returns; it knows no ROS itself.
//
// Start and restart: an arm follows its master only once the robot's measured joints have come
// (the mapping starts from the slave's measured pose and the predictor from its joints, as
// dVRK's teleop engages from the current poses). resync() (the robot side was lost and came back)
// makes the next measured joints do that again, so a restarted robot is followed from where it
// is, not from where the old one was.
//
// THREADING: master() and measured() may be called from any thread (one mutex guards the
// mappings and predictors); display() needs the GL context current on its thread, from
// construction to destruction.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/render/stereo_ar_renderer.hpp>
#include <sarpd/ros/frame_assembler.hpp>
#include <sarpd/sim/tracker_runner.hpp>
#include <sarpd/sim/world_setup.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::ros1 {

using geometry::Pose;

struct ArConsoleOptions {
  double delay_s = 1.0;    ///< the round trip the HUD states
  bool prediction = true;  ///< false: the delayed images only
  bool tracking = true;    ///< false: the calibrated hand-eye
  tracking::TrackingEyes tracking_eyes = tracking::TrackingEyes::kStereo;
  bool tracking_acquisition = true;
  bool tracking_window_solve = true;
  /// The most frames a second handed to the tracker (0: every frame). The hand-eye error it
  /// corrects changes slowly, and on a small machine the cores it leaves free are the display's
  /// and the robot side's (docs/ros.md).
  double tracking_rate_hz = 0.0;
  /// Throws sarpd::Error::inOptions("ArConsoleOptions", field, ...).
  void validate() const;
};

/// The tracker's options on the wall clock, for the console's worker and sarpd_tracker alike:
/// searches for lost tools get at most a quarter of its time (docs/tracking.md).
[[nodiscard]] tracking::HandEyeTrackerOptions realTimeTrackerOptions(const ArConsoleOptions& o);

class ArConsole {
 public:
  /// `world`: the arms (names, kinematics, CALIBRATED hand-eyes) and the rig; `mappings`: one
  /// per arm (R_base_cam must agree with the calibrated hand-eye).
  ArConsole(const sim::WorldSetup& world, std::vector<teleop::TeleopMappingOptions> mappings,
            ArConsoleOptions options);
  ~ArConsole();
  ArConsole(const ArConsole&) = delete;
  ArConsole& operator=(const ArConsole&) = delete;

  [[nodiscard]] std::size_t arms() const { return arms_.size(); }
  [[nodiscard]] const std::string& armName(std::size_t arm) const;
  [[nodiscard]] const camera::StereoRig& rig() const { return world_.rig; }
  /// The renderer, whose last frame a render::DisplayWindow can show.
  [[nodiscard]] const render::StereoArRenderer& renderer() const { return display_; }

  /// The measured joints of `arm` (from the delayed frames): the first after construction or
  /// resync() starts the arm's mapping and predictor there.
  void measured(std::size_t arm, const kinematics::PsmJoints& q, double jaw);
  /// A master sample of `arm`: the slave target to send, or nothing while the arm waits for its
  /// first measured joints or when the mapping rejects the sample (`status` says which).
  std::optional<teleop::SlaveTarget> master(std::size_t arm, const teleop::MasterSample& sample,
                                            std::optional<teleop::MappingStatus>* status = nullptr);
  /// The robot side came back: restart every arm from its next measured joints.
  void resync();
  /// A hand-eye for `arm` from a tracker elsewhere (sarpd_tracker): drawn with from now on when
  /// the console does not track itself, `source` on the HUD.
  void setHandEye(std::size_t arm, const Pose& T_cam_base, const std::string& source);
  /// Whether arm `arm` follows its master (has started from measured joints).
  [[nodiscard]] bool started(std::size_t arm) const;

  struct Shown {
    cv::Mat left;  ///< CV_8UC3 BGR, the AR view of each eye
    cv::Mat right;
    std::optional<sim::TrackerSnapshot> tracked;  ///< what the tracker last produced
    std::vector<Pose> T_cam_base;                 ///< the hand-eye each tool was drawn with
  };
  /// Draws `frame` (its joints go to measured() too) with `status_line` on the HUD (e.g. the
  /// link's state; empty: none). `fps`: the display rate for the HUD.
  Shown display(const AssembledFrame& frame, double fps, const std::string& status_line);
  /// Draws the last frame again with a new status line (the robot side is lost: say so on the
  /// screen); nothing before the first frame.
  std::optional<Shown> redisplay(double fps, const std::string& status_line);

 private:
  Shown draw(const AssembledFrame& frame, double fps, const std::string& status_line, bool track);

  struct Arm {
    std::string name;
    kinematics::Psm psm;
    Pose T_cam_base_calibrated = Pose::Identity();
    teleop::TeleopMappingOptions mapping_options;
    std::optional<teleop::TeleopMapping> mapping;  ///< once started
    teleop::Predictor predictor;
    std::optional<Pose> T_cam_base_external;  ///< setHandEye()'s
    std::string external_source;
  };

  sim::WorldSetup world_;
  ArConsoleOptions options_;
  mutable std::mutex mutex_;  // guards arms_' mappings, predictors and external hand-eyes
  std::vector<Arm> arms_;
  render::StereoArRenderer display_;
  std::unique_ptr<sim::TrackerRunner> tracker_;  ///< null when tracking is off
  std::optional<AssembledFrame> last_frame_;
  std::optional<TimeNs> last_tracked_stamp_;  ///< the last frame handed to the tracker
};

}  // namespace sarpd::ros1
