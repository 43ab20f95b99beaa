// Stage 6 of HandEyeTracker::track: the EKF's measurement update (hand_eye_ekf.hpp) per tool
// and eye with the kept keypoints and edge points, each gated by its Mahalanobis distance; or,
// with TrackerEkfOptions::pnp_initialisation, PnP over a few frames to start the track.

#include <cmath>
#include <cstddef>
#include <vector>

#include <sarpd/tracking/hand_eye_ekf.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/pnp_initializer.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

void HandEyeTracker::updateEkf(detail::TrackFrame& frame) {
  const TrackerEkfOptions& o = options_.ekf;
  const bool pnp_start = o.pnp_initialisation;
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    ToolState& s = tools_[t];
    ToolTrackResult& r = frame.results[t];
    detail::ToolFrame& tf = frame.tools[t];
    double sq_sum = 0.0;
    if (tf.fk != nullptr) {
      for (const detail::EyeTask& task : frame.tasks) {
        if (task.tool != t) continue;
        // While PnP starts the track, the EKF waits for it: its gate is no guard yet against a
        // consistent set of wrong matches.
        if (task.kept.empty() || (pnp_start && s.status == TrackStatus::kInitialising)) continue;
        // Initialising, the calibration may be off by more than its covariance says: the gate
        // opens wider (the geometric context has already removed what disagrees).
        HandEyeEkfOptions ekf = o.model;
        ekf.sigma_pixel = s.sigma_pixel;
        if (s.status == TrackStatus::kInitialising) ekf.gate_chi2 = o.initial_gate_chi2;
        const HandEyeUpdateReport u =
            task.eye == 0 ? updateHandEye(s.ekf, working_rig_.left, task.kept, ekf)
                          : updateHandEye(s.ekf, working_rig_.right, working_rig_.T_right_left,
                                          task.kept, ekf);
        r.used += u.used;
        sq_sum += u.rms_residual_px * u.rms_residual_px * static_cast<double>(u.used);
      }
    }
    r.sigma_pixel_px = s.sigma_pixel;
    if (r.used > 0) r.rms_residual_px = std::sqrt(sq_sum / static_cast<double>(r.used));
    tf.counted = r.used >= o.min_keypoints;

    // PnP start: a few frames of kept left-image keypoints (the joints differ between them, so
    // the points spread in the base frame).
    if (pnp_start && s.status == TrackStatus::kInitialising && !tf.left_kept.empty()) {
      s.pnp.addFrame(tf.left_kept);
      if (s.pnp.ready()) {
        const PnpResult pnp = s.pnp.estimate(working_rig_.left, s.tool.T_cam_base_calib, o.pnp);
        s.pnp.reset();
        if (pnp.ok()) {
          s.ekf.T_cam_base = pnp.T_cam_base;
          s.ekf.P = detail::diagonalCovariance(o.pnp_sigma_translation_m, o.pnp_sigma_rotation_rad);
          s.filter.reset();
          s.status = TrackStatus::kTracking;
          s.last_update_ns = frame.stamp_ns;
          r.pnp_started = true;
        }
      }
    }
  }
}

}  // namespace sarpd::tracking
