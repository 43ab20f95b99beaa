#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/cylinder_silhouette.hpp>

namespace sarpd::geometry {

std::optional<CylinderTangents> cylinderTangents(const Vec3& eye_cyl, double radius,
                                                 double min_distance_ratio) {
  if (!(radius > 0.0) || !(min_distance_ratio >= 1.0)) {
    throw Error(
        fmt::format("cylinderTangents: radius {} must be > 0 and min_distance_ratio {} >= 1",
                    radius, min_distance_ratio));
  }
  const double rho = eye_cyl.head<2>().norm();
  if (!(rho > radius * min_distance_ratio)) return std::nullopt;
  return CylinderTangents{std::atan2(eye_cyl.y(), eye_cyl.x()), std::acos(radius / rho)};
}

Vec3 cylinderTangentPoint(const CylinderTangents& tangents, double radius, double z, int side) {
  const double a = tangents.alpha + (side < 0 ? -tangents.beta : tangents.beta);
  return Vec3(radius * std::cos(a), radius * std::sin(a), z);
}

}  // namespace sarpd::geometry
