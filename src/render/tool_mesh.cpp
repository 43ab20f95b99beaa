#include <algorithm>
#include <cmath>
#include <numbers>
#include <variant>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/mesh_loader.hpp>
#include <sarpd/render/tool_mesh.hpp>

namespace sarpd::render {

namespace {

void requirePositive(std::string_view shape, std::string_view field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw Error::inOptions(shape, field, fmt::format("{} must be a positive length", value));
  }
}

// The prism generator extrudes along z; the clevis runs along x. This rotation takes the prism's
// (x, y, z) to the wrist-pitch frame's (y, z, x): a cyclic permutation, so windings survive.
geometry::Pose prismZToX() {
  geometry::Pose T = geometry::Pose::Identity();
  T.linear() << 0, 0, 1,  //
      1, 0, 0,            //
      0, 1, 0;
  return T;
}

Mesh partMesh(const kinematics::ToolPart& part, const ToolMeshOptions& options) {
  if (part.mesh) {
    const kinematics::MeshRef& ref = *part.mesh;
    return transformed(loadMesh(ref.path, ref.scale), ref.T_link_mesh);
  }
  return std::visit(
      [&](const auto& shape) -> Mesh {
        using Shape = std::decay_t<decltype(shape)>;
        if constexpr (std::is_same_v<Shape, kinematics::ShaftShape>) {
          return shaftMesh(shape, options.radial_segments, options.max_edge_m,
                           options.shaft_ring_growth);
        } else if constexpr (std::is_same_v<Shape, kinematics::ClevisShape>) {
          return clevisMesh(shape, options.radial_segments, options.max_edge_m);
        } else {
          return jawMesh(shape, options.max_edge_m);
        }
      },
      part.shape);
}

}  // namespace

void ToolMeshOptions::validate() const {
  if (radial_segments < 8 || radial_segments > 1024) {
    throw Error::inOptions("ToolMeshOptions", "radial_segments",
                           fmt::format("{} is not in 8..1024", radial_segments));
  }
  if (!(max_edge_m >= 1e-4 && max_edge_m <= 1.0)) {
    throw Error::inOptions("ToolMeshOptions", "max_edge_m",
                           fmt::format("{} m is not in [0.0001, 1]", max_edge_m));
  }
  if (!(shaft_ring_growth >= 1.0 && shaft_ring_growth <= 4.0)) {
    throw Error::inOptions("ToolMeshOptions", "shaft_ring_growth",
                           fmt::format("{} is not in [1, 4]", shaft_ring_growth));
  }
}

Mesh shaftMesh(const kinematics::ShaftShape& shape, int radial_segments) {
  requirePositive("ShaftShape", "radius", shape.radius);
  requirePositive("ShaftShape", "length", shape.length);
  return cylinderMesh(shape.radius, shape.distal_z - shape.length, shape.distal_z, radial_segments);
}

std::vector<double> shaftRings(const kinematics::ShaftShape& shape, double first_ring_m,
                               double ring_growth) {
  requirePositive("ShaftShape", "length", shape.length);
  requirePositive("shaftRings", "first_ring_m", first_ring_m);
  if (!(ring_growth >= 1.0 && std::isfinite(ring_growth)))
    throw Error::inOptions("shaftRings", "ring_growth", fmt::format("{} is not >= 1", ring_growth));
  std::vector<double> from_tip{0.0};
  // Stop when the next ring would leave less than half a spacing before the proximal end.
  for (double step = first_ring_m, s = step;
       s < shape.length - 0.5 * step && from_tip.size() < 10000; step *= ring_growth, s += step) {
    from_tip.push_back(s);
  }
  from_tip.push_back(shape.length);
  std::vector<double> z;
  for (auto it = from_tip.rbegin(); it != from_tip.rend(); ++it)
    z.push_back(shape.distal_z - *it);
  return z;
}

Mesh shaftMesh(const kinematics::ShaftShape& shape, int radial_segments, double first_ring_m,
               double ring_growth) {
  requirePositive("ShaftShape", "radius", shape.radius);
  return cylinderMesh(shape.radius, shaftRings(shape, first_ring_m, ring_growth), radial_segments);
}

double clevisEdgeRadius(const kinematics::ClevisShape& shape) {
  // A quarter of the smaller width rounds the block visibly without turning it into a cylinder,
  // and leaves flat faces for the tracker's logo templates.
  return 0.25 * std::min(shape.width_yaw, shape.width_pitch);
}

namespace {
/// Cuts of a length into pieces at most `spacing` long (spacing <= 0: one piece).
int piecesFor(double length, double spacing) {
  return spacing > 0.0 ? std::max(1, static_cast<int>(std::ceil(length / spacing - 1e-9))) : 1;
}
}  // namespace

Mesh clevisMesh(const kinematics::ClevisShape& shape, int radial_segments, double ring_spacing_m) {
  requirePositive("ClevisShape", "width_yaw", shape.width_yaw);
  requirePositive("ClevisShape", "width_pitch", shape.width_pitch);
  requirePositive("ClevisShape", "x_end - x_begin", shape.x_end - shape.x_begin);
  // Profile in the prism's xy plane = the wrist-pitch frame's (y, z): a rounded rectangle,
  // counter-clockwise, each quarter arc from its start to its end angle (both on the arc, so the
  // flat faces and the bounds are exact).
  const double r = clevisEdgeRadius(shape);
  const double hy = 0.5 * shape.width_yaw - r;
  const double hz = 0.5 * shape.width_pitch - r;
  const int arc_segments = std::max(2, radial_segments / 4);
  const std::array<Eigen::Vector2d, 4> centres = {Eigen::Vector2d(hy, hz), Eigen::Vector2d(-hy, hz),
                                                  Eigen::Vector2d(-hy, -hz),
                                                  Eigen::Vector2d(hy, -hz)};
  std::vector<ProfilePoint> profile;
  for (std::size_t q = 0; q < 4; ++q) {
    for (int k = 0; k <= arc_segments; ++k) {
      const double a =
          std::numbers::pi / 2.0 * (static_cast<double>(q) + static_cast<double>(k) / arc_segments);
      const Eigen::Vector2d n(std::cos(a), std::sin(a));
      profile.push_back({centres[q] + r * n, n});
    }
  }
  const int pieces = piecesFor(shape.x_end - shape.x_begin, ring_spacing_m);
  std::vector<double> rings;
  for (int k = 0; k <= pieces; ++k)
    rings.push_back(shape.x_begin + (shape.x_end - shape.x_begin) * k / pieces);
  return transformed(prismMesh(profile, rings), prismZToX());
}

Mesh jawMesh(const kinematics::JawShape& shape, double ring_spacing_m) {
  requirePositive("JawShape", "length", shape.length);
  requirePositive("JawShape", "base_width", shape.base_width);
  requirePositive("JawShape", "tip_width", shape.tip_width);
  requirePositive("JawShape", "thickness", shape.thickness);
  if (shape.side != 1.0 && shape.side != -1.0) {
    throw Error::inOptions("JawShape", "side", fmt::format("{} is not +1 or -1", shape.side));
  }
  const double y = shape.side * shape.thickness;
  const double b = 0.5 * shape.base_width;
  const double t = 0.5 * shape.tip_width;
  const double L = shape.length;
  // Base face (z = 0) and tip face (z = L), corners in the same order.
  return hexahedronMesh(
      {Eigen::Vector3d(-b, 0, 0), Eigen::Vector3d(b, 0, 0), Eigen::Vector3d(b, y, 0),
       Eigen::Vector3d(-b, y, 0), Eigen::Vector3d(-t, 0, L), Eigen::Vector3d(t, 0, L),
       Eigen::Vector3d(t, y, L), Eigen::Vector3d(-t, y, L)},
      piecesFor(L, ring_spacing_m));
}

std::vector<ToolPartMesh> buildToolMeshes(const kinematics::ToolGeometry& geometry,
                                          const ToolMeshOptions& options) {
  options.validate();
  std::vector<ToolPartMesh> parts;
  parts.reserve(geometry.parts.size());
  for (const kinematics::ToolPart& part : geometry.parts) {
    ToolPartMesh out{part.name, part.link, partMesh(part, options), std::nullopt};
    if (const auto* shaft = std::get_if<kinematics::ShaftShape>(&part.shape); shaft && !part.mesh) {
      out.cylinder = CylinderPart{
          shaft->radius, shaftRings(*shaft, options.max_edge_m, options.shaft_ring_growth)};
    }
    parts.push_back(std::move(out));
  }
  return parts;
}

}  // namespace sarpd::render
