#pragma once

// The options `sarpd demo` and `sarpd sim record` share: which simulated world and how it differs
// from what the console knows. One definition, so both commands spell and check them alike.

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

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

  /// The checks a CLI user gets as "--option: ..." (sarpd::Error); the rest is the options
  /// structs' validate().
  void check() const;
  /// The scenario options these give (image size parsed).
  [[nodiscard]] sim::ScenarioOptions scenarioOptions() const;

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
  }
};

/// The hand-eyes of --handeye files (calibration::readHandEyeYaml), one per arm; sarpd::Error
/// naming the option for an unreadable file or two files for one arm.
[[nodiscard]] std::vector<sim::ArmHandEye> readArmHandEyes(const std::vector<std::string>& files);

/// Adds --handeye FILE (repeatable) to `command`.
void addHandEyeOption(CLI::App& command, std::vector<std::string>& files);

/// Adds --scenario --duration --seed --handeye-error-mm --handeye-error-deg --wrist-offset-deg
/// --image-size --calibration to `command`, stored in `args` (which must outlive the parse).
void addWorldOptions(CLI::App& command, WorldArgs& args);

}  // namespace sarpd::apps
