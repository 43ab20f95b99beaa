#pragma once

// A sliding window of the kept keypoints of past frames, and a robust batch solve of the hand-eye
// over it: the EKF's relinearisation.
//
// Why: the EKF linearises each frame's keypoints at the estimate of that frame and keeps only
// the result. When it starts far from the truth (15 mm / 8 degrees), what it learned from the
// first seconds was linearised far off, and its covariance shrinks faster than its error: on the
// same 30 s recording (seed 5, PSM2 at the image border) it still stood 1.1 mm off after 30 s,
// against 0.3 mm after 6 s when it started from 8 mm / 4 degrees. The data were the same; only
// the start differed. Solving again over the last seconds' measurements, at the current
// estimate, forgets the bad linearisation points, as a fixed-lag smoother does.
//
// The solve: Gauss-Newton with Levenberg-Marquardt damping on the distorted pixel residuals of
// every stored measurement in its own eye (h = project(eye, T_eye_cam * T_cam_base * p_base),
// a left perturbation of T_cam_base as in hand_eye_ekf.hpp), edge points along their normal only,
// each weighted by the Cauchy loss (rho(s) = c^2 log(1 + s / c^2)): wrong matches the geometric
// context let through weigh little without a hard threshold to tune.

#include <cstddef>
#include <cstdint>
#include <deque>
#include <optional>
#include <span>
#include <vector>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/tracking/hand_eye_ekf.hpp>

namespace sarpd::tracking {

struct HandEyeWindowOptions {
  /// One frame is stored per this interval (successive frames at 30 Hz show nearly the same
  /// pose: more of them would weigh one moment more, not add information).
  double frame_interval_s = 0.2;
  /// The oldest frames are dropped beyond this many (50 at 0.2 s: the last 10 s).
  std::size_t max_frames = 50;
  /// A solve needs at least this many stored frames: 4 (0.8 s at 0.2 s). A tool acquired from a
  /// sliver at the border is placed well only in the directions its sliver fixes; the sooner
  /// the window solves, the sooner the frames after it correct the rest (from 10 frames, the
  /// first solve came 2 s after the tool was tracked; docs/tracking.md).
  std::size_t min_frames = 4;
  /// The Cauchy loss's scale, pixels: residuals well beyond it weigh little.
  double loss_scale_px = 2.0;
  /// Levenberg-Marquardt iterations of one solve.
  int iterations = 15;
  /// Throws sarpd::Error::inOptions("HandEyeWindowOptions", field, ...).
  void validate() const;
};

/// An eye of the rig as the window sees it: its camera and where it is from the left camera
/// (identity for the left camera itself).
struct WindowEye {
  camera::CameraModel camera;
  geometry::Pose T_eye_cam = geometry::Pose::Identity();
};

/// A stored measurement: which eye (an index into the eyes given to the solve) saw it.
struct WindowMeasurement {
  std::size_t eye = 0;
  KeypointMeasurement keypoint;
};

struct HandEyeWindowSolution {
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  /// The robust cost (sum of the Cauchy loss, pixels squared) at the start and at the solution.
  double cost_start = 0.0;
  double cost = 0.0;
  /// Measurements that could be projected at the start (in front of their eye).
  std::size_t measurements = 0;
};

/// The robust cost of T_cam_base over the measurements (those behind their eye, or with a
/// non-finite entry, left out) and how many counted. Throws sarpd::Error for an eye index out
/// of range.
struct WindowCost {
  double cost = 0.0;
  std::size_t measurements = 0;
};
[[nodiscard]] WindowCost handEyeWindowCost(std::span<const WindowEye> eyes,
                                           std::span<const WindowMeasurement> measurements,
                                           const geometry::Pose& T_cam_base, double loss_scale_px);

/// The residuals' robust scale at T_cam_base (pixels): 1.4826 times the median of their
/// absolute components (a keypoint's two, an edge point's along its normal), the standard
/// deviation of Gaussian residuals that a minority of outliers leaves nearly unchanged. What the
/// measurements actually scatter by, model against image, for the EKF's measurement noise
/// (HandEyeTracker's stage 7). nullopt when no measurement can be projected.
[[nodiscard]] std::optional<double> handEyeWindowResidualScale(
    std::span<const WindowEye> eyes, std::span<const WindowMeasurement> measurements,
    const geometry::Pose& T_cam_base);

/// The robust solve from T_cam_base_start. nullopt when no measurement can be projected at the
/// start. The cost never rises (a step that would raise it is not taken). Validates the options.
[[nodiscard]] std::optional<HandEyeWindowSolution> solveHandEyeWindow(
    std::span<const WindowEye> eyes, std::span<const WindowMeasurement> measurements,
    const geometry::Pose& T_cam_base_start, const HandEyeWindowOptions& options);

/// The stored frames as one problem for solveHandEyeWindow in the current camera: the rig's eyes
/// first, then, for each stored frame taken from another camera (a moving endoscope), its own
/// copies of them placed where that camera was (T_eye_cam * T_framecam_cam), its measurements
/// pointing at those.
struct WindowProblem {
  std::vector<WindowEye> eyes;
  std::vector<WindowMeasurement> measurements;
};

/// The stored frames of one tool (one hand-eye).
class HandEyeWindow {
 public:
  /// Validates the options (throws sarpd::Error).
  explicit HandEyeWindow(const HandEyeWindowOptions& options = {});

  /// Stores the frame when frame_interval_s has passed since the last stored one (or an earlier
  /// stamp restarts the window); returns whether it was stored. Non-finite measurements are
  /// dropped; an empty frame is not stored.
  bool addFrame(std::int64_t stamp_ns, std::span<const WindowMeasurement> measurements);
  [[nodiscard]] std::size_t frameCount() const { return frames_.size(); }
  [[nodiscard]] bool ready() const { return frames_.size() >= options_.min_frames; }
  /// All the stored measurements, oldest frame first, each in the eye that saw it (whatever the
  /// camera's motion since).
  [[nodiscard]] std::vector<WindowMeasurement> measurements() const;
  /// The camera moved by a known T_camnew_camold (the ECM's joints give it): the stored frames
  /// stay, each now seen from where its camera is from the new one, so a solve after the move
  /// still uses them (the EKF's estimate moves with the camera, HandEyeTracker::cameraMoved).
  /// sarpd::Error for a non-finite motion.
  void moveCamera(const geometry::Pose& T_camnew_camold);
  /// The stored frames as a problem in the current camera over the rig's `eyes`. sarpd::Error
  /// for a stored measurement's eye out of their range.
  [[nodiscard]] WindowProblem problem(std::span<const WindowEye> eyes) const;
  [[nodiscard]] const HandEyeWindowOptions& options() const { return options_; }
  void reset();

 private:
  struct StoredFrame {
    std::vector<WindowMeasurement> measurements;
    /// Where the camera that took the frame is from the current one; nullopt: the current one.
    std::optional<geometry::Pose> T_framecam_cam;
  };
  HandEyeWindowOptions options_;
  std::deque<StoredFrame> frames_;
  std::optional<std::int64_t> last_stored_ns_;
};

}  // namespace sarpd::tracking
