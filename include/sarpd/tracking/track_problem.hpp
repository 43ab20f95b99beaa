#pragma once

// Why a tool was not measured (or measured in the left image only) in a frame: bad input is a
// per-tool value of the result, never an exception, and the track goes on with the next frame.

#include <string_view>

namespace sarpd::tracking {

enum class TrackProblem {
  kNone,
  kNoJoints,         ///< no joints came with the images: nothing measured
  kJointsNotFinite,  ///< a link's FK is not finite: nothing measured
  /// The left image is unusable: nothing measured.
  kLeftImageEmpty,
  kLeftImageWrongType,
  kLeftImageWrongSize,  ///< not the calibration's size
  /// Stereo: the right image is unusable, the keypoints are measured in the left image only.
  kRightImageEmpty,
  kRightImageWrongType,
  kRightImageWrongSize,
};

/// The words of the log and of `sarpd track`'s JSON ("no joints for this frame", "left image is
/// empty", ...; "" for kNone). The wrong-size problems' text with the sizes is
/// ToolTrackResult::problem_detail.
[[nodiscard]] constexpr std::string_view toString(TrackProblem problem) {
  switch (problem) {
    case TrackProblem::kNone:
      return "";
    case TrackProblem::kNoJoints:
      return "no joints for this frame";
    case TrackProblem::kJointsNotFinite:
      return "joints not finite";
    case TrackProblem::kLeftImageEmpty:
      return "left image is empty";
    case TrackProblem::kLeftImageWrongType:
      return "left image is not 8-bit BGR or grey";
    case TrackProblem::kLeftImageWrongSize:
      return "left image is not the calibration's size";
    case TrackProblem::kRightImageEmpty:
      return "right image is empty (left image only)";
    case TrackProblem::kRightImageWrongType:
      return "right image is not 8-bit BGR or grey (left image only)";
    case TrackProblem::kRightImageWrongSize:
      return "right image is not the calibration's size (left image only)";
  }
  return "unknown";
}

}  // namespace sarpd::tracking
