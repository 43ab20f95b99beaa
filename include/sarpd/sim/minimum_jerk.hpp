#pragma once

// Minimum-jerk motion (Flash & Hogan 1985), the smooth point-to-point profile of human reaching:
//   x(s) = x0 + (x1 - x0) * (10 s^3 - 15 s^4 + 6 s^5),  s = t / T in [0, 1],
// whose velocity and acceleration are zero at both ends. Orientation follows the same profile on
// the shorter great arc (geometry::slerpShorterArc), the jaw likewise.

#include <sarpd/geometry/types.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::sim {

using geometry::Pose;
using geometry::Quat;
using geometry::Vec3;
using teleop::TimeNs;

/// The profile 10 s^3 - 15 s^4 + 6 s^5 for s in [0, 1]; s is clamped to [0, 1] first, so the
/// motion holds its end points outside the segment.
[[nodiscard]] double minimumJerkProfile(double s);
/// d/ds and d^2/ds^2 of the profile (0 outside [0, 1]): 30 s^2 (1 - s)^2 and 60 s (1 - s)(1 - 2 s).
[[nodiscard]] double minimumJerkProfileRate(double s);
[[nodiscard]] double minimumJerkProfileAcceleration(double s);

/// A tool state the scripted operator plans: the tool tip pose and the jaw opening.
struct ToolState {
  Pose T_cam_tip = Pose::Identity();
  double jaw = 0.0;  ///< rad
};

/// Interpolates two tool states at the profile of s: position and jaw along straight lines,
/// rotation on the shorter arc.
[[nodiscard]] ToolState minimumJerkBlend(const ToolState& from, const ToolState& to, double s);

/// One minimum-jerk move from `from` (at `start`) to `to` (at `start + duration`).
struct MinimumJerkSegment {
  ToolState from;
  ToolState to;
  TimeNs start = 0;
  TimeNs duration = 1;  ///< > 0

  /// s = (t - start) / duration, clamped to [0, 1].
  [[nodiscard]] double phase(TimeNs t) const;
  [[nodiscard]] ToolState at(TimeNs t) const { return minimumJerkBlend(from, to, phase(t)); }
  [[nodiscard]] TimeNs end() const { return start + duration; }
};

}  // namespace sarpd::sim
