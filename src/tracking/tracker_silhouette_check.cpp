// Stage 8 of HandEyeTracker::track, before the results: the region score of each tracked tool's
// silhouette at the EKF's estimate (tool_acquisition.hpp's SilhouetteScore), with the other
// tracked tools' pixels left out: how well the image's colours bear out where the estimate puts
// the tool. A lock the image does not bear out is not labelled tracking (filterResults), at once
// rather than lost_after_s later: the keypoints can still be matched on something else.

#include <cstddef>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

void HandEyeTracker::checkSilhouettes(detail::TrackFrame& frame) const {
  if (!frame.images_ok) return;
  const std::size_t n = tools_.size();
  std::vector<std::size_t> checked;
  for (std::size_t t = 0; t < n; ++t)
    if (frame.tools[t].fk != nullptr && tools_[t].status == TrackStatus::kTracking)
      checked.push_back(t);
  if (checked.empty()) return;

  const camera::CameraModel& cam = scoring_camera_;
  cv::Mat small;
  cv::resize(frame.working[0], small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
  const cv::Mat bins = colourBins(small, options_.acquisition.bins);
  // Each tracked tool's silhouette, grown by 2 px: what the other tools' scores leave out.
  std::vector<cv::Mat> tracked(n);
  for (std::size_t t : checked) {
    const ToolState& s = tools_[t];
    tracked[t] = s.acquirer.silhouette(cam, s.ekf.T_cam_base, *frame.tools[t].fk);
    cv::dilate(tracked[t], tracked[t], cv::Mat(), cv::Point(-1, -1), 2);
  }
  for (std::size_t t : checked) {
    cv::Mat own = bins.clone();
    for (std::size_t o = 0; o < n; ++o)
      if (o != t && !tracked[o].empty()) own.setTo(kIgnoredBin, tracked[o]);
    const ToolState& s = tools_[t];
    frame.results[t].silhouette = s.acquirer.score(cam, own, s.ekf.T_cam_base, *frame.tools[t].fk);
  }
}

}  // namespace sarpd::tracking
