#pragma once

// One frame of the demo's video: the console's stereo AR view side by side on top, and below it,
// at half size, the same moment without prediction (the delayed images only).

#include <opencv2/core.hpp>

namespace sarpd::sim {

/// `ar_side_by_side`: the console's display of both eyes (2W x H, CV_8UC3); `left`, `right`: the
/// delayed images it was drawn over. A (2W x 3H/2) CV_8UC3 image.
[[nodiscard]] cv::Mat composeDemoFrame(const cv::Mat& ar_side_by_side, const cv::Mat& left,
                                       const cv::Mat& right);

}  // namespace sarpd::sim
