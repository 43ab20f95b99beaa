// Stage 7 of HandEyeTracker::track: the window solve (hand_eye_window.hpp), the EKF's
// relinearisation. While a tool is tracked its kept measurements are stored, and every
// TrackerWindowOptions::interval_s the hand-eye is solved again over the stored ones from the
// EKF's estimate; a solution that lowers the cost replaces the estimate (the covariance kept),
// and the residuals' robust scale there becomes the tool's measurement noise.

#include <algorithm>
#include <cstddef>
#include <vector>

#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/hand_eye_window.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

void HandEyeTracker::solveWindows(detail::TrackFrame& frame) {
  const TrackerWindowOptions& o = options_.window;
  if (!o.enabled) return;
  const std::int64_t stamp_ns = frame.stamp_ns;
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    ToolState& s = tools_[t];
    if (s.status != TrackStatus::kTracking) continue;
    // The kept measurements of tracked frames only: while initialising, a consistent set of
    // wrong matches may still pass the context.
    if (frame.tools[t].counted) (void)s.window.addFrame(stamp_ns, frame.tools[t].window_frame);
    const bool due = !s.last_window_solve_ns ||
                     1e-9 * static_cast<double>(stamp_ns - *s.last_window_solve_ns) >= o.interval_s;
    if (!due || !s.window.ready()) continue;
    s.last_window_solve_ns = stamp_ns;
    // The stored frames, those from before a camera move seen from where their camera was.
    const WindowProblem stored = s.window.problem(window_eyes_);
    const auto solved =
        solveHandEyeWindow(stored.eyes, stored.measurements, s.ekf.T_cam_base, o.solve);
    if (solved && solved->cost < solved->cost_start) {
      s.ekf.T_cam_base = solved->T_cam_base;
      frame.results[t].window_solved = true;
    }
    if (o.adapt_sigma_pixel) {
      const auto scale =
          handEyeWindowResidualScale(stored.eyes, stored.measurements, s.ekf.T_cam_base);
      if (scale) s.sigma_pixel = std::clamp(*scale, o.sigma_pixel_min_px, o.sigma_pixel_max_px);
    }
  }
}

}  // namespace sarpd::tracking
