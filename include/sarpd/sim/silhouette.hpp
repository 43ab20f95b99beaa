#pragma once

// Comparing tool silhouettes (docs/metrics.md, prediction): the predicted silhouette the display
// drew at master time t against the true silhouette the camera shows once those commands have
// executed. Masks are CV_8UC1 images in which any non-zero pixel belongs to the silhouette.

#include <cstddef>
#include <optional>

#include <opencv2/core.hpp>

namespace sarpd::sim {

/// Pixel counts of two masks: |a ∩ b| and |a ∪ b|.
struct MaskOverlap {
  std::size_t intersection = 0;
  std::size_t union_ = 0;
};

/// |a ∩ b| and |a ∪ b| of two CV_8UC1 masks of the same size (non-zero = inside; values need not
/// be 255). Throws sarpd::Error when a mask is empty (no pixels), not CV_8UC1, or the sizes differ.
[[nodiscard]] MaskOverlap maskOverlap(const cv::Mat& a, const cv::Mat& b);

/// Intersection over union |a ∩ b| / |a ∪ b| in [0, 1].
/// Convention for two empty silhouettes (the tool is out of view in both): std::nullopt, i.e. the
/// frame is excluded from the IoU statistics instead of counting as a perfect 1 or a failed 0.
/// One empty and one non-empty mask give 0. Throws like maskOverlap.
[[nodiscard]] std::optional<double> maskIoU(const cv::Mat& a, const cv::Mat& b);

}  // namespace sarpd::sim
