// Stage 2 of HandEyeTracker::track: the region-based search over the hand-eye
// (tool_acquisition.hpp) for the tools not tracked, before their keypoints are measured.

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <vector>

#include <opencv2/imgproc.hpp>

#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "acquisition_choice.hpp"
#include "tracker_frame.hpp"

namespace sarpd::tracking {

void HandEyeTracker::acquireTools(detail::TrackFrame& frame) {
  const TrackerAcquisitionOptions& o = options_.acquisition;
  if (!o.enabled || !frame.images_ok) return;
  const std::int64_t stamp_ns = frame.stamp_ns;
  const std::size_t n = tools_.size();
  // The tools searched for: measured and not tracked, once the keypoints have had their chance
  // (where they find the tool, they place it better than any silhouette, and it is tracked
  // before the interval is over).
  std::vector<std::size_t> searching;
  for (std::size_t t = 0; t < n; ++t) {
    const ToolState& s = tools_[t];
    if (frame.tools[t].fk == nullptr || s.status == TrackStatus::kTracking) continue;
    std::int64_t since = s.initialising_since_ns.value();
    if (s.status == TrackStatus::kLost && s.last_update_ns)
      since = std::max(since, *s.last_update_ns);
    if (s.last_acquisition_ns) since = std::max(since, *s.last_acquisition_ns);
    if (1e-9 * static_cast<double>(stamp_ns - since) < o.interval_s) continue;
    searching.push_back(t);
  }
  // The share of the time the searches may take, on the wall clock.
  if (next_acquisition_ns_ && stamp_ns < *next_acquisition_ns_) searching.clear();
  if (searching.empty()) return;

  // The left image at the search's scoring size, in colour bins (a grey camera's in grey
  // levels); the tools being tracked are left out of what it scores (their pixels are ignored),
  // so that one tool's search does not settle on the other tool.
  const auto search_start = std::chrono::steady_clock::now();
  const camera::CameraModel& cam = scoring_camera_;
  cv::Mat small;
  cv::resize(frame.working[0], small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
  cv::Mat bins = colourBins(small, o.bins);
  for (std::size_t t = 0; t < n; ++t) {
    const ToolState& s = tools_[t];
    if (frame.tools[t].fk == nullptr || s.status != TrackStatus::kTracking) continue;
    cv::Mat other = s.acquirer.silhouette(cam, s.ekf.T_cam_base, *frame.tools[t].fk);
    cv::dilate(other, other, cv::Mat(), cv::Point(-1, -1), 2);
    bins.setTo(kIgnoredBin, other);
  }
  std::vector<ToolAcquisitionResult> found(searching.size());
  std::vector<SilhouetteScore> current(searching.size());
  // One tool after the other: each search scores its hypotheses in parallel (a search in a
  // parallel loop over the tools would run serially, and one tool searching is the usual case).
  for (std::size_t i = 0; i < searching.size(); ++i) {
    const std::size_t t = searching[i];
    // Around the calibration: the truth is within its error of it, while the estimate may
    // have been taken anywhere by wrong matches.
    const ToolState& s = tools_[t];
    found[i] = s.acquirer.acquire(cam, bins, s.tool.T_cam_base_calib, *frame.tools[t].fk);
    current[i] = s.acquirer.score(cam, bins, s.ekf.T_cam_base, *frame.tools[t].fk);
  }
  if (o.max_share > 0.0) {
    const double share = o.max_share;
    const double wait_s = detail::secondsSince(search_start) * (1.0 - share) / share;
    next_acquisition_ns_ = stamp_ns + static_cast<std::int64_t>(1e9 * wait_s);
  }
  for (std::size_t i = 0; i < searching.size(); ++i) {
    ToolState& s = tools_[searching[i]];
    ToolTrackResult& r = frame.results[searching[i]];
    const ToolAcquisitionResult& a = found[i];
    s.last_acquisition_ns = stamp_ns;
    const ToolAcquisitionCandidate* taken = detail::chooseAcquisition(a, current[i], s.status, o);
    r.acquisition_score = taken != nullptr ? taken->score.normalised : a.best.normalised;
    if (taken != nullptr) {
      s.ekf.T_cam_base = taken->T_cam_base;
      s.ekf.P =
          detail::diagonalCovariance(o.acquired_sigma_translation_m, o.acquired_sigma_rotation_rad);
      // A lost tool found elsewhere starts again from there.
      s.status = TrackStatus::kInitialising;
      s.filter.reset();
      s.window.reset();
      s.acquired = true;
      r.acquired = true;
    }
  }
}

}  // namespace sarpd::tracking
