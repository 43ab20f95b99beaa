// The vertex warp's view-aligned shaft (view_aligned_cylinder.hpp).

#include "view_aligned_cylinder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/cylinder_silhouette.hpp>

namespace sarpd::render::detail {

ViewAlignedCylinder::ViewAlignedCylinder(double radius, std::vector<double> z_rings,
                                         int front_segments, int back_segments)
    : radius_(radius),
      z_rings_(std::move(z_rings)),
      front_segments_(front_segments),
      back_segments_(back_segments) {
  if (!(std::isfinite(radius_) && radius_ > 0.0))
    throw Error(fmt::format("ViewAlignedCylinder: radius {} must be > 0", radius_));
  if (front_segments_ < 2 || back_segments_ < 2)
    throw Error("ViewAlignedCylinder: at least two front and two back segments");
  (void)meshFor(Eigen::Vector3d(1.0, 0.0, 0.0));  // validates the rings (prismMesh throws)
}

Mesh ViewAlignedCylinder::meshFor(const Eigen::Vector3d& eye) const {
  return build(eye, z_rings_);
}

std::optional<Mesh> ViewAlignedCylinder::meshFor(const geometry::Pose& T_eye_cyl,
                                                 double min_depth) const {
  // Depth of (x, y, z) in the eye: d . (x, y, z) + t_z, d the rotation's third row. Over a
  // ring's points it is at least d_z z + t_z - radius |d_xy|: keep z where that is >= min_depth.
  const Eigen::Vector3d d = T_eye_cyl.linear().row(2).transpose();
  const double bound = min_depth - T_eye_cyl.translation().z() + radius_ * d.head<2>().norm();
  double z_lo = z_rings_.front();
  double z_hi = z_rings_.back();
  if (std::abs(d.z()) < 1e-12) {
    if (bound > 0.0) return std::nullopt;  // the axis lies in a plane of one depth, too near
  } else if (d.z() > 0.0) {
    z_lo = std::max(z_lo, bound / d.z());
  } else {
    z_hi = std::min(z_hi, bound / d.z());
  }
  if (z_lo >= z_hi) return std::nullopt;
  std::vector<double> rings = z_rings_;
  for (double& z : rings)
    z = std::clamp(z, z_lo, z_hi);
  return build(T_eye_cyl.inverse().translation(), rings);
}

Mesh ViewAlignedCylinder::build(const Eigen::Vector3d& eye,
                                const std::vector<double>& z_rings) const {
  // The eye's direction about the axis, and the half angle between the two tangent points seen
  // from it: the ray to (r cos t, r sin t) grazes the circle where cos(t - alpha) = r / rho.
  // An eye on or inside the surface sees no silhouette lines: half the circle either way.
  const std::optional<geometry::CylinderTangents> tangents =
      geometry::cylinderTangents(eye, radius_, 1.0 + 1e-9);
  const double alpha = tangents ? tangents->alpha : std::atan2(eye.y(), eye.x());
  const double beta = tangents ? tangents->beta : 0.5 * std::numbers::pi;
  std::vector<ProfilePoint> profile;
  profile.reserve(static_cast<std::size_t>(front_segments_ + back_segments_));
  const auto add = [&](double t) {
    const Eigen::Vector2d n(std::cos(t), std::sin(t));
    profile.push_back({radius_ * n, n});
  };
  // Counter-clockwise from the first tangent point: the front arc, then the back.
  for (int k = 0; k < front_segments_; ++k)
    add(alpha - beta + 2.0 * beta * k / front_segments_);
  for (int k = 0; k < back_segments_; ++k)
    add(alpha + beta + (2.0 * std::numbers::pi - 2.0 * beta) * k / back_segments_);
  return prismMesh(profile, z_rings);
}

}  // namespace sarpd::render::detail
