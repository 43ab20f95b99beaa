#pragma once

// The simulator's endoscope arm (issue 31, docs/world.md): the stereo camera on the ECM's tip,
// moved by the operator's camera control and by nothing else. The scripted peg transfer re-frames
// the view a few times per run (dVRK's camera control: the masters move the ECM while the camera
// pedal is held), at up to 20 deg/s and 30 mm/s; the commands travel the delay like the PSMs',
// the ECM's joints follow them with a short lag, and every frame carries the joints measured with
// it. The scene (board, pegs, rings, tissue, the PSMs' bases) is fixed in the camera of the ECM's
// home joints, where each arm's hand-eye was calibrated: a frame sees it moved by the camera's
// motion from there.

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/ecm_camera.hpp>
#include <sarpd/sim/scene_state.hpp>

namespace sarpd::sim {

enum class EcmMode {
  kFixed,     ///< no ECM: the camera never moves (the paper's set-up)
  kScripted,  ///< the scripted camera control re-frames the view
};
[[nodiscard]] std::string_view toString(EcmMode mode);
/// "fixed" or "scripted"; sarpd::Error naming `option` and the choices otherwise.
[[nodiscard]] EcmMode ecmModeFromName(std::string_view name, std::string_view option);

/// One move of the camera control: from the joints the previous moves left to those plus
/// `delta`, on a minimum-jerk profile.
struct EcmReframe {
  double start_s = 0.0;
  double duration_s = 1.0;
  kinematics::EcmJoints delta{};
};

struct EcmSetup {
  kinematics::EcmDefinition definition;
  kinematics::EcmJoints q_home{};  ///< where the arms' hand-eyes were calibrated
  /// The left camera on the tip as it is, and as the console knows it.
  Pose T_tip_cam_true = Pose::Identity();
  Pose T_tip_cam_calibrated = Pose::Identity();
  /// The ECM's joints follow their setpoint as a first-order lag of this time constant (s).
  double response_s = 0.03;
  std::vector<EcmReframe> reframes;  ///< the camera control's script, by start

  /// Throws sarpd::Error::inOptions("EcmSetup", field, ...).
  void validate() const;
  /// The camera control's joints at master time t (s): q_home plus the moves so far.
  [[nodiscard]] kinematics::EcmJoints commandAt(double t_s) const;
};

/// The script's limits: the camera's speeds and how far from home it goes.
struct EcmScriptOptions {
  double first_s = 3.0;                                     ///< the first move starts then
  double every_s = 6.0;                                     ///< one move per this long
  double max_rate_rad_s = 20.0 * 3.14159265358979 / 180.0;  ///< peak yaw/pitch rate
  double max_insertion_m_s = 0.03;                          ///< peak insertion rate
  double max_yaw_rad = 8.0 * 3.14159265358979 / 180.0;      ///< from home
  double max_pitch_rad = 5.0 * 3.14159265358979 / 180.0;
  double max_insertion_m = 0.008;
};

/// The ECM of a world, home at 5 cm of insertion, the left camera half the rig's baseline
/// (`baseline_m`) beside the shaft; in the realistic world T_tip_cam_true is off the calibration
/// by 0.5 mm / 0.3 deg (directions from the seed). `length_s` of script for `seed`.
[[nodiscard]] EcmSetup scriptedEcm(std::uint64_t seed, double length_s, double baseline_m,
                                   bool realistic, const EcmScriptOptions& options = {});

/// The ECM as the robot has it: joints that follow the setpoint, measured with each frame.
class EcmPlant {
 public:
  explicit EcmPlant(const EcmSetup& setup);
  void command(const kinematics::EcmJoints& setpoint) { setpoint_ = setpoint; }
  void advance(double dt_s);
  [[nodiscard]] const kinematics::EcmJoints& joints() const { return q_; }
  [[nodiscard]] const kinematics::EcmJoints& setpoint() const { return setpoint_; }
  /// T_camnow_camhome: how the scene, fixed in the home camera, reads in the camera now.
  [[nodiscard]] Pose cameraFromHome() const;

 private:
  kinematics::EcmCamera camera_;
  kinematics::EcmJoints q_home_{};
  kinematics::EcmJoints setpoint_{};
  kinematics::EcmJoints q_{};
  double response_s_ = 0.03;
};

/// The scene as a camera moved by T_camnew_camold sees it: every pose in it moved.
[[nodiscard]] SceneState seenFrom(const SceneState& scene, const Pose& T_camnew_camold);

}  // namespace sarpd::sim
