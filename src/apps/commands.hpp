#pragma once

// Each module adds its subcommands to the `sarpd` program through one function here.
// A subcommand's callback does its work and throws sarpd::Error on bad input; main() turns that
// into one line on stderr and exit code 2.

#include <cstdint>
#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/sim/pipeline.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::apps {

// sarpd::davinciCalibrationFile() (common/data_dir.hpp), the recorded da Vinci stereo calibration
// shipped in data/ (T in mm), is the default rig of the commands that need one.

/// "WIDTHxHEIGHT" (e.g. 1920x1080) -> size; sarpd::Error naming `option` otherwise.
[[nodiscard]] cv::Size parseSize(const std::string& text, const std::string& option);

/// Adds --seed to `command`: a whole number >= 0 (CLI11 alone would take -3 as 2^64 - 3).
CLI::Option* addSeedOption(CLI::App& command, std::uint64_t& seed, const std::string& help);

void addKinematicsCommands(CLI::App& app);
void addCameraCommands(CLI::App& app);
void addRenderCommands(CLI::App& app);
void addDemoCommands(CLI::App& app);
void addReplayCommands(CLI::App& app);
void addSimCommands(CLI::App& app);
void addTrackCommands(CLI::App& app);
/// `sarpd bench console` (after addRenderCommands, which makes `bench`).
void addBenchConsoleCommands(CLI::App& app);
void addCalibrateCommands(CLI::App& app);
void addStudyCommands(CLI::App& app);
void addViewCommands(CLI::App& app);

/// --predictor setpoint|dynamic (checked by CLI11: a bad value is one line, exit 2).
CLI::Option* addPredictorOption(CLI::App& command, std::string& predictor);
/// "setpoint" or "dynamic"; sarpd::Error naming --predictor otherwise.
[[nodiscard]] teleop::PredictorModel parsePredictorModel(const std::string& name);

/// What the console makes of the delayed images in `sarpd demo` and `sarpd replay`: the
/// tracker's switches --no-tracking, --no-acquisition, --no-window-solve and --tracking-eyes
/// (mono|stereo), --tissue-depth (tissue in front of the predicted tools, issue 31) and --view
/// predicted|delayed (the camera a moving endoscope's tools are drawn from).
struct TrackingArgs {
  bool no_tracking = false;
  bool no_acquisition = false;
  bool no_window_solve = false;
  std::string eyes = "stereo";
  bool tissue_depth = false;
  std::string view = "predicted";
  /// Sets the pipeline's tracking, tissue and view fields; sarpd::Error naming --tracking-eyes
  /// or --view for a bad value.
  void applyTo(sim::PipelineOptions& options) const;
};
void addTrackingOptions(CLI::App& command, TrackingArgs& args);
/// "mono" or "stereo"; sarpd::Error naming --tracking-eyes otherwise.
[[nodiscard]] tracking::TrackingEyes parseTrackingEyes(const std::string& eyes);

}  // namespace sarpd::apps
