#pragma once

// The live predictive display behind `sarpd view` (issue 9), without its window: a person's
// virtual masters -> teleop mapping and predictor (console) -> a delay of d/2 -> the simulated
// robot with the interactive peg-transfer task (rings grasped, handed off, placed; its errors
// detected) -> the stereo frames and joints back through d/2 -> the stereo AR display. The
// trial recorder counts the task's errors while a trial runs.
//
// One thread and one GL context drive it all: step() advances every stage to a time. The window
// (viewer_app.hpp) calls it with the wall clock; the tests with whatever times they like, so that
// "the prediction moves at once, the tool after d" is checked exactly.
//
// THREADING: needs a current GL context on the calling thread, from construction to
// destruction (the simulator's camera and the display draw in it).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sarpd/console/console.hpp>
#include <sarpd/sim/peg_transfer_task.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/simulated_robot.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/viewer/delay_line.hpp>
#include <sarpd/viewer/trial_recorder.hpp>
#include <sarpd/viewer/virtual_master.hpp>

namespace sarpd::viewer {

struct ViewerOptions {
  double delay_s = 1.0;    ///< round trip d (each direction d/2, eq. 3); the panel changes it
  bool prediction = true;  ///< SARPD on: the predicted tools over the delayed images
  bool tracking = true;    ///< the tracker corrects the hand-eye (else the calibration)
  teleop::OpacityOptions opacity;  ///< eq. 7-8
  double frame_rate_hz = 30.0;     ///< the endoscope's
  double control_rate_hz = 100.0;  ///< master samples
  std::uint64_t seed = 1;          ///< hand-eye error directions, image noise
  double handeye_error_mm = 8.0;   ///< the calibration's error against the true hand-eye
  double handeye_error_deg = 4.0;
  /// The endoscope's image size (sim::ScenarioOptions); 0 x 0: the calibration's.
  int image_width = 0;
  int image_height = 0;
  std::filesystem::path calibration;  ///< OpenCV stereo calibration (T in mm)
  VirtualMasterOptions master;
  sim::PegTransferTaskOptions task;
  std::filesystem::path trials_csv;  ///< where trials are appended; empty: not written
  /// Throws sarpd::Error::inOptions("ViewerOptions", field, ...).
  void validate() const;
};

/// What one step showed, for the window's panel, the log and the tests.
struct ViewerStep {
  bool displayed = false;   ///< a delayed frame arrived and was drawn (renderer() holds it)
  std::uint64_t frame = 0;  ///< its camera frame number
  /// Per arm, in each arm's base frame: the tool tip the shown (delayed) image has, by the
  /// joints that came with it, and the predicted tip drawn over it.
  std::vector<Vec3> p_tip_base_shown;
  std::vector<Vec3> p_tip_base_predicted;
  std::vector<sim::TaskEvent> events;          ///< the task's errors in this step (robot time)
  std::optional<study::Trial> trial_finished;  ///< the task was completed: the trial stopped
};

class ViewerSession {
 public:
  explicit ViewerSession(const ViewerOptions& options);
  ~ViewerSession();
  ViewerSession(const ViewerSession&) = delete;
  ViewerSession& operator=(const ViewerSession&) = delete;

  /// Advances to time t (ns since the start, not decreasing): integrates the input since the
  /// last step, samples the masters at the control rate, runs the robot and the link, and
  /// displays the newest frame that has come back.
  ViewerStep step(TimeNs t, const DeviceInput& input);

  // The panel's controls.
  void setDelay(double delay_s);
  void setPrediction(bool on);
  void setTracking(bool on);
  void setOpacity(const teleop::OpacityOptions& opacity);
  /// Puts the rings and pegs back where they start (a new trial on a fresh board); the tools stay.
  void resetTask();

  [[nodiscard]] double delayS() const { return delay_s_; }
  [[nodiscard]] const console::Console& console() const { return *console_; }
  [[nodiscard]] console::Console& console() { return *console_; }
  [[nodiscard]] VirtualMaster& master() { return master_; }
  [[nodiscard]] TrialRecorder& trials() { return recorder_; }
  [[nodiscard]] const sim::PegTransferTask& task() const;
  [[nodiscard]] const sim::WorldSetup& world() const { return world_; }
  [[nodiscard]] std::vector<std::string> armNames() const { return world_.armNames(); }
  [[nodiscard]] TimeNs now() const { return last_t_; }

 private:
  ViewerSession(const ViewerOptions& options, sim::Scenario scenario);

  ViewerOptions options_;
  sim::WorldSetup world_;
  double delay_s_ = 0.0;
  VirtualMaster master_;
  std::unique_ptr<console::Console> console_;
  std::unique_ptr<sim::SimulatedRobot> robot_;
  DelayLine<std::vector<teleop::SlaveTarget>> to_robot_;
  DelayLine<sim::RobotFrame> to_console_;
  TrialRecorder recorder_;
  TimeNs next_control_ = 0;
  TimeNs last_t_ = 0;
  bool started_ = false;
};

}  // namespace sarpd::viewer
