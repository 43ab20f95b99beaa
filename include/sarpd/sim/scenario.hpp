#pragma once

// The simulated scenarios of `sarpd demo` and `sarpd sim record` (docs/demo.md):
//   peg-transfer    the scripted two-arm peg transfer (PegTransferOperator) through the teleop
//                   mapping, on the default board;
//   davinci-replay  the recorded da Vinci motion of data/davinci-tooltrack/: the recorded
//                   end-effector poses and jaws are the commands (the recording is of the slave,
//                   there is no master), over a tissue background without a board.
// Both give the world (arms, true and calibrated hand-eyes, rig, scene), the command source, the
// ring events and the scenario's own length.

#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sarpd/console/console_config.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/davinci_replay.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/sim/tissue_fold.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

/// The scenario names, in the order the CLI lists them.
[[nodiscard]] const std::vector<std::string>& scenarioNames();

struct ScenarioOptions {
  std::string name = "peg-transfer";  ///< one of scenarioNames()
  std::uint64_t seed = 1;             ///< operator variation, hand-eye error directions
  /// The calibrated hand-eye differs from the true one by this much (directions from the seed).
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  /// Each arm's true wrist joints differ from the measured ones by up to this much each (signs
  /// and sizes from the seed; ArmSetup::wrist_offset_rad).
  double wrist_offset_deg = 0.5;
  /// OpenCV stereo calibration of the endoscope (T in mm), e.g. data/davinci-tooltrack/.
  std::filesystem::path calibration;
  /// The endoscope's image size: 0 x 0 keeps the calibration's; otherwise both cameras are
  /// resampled to it (StereoRig::resampled: the same lenses on another sensor), e.g. 1920 x 1080
  /// for an HD rig.
  int image_width = 0;
  int image_height = 0;
  /// davinci-replay: the folder with sim-PSM1-*.xml, sim-PSM2-*.xml and out_handeye_data.xml;
  /// empty: the calibration file's folder.
  std::filesystem::path davinci_recording;
  /// Calibrated hand-eyes that replace the drawn ones (setCalibratedHandEyes) after the true
  /// ones are drawn from them: the camera sees the same world, the console knows it better.
  std::vector<ArmHandEye> calibrated_handeyes;
  /// The nominal world (the console's own parts) or the realistic one, its effects drawn from
  /// the seed (world_options.hpp).
  WorldOptions world;
  /// A fold of tissue over part of the board (tissue_fold.hpp; issue 31): the peg transfer only.
  std::optional<TissueFoldShape> tissue_fold;
  /// The endoscope: fixed, or on an ECM the scripted camera control moves (ecm_world.hpp; issue
  /// 31): the peg transfer only.
  EcmMode ecm = EcmMode::kFixed;

  /// Throws sarpd::Error::inOptions("ScenarioOptions", field, ...).
  void validate() const;
};

struct Scenario {
  WorldSetup world;
  std::vector<PegTransferEvent> events;  ///< ring grasps and releases (peg-transfer)
  TimeNs length = 0;                     ///< the script's or the recording's length
  std::optional<PegTransferOperator> peg_transfer;
  std::vector<DavinciReplay> davinci;  ///< per arm (davinci-replay)

  /// A fresh command source for one run.
  [[nodiscard]] std::unique_ptr<CommandSource> commands() const;
  /// The arms as the run's console knows them (consoleArms: calibrated hand-eyes, the masters'
  /// mappings, the start poses of the script or the recording).
  [[nodiscard]] std::vector<console::ConsoleArm> consoleArms() const;
};

/// Builds the scenario; throws sarpd::Error for an unknown name or unreadable files.
[[nodiscard]] Scenario makeScenario(const ScenarioOptions& options);

/// Makes `world` the realistic world of `options` for `seed` (nothing in the nominal one): each
/// arm's kinematic errors (which replace its wrist offsets) and dynamics, the camera's true rig
/// (the console keeps rig_calibrated).
void applyWorldEffects(WorldSetup& world, const WorldOptions& options, std::uint64_t seed);

/// T_cam_base_true = T_cam_base_calibrated * T_error, T_error a translation of error_m and a
/// rotation of error_rad about directions drawn from the seed (one pair per arm).
/// Arm `arm`'s wrist offsets (ArmSetup::wrist_offset_rad): uniform in [-max_rad, max_rad], drawn
/// from the seed, platform-independent.
[[nodiscard]] std::array<double, 3> wristOffsets(double max_rad, std::uint64_t seed,
                                                 std::size_t arm);

/// T * T_error, T_error a translation of error_m and a rotation of error_rad about directions
/// drawn from the seed for `index` (platform-independent): trueHandEye's error, and any other
/// pose the simulator builds off its design (the calibration board's mounting).
[[nodiscard]] Pose poseWithError(const Pose& T, double error_m, double error_rad,
                                 std::uint64_t seed, std::size_t index);

[[nodiscard]] Pose trueHandEye(const Pose& T_cam_base_calibrated, double error_m, double error_rad,
                               std::uint64_t seed, std::size_t arm);

}  // namespace sarpd::sim
