#pragma once

// The tracker of docs/architecture.md (paper §II-A, after Ye et al. 2016). One frame, per tool,
// runs these stages in order (HandEyeTracker::track; each has its options struct in
// HandEyeTrackerOptions):
//  1. images: the frame's problem (TrackProblem) and the images at the working size;
//  2. acquisition: for a tool not tracked, a region-based search over the hand-eye itself
//     (tool_acquisition), which finds tools the keypoints' windows cannot reach;
//  3. raster and templates: per tool and eye, the tool drawn at (delayed joints, current
//     hand-eye) through the lens model (tool_raster), one template cut around each visible
//     keypoint (gradient_template), and points on the shaft's silhouette lines;
//  4. matching: each template searched in a window around its projection (template_match), the
//     window sized from the EKF's covariance, each shaft point by a 1D edge search;
//  5. context: the detections whose layout agrees with the projection (geometric_context);
//  6. EKF update: the hand-eye's EKF (hand_eye_ekf) updated with them per eye, each gated by
//     its Mahalanobis distance; or PnP over a few frames to start (pnp_initializer);
//  7. window solve: the hand-eye solved again, robustly, over the kept measurements of the last
//     seconds (hand_eye_window): the EKF's relinearisation;
//  8. status (initialising, tracking, lost; a tracked tool whose tip the EKF's covariance does
//     not pin down, or whose silhouette at the estimate the image's colours do not bear out, is
//     reported uncertain), re-initialisation when the estimate strays from
//     the calibration, and the paper's filter (eq. 4-6, geometry::HandEyeFilter) on the EKF's
//     output: what the display draws with. The status is settled before the window solve,
//     which stores and solves only while the tool is tracked.
// Stages 3 and 4 run in parallel on OpenCV's thread pool (cv::parallel_for_) over the tools and
// eyes; the others in order.
//
// The tracker works on the delayed joints and the images that came with them (same stamp), so
// the correction matches the picture it is drawn over (docs/architecture.md).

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
#include <sarpd/tracking/track_problem.hpp>
#include <sarpd/tracking/track_status.hpp>
#include <sarpd/tracking/tracker_tool.hpp>

namespace sarpd::tracking {

namespace detail {
struct TrackFrame;  // one track() call's work, handed from stage to stage (tracker_frame.hpp)
}  // namespace detail

/// Stage 1, the images: which eyes measure, and the size they are measured at.
struct TrackerImageOptions {
  TrackingEyes eyes = TrackingEyes::kMono;
  /// Images wider than this are measured at an integer fraction of their size (1080p at half):
  /// the working size, in which the stages below count their pixels.
  int max_working_width = 1000;
};

/// Stage 2, the region-based search over the hand-eye (tool_acquisition.hpp), around the
/// calibration, for a tool not tracked: it finds tools the keypoints' windows cannot reach when
/// the calibration is far off.
struct TrackerAcquisitionOptions {
  /// false: the windows alone.
  bool enabled = true;
  /// The first search interval_s after the tool started initialising (or, lost, after its last
  /// update), then every interval_s until it is tracked.
  double interval_s = 0.1;
  /// When > 0, the searches take at most about this share of the tracker's time: after one that
  /// took t seconds of wall clock, the next waits t (1 - share) / share seconds of frame stamps
  /// besides the interval. For a tracker on the wall clock (the real-time pipeline), where a
  /// search's time is frames the keypoints do not see; 0 (off) keeps a run that is not on the
  /// wall clock the same from one machine to another.
  double max_share = 0.0;
  /// A search's candidate (ToolAcquisitionResult::candidates) replaces the estimate only when
  /// it shows at least min_pixels (at the search's scoring size) with a normalised score of at
  /// least min_score, and beats the estimate's and the calibration's own scores, the normalised
  /// ones by min_gain (detail::chooseAcquisition, src/tracking/acquisition_choice.hpp).
  int min_pixels = 240;
  double min_score = 0.4;
  double min_gain = 0.1;
  /// Nor when more than this share of its silhouette in view lies on pixels the search ignores
  /// (a tracked tool's): it would be on the other tool, placed by the other tool's fringe.
  double max_ignored_share = 0.25;
  /// The search's share chain's best (ToolAcquisitionResult::candidates) is taken only when its
  /// nats chain's best fails these tests, and with this min_score instead.
  double share_min_score = 0.5;
  /// A lost tool's estimate is its last lock, moved by the joints: the share chain's best is
  /// taken for it only when it shows at least this share of the pixels the lock puts in view
  /// (silhouette and ignored). A tool hidden where its lock puts it (tissue, a flap) is
  /// otherwise "found" on a patch elsewhere that shows a part of a tool. Not for a tool
  /// initialising, whose estimate is the calibration or an unconfirmed candidate, nor for the
  /// nats chain, whose score grows with what it shows. 0: off.
  double lost_min_view_share = 0.8;
  /// The covariance after an acquisition, as standard deviations.
  double acquired_sigma_translation_m = 0.004;
  double acquired_sigma_rotation_rad = 0.035;
  ToolAcquisitionOptions search;
  ColourBinOptions bins;
};

/// Stage 3, per tool and eye: the raster at (delayed joints, current hand-eye), the points
/// measured on it and their templates.
struct TrackerTemplateOptions {
  /// Half-size of the square patch cut around each keypoint, pixels at the working size.
  int patch_radius_px = 22;
  /// Surface points measured per tool and eye beyond the named keypoints, taken on a grid over
  /// the raster (not on the shaft, whose template would slide along it); 0: the named keypoints
  /// only. A tool shows only a few of its named keypoints at a time.
  int surface_keypoints = 12;
  /// A keypoint is measured only where it is seen: at most this far behind the drawn surface
  /// at its pixel (m). Keypoints of the real tool may lie a little inside the parametric model;
  /// those on the far side of the 7.5 mm clevis are well beyond this.
  double keypoint_depth_tolerance_m = 0.0025;
  /// Points on the shaft's two silhouette lines, every shaft_edge_step_m from its wrist end over
  /// shaft_edge_length_m (0 length: none), measured along the line's normal only (stage 4). The
  /// shaft is the tool's long lever: its image direction is what pins the hand-eye's rotation
  /// down. Not while initialising.
  double shaft_edge_length_m = 0.05;
  double shaft_edge_step_m = 0.005;
  ToolRasterOptions raster;
  /// The gradients of the templates, and of the response maps they are matched in (stage 4), so
  /// that both quantise the same way.
  GradientOptions gradient;
  TemplateOptions extraction;
};

/// Stage 4: each template searched in a window around its predicted pixel, each shaft edge
/// point by a 1D search along its normal.
struct TrackerMatchingOptions {
  /// Search windows: three standard deviations of the point's projection under the EKF's
  /// covariance, within these bounds (pixels at the working size); the widest while
  /// initialising, when the calibration's error is not in the covariance.
  int search_radius_min_px = 8;
  int search_radius_max_px = 160;
  /// An edge is taken where the grey level changes by at least edge_min_step over 2 px, and the
  /// next strongest change along the search (3 px away or more) is weaker by edge_ambiguity.
  double edge_min_step = 20.0;
  double edge_ambiguity = 0.8;
  MatchOptions match;
};

/// Stage 6: the EKF's measurement update per eye (hand_eye_ekf.hpp), and its start.
struct TrackerEkfOptions {
  /// The hand-eye is constant in truth: a slow random walk lets the filter average many frames
  /// (the depth of a small tool is weakly seen in one image, and a rotation about the shaft
  /// through the remote centre moves the wrist by a fraction of a pixel). A robot whose
  /// effective hand-eye changes with its pose (kinematic errors) wants a faster walk.
  HandEyeEkfOptions model{.sigma_translation_per_sqrt_s = 0.00002,
                          .sigma_rotation_per_sqrt_s = 0.00005,
                          .initial_sigma_translation_m = 0.01,
                          .initial_sigma_rotation_rad = 0.07,
                          .sigma_pixel = 2.0,
                          .gate_chi2 = 9.21,
                          .gate_chi2_line = 6.63};
  /// The gate while initialising without PnP (chi-square, 2 degrees of freedom): the calibration
  /// may be off by more than its covariance says, and the context has already removed what
  /// disagrees.
  double initial_gate_chi2 = 400.0;
  /// Keypoints an update needs (after the context and the gate) to count (stage 8's status).
  std::size_t min_keypoints = 3;
  /// Start with PnP over a few frames (pnp_initializer.hpp; false: the EKF alone from the
  /// calibration).
  bool pnp_initialisation = false;
  PnpOptions pnp;
  /// A tool's keypoints span a few millimetres and spread little in the base frame over a few
  /// frames of motion, hence the low spread.
  PnpInitializerOptions pnp_frames{
      .min_points = 24, .min_frames = 5, .min_spread_m = 0.0015, .max_frames = 10};
  /// The covariance after a PnP start, as standard deviations.
  double pnp_sigma_translation_m = 0.002;
  double pnp_sigma_rotation_rad = 0.02;
  /// The PnP start's stored frames hold in the camera they were taken from: once a moving
  /// endoscope has moved this far (m, rad) since the oldest of them, they are dropped
  /// (cameraMoved(); the window's stored frames are kept, moved with the camera).
  double pnp_camera_moved_m = 0.0005;
  double pnp_camera_moved_rad = 0.0035;
};

/// Stage 7, the EKF's relinearisation (hand_eye_window.hpp): a tool's kept measurements of the
/// last seconds are stored while it is tracked, and every interval_s the hand-eye is solved
/// again over them, robustly, from the EKF's estimate; the solution replaces the estimate (the
/// covariance is kept). Without it an EKF started far off keeps what it learned from
/// linearisations far from the truth.
struct TrackerWindowOptions {
  /// false: the EKF alone.
  bool enabled = true;
  /// After each solve, the EKF's measurement noise for the tool becomes the residuals' robust
  /// scale at the solution (handEyeWindowResidualScale), within these bounds (pixels at the
  /// working size), and its search windows widen by what it has beyond ekf.model.sigma_pixel
  /// (which holds until the first solve): the noise the model-against-image residuals actually
  /// show. The floor is the configured noise: the residuals of a model mismatch are correlated
  /// from frame to frame, so a lower figure would make the EKF overconfident (docs/tracking.md).
  /// false: ekf.model.sigma_pixel throughout.
  bool adapt_sigma_pixel = true;
  double sigma_pixel_min_px = 2.0;
  double sigma_pixel_max_px = 6.0;
  double interval_s = 0.5;
  /// The window (frames stored) and its solve.
  HandEyeWindowOptions solve;
};

/// Stage 8: the status, the re-initialisation and the paper's filter on the EKF's output.
struct TrackerStatusOptions {
  /// Tracking becomes lost after this long without an update that counted.
  double lost_after_s = 0.25;
  /// Tracking is declared after this many consecutive updates that counted (from initialising
  /// or lost), unless PnP succeeded first.
  int confirm_updates = 3;
  /// A tool the EKF tracks is reported kUncertain while the tip's uncertainty under its
  /// covariance (ToolTrackResult::tip_sigma_m) is above this: the status is honest about a lock
  /// that its measurements do not pin down yet (docs/tracking.md says what it was tuned on).
  double max_tip_sigma_m = 0.0002;
  /// A tool the EKF tracks is reported kUncertain while its silhouette's normalised region score
  /// at the estimate (ToolTrackResult::silhouette) is below this: the image's colours do not
  /// bear out where the estimate puts the tool (out of view, or on the board), whatever the
  /// keypoints matched. In [0, 1]; 0 turns the check off (docs/tracking.md: what it was tuned on).
  double min_silhouette_score = 0.1;
  /// Back to the calibration beyond what the calibration may be off (15 mm / 8 degrees in the
  /// issue's acceptance).
  HandEyeReinitOptions reinit{.max_translation_m = 0.025, .max_angle_rad = 0.21};
  /// eq. 4-6: what the display draws with.
  geometry::HandEyeFilterOptions filter;
};

/// The options of HandEyeTracker, one struct per stage of a frame, in the order they run
/// (docs/tracking.md says what the defaults were tuned on).
struct HandEyeTrackerOptions {
  TrackerImageOptions images;             ///< 1
  TrackerAcquisitionOptions acquisition;  ///< 2
  TrackerTemplateOptions templates;       ///< 3
  TrackerMatchingOptions matching;        ///< 4
  GeometricContextOptions context;        ///< 5: the detections kept per tool and eye
  TrackerEkfOptions ekf;                  ///< 6
  TrackerWindowOptions window;            ///< 7
  TrackerStatusOptions status;            ///< 8
  /// Throws sarpd::Error::inOptions("HandEyeTrackerOptions", "<stage>.<field>", ...); a nested
  /// struct's own error is given after its field ("HandEyeTrackerOptions.ekf.model:
  /// HandEyeEkfOptions.gate_chi2: ...").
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
  /// The measurement noise the EKF used (pixels at the working size).
  double sigma_pixel_px = 0.0;
  /// The tool tip's position uncertainty under the EKF's covariance (m, the root of the trace of
  /// its 3x3 covariance in the camera frame); nullopt without joints for the frame.
  std::optional<double> tip_sigma_m;
  bool pnp_started = false;  ///< PnP set the estimate in this frame
  /// The region-based search's best normalised score when it ran in this frame, and whether its
  /// hypothesis was taken.
  std::optional<double> acquisition_score;
  bool acquired = false;
  /// The window's solve replaced the EKF's estimate in this frame.
  bool window_solved = false;
  bool reinitialised = false;
  /// The region score (tool_acquisition.hpp) of the tool's silhouette at the EKF's estimate in
  /// the left image, the other tracked tools' pixels left out; computed while the tool is
  /// tracked (nullopt otherwise). Below TrackerStatusOptions::min_silhouette_score, the lock is
  /// reported kUncertain.
  std::optional<SilhouetteScore> silhouette;
  /// Why nothing was measured (or, for a bad right image, only the left image), kNone when
  /// the input was good.
  TrackProblem problem = TrackProblem::kNone;
  /// The sizes, for the wrong-size problems ("left image is 640x480, the calibration's is
  /// 720x576"; the right image's ends in " (left image only)"); empty otherwise.
  std::string problem_detail;
  /// The text for the log: problem_detail when there is one, else toString(problem) ("" for
  /// kNone).
  [[nodiscard]] std::string problemText() const;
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
  /// The camera moved by a known T_camnew_camold since the last frame (a moving endoscope, issue
  /// 31: the ECM's joints give it): each tool's calibration, EKF and filter move with it, so that
  /// the next frame is tracked in its own camera; the window's stored frames are kept, each seen
  /// from where its camera is from the new one (HandEyeWindow::moveCamera), and the PnP start's
  /// are dropped once the camera has moved beyond TrackerEkfOptions::pnp_camera_moved_m / _rad
  /// since they began. sarpd::Error for a non-finite motion.
  void cameraMoved(const geometry::Pose& T_camnew_camold);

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
    /// The EKF's measurement noise for this tool (pixels at the working size): the options'
    /// until the window measures it (TrackerWindowOptions::adapt_sigma_pixel).
    double sigma_pixel = 0.0;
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

  // The stages of track(), in order; each works on the frame's detail::TrackFrame.
  /// 1. The images' problem and the working-size images (hand_eye_tracker.cpp) ...
  void checkImages(detail::TrackFrame& frame, const cv::Mat& left, const cv::Mat& right) const;
  /// ... and per tool: the EKF's random walk, whether its joints can be measured, and its tasks
  /// (one per eye).
  void startTools(detail::TrackFrame& frame, std::span<const ToolObservation> observations);
  /// 2. The region-based search for the tools not tracked (tracker_acquisition.cpp).
  void acquireTools(detail::TrackFrame& frame);
  /// 3. Rasters, named and surface keypoints, shaft edge points, template cuts
  /// (tracker_templates.cpp).
  void buildTemplates(detail::TrackFrame& frame) const;
  /// 4. Response maps, edge searches, template matches (tracker_matching.cpp).
  void matchTemplates(detail::TrackFrame& frame) const;
  /// 5. The geometric context per tool and eye: kept detections, traces (tracker_context.cpp).
  void keepConsistent(detail::TrackFrame& frame);
  /// 6. The EKF's update per eye, its gates, the PnP start (tracker_ekf_update.cpp).
  void updateEkf(detail::TrackFrame& frame);
  /// 8, first half: the status transitions and the re-initialisation (tracker_status.cpp);
  /// before the window solve, which works only while a tool is tracked.
  void updateStatus(detail::TrackFrame& frame);
  /// 7. The window solve every window.interval_s (tracker_window.cpp).
  void solveWindows(detail::TrackFrame& frame);
  /// 8. The silhouette's region score at the estimate (tracker_silhouette_check.cpp) ...
  void checkSilhouettes(detail::TrackFrame& frame) const;
  /// ... the eq. 4-6 filter, the confidence and the results (tracker_status.cpp).
  void filterResults(detail::TrackFrame& frame);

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
  /// No search before this stamp (acquisition.max_share).
  std::optional<std::int64_t> next_acquisition_ns_;
  /// How far the camera moved since the PnP start's stored frames began.
  geometry::Pose T_cam_camstored_ = geometry::Pose::Identity();
};

}  // namespace sarpd::tracking
