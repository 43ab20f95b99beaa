#include <algorithm>

#include <sarpd/geometry/rotation.hpp>
#include <sarpd/sim/minimum_jerk.hpp>

namespace sarpd::sim {

double minimumJerkProfile(double s) {
  s = std::clamp(s, 0.0, 1.0);
  // Horner form of 10 s^3 - 15 s^4 + 6 s^5.
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

double minimumJerkProfileRate(double s) {
  if (s <= 0.0 || s >= 1.0) return 0.0;
  const double u = s * (1.0 - s);
  return 30.0 * u * u;
}

double minimumJerkProfileAcceleration(double s) {
  if (s <= 0.0 || s >= 1.0) return 0.0;
  return 60.0 * s * (1.0 - s) * (1.0 - 2.0 * s);
}

ToolState minimumJerkBlend(const ToolState& from, const ToolState& to, double s) {
  const double k = minimumJerkProfile(s);
  ToolState out;
  out.T_cam_tip.translation() = from.T_cam_tip.translation() +
                                k * (to.T_cam_tip.translation() - from.T_cam_tip.translation());
  const Quat q =
      geometry::slerpShorterArc(Quat(from.T_cam_tip.linear()), Quat(to.T_cam_tip.linear()), k);
  out.T_cam_tip.linear() = q.toRotationMatrix();
  out.jaw = from.jaw + k * (to.jaw - from.jaw);
  return out;
}

double MinimumJerkSegment::phase(TimeNs t) const {
  if (t <= start) return 0.0;
  if (t >= start + duration) return 1.0;
  return static_cast<double>(t - start) / static_cast<double>(duration);
}

}  // namespace sarpd::sim
