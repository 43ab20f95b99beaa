#include <algorithm>
#include <cmath>

#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/so3.hpp>

namespace sarpd::geometry {

Mat3 rotationFromRpy(const Rpy& rpy) {
  return (Eigen::AngleAxisd(rpy.yaw, Vec3::UnitZ()) * Eigen::AngleAxisd(rpy.pitch, Vec3::UnitY()) *
          Eigen::AngleAxisd(rpy.roll, Vec3::UnitX()))
      .toRotationMatrix();
}

Rpy rpyFromRotation(const Mat3& R) {
  // R = Rz(y) Ry(p) Rx(r): R(2,0) = -sin p, R(2,1) = cos p sin r, R(2,2) = cos p cos r,
  // R(1,0) = sin y cos p, R(0,0) = cos y cos p.
  Rpy rpy;
  const double cos_pitch = std::hypot(R(0, 0), R(1, 0));
  rpy.pitch = std::atan2(-R(2, 0), cos_pitch);
  if (cos_pitch > 1e-10) {
    rpy.roll = std::atan2(R(2, 1), R(2, 2));
    rpy.yaw = std::atan2(R(1, 0), R(0, 0));
  } else {
    // Gimbal lock: only roll -+ yaw is observable. Put it all in yaw; then R(0,1) = -sin y and
    // R(1,1) = cos y for both pitch = +pi/2 and -pi/2.
    rpy.roll = 0.0;
    rpy.yaw = std::atan2(-R(0, 1), R(1, 1));
  }
  return rpy;
}

double rotationAngle(const Mat3& R) {
  return so3Log(R).norm();
}

Quat slerpShorterArc(const Quat& q0_in, const Quat& q1_in, double t) {
  const Eigen::Vector4d a = q0_in.coeffs().normalized();
  Eigen::Vector4d b = q1_in.coeffs().normalized();
  if (a.dot(b) < 0.0) b = -b;  // q and -q are one rotation: take the shorter arc (eq. 5)
  // Angle between the unit 4-vectors, accurate at every angle (acos of the dot product is not
  // near 0, where it matters most for a filter that converges).
  const double omega = 2.0 * std::atan2((a - b).norm(), (a + b).norm());
  const double sin_omega = std::sin(omega);
  Eigen::Vector4d c;
  if (sin_omega < 1e-9) {
    c = (1.0 - t) * a + t * b;  // Omega -> 0: the weights tend to (1 - t) and t
  } else {
    c = (std::sin((1.0 - t) * omega) / sin_omega) * a + (std::sin(t * omega) / sin_omega) * b;
  }
  Quat q;
  q.coeffs() = c.normalized();
  return q;
}

}  // namespace sarpd::geometry
