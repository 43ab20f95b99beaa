#pragma once

// Matching a keypoint's GradientTemplate in the response maps of the endoscope image, within a
// search window around where the kinematics and the current hand-eye project the keypoint
// (docs/architecture.md, tracking step 2). The score at an anchor position is LINE-MOD's: the sum
// over the features of the response of their orientation at their offset, divided by kMaxSimilarity
// times the number of features, so in [0, 1].
//
// Coarse to fine: the spread score on a grid of step T over the window (spreading by T makes a
// peak at least T wide, so the grid cannot step over it), the best few grid maxima refined at
// step 1 within +-T. The quantised score is flat over an edge's width plus T, so the position is
// then refined with a second, continuous score: the normalised correlation of the template's
// edge gradients with the image's, each orientation weighing the same, whose integer top within
// T + 2 of the first and a quadratic fit around it give the sub-pixel position.

#include <string_view>

#include <opencv2/core.hpp>

#include <sarpd/tracking/gradient_orientations.hpp>
#include <sarpd/tracking/gradient_template.hpp>

namespace sarpd::tracking {

struct MatchOptions {
  /// Found when the score reaches this.
  double threshold = 0.6;
  /// Step of the coarse grid, pixels; 0 = the spreading T of the response maps.
  int coarse_step = 0;
  /// How many coarse maxima (at least a step apart) are refined at step 1.
  int refined_candidates = 3;
  /// The second-best peak is the best position at least this far (pixels, max of |dx|, |dy|)
  /// from the best one: how ambiguous the match is (a repeated structure, a parallel edge).
  int ambiguity_radius_px = 6;
  /// Throws sarpd::Error::inOptions("MatchOptions", field, ...).
  void validate() const;
};

enum class MatchStatus {
  kFound,
  kBelowThreshold,  ///< the best position scores less than the threshold
  kOutsideMaps,     ///< the search window does not overlap the response maps
  kEmptyTemplate,
};

[[nodiscard]] std::string_view toString(MatchStatus status);

struct MatchResult {
  MatchStatus status = MatchStatus::kOutsideMaps;
  /// The best anchor (keypoint) position, image pixels, sub-pixel; inside the search window.
  /// Set (as the best position found) also when below the threshold.
  cv::Point2d anchor_px{0.0, 0.0};
  /// The score there, in [0, 1].
  double score = 0.0;
  /// The best score at least ambiguity_radius_px from it inside the window; 0 when none.
  double second_score = 0.0;

  [[nodiscard]] bool found() const { return status == MatchStatus::kFound; }
};

/// Where the anchor is searched: the square window of half-size `search_radius_px` around
/// `predicted_anchor_px`. The anchor must lie in the response maps (features falling outside them
/// count as no response). Throws sarpd::Error for a negative or huge radius, a non-finite
/// prediction or invalid options.
[[nodiscard]] MatchResult matchTemplate(const ResponseMaps& maps, const GradientTemplate& templ,
                                        cv::Point2d predicted_anchor_px, int search_radius_px,
                                        const MatchOptions& options);

/// The region the tracker should compute response maps over for this search (before clipping
/// to the image): the window grown by the template's extent and the refinement's margin.
[[nodiscard]] cv::Rect searchRegion(const GradientTemplate& templ, cv::Point2d predicted_anchor_px,
                                    int search_radius_px);

}  // namespace sarpd::tracking
