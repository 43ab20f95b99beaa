#pragma once

// The work of one HandEyeTracker::track() call, handed from stage to stage (the stages are
// HandEyeTracker's private members, in hand_eye_tracker.cpp and tracker_*.cpp), and the small
// helpers more than one stage uses. Internal to the tracking module.

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/tracking/gradient_template.hpp>
#include <sarpd/tracking/hand_eye_ekf.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/hand_eye_window.hpp>
#include <sarpd/tracking/template_match.hpp>
#include <sarpd/tracking/tool_raster.hpp>
#include <sarpd/tracking/track_problem.hpp>

namespace sarpd::tracking::detail {

/// The keypoint index of a surface point (TrackerTemplateOptions::surface_keypoints).
inline constexpr std::size_t kSurfaceKeypoint = static_cast<std::size_t>(-1);

/// One keypoint's search in one eye: made in stage 3, matched in stage 4.
struct Search {
  std::size_t keypoint = 0;
  geometry::Vec2 predicted = geometry::Vec2::Zero();  ///< working pixels
  geometry::Vec3 p_base = geometry::Vec3::Zero();
  GradientTemplate templ;
  int radius = 0;
  MatchResult match;
};

/// One point of a shaft's silhouette line and its 1D search.
struct EdgeSearch {
  geometry::Vec2 predicted = geometry::Vec2::Zero();  ///< working pixels
  geometry::Vec2 normal = geometry::Vec2::Zero();     ///< unit, away from the shaft's axis
  geometry::Vec3 p_base = geometry::Vec3::Zero();
  int radius = 0;
  std::optional<double> offset;  ///< along the normal, when an edge was found
};

/// A point whose template is still to be cut from the raster: a search once it has one.
struct PendingSearch {
  Search search;
  cv::Rect patch;      ///< in the raster
  cv::Point2d anchor;  ///< in the raster
  bool ok = false;     ///< the template was cut
  double seconds = 0.0;
};

/// The work of one tool in one eye: its raster, templates, response maps and matches (stages 3
/// and 4), and what the context kept of them (stage 5).
struct EyeTask {
  std::size_t tool = 0;
  int eye = 0;
  ToolRaster raster;
  RenderGradients raster_gradients;  ///< over the pending searches' patches
  std::vector<PendingSearch> pending;
  std::vector<Search> searches;
  std::vector<EdgeSearch> edges;
  cv::Rect region;    ///< the union of the searches' windows: where the response maps are needed
  ResponseMaps maps;  ///< of the eye's image over the region
  /// The kept keypoints, then the edge points found: what the EKF is updated with.
  std::vector<KeypointMeasurement> kept;
  double templates_s = 0.0;
  double edges_s = 0.0;
  double response_maps_s = 0.0;
  double matching_s = 0.0;
};

/// One tool's share of the frame.
struct ToolFrame {
  /// The FK of its joints when it is measured in this frame; null otherwise (the result's
  /// problem says why).
  const kinematics::PsmFk* fk = nullptr;
  /// Stage 5: the sum of the kept detections' scores over the eyes, the left eye's kept
  /// keypoints (for PnP) and the kept measurements of both eyes (for the window).
  double score_sum = 0.0;
  std::vector<KeypointMeasurement> left_kept;
  std::vector<WindowMeasurement> window_frame;
  /// Stage 6: the update used at least min_keypoints.
  bool counted = false;
};

struct TrackFrame {
  std::chrono::steady_clock::time_point start;
  std::int64_t stamp_ns = 0;
  double dt = 0.0;  ///< since the last frame (0 for the first, or after an earlier stamp)
  /// The images' problem, every tool's this frame.
  TrackProblem problem = TrackProblem::kNone;
  std::string problem_detail;
  bool images_ok = false;          ///< the left image can be measured in
  bool use_right = false;          ///< stereo, and the right image can be measured in too
  std::array<cv::Mat, 2> working;  ///< the images at the working size
  std::vector<EyeTask> tasks;      ///< per measured tool, per eye
  std::vector<ToolFrame> tools;
  std::vector<ToolTrackResult> results;
};

inline double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

inline geometry::Vec2 toFullSize(const geometry::Vec2& uv, int factor) {
  // Pixel centres at integers: (u + 0.5) * f - 0.5 (camera::resampled's convention).
  return (uv.array() + 0.5) * factor - 0.5;
}

inline geometry::Mat6 diagonalCovariance(double sigma_t, double sigma_r) {
  geometry::Mat6 P = geometry::Mat6::Zero();
  P.diagonal() << geometry::Vec3::Constant(sigma_t * sigma_t),
      geometry::Vec3::Constant(sigma_r * sigma_r);
  return P;
}

/// A search window: three standard deviations of the predicted position, plus a margin, within
/// the options' bounds.
inline int windowRadius(double sigma, int margin_px, const TrackerMatchingOptions& options) {
  return std::clamp(static_cast<int>(std::ceil(3.0 * sigma)) + margin_px,
                    options.search_radius_min_px, options.search_radius_max_px);
}

}  // namespace sarpd::tracking::detail
