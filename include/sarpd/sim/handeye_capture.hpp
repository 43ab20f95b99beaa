#pragma once

// `sarpd sim record --scenario handeye-calibration` (docs/calibration.md): a hand-eye capture
// set (calibration/capture_set.hpp) of one arm of the simulated world, with ground truth.
//
// The world is the peg transfer's of the same seed, so the calibration recovers the very
// T_cam_base_true that `sarpd demo --seed N` renders with. A board of 8 x 5 inner corners on a
// bracket on the shaft (calibration::shaftBoardMount) is built with a mounting error and printed
// with squares a little off their design size; the arm is moved through planned poses (the wrist
// joints' encoder offsets included, as in the demo); each image is the board ray-cast exactly
// through the lens model (4 rays a pixel) over a tissue-coloured background, its corners
// displaced by corner_noise_px (RMS in the left image, each corner on its own: what a real
// detector's error and the print's waviness look like), blurred and noised. Some captures have a
// specular glare across the board, so that its detection fails, as real captures sometimes do. The
// tool itself is not drawn (only the board matters to the calibration).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>

#include <sarpd/sim/scenario.hpp>

namespace sarpd::sim {

struct HandEyeCaptureOptions {
  ScenarioOptions world;  ///< name is ignored: the peg transfer's world
  std::string arm = "PSM1";
  int captures = 20;
  int glare_captures = 2;  ///< of those, this many with a glare (detection fails)
  int board_cols = 8;
  int board_rows = 5;
  double square_m = 0.003;            ///< the design's
  double square_print_error = 0.006;  ///< the printed squares are (1 + this) times the design's
  /// The bracket turns the board this far out of the shaft's cross-section
  /// (calibration::shaftBoardMount).
  double mount_tilt_deg = 30.0;
  double mount_error_mm = 1.5;  ///< the mounting's error (directions from the seed)
  double mount_error_deg = 1.5;
  /// RMS of each corner's drawn 2D displacement in the left image (cv::findChessboardCornersSB
  /// returns about 0.8 of it: docs/calibration.md).
  double corner_noise_px = 0.3;
  double blur_sigma_px = 0.6;
  double noise_sigma_grey = 2.0;
  /// Throws sarpd::Error::inOptions("HandEyeCaptureOptions", field, ...).
  void validate() const;
};

struct HandEyeCaptureResult {
  std::filesystem::path dir;
  int captures = 0;
  double wall_s = 0.0;
};

/// Writes the set into `out` (which must not exist). progress(fraction) after each capture.
/// Throws sarpd::Error for bad options, an unknown arm, or a folder that exists.
HandEyeCaptureResult recordHandEyeCaptures(const HandEyeCaptureOptions& options,
                                           const std::filesystem::path& out,
                                           const std::function<void(double)>& progress = {});

}  // namespace sarpd::sim
