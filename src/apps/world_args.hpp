#pragma once

// The options `sarpd demo` and `sarpd sim record` share: which simulated world and how it differs
// from what the console knows. One definition, so both commands spell and check them alike.

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/scenario.hpp>

#include "commands.hpp"

namespace sarpd::apps {

struct WorldArgs {
  std::string scenario = "peg-transfer";
  double duration_s = 30.0;
  std::uint64_t seed = 1;
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  double wrist_offset_deg = 0.5;
  std::string image_size;  ///< empty: the calibration's
  std::string calibration = davinciCalibrationFile();
  /// --handeye: hand-eye YAMLs (sarpd calibrate handeye) the console uses instead.
  std::vector<std::string> handeye_files;
  /// --world and the realistic world's effects, in the CLI's units (degrees, mm, per cent).
  std::string world_name = "realistic";
  std::string image_mode = "colour";  ///< --image-mode colour|grey
  bool no_slave_dynamics = false;
  bool no_kinematic_errors = false;
  bool no_lens_errors = false;
  std::string background = "per-seed";  ///< --background tissue|bench|per-seed
  bool no_look = false;
  bool no_haze = false;
  bool no_jpeg = false;
  bool no_auto_exposure = false;
  bool no_motion_blur = false;
  std::string instruments = "console";  ///< --instruments console|dvrk
  double joint_offset_max_deg = 1.0;
  double link_error_max_mm = 0.5;
  double insertion_scale_max_pct = 0.5;
  double wrist_coupling_max = 0.02;
  double wrist_backlash_deg = 0.5;
  double dynamics_spread = 0.3;
  double focal_error_pct = 1.0;
  double k1_error = 0.02;
  double baseline_error_mm = 0.2;
  bool tissue_fold = false;   ///< --tissue-fold
  std::string ecm = "fixed";  ///< --ecm fixed|scripted

  /// The checks a CLI user gets as "--option: ..." (sarpd::Error); the rest is the options
  /// structs' validate().
  void check() const;
  /// The scenario options these give (image size parsed).
  [[nodiscard]] sim::ScenarioOptions scenarioOptions() const;
  /// The world options these give (--world parsed, the units converted).
  [[nodiscard]] sim::WorldOptions worldOptions() const;

  /// Sets the world fields that sim::PipelineOptions and sim::RecordOptions share (same names).
  template <typename Options>
  void applyTo(Options& options) const {
    const sim::ScenarioOptions world = scenarioOptions();
    options.scenario = world.name;
    options.duration_s = duration_s;
    options.seed = world.seed;
    options.handeye_error_mm = world.handeye_error_mm;
    options.handeye_error_deg = world.handeye_error_deg;
    options.wrist_offset_deg = world.wrist_offset_deg;
    options.image_width = world.image_width;
    options.image_height = world.image_height;
    options.calibration = world.calibration;
    options.calibrated_handeyes = world.calibrated_handeyes;
    options.world = world.world;
    options.tissue_fold = world.tissue_fold;
    if constexpr (requires { options.ecm; }) {
      options.ecm = world.ecm;
    } else if (world.ecm != sim::EcmMode::kFixed) {
      throw Error(
          "--ecm scripted: a dataset does not record the ECM's joints yet (docs/moving-camera.md)");
    }
  }
};

/// The hand-eyes of --handeye files (calibration::readHandEyeYaml), one per arm; sarpd::Error
/// naming the option for an unreadable file or two files for one arm.
[[nodiscard]] std::vector<sim::ArmHandEye> readArmHandEyes(const std::vector<std::string>& files);

/// Adds --handeye FILE (repeatable) to `command`.
void addHandEyeOption(CLI::App& command, std::vector<std::string>& files);

/// Adds --scenario --duration --seed --handeye-error-mm --handeye-error-deg --wrist-offset-deg
/// --image-size --calibration, --world and its effects' options to `command`, stored in `args`
/// (which must outlive the parse).
void addWorldOptions(CLI::App& command, WorldArgs& args);

}  // namespace sarpd::apps
