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
// picture: a hypothesis scores by how well the colours under its silhouette (the part of it in
// view) separate from the colours around it. No colour is taken to be an instrument's.
//
// The search: hypotheses T = T_prior * Exp(x), x = [rho; theta] in the BASE frame (a rotation
// error about the arm's remote centre, as a hand-eye error is), drawn uniformly within the
// largest error the calibration may have, then refined by the cross-entropy method (the best
// few fit a Gaussian, which is sampled again). Deterministic for a given seed.
//
// Some of the first hypotheses are drawn from the image rather than uniformly (anchored): a
// rotation drawn uniformly, then the translation that puts a point of the tool (on its shaft's
// axis or a wrist part) on a pixel of the image, half of them drawn uniformly and half from a
// colour bin drawn uniformly from those the image has, so that the few pixels of a rare colour (a
// tool's) are drawn as often as the many of the board's. A tool of which only a sliver is in view
// (entering at the border) is covered by a thin set of hypotheses that uniform draws rarely hit;
// anchored ones land on it.

#include <cstdint>
#include <limits>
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

/// The image quantised into colour bins, for the search's region score. No colour is assumed to
/// be an instrument's: a hypothesis scores by how well its silhouette's colours separate from the
/// colours of a band around it (below), so an unbalanced camera, a warm light, a grey image or a
/// grey bench need no fitted palette.
struct ColourBinOptions {
  /// Levels per channel of a BGR image (levels^3 bins).
  int levels = 8;
  /// Levels of a single-channel (grey) image.
  int grey_levels = 32;
  /// Throws sarpd::Error::inOptions("ColourBinOptions", field, ...).
  void validate() const;
};

/// The bin a pixel left out of every score (a tracked tool's, say) is given.
inline constexpr std::uint16_t kIgnoredBin = 0xFFFF;

/// Each pixel's bin: CV_16UC1 of the image's size, from an 8-bit BGR or grey image. Throws
/// sarpd::Error for any other image.
[[nodiscard]] cv::Mat colourBins(const cv::Mat& image, const ColourBinOptions& options = {});

/// The number of bins colourBins gives an image of `channels` channels.
[[nodiscard]] int colourBinCount(int channels, const ColourBinOptions& options = {});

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
  /// Uniform hypotheses first, then the cross-entropy iterations (none when no hypothesis scores
  /// above 0: no silhouette's colours stand out from the image's).
  int samples = 600;
  /// The share of the first hypotheses anchored on the image's pixels (see above), in [0, 1].
  double anchored_share = 0.5;
  int iterations = 8;
  /// Iterations of the refinement against the band (see SilhouetteScore), from the search's
  /// elites.
  int refine_iterations = 3;
  int population = 80;
  int elites = 10;
  /// The width (px at the scoring width) of the band around a silhouette whose colours the
  /// silhouette's are compared with: the tool's surroundings, not the whole image, so that a
  /// silhouette lying on one large uniform region (the tissue beside the board) gains nothing.
  int band_px = 8;
  /// The weight of the prior (a Gaussian of half the largest error as its standard deviation)
  /// against the score: 0 for the best score alone.
  double prior_weight = 20.0;
  /// While searching (against the whole image), the objective is this many times the normalised
  /// score, less the prior: the share of the labelling the colours explain, not the nats, which
  /// grow with the silhouette, so that a large silhouette half on a big dark region outscored a
  /// tool's small part in view at the border (docs/tracking.md). The refinement keeps the nats.
  double search_scale = 1000.0;
  /// Triangles and shaft points nearer than this (m) are left out of a silhouette.
  double near_m = 0.005;
  /// Steps (m) between the shaft's sections drawn into a silhouette.
  double shaft_step_m = 0.004;
  std::uint64_t seed = 1;
  /// Throws sarpd::Error::inOptions("ToolAcquisitionOptions", field, ...).
  void validate() const;
};

/// A hypothesis's score, a region score after PWP3D's: the silhouette in view and a band of
/// `band_px` around it each get the histogram of their own colour bins, and the score is how much
/// likelier their colours are under those two histograms than under the one of both regions
/// together (the labelling's mutual information with the colour, times the pixels: nats). Less
/// (K - 1) / 2 with K occupied bins, what a labelling that has nothing to do with the colours
/// gains on average, so that a small silhouette on noise scores about 0. The best silhouette
/// covers the tool and no more: covering background mixes it into the tool's histogram, and
/// missing part of the tool mixes the tool into the band's. Ignored pixels count nothing.
struct SilhouetteScore {
  double score = 0.0;
  int silhouette_px = 0;  ///< pixels of the silhouette in view, not ignored
  int ignored_px = 0;     ///< pixels of the silhouette in view that are ignored (kIgnoredBin)
  /// score (0 where negative) over the pixels times the labelling's own entropy: the share of it
  /// that the colours explain, 1 when the silhouette and its band share no colour, 0 when their
  /// colours are alike; 0 with nothing in view.
  double normalised = 0.0;
};

/// One refinement's best hypothesis (its objective: the band's score less the prior).
struct ToolAcquisitionCandidate {
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  SilhouetteScore score;
  double objective = -std::numeric_limits<double>::infinity();
};

struct ToolAcquisitionResult {
  geometry::Pose T_cam_base = geometry::Pose::Identity();  ///< the best hypothesis
  SilhouetteScore best;
  /// Each refinement's best: the search's nats chain's first, then its share chain's (see
  /// ToolAcquisitionOptions::search_scale); one of them is `best`. Only the prior's, once, when
  /// no hypothesis scored above 0. A caller with tests of its own can fall back on the second
  /// when the first fails them.
  std::vector<ToolAcquisitionCandidate> candidates;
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

  /// The score of one hypothesis against colourBins of the image at the camera's size.
  [[nodiscard]] SilhouetteScore score(const camera::CameraModel& camera, const cv::Mat& bins,
                                      const geometry::Pose& T_cam_base,
                                      const kinematics::PsmFk& fk) const;

  /// The search around T_cam_base_prior. `bins` is colourBins of the image at the scoring
  /// camera's size (kIgnoredBin where no score may count). Throws sarpd::Error for a bin image of
  /// the wrong size or type.
  [[nodiscard]] ToolAcquisitionResult acquire(const camera::CameraModel& camera,
                                              const cv::Mat& bins,
                                              const geometry::Pose& T_cam_base_prior,
                                              const kinematics::PsmFk& fk) const;

  [[nodiscard]] const ToolAcquisitionOptions& options() const { return options_; }

 private:
  /// silhouette(), with the rectangle of the image holding every pixel drawn (empty for none).
  /// `monotone_radius` is monotoneRadius(camera.D), which the search computes once.
  [[nodiscard]] cv::Mat silhouetteWithin(const camera::CameraModel& camera, double monotone_radius,
                                         const geometry::Pose& T_cam_base,
                                         const kinematics::PsmFk& fk, cv::Rect& bounds) const;

  /// The bins' counts over the whole image (not ignored), and their sum: the search computes
  /// them once.
  struct ImageHistogram {
    std::span<const int> counts;  ///< empty: none given
    int pixels = 0;
  };

  /// score() with the bin count and the camera's monotone radius given (the search computes
  /// them once). With the image's histogram given, the silhouette is compared with the rest of
  /// the image instead of its band.
  [[nodiscard]] SilhouetteScore scoreAgainst(const camera::CameraModel& camera,
                                             double monotone_radius, const cv::Mat& bins,
                                             int bin_count, const ImageHistogram& image,
                                             const geometry::Pose& T_cam_base,
                                             const kinematics::PsmFk& fk) const;

  /// A hypothesis that puts a tool point on a pixel, or none when that needs more
  /// translation than the search allows or the point is behind the camera.
  [[nodiscard]] std::optional<geometry::Vec6> anchoredHypothesis(
      const camera::CameraModel& camera, const geometry::Pose& T_cam_base_prior,
      const kinematics::PsmFk& fk, const geometry::Vec3& rotation, const ToolPoint& point,
      const cv::Point& pixel) const;

  ToolRasterizer wrist_;
  std::vector<render::ToolPartMesh> shafts_;
  /// The points anchored hypotheses put on the image's pixels: along each shaft's axis, and each
  /// wrist part's centroid.
  std::vector<ToolPoint> shaft_points_;
  std::vector<ToolPoint> wrist_points_;
  ToolAcquisitionOptions options_;
};

/// The camera resampled to the acquisition's scoring width (its aspect kept).
[[nodiscard]] camera::CameraModel scoringCamera(const camera::CameraModel& camera,
                                                const ToolAcquisitionOptions& options);

}  // namespace sarpd::tracking
