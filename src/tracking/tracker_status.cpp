// Stage 8 of HandEyeTracker::track: each tool's status (initialising, tracking, lost; reported as
// uncertain while tracked with a tip uncertainty above the bound, or a silhouette the image does
// not bear out: tracker_silhouette_check.cpp) and its
// re-initialisation when the estimate strays from the calibration (run before the window solve
// of stage 7, which works only while a tool is tracked), then the paper's filter (eq. 4-6) on
// the EKF's output, the confidence and the results.

#include <algorithm>
#include <cmath>
#include <cstddef>

#include <sarpd/geometry/so3.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/pnp_initializer.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

namespace {

/// The root of the trace of the tip's covariance in the camera frame: the state's perturbation
/// is Exp(delta) * T with delta = (rho, phi), so the tip q = T p moves by rho - [q]x phi.
double tipSigma(const HandEyeEkfState& ekf, const kinematics::PsmFk& fk) {
  const geometry::Vec3 q = ekf.T_cam_base * fk.T_base_tip().translation();
  Eigen::Matrix<double, 3, 6> J;
  J.leftCols<3>().setIdentity();
  J.rightCols<3>() = -geometry::hat(q);
  return std::sqrt(std::max(0.0, (J * ekf.P * J.transpose()).trace()));
}

}  // namespace

void HandEyeTracker::updateStatus(detail::TrackFrame& frame) {
  const TrackerStatusOptions& o = options_.status;
  const std::int64_t stamp_ns = frame.stamp_ns;
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    ToolState& s = tools_[t];
    if (frame.tools[t].counted) {
      s.last_update_ns = stamp_ns;
      ++s.consecutive;
      if (s.status != TrackStatus::kTracking && s.consecutive >= o.confirm_updates)
        s.status = TrackStatus::kTracking;
    } else {
      s.consecutive = 0;
    }
    if (s.status == TrackStatus::kTracking &&
        (!s.last_update_ns ||
         1e-9 * static_cast<double>(stamp_ns - *s.last_update_ns) > o.lost_after_s)) {
      s.status = TrackStatus::kLost;
    }
    if (needsReinit(s.ekf.T_cam_base, s.tool.T_cam_base_calib, o.reinit)) {
      if (s.status == TrackStatus::kTracking) {
        resetTool(s);
      } else {
        // Wrong matches took an estimate that was never confirmed beyond what the calibration
        // may be off: back to the calibration, the search's timers kept.
        s.ekf = initialHandEyeState(s.tool.T_cam_base_calib, options_.ekf.model);
        s.consecutive = 0;
        s.acquired = false;
      }
      frame.results[t].reinitialised = true;
    }
  }
}

void HandEyeTracker::filterResults(detail::TrackFrame& frame) {
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    ToolState& s = tools_[t];
    ToolTrackResult& r = frame.results[t];
    const detail::ToolFrame& tf = frame.tools[t];
    // An acquired estimate passed the search's tests against the calibration: it is drawn while
    // the keypoints confirm it (3 frames), not the calibration it beat.
    if (s.status == TrackStatus::kTracking ||
        (s.status == TrackStatus::kInitialising && s.acquired))
      (void)s.filter.update(s.ekf.T_cam_base);

    // The share of the templates used times the kept detections' mean score, smoothed.
    const double instant =
        tf.counted && r.templates > 0
            ? std::min(1.0, static_cast<double>(r.used) / static_cast<double>(r.templates)) *
                  (r.kept > 0 ? tf.score_sum / static_cast<double>(r.kept) : 0.0)
            : 0.0;
    s.confidence = s.status == TrackStatus::kTracking ? 0.7 * s.confidence + 0.3 * instant
                                                      : 0.7 * s.confidence;
    if (tf.fk != nullptr) r.tip_sigma_m = tipSigma(s.ekf, *tf.fk);
    r.status = s.status;
    if (r.status == TrackStatus::kTracking && r.tip_sigma_m &&
        *r.tip_sigma_m > options_.status.max_tip_sigma_m)
      r.status = TrackStatus::kUncertain;
    if (r.status == TrackStatus::kTracking && r.silhouette &&
        r.silhouette->normalised < options_.status.min_silhouette_score)
      r.status = TrackStatus::kUncertain;
    r.confidence = s.confidence;
    r.T_cam_base_ekf = s.ekf.T_cam_base;
    r.T_cam_base = s.filter.estimate().value_or(s.tool.T_cam_base_calib);
  }
}

}  // namespace sarpd::tracking
