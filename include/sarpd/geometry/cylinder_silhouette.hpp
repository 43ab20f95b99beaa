#pragma once

// Where a cylinder about its frame's z axis is grazed by the rays from an eye: its silhouette
// lines. Seen from an eye at (rho, alpha) in cylindrical coordinates, the ray to the surface point
// at angle t touches the circle where cos(t - alpha) = radius / rho, i.e. at t = alpha +- beta.
// The renderer draws the shaft's visible half from these angles, the tracker measures its edges
// along them, and its search draws the shaft's outline through them.

#include <optional>

#include <sarpd/geometry/types.hpp>

namespace sarpd::geometry {

struct CylinderTangents {
  double alpha = 0.0;  ///< the eye's angle about the axis (rad)
  double beta = 0.0;   ///< half the angle between the two tangent points (rad), in (0, pi/2)
};

/// The tangent angles for an eye at eye_cyl (the cylinder's frame); nullopt when the eye is
/// within min_distance_ratio * radius of the axis (inside or looking along the cylinder, where
/// there are no silhouette lines). Requires radius > 0 and min_distance_ratio >= 1.
[[nodiscard]] std::optional<CylinderTangents> cylinderTangents(const Vec3& eye_cyl, double radius,
                                                               double min_distance_ratio = 1.0);

/// The surface point at height z on silhouette line `side` (-1 or +1: angle alpha - beta or
/// alpha + beta), in the cylinder's frame.
[[nodiscard]] Vec3 cylinderTangentPoint(const CylinderTangents& tangents, double radius, double z,
                                        int side);

}  // namespace sarpd::geometry
