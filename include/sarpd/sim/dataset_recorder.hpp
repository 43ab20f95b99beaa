#pragma once

// `sarpd sim record`: runs a scenario's robot side without delay and writes what it produces
// (and the commands it was sent) as a dataset (dataset.hpp, docs/datasets.md). The stages are the
// pipeline's own (the scenario's CommandSource, SimulatedRobot); only the console's display is
// left out, since nothing is displayed while recording.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/tissue_fold.hpp>

namespace sarpd::sim {

struct RecordOptions {
  std::string scenario = "peg-transfer";
  double duration_s = 30.0;  ///< davinci-replay: at most the recording's length
  std::uint64_t seed = 1;
  double frame_rate_hz = 30.0;
  double control_rate_hz = 100.0;
  double handeye_error_mm = 8.0;
  double handeye_error_deg = 4.0;
  double wrist_offset_deg = 0.5;  ///< ScenarioOptions::wrist_offset_deg
  int image_width = 0;            ///< ScenarioOptions::image_width (0 x 0: the calibration's size)
  int image_height = 0;
  std::filesystem::path calibration;            ///< OpenCV stereo calibration (T in mm)
  std::vector<ArmHandEye> calibrated_handeyes;  ///< ScenarioOptions::calibrated_handeyes
  WorldOptions world;                           ///< ScenarioOptions::world
  std::optional<TissueFoldShape> tissue_fold;   ///< ScenarioOptions::tissue_fold
  DatasetWriterOptions writer;

  /// Throws sarpd::Error::inOptions("RecordOptions", field, ...).
  void validate() const;
};

struct RecordResult {
  std::filesystem::path dir;
  std::size_t frames = 0;
  std::size_t commands = 0;
  std::uintmax_t image_bytes = 0;
  double wall_s = 0.0;
};

/// Records into `out` (which must not exist, or be empty). `progress` gets the fraction done.
RecordResult recordDataset(const RecordOptions& options, const std::filesystem::path& out,
                           const std::function<void(double)>& progress = {});

}  // namespace sarpd::sim
