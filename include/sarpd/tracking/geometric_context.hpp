#pragma once

// The tracker's geometric context (docs/architecture.md, tracking step 3, after Ye et al. 2016): of
// the template matches of one tool, keep those whose configuration agrees with the projected
// keypoints.
//
// Each detection i has the keypoint's predicted pixel p_i (its projection through the current
// hand-eye estimate) and the detected pixel d_i. A hand-eye error moves the whole configuration
// (mostly a shift, a little scale from depth and a little in-plane rotation), a wrong match moves
// one keypoint alone. A common similarity d ~ s R(theta) p + t is hypothesised from every pair
// (i, j) (s = |d_ij| / |p_ij|, theta = angle(d_ij) - angle(p_ij), with d_ij = d_j - d_i) and from
// the pure translation (s = 1, theta = 0, the degenerate case, also what a pair too short to fix
// an angle gives). Under a hypothesis, a pair (a, b) agrees when its detected vector d_ab matches
// the expected e_ab = s R(theta) p_ab:
//   |d_ab - e_ab| <= pixel_tolerance_px                                    (short pairs), or
//   |angle(d_ab) - angle(e_ab)| <= max_angle_difference_rad  and
//   | |d_ab| / |e_ab| - 1 |     <= max_scale_deviation                    (scale-normalised).
// The kept set is the largest set of detections that agree pairwise (a maximum clique of the
// agreement graph, exhaustive: n is small), over all hypotheses; ties go to the larger sum of
// scores. It is kept when it has at least min_support detections.

#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include <sarpd/geometry/types.hpp>

namespace sarpd::tracking {

struct GeometricContextOptions {
  /// A pair agrees when its detected vector is within this angle of the expected one (rad).
  double max_angle_difference_rad = 0.15;
  /// ... and its length within this fraction of the expected length (after the common scale).
  double max_scale_deviation = 0.12;
  /// A pair also agrees when its detected vector is within this many pixels of the expected one,
  /// whatever the angle (short pairs, where a pixel of noise turns the angle a lot). It also
  /// absorbs what no similarity models: the parallax of a hand-eye translation error between
  /// keypoints at different depths (6 mm of error over 2.5 cm of depth at 15 cm: about 5.7 px).
  double pixel_tolerance_px = 5.0;
  /// The common similarity must be plausible for a hand-eye error: rotation in the image at most
  /// this (rad) ...
  double max_common_rotation_rad = 0.35;
  /// ... and scale within [1 / (1 + max_common_scale_change), 1 + max_common_scale_change].
  double max_common_scale_change = 0.5;
  /// The consensus is kept only with at least this many detections (>= 1).
  std::size_t min_support = 2;
  /// Throws sarpd::Error::inOptions("GeometricContextOptions", field, ...).
  void validate() const;
};

/// One template match of a keypoint.
struct ContextDetection {
  geometry::Vec2 predicted_px;  ///< projection of the keypoint through the hand-eye estimate
  geometry::Vec2 detected_px;   ///< where the template matched
  double score = 0.0;           ///< match score (higher is better); breaks ties between sets
};

/// Why a detection was kept or not.
enum class ContextVerdict {
  kKept,          ///< in the consensus
  kInconsistent,  ///< disagrees with the consensus
  kNoConsensus,   ///< the largest consistent set is smaller than min_support: nothing kept
  kInvalid,       ///< a non-finite coordinate or score
  kNotEvaluated,  ///< beyond the first kMaxContextDetections detections
};

[[nodiscard]] std::string_view contextVerdictName(ContextVerdict verdict);

/// The most detections one call considers; any beyond are kNotEvaluated.
inline constexpr std::size_t kMaxContextDetections = 64;

struct ContextDecision {
  ContextVerdict verdict = ContextVerdict::kNotEvaluated;
  /// With how many members of the consensus (itself excluded) its pairs disagree.
  std::size_t disagreements = 0;
  /// |d - fit(p)| under the fitted similarity, pixels (0 when there is no fit).
  double residual_px = 0.0;
  [[nodiscard]] bool kept() const { return verdict == ContextVerdict::kKept; }
};

/// d = scale * R(rotation_rad) * p + translation.
struct Similarity2 {
  double scale = 1.0;
  double rotation_rad = 0.0;
  geometry::Vec2 translation = geometry::Vec2::Zero();
  bool translation_only = true;  ///< fitted as a pure translation (scale 1, rotation 0)
  [[nodiscard]] geometry::Vec2 apply(const geometry::Vec2& p) const;
};

struct GeometricContextResult {
  std::vector<ContextDecision> decisions;  ///< one per input detection, in order
  std::size_t kept = 0;                    ///< the size of the consensus when kept, else 0
  bool consensus = false;                  ///< a set of at least min_support was found (and kept)
  /// Least-squares fit (2D Umeyama) of the largest consistent set, also when it is too small to
  /// keep: a similarity, or a translation when the set has one detection or its predicted
  /// points spread (RMS about their centroid) less than pixel_tolerance_px.
  Similarity2 fit;
  double rms_residual_px = 0.0;  ///< of that set under the fit, per coordinate
};

/// The geometric context of one tool's matches. Validates the options (throws sarpd::Error).
[[nodiscard]] GeometricContextResult checkGeometricContext(
    std::span<const ContextDetection> detections, const GeometricContextOptions& options);

}  // namespace sarpd::tracking
