#pragma once

// Each module adds its subcommands to the `sarpd` program through one function here.
// A subcommand's callback does its work and throws sarpd::Error on bad input; main() turns that
// into one line on stderr and exit code 2.

#include <string>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>

#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::apps {

/// The recorded da Vinci stereo calibration shipped in data/ (T in mm): the default rig of the
/// commands that need one.
inline constexpr const char* kDefaultCalibrationFile =
    SARPD_DATA_DIR "/davinci-tooltrack/out_camera_data.xml";

/// "WIDTHxHEIGHT" (e.g. 1920x1080) -> size; sarpd::Error naming `option` otherwise.
[[nodiscard]] cv::Size parseSize(const std::string& text, const std::string& option);

void addKinematicsCommands(CLI::App& app);
void addCameraCommands(CLI::App& app);
void addRenderCommands(CLI::App& app);
void addDemoCommands(CLI::App& app);
void addReplayCommands(CLI::App& app);
void addSimCommands(CLI::App& app);
void addTrackCommands(CLI::App& app);
void addCalibrateCommands(CLI::App& app);

/// --no-tracking, --no-acquisition and --tracking-eyes (mono|stereo), as `sarpd demo` and
/// `sarpd replay` spell them.
void addTrackingOptions(CLI::App& command, bool& no_tracking, bool& no_acquisition,
                        std::string& eyes);
/// "mono" or "stereo"; sarpd::Error naming --tracking-eyes otherwise.
[[nodiscard]] tracking::TrackingEyes parseTrackingEyes(const std::string& eyes);

}  // namespace sarpd::apps
