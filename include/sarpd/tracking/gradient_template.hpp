#pragma once

// A LINE-2D template of one keypoint (docs/architecture.md, tracking step 1): the tracker renders
// the tool at its predicted pose and cuts a patch around each projected keypoint; the template
// keeps a scattered set of that patch's strong-gradient pixels as features (offset from the
// keypoint, quantised orientation). It is matched in the endoscope image by template_match.hpp.

#include <cstdint>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/tracking/gradient_orientations.hpp>

namespace sarpd::tracking {

/// One feature: a pixel offset from the template's reference pixel and its orientation bin.
struct TemplateFeature {
  int dx = 0;
  int dy = 0;
  int bin = 0;  ///< 0 .. kOrientationBins - 1
};

/// A pixel of the patch's edges with the render's gradient there, for the sub-pixel refinement.
struct TemplateEdgePixel {
  int dx = 0;
  int dy = 0;
  std::int16_t gx = 0;  ///< Sobel of the strongest channel
  std::int16_t gy = 0;
};

struct GradientTemplate {
  /// Offsets from the reference pixel: the anchor (keypoint) rounded to the nearest pixel.
  std::vector<TemplateFeature> features;
  /// The anchor minus the reference pixel, each coordinate in [-0.5, 0.5]: templates keep the
  /// keypoint's sub-pixel position although features lie on whole pixels.
  cv::Point2d anchor_offset{0.0, 0.0};
  /// Every strong-gradient pixel of the patch (up to TemplateOptions::max_edge_pixels, evenly
  /// thinned), same offsets: the refinement correlates their gradients with the image's, which
  /// peaks at the true position (the few features, quantised and spread, are flat around it).
  std::vector<TemplateEdgePixel> edges;
  /// Bounding box of the feature and edge offsets (x, y = the smallest dx, dy).
  cv::Rect extent;

  [[nodiscard]] bool empty() const { return features.empty(); }
};

struct TemplateOptions {
  /// At most this many features (LINE-MOD: 63, so that sums fit 8-bit accumulators).
  int max_features = 64;
  /// Fewer candidates than this: no template (the keypoint's patch has too little structure).
  int min_features = 12;
  /// Candidates are the pixels whose Sobel magnitude reaches this (LINE-MOD's strong threshold);
  /// at least GradientOptions::magnitude_threshold, where orientations are kept at all.
  float strong_threshold = 80.0f;
  /// At most this many edge pixels are kept for the sub-pixel refinement.
  int max_edge_pixels = 1024;
  /// Throws sarpd::Error::inOptions("TemplateOptions", field, ...).
  void validate() const;
};

enum class TemplateStatus {
  kOk,
  kEmptyPatch,      ///< empty render, or the patch lies outside it
  kTooFewFeatures,  ///< fewer than min_features strong-gradient pixels in the patch
};

[[nodiscard]] std::string_view toString(TemplateStatus status);

struct TemplateExtraction {
  TemplateStatus status = TemplateStatus::kEmptyPatch;
  GradientTemplate templ;  ///< empty unless status is kOk
  int candidates = 0;      ///< strong-gradient pixels found in the patch
};

/// The template of the keypoint at `anchor_px` (pixels of `render`, sub-pixel) from the part of
/// `render` (a grey or BGR render on black) inside `patch`, clipped to it. Features are chosen
/// among the strong-gradient pixels by LINE-MOD's scattered selection: strongest first, at least
/// a distance apart that starts at (candidates / max_features + 1) and shrinks until enough are
/// kept. Gradients are computed from the render around the patch, with `gradient`'s settings
/// (those the image's response maps use). Throws sarpd::Error for a render that is not CV_8UC1 or
/// CV_8UC3, a non-finite anchor or invalid options; per-frame problems are the status.
[[nodiscard]] TemplateExtraction extractTemplate(const cv::Mat& render, cv::Rect patch,
                                                 cv::Point2d anchor_px,
                                                 const GradientOptions& gradient,
                                                 const TemplateOptions& options);

/// The gradient pass of a render for cutting the templates of the patches inside a region: the
/// region clipped to the render, grown by the pixel the thinning looks beyond a patch and clipped
/// again. The patches of a tool's keypoints overlap, and each pixel's gradient is then computed
/// once. The pass looks only a fixed distance around each pixel (replicating the
/// render's border), so it gives every pixel what the pass over any region holding it gives.
struct RenderGradients {
  cv::Size render_size;
  cv::Rect roi;       ///< in the render; empty when the region missed it
  cv::Mat quantized;  ///< CV_8UC1, roi.size()
  cv::Mat magnitude;  ///< CV_32FC1
  cv::Mat sobel;      ///< CV_16SC2
};

/// Throws sarpd::Error for a render that is not CV_8UC1 or CV_8UC3 and for invalid options.
[[nodiscard]] RenderGradients renderGradients(const cv::Mat& render, cv::Rect roi,
                                              const GradientOptions& gradient);

/// extractTemplate from gradients computed beforehand: the same result as from the render, for
/// a patch inside the region they were computed for (sarpd::Error for one that needs pixels
/// beyond it, and for what the other form throws for).
[[nodiscard]] TemplateExtraction extractTemplate(const RenderGradients& gradients, cv::Rect patch,
                                                 cv::Point2d anchor_px,
                                                 const TemplateOptions& options);

}  // namespace sarpd::tracking
