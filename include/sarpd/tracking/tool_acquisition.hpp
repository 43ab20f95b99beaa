#pragma once

// Finding a tool the keypoint templates cannot: a region-based search over the hand-eye itself
// (after the region-based pose estimation of Allan et al., "3-D Pose Estimation of Articulated
// Instruments in Robotic Minimally Invasive Surgery", IEEE TMI 2018, and PWP3D before it).
//
// Why: the templates are searched in windows around the keypoints' predicted pixels. With the
// calibration 15 mm / 8 degrees off, a tool near the lens is predicted 500-700 px from where it
// is, sometimes out of view, and seen from another side than the real one, so no window and no
// 2D shift, turn or scale of its predicted picture finds it (docs/tracking.md). Here every
// hypothesis of the hand-eye is drawn as a whole silhouette, so the search needs no predicted
// picture: a hypothesis scores by how well its silhouette separates pixels that look like an
// instrument from pixels that do not, over the part of it in view.
//
// The search: hypotheses T = T_prior * Exp(x), x = [rho; theta] in the BASE frame (a rotation
// error about the arm's remote centre, as a hand-eye error is), drawn uniformly within the
// largest error the calibration may have, then refined by the cross-entropy method (the best
// few fit a Gaussian, which is sampled again). Deterministic for a given seed.
//
// Some of the first hypotheses are drawn from the image rather than uniformly (anchored): a
// rotation drawn uniformly, then the translation that puts a point of the tool (on its shaft's
// axis or a wrist part) on a pixel that looks like an instrument. A tool of which only a sliver
// is in view (entering at the border) is covered by a thin set of hypotheses that uniform
// draws rarely hit; anchored ones land on every instrument-coloured pixel, the sliver's too.

#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/tracking/tool_raster.hpp>

namespace sarpd::tracking {

/// A per-pixel colour model of the instruments: they are grey or black metal and plastic, the
/// scene (tissue, blood, the simulator's board and rings) is warm or coloured. A pixel is
/// "instrument" when its chroma is low against its brightness and it is not warm; "ambiguous"
/// just beyond; "background" otherwise. A lab with a trained classifier (Allan et al. use a
/// random forest) can pass its own probability image to the search instead.
struct ToolColourOptions {
  /// (max - min of B, G, R) / max(V, dark_floor) below which a pixel is achromatic.
  double max_chroma_ratio = 0.2;
  /// (R - B) / max(V, dark_floor) below which an achromatic pixel counts as an instrument, and
  /// up to which it is ambiguous.
  double max_warmth = 0.06;
  double ambiguous_warmth = 0.1;
  /// Brightness (0-255) below which noise dominates the ratios (their denominator is at least
  /// this), and below which a pixel has no colour to judge (ambiguous: a black frame is not an
  /// instrument).
  double dark_floor = 24.0;
  double min_value = 12.0;
  /// The probabilities of the three classes.
  double instrument_probability = 0.85;
  double ambiguous_probability = 0.5;
  double background_probability = 0.1;
  /// Throws sarpd::Error::inOptions("ToolColourOptions", field, ...).
  void validate() const;
};

/// The log-odds log(p / (1 - p)) that each pixel shows an instrument: CV_32FC1 of the image's
/// size. Throws sarpd::Error for an image that is not 8-bit BGR.
[[nodiscard]] cv::Mat instrumentLogOdds(const cv::Mat& bgr, const ToolColourOptions& options = {});

struct ToolAcquisitionOptions {
  /// The images are scored at this width (the camera resampled to it): the search needs the
  /// silhouette's place, not its edges to the pixel. Half a 720-px image: at a quarter (180 px)
  /// a tool entering the view with 700 full-size pixels is 44 px, too few for any silhouette
  /// to be placed on it; at 360 it is 175.
  int width = 360;
  /// The largest calibration error searched: translation (m) and rotation (rad) of the
  /// correction in the base frame. 20 mm and 10 degrees: beyond the 15 mm / 8 degrees the
  /// issue allows for.
  double max_translation_m = 0.02;
  double max_rotation_rad = 0.175;
  /// Uniform hypotheses first, then the cross-entropy iterations (none when no uniform
  /// hypothesis scores above 0: nothing of an instrument in view).
  int samples = 600;
  /// The share of the first hypotheses anchored on instrument pixels (see above), in [0, 1].
  double anchored_share = 0.5;
  int iterations = 8;
  int population = 80;
  int elites = 10;
  /// The weight of the prior (a Gaussian of half the largest error as its standard deviation)
  /// against the score: 0 for the best score alone.
  double prior_weight = 20.0;
  /// Triangles and shaft points nearer than this (m) are left out of a silhouette.
  double near_m = 0.005;
  /// Steps (m) between the shaft's sections drawn into a silhouette.
  double shaft_step_m = 0.004;
  std::uint64_t seed = 1;
  /// Throws sarpd::Error::inOptions("ToolAcquisitionOptions", field, ...).
  void validate() const;
};

/// A hypothesis's score: the sum of the log-odds over its silhouette in view, i.e. the log of
/// how much likelier the image is with the tool there than with background there (pixels out
/// of view count nothing; covering background costs what covering an instrument's pixels
/// gains, so the best silhouette is the one that covers the tool and no more).
struct SilhouetteScore {
  double score = 0.0;
  int silhouette_px = 0;  ///< pixels of the silhouette in view
  /// score / silhouette_px over the largest log-odds: 1 when every pixel covered is an
  /// instrument's, negative when most are background's (-1.27 when all are, with the default
  /// colours: log(0.1 / 0.9) over log(0.85 / 0.15)); 0 with nothing in view.
  double normalised = 0.0;
};

struct ToolAcquisitionResult {
  geometry::Pose T_cam_base = geometry::Pose::Identity();  ///< the best hypothesis
  SilhouetteScore best;
  SilhouetteScore prior;  ///< the prior's own score
  int hypotheses = 0;     ///< scored in all
};

/// A point fixed in one of the tool's links.
struct ToolPoint {
  kinematics::PsmLink link = kinematics::PsmLink::kRoll;
  geometry::Vec3 p_link = geometry::Vec3::Zero();
};

/// One tool's silhouettes and the search over its hand-eye.
class ToolAcquirer {
 public:
  /// Throws sarpd::Error for a tool with no parts besides its shaft, or invalid options.
  ToolAcquirer(std::span<const render::ToolPartMesh> parts, ToolAcquisitionOptions options = {});

  /// The tool's silhouette (CV_8UC1, 255 inside) at (fk, T_cam_base) in `camera` (at the
  /// scoring width, see scoringCamera): the non-cylinder parts rasterised, the shaft drawn from
  /// its silhouette lines section by section, so that a shaft passing beside the lens is drawn
  /// as far as it is in front of it.
  [[nodiscard]] cv::Mat silhouette(const camera::CameraModel& camera,
                                   const geometry::Pose& T_cam_base,
                                   const kinematics::PsmFk& fk) const;

  /// The score of one hypothesis against a log-odds image of the camera's size.
  [[nodiscard]] SilhouetteScore score(const camera::CameraModel& camera, const cv::Mat& log_odds,
                                      const geometry::Pose& T_cam_base,
                                      const kinematics::PsmFk& fk) const;

  /// The search around T_cam_base_prior. `log_odds` is instrumentLogOdds of the image at the
  /// scoring camera's size. Throws sarpd::Error for a log-odds image of the wrong size or type.
  [[nodiscard]] ToolAcquisitionResult acquire(const camera::CameraModel& camera,
                                              const cv::Mat& log_odds,
                                              const geometry::Pose& T_cam_base_prior,
                                              const kinematics::PsmFk& fk) const;

  [[nodiscard]] const ToolAcquisitionOptions& options() const { return options_; }

 private:
  /// silhouette(), with the rectangle of the image holding every pixel drawn (empty for none).
  /// `monotone_radius` is monotoneRadius(camera.D), which the search computes once.
  [[nodiscard]] cv::Mat silhouetteWithin(const camera::CameraModel& camera, double monotone_radius,
                                         const geometry::Pose& T_cam_base,
                                         const kinematics::PsmFk& fk, cv::Rect& bounds) const;

  /// score() with the image's largest log-odds and the camera's monotone radius given (the
  /// search computes them once).
  [[nodiscard]] SilhouetteScore scoreAgainst(const camera::CameraModel& camera,
                                             double monotone_radius, const cv::Mat& log_odds,
                                             double largest, const geometry::Pose& T_cam_base,
                                             const kinematics::PsmFk& fk) const;

  /// A hypothesis that puts a tool point on an instrument pixel, or none when that needs more
  /// translation than the search allows or the point is behind the camera.
  [[nodiscard]] std::optional<geometry::Vec6> anchoredHypothesis(
      const camera::CameraModel& camera, const geometry::Pose& T_cam_base_prior,
      const kinematics::PsmFk& fk, const geometry::Vec3& rotation, const ToolPoint& point,
      const cv::Point& pixel) const;

  ToolRasterizer wrist_;
  std::vector<render::ToolPartMesh> shafts_;
  /// The points anchored hypotheses put on instrument pixels: along each shaft's axis, and each
  /// wrist part's centroid.
  std::vector<ToolPoint> shaft_points_;
  std::vector<ToolPoint> wrist_points_;
  ToolAcquisitionOptions options_;
};

/// The camera resampled to the acquisition's scoring width (its aspect kept).
[[nodiscard]] camera::CameraModel scoringCamera(const camera::CameraModel& camera,
                                                const ToolAcquisitionOptions& options);

}  // namespace sarpd::tracking
