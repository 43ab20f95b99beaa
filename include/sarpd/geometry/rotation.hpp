#pragma once

// Roll-pitch-yaw and quaternion helpers.

#include <sarpd/geometry/types.hpp>

namespace sarpd::geometry {

/// Roll, pitch, yaw in radians with the ROS / URDF convention: R = Rz(yaw) * Ry(pitch) * Rx(roll)
/// (fixed axes X, then Y, then Z).
struct Rpy {
  double roll = 0.0;
  double pitch = 0.0;
  double yaw = 0.0;
};

[[nodiscard]] Mat3 rotationFromRpy(const Rpy& rpy);
/// Inverse of rotationFromRpy with pitch in [-pi/2, pi/2]; at gimbal lock (|pitch| = pi/2) the
/// roll is set to 0 and the whole rotation about Z goes to yaw.
[[nodiscard]] Rpy rpyFromRotation(const Mat3& R);

/// Angle of a rotation, in [0, pi].
[[nodiscard]] double rotationAngle(const Mat3& R);

/// Spherical linear interpolation on the shorter arc: t = 0 gives q0, t = 1 gives q1 or -q1
/// (whichever is nearer q0; both are the same rotation). Inputs are normalised; near-equal
/// quaternions (Omega -> 0) fall back to normalised linear interpolation, so no division by
/// sin(Omega) ever reaches 0. The result has unit norm.
[[nodiscard]] Quat slerpShorterArc(const Quat& q0, const Quat& q1, double t);

}  // namespace sarpd::geometry
