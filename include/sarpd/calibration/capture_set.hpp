#pragma once

// The hand-eye capture format (docs/calibration.md): what a lab records to calibrate one arm's
// hand-eye with a checkerboard on its tool, and what `sarpd sim record --scenario
// handeye-calibration` writes with ground truth beside it.
//
//   DATASET/captures.json    the index: format, rig, arm, board and its mounting, image list
//   DATASET/joints.csv       one row per image, in the index's order: q1..q6 (rad, m), jaw (rad)
//   DATASET/rig.xml          the endoscope's OpenCV stereo calibration (T in mm)
//   DATASET/images/...       the images the index names (left; right optional)
//   DATASET/ground_truth.json  simulated sets only (CaptureTruth)
//
// Paths in the index are relative to DATASET and may not leave it.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <sarpd/calibration/checkerboard.hpp>
#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/kinematics/psm_frames.hpp>

namespace sarpd::calibration {

/// The board and where it is meant to sit on the tool: T_link_board is the design's mounting
/// (the calibration estimates the mounting's error on top of it, eq. 9's T_e^-e).
struct BoardMount {
  CheckerboardSpec board;
  kinematics::PsmLink link = kinematics::PsmLink::kRoll;
  geometry::Pose T_link_board = geometry::Pose::Identity();
};

struct CaptureImages {
  std::filesystem::path left;   ///< relative to the set's folder
  std::filesystem::path right;  ///< empty: none
};

struct CaptureSet {
  std::filesystem::path dir;  ///< the folder (set by readCaptureSet)
  std::filesystem::path rig_file = "rig.xml";
  std::string arm_name = "PSM1";
  std::string arm_model = "PSM-Classic";
  std::string tool_model = "LND400006";
  BoardMount mount;
  std::vector<CaptureImages> images;
  /// One per image: the measured joints and jaw at the capture.
  std::vector<kinematics::PsmJoints> joints;
  std::vector<double> jaws;
};

/// What a simulated set was made with (the truth the calibration should find).
struct CaptureTruth {
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  geometry::Pose T_link_board = geometry::Pose::Identity();  ///< the mounting as built
  double square_m = 0.0;                                     ///< the squares as printed
  double corner_noise_px = 0.0;  ///< RMS of the corners' displacement drawn into the images
  /// Per image: the true pixel of every corner in the left image (empty where the board is
  /// partly out of view, drawn so on purpose).
  std::vector<std::vector<geometry::Vec2>> corners_left_px;
};

/// Reads and checks captures.json and joints.csv in `dir`. Throws sarpd::Error naming the file
/// and the field for anything missing or malformed: an unknown link, a path that leaves the
/// folder, a joint row that is not 7 finite numbers, and a joint file with another number of
/// rows than the index has images ("joints.csv: 18 rows of joints for the 20 images
/// captures.json lists").
[[nodiscard]] CaptureSet readCaptureSet(const std::filesystem::path& dir);

/// Writes captures.json and joints.csv into set.dir (which must exist; the images are the
/// caller's). Throws sarpd::Error when a file cannot be written or images and joints differ in
/// number.
void writeCaptureSet(const CaptureSet& set);

/// The rig of a set (set.dir / set.rig_file, T in mm); sarpd::Error as readOpenCvStereoCalibration.
[[nodiscard]] camera::StereoRig readCaptureRig(const CaptureSet& set);

/// ground_truth.json of a simulated set; nullopt when there is none. Throws sarpd::Error for a
/// malformed one.
[[nodiscard]] std::optional<CaptureTruth> readCaptureTruth(const std::filesystem::path& dir);
void writeCaptureTruth(const std::filesystem::path& dir, const CaptureTruth& truth);

}  // namespace sarpd::calibration
