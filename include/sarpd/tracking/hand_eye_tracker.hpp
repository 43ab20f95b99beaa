#pragma once

// The tracker of DESIGN §4 (paper §II-A, after Ye et al. 2016), per frame and per tool:
//  1. the tool drawn at (delayed joints, current hand-eye) through the lens model (tool_raster)
//     and one template cut around each keypoint (gradient_template);
//  2. each template matched in a search window around its projected keypoint (template_match),
//     the window sized from the EKF's covariance, wide while initialising or lost;
//  3. the geometric context keeps the detections whose layout agrees with the projection;
//  4. the EKF on the hand-eye (hand_eye_ekf) updated with the kept keypoints, each gated by its
//     Mahalanobis distance; PnP over a few frames (pnp_initializer) to start, and again after a
//     re-initialisation when the correction drifts past HandEyeReinitOptions;
//  4b. every second, the hand-eye solved again, robustly, over the kept keypoints of the last
//     10 s (hand_eye_window): the EKF's relinearisation;
//  5. the paper's filter (eq. 4-6, geometry::HandEyeFilter) on the EKF's output: what the
//     display draws with.
// The rasters, response maps and matches of all tools (and both eyes in stereo mode) run in
// parallel on OpenCV's thread pool (cv::parallel_for_).
//
// The tracker works on the delayed joints and the images that came with them (same stamp), so
// the correction matches the picture it is drawn over (DESIGN §1).

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/hand_eye_filter.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/tracking/geometric_context.hpp>
#include <sarpd/tracking/gradient_orientations.hpp>
#include <sarpd/tracking/gradient_template.hpp>
#include <sarpd/tracking/hand_eye_ekf.hpp>
#include <sarpd/tracking/hand_eye_window.hpp>
#include <sarpd/tracking/pnp_initializer.hpp>
#include <sarpd/tracking/template_match.hpp>
#include <sarpd/tracking/tool_acquisition.hpp>
#include <sarpd/tracking/tool_raster.hpp>
#include <sarpd/tracking/track_status.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::tracking {

struct HandEyeTrackerOptions {
  /// The hand-eye is constant in truth: a slow random walk lets the filter average many frames
  /// (the depth of a small tool is weakly seen in one image, and a rotation about the shaft
  /// through the remote centre moves the wrist by a fraction of a pixel). 0.02 mm and 0.003 deg
  /// per root second instead of 0.2 mm and 0.046 deg took the 10 s peg transfer's hand-eye
  /// rotation error from 1.39 to 0.41 deg and its tip error from 0.34 to 0.17 mm
  /// (docs/tracking.md). A robot whose effective hand-eye changes with its pose (kinematic
  /// errors) wants a faster walk.
  HandEyeEkfOptions ekf{.sigma_translation_per_sqrt_s = 0.00002,
                        .sigma_rotation_per_sqrt_s = 0.00005,
                        .initial_sigma_translation_m = 0.01,
                        .initial_sigma_rotation_rad = 0.07,
                        .sigma_pixel = 2.0,
                        .gate_chi2 = 9.21,
                        .gate_chi2_line = 6.63};
  GradientOptions gradient;
  TemplateOptions templates;
  MatchOptions match;
  GeometricContextOptions context;
  PnpOptions pnp;
  /// A tool's keypoints span a few millimetres; over a third of a second of motion they spread
  /// about 2 mm in the base frame (measured on the peg transfer), hence the low spread.
  PnpInitializerOptions pnp_frames{
      .min_points = 24, .min_frames = 5, .min_spread_m = 0.0015, .max_frames = 10};
  /// Beyond what the calibration may be off (15 mm / 8 degrees in the acceptance).
  HandEyeReinitOptions reinit{.max_translation_m = 0.025, .max_angle_rad = 0.21};
  geometry::HandEyeFilterOptions filter;
  ToolRasterOptions raster;
  TrackingEyes eyes = TrackingEyes::kMono;
  /// A keypoint is measured only where it is seen: at most this far behind the drawn surface
  /// at its pixel (m). Keypoints of the real tool may lie a little inside the parametric model;
  /// those on the far side of the 7.5 mm clevis are well beyond this.
  double keypoint_depth_tolerance_m = 0.0025;
  /// Surface points measured per tool and eye beyond the named keypoints, taken on a grid over
  /// the raster (not on the shaft); 0: the named keypoints only.
  int surface_keypoints = 12;
  /// Points on the shaft's two silhouette lines, every shaft_edge_step_m from its wrist end over
  /// shaft_edge_length_m, each found by a 1D search for the strongest edge along the line's
  /// normal and measured along it only (0 length: none). The shaft is the tool's long lever:
  /// its image direction is what pins the hand-eye's rotation down. Not while initialising.
  double shaft_edge_length_m = 0.05;
  double shaft_edge_step_m = 0.005;
  /// An edge is taken where the grey level changes by at least this much over 2 px, and the
  /// next strongest change along the search (3 px away or more) is weaker by this factor.
  double edge_min_step = 20.0;
  double edge_ambiguity = 0.8;
  /// Half-size of the square patch cut around each keypoint, pixels at the working size.
  int patch_radius_px = 22;
  /// Search windows: three standard deviations of the keypoint's projection under the EKF's
  /// covariance, within these bounds (pixels at the working size); the widest while
  /// initialising (8 mm / 4 degrees of calibration error move a keypoint about 120 px at 720x576,
  /// 15 mm / 8 degrees twice that).
  int search_radius_min_px = 8;
  int search_radius_max_px = 160;
  /// Images wider than this are matched at an integer fraction of their size (1080p at half).
  int max_working_width = 1000;
  /// Keypoints an update needs (after the context and the gate) to count as tracked.
  std::size_t min_keypoints = 3;
  /// Tracking becomes lost after this long without an update that counted.
  double lost_after_s = 0.25;
  /// Tracking is declared after this many consecutive updates that counted (from initialising
  /// or lost), unless PnP succeeded first.
  int confirm_updates = 3;
  /// Start with PnP over a few frames (false: the EKF alone from the calibration).
  bool pnp_initialisation = false;
  /// The EKF's gate while initialising without PnP (chi-square, 2 degrees of freedom).
  double initial_gate_chi2 = 400.0;
  /// The covariance after a PnP start, as standard deviations.
  double pnp_sigma_translation_m = 0.002;
  double pnp_sigma_rotation_rad = 0.02;
  /// The region-based search over the hand-eye (tool_acquisition.hpp), around the calibration,
  /// for a tool not tracked: acquisition_interval_s after it started initialising (or, lost,
  /// after its last update) and every acquisition_interval_s after, until it is tracked. It
  /// finds tools the keypoints' windows cannot reach (a calibration 15 mm / 8 degrees off moves
  /// a tool near the lens 500-700 px); false: the windows alone. Every 0.1 s: a tool entering
  /// the view grows by a few hundred pixels a frame, and each search that comes later than the
  /// first one that could find it leaves it drawn where the calibration puts it (20 ms a
  /// search on this project's 2-core machine, docs/tracking.md).
  bool acquisition = true;
  ToolAcquisitionOptions acquisition_search;
  ToolColourOptions acquisition_colours;
  double acquisition_interval_s = 0.1;
  /// When > 0, the searches take at most about this share of the tracker's time: after one that
  /// took t seconds of wall clock, the next waits t (1 - share) / share seconds of frame stamps
  /// besides the interval. For a tracker on the wall clock (the real-time pipeline), where a
  /// search's time is frames the keypoints do not see; 0 (off) keeps a run that is not on the
  /// wall clock the same from one machine to another.
  double acquisition_max_share = 0.0;
  /// The search's best hypothesis replaces the estimate only when it shows at least
  /// acquisition_min_pixels (at the search's scoring size: 240 at 360 px wide is about 960 of a
  /// 720x576 image) with a normalised score of at least acquisition_min_score, and beats the
  /// estimate's and the calibration's own scores, the normalised ones by acquisition_min_gain.
  int acquisition_min_pixels = 240;
  double acquisition_min_score = 0.4;
  double acquisition_min_gain = 0.1;
  /// The covariance after an acquisition, as standard deviations.
  double acquired_sigma_translation_m = 0.004;
  double acquired_sigma_rotation_rad = 0.035;
  /// The EKF's relinearisation (hand_eye_window.hpp): a tool's kept keypoints of the last
  /// seconds are stored while it is tracked, and every window_solve_interval_s the hand-eye is
  /// solved again over them, robustly, from the EKF's estimate; the solution replaces the
  /// estimate (the covariance is kept). Without it an EKF started 15 mm / 8 degrees off keeps
  /// what it learned from linearisations far from the truth (docs/tracking.md). false: the EKF
  /// alone.
  bool window_solve = true;
  HandEyeWindowOptions window;
  /// Every 0.5 s: 3 ms per solve over a full window (sarpd-bench-window), about 1 % of the
  /// tracker's time for two tools.
  double window_solve_interval_s = 0.5;
  /// Throws sarpd::Error::inOptions("HandEyeTrackerOptions", field, ...) (and the nested
  /// options' own errors).
  void validate() const;
};

/// One tool's input for one frame: the FK of the delayed joints that came with the images.
struct ToolObservation {
  std::optional<kinematics::PsmFk> fk;  ///< nullopt: no joints for this frame
};

/// One tool's result for one frame.
struct ToolTrackResult {
  TrackStatus status = TrackStatus::kInitialising;
  /// [0, 1]: the share of the keypoints kept and used, times their mean match score, smoothed.
  double confidence = 0.0;
  /// The EKF's estimate (the tracker's T-hat) and the filtered one (eq. 4-6), which the display
  /// should use; before any update both are the calibration.
  geometry::Pose T_cam_base_ekf = geometry::Pose::Identity();
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  std::size_t templates = 0;  ///< keypoints with a template, over the eyes
  std::size_t found = 0;      ///< of those, matched above the threshold
  std::size_t kept = 0;       ///< of those, kept by the geometric context
  std::size_t used = 0;       ///< of those, passed the EKF's gate
  double rms_residual_px = 0.0;
  int search_radius_px = 0;
  bool pnp_started = false;  ///< PnP set the estimate in this frame
  /// The region-based search's best normalised score when it ran in this frame, and whether its
  /// hypothesis was taken.
  std::optional<double> acquisition_score;
  bool acquired = false;
  /// The window's solve replaced the EKF's estimate in this frame.
  bool window_solved = false;
  bool reinitialised = false;
  /// Why nothing was measured, when nothing was ("no joints", "joints not finite", "left image
  /// is 640x480, the calibration's is 720x576", ...); empty otherwise.
  std::string problem;
};

/// Where the last frame's time went (wall clock, seconds). The stages per tool and eye are
/// summed over the tools and eyes (they run in parallel: this is their CPU time).
struct TrackTiming {
  double templates_s = 0.0;      ///< rasters and template extraction
  double edges_s = 0.0;          ///< the shaft's silhouette lines
  double response_maps_s = 0.0;  ///< gradient orientations, spreading, response maps
  double matching_s = 0.0;       ///< the templates' searches in the response maps
  double total_s = 0.0;          ///< the whole track() call
};

/// What one keypoint's search gave, for the display or diagnostics.
struct KeypointTrace {
  std::size_t tool = 0;
  int eye = 0;  ///< 0 left, 1 right
  std::string name;
  geometry::Vec2 predicted_px = geometry::Vec2::Zero();  ///< full-size image pixels
  geometry::Vec2 detected_px = geometry::Vec2::Zero();
  double score = 0.0;
  bool found = false;
  bool kept = false;
};

class HandEyeTracker {
 public:
  /// Validates the rig (both cameras; kStereo needs the right one to have a size), the tools
  /// (at least one, each with keypoints) and the options; throws sarpd::Error.
  HandEyeTracker(camera::StereoRig rig, std::vector<TrackerTool> tools,
                 HandEyeTrackerOptions options = {});

  /// Tracks one frame taken at `stamp_ns` (non-decreasing; an earlier stamp restarts the time
  /// base): `left` (and `right` in stereo mode; may be empty otherwise) BGR 8-bit at the rig's
  /// size, one observation per tool. Bad input is a per-tool problem, never an exception.
  std::vector<ToolTrackResult> track(std::int64_t stamp_ns, const cv::Mat& left,
                                     const cv::Mat& right, std::span<const ToolObservation> tools);

  /// The results of the last frame (the calibration and kInitialising before the first).
  [[nodiscard]] const std::vector<ToolTrackResult>& results() const { return results_; }
  /// The keypoints of the last frame.
  [[nodiscard]] const std::vector<KeypointTrace>& keypoints() const { return traces_; }
  [[nodiscard]] const TrackTiming& timing() const { return timing_; }
  [[nodiscard]] std::size_t toolCount() const { return tools_.size(); }
  [[nodiscard]] const TrackerTool& tool(std::size_t i) const { return tools_[i].tool; }
  [[nodiscard]] const HandEyeTrackerOptions& options() const { return options_; }
  /// Back to the calibration, initialising.
  void reset();

 private:
  struct ToolState {
    TrackerTool tool;
    ToolRasterizer raster;
    HandEyeEkfState ekf;
    geometry::HandEyeFilter filter;
    PnpInitializer pnp;
    ToolAcquirer acquirer;
    HandEyeWindow window;
    std::optional<std::int64_t> last_window_solve_ns;
    std::optional<std::int64_t> last_acquisition_ns;
    /// When the tool last started initialising (its first frame, or a re-initialisation).
    std::optional<std::int64_t> initialising_since_ns;
    TrackStatus status = TrackStatus::kInitialising;
    /// The part of tool.parts that is its shaft (a cylinder), for its silhouette lines.
    std::optional<std::size_t> shaft_part;
    std::optional<std::int64_t> last_update_ns;
    int consecutive = 0;
    double confidence = 0.0;
    /// The search took the estimate and it has not been reset since: while it is confirmed
    /// (initialising), the display draws with it rather than with the calibration.
    bool acquired = false;
  };

  void resetTool(ToolState& tool) const;

  camera::StereoRig rig_;
  camera::StereoRig working_rig_;  ///< the rig at the working size
  int working_factor_ = 1;
  /// The eyes the window solve measures in (the working rig's; the right one in stereo mode) and
  /// the left camera at the search's scoring size: fixed by the rig and the options.
  std::vector<WindowEye> window_eyes_;
  camera::CameraModel scoring_camera_;
  HandEyeTrackerOptions options_;
  std::vector<ToolState> tools_;
  std::vector<ToolTrackResult> results_;
  std::vector<KeypointTrace> traces_;
  TrackTiming timing_;
  std::optional<std::int64_t> last_stamp_ns_;
  /// No search before this stamp (acquisition_max_share).
  std::optional<std::int64_t> next_acquisition_ns_;
};

}  // namespace sarpd::tracking
