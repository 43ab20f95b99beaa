// A fold of tissue over the board (tissue_fold.hpp).

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>
#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/tissue_fold.hpp>

namespace sarpd::sim {

namespace {

constexpr const char* kShape = "TissueFoldShape";

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw Error::inOptions(kShape, field, fmt::format("must be finite and > 0, got {}", value));
}

}  // namespace

void TissueFoldShape::validate() const {
  if (!std::isfinite(centre_x_m))
    throw Error::inOptions(kShape, "centre_x_m", fmt::format("must be finite, got {}", centre_x_m));
  if (!std::isfinite(centre_y_m))
    throw Error::inOptions(kShape, "centre_y_m", fmt::format("must be finite, got {}", centre_y_m));
  requirePositive(width_m, "width_m");
  requirePositive(length_m, "length_m");
  requirePositive(height_m, "height_m");
  if (!std::isfinite(yaw_rad))
    throw Error::inOptions(kShape, "yaw_rad", fmt::format("must be finite, got {}", yaw_rad));
  if (segments < 2 || segments > 512)
    throw Error::inOptions(kShape, "segments", fmt::format("must be 2 to 512, got {}", segments));
}

render::Mesh tissueFoldMesh(const TissueFoldShape& shape) {
  shape.validate();
  // A half period of a cosine across: z = h cos(pi x / w), 0 at x = +-w/2, the crest at x = 0.
  const double w = shape.width_m;
  const double h = shape.height_m;
  const auto hy = static_cast<float>(0.5 * shape.length_m);
  render::Mesh m;
  for (int i = 0; i <= shape.segments; ++i) {
    const double x = w * (static_cast<double>(i) / shape.segments - 0.5);
    const double z = h * std::cos(std::numbers::pi * x / w);
    const double dz_dx = -h * std::numbers::pi / w * std::sin(std::numbers::pi * x / w);
    const Eigen::Vector3f normal = Eigen::Vector3d(-dz_dx, 0.0, 1.0).normalized().cast<float>();
    for (const float y : {-hy, hy}) {
      m.positions.emplace_back(static_cast<float>(x), y, static_cast<float>(z));
      m.normals.push_back(normal);
    }
  }
  for (int i = 0; i < shape.segments; ++i) {
    const auto a = static_cast<std::uint32_t>(2 * i);
    m.indices.insert(m.indices.end(), {a, a + 2, a + 3, a, a + 3, a + 1});
  }
  return m;
}

geometry::Pose boardFromFold(const TissueFoldShape& shape) {
  shape.validate();
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() = Eigen::AngleAxisd(shape.yaw_rad, geometry::Vec3::UnitZ()).toRotationMatrix();
  T.translation() = geometry::Vec3(shape.centre_x_m, shape.centre_y_m, 0.0);
  return T;
}

}  // namespace sarpd::sim
