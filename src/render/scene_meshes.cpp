#include <cmath>
#include <numbers>
#include <string_view>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/render/scene_meshes.hpp>

namespace sarpd::render {

namespace {

void requirePositive(std::string_view type, std::string_view field, double value) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw Error::inOptions(type, field, fmt::format("{} must be positive", value));
  }
}

void requireSegments(std::string_view type, std::string_view field, int segments, int at_least) {
  if (segments < at_least || segments > 4096) {
    throw Error::inOptions(type, field, fmt::format("{} is not in {}..4096", segments, at_least));
  }
}

// Offset of grid line i of n, spaced by `spacing` and centred on 0.
double gridOffset(int i, int n, double spacing) {
  return (static_cast<double>(i) - 0.5 * static_cast<double>(n - 1)) * spacing;
}

}  // namespace

void PegBoardOptions::validate() const {
  constexpr std::string_view kType = "PegBoardOptions";
  requirePositive(kType, "width", width);
  requirePositive(kType, "depth", depth);
  requirePositive(kType, "thickness", thickness);
  requirePositive(kType, "peg_radius", peg_radius);
  requirePositive(kType, "peg_height", peg_height);
  requirePositive(kType, "peg_spacing", peg_spacing);
  if (pegs_x < 1) throw Error::inOptions(kType, "pegs_x", fmt::format("{} is not >= 1", pegs_x));
  if (pegs_y < 1) throw Error::inOptions(kType, "pegs_y", fmt::format("{} is not >= 1", pegs_y));
  if (peg_spacing <= 2.0 * peg_radius) {
    throw Error::inOptions(
        kType, "peg_spacing",
        fmt::format("{} m leaves no room between pegs of radius {} m", peg_spacing, peg_radius));
  }
  const double span_x = (pegs_x - 1) * peg_spacing + 2.0 * peg_radius;
  const double span_y = (pegs_y - 1) * peg_spacing + 2.0 * peg_radius;
  if (span_x > width) {
    throw Error::inOptions(
        kType, "pegs_x",
        fmt::format("{} pegs span {} m, more than the width {} m", pegs_x, span_x, width));
  }
  if (span_y > depth) {
    throw Error::inOptions(
        kType, "pegs_y",
        fmt::format("{} pegs span {} m, more than the depth {} m", pegs_y, span_y, depth));
  }
}

Mesh pegBoardMesh(const PegBoardOptions& options) {
  options.validate();
  const Eigen::Vector3d half(0.5 * options.width, 0.5 * options.depth, 0.0);
  return boxMesh(-half - Eigen::Vector3d(0, 0, options.thickness), half);
}

std::vector<Eigen::Vector3d> pegPositions(const PegBoardOptions& options) {
  options.validate();
  std::vector<Eigen::Vector3d> out;
  out.reserve(static_cast<std::size_t>(options.pegs_x * options.pegs_y));
  for (int j = 0; j < options.pegs_y; ++j) {
    for (int i = 0; i < options.pegs_x; ++i) {
      out.emplace_back(gridOffset(i, options.pegs_x, options.peg_spacing),
                       gridOffset(j, options.pegs_y, options.peg_spacing), 0.0);
    }
  }
  return out;
}

Mesh pegMesh(double radius, double height, int segments) {
  requirePositive("pegMesh", "radius", radius);
  requirePositive("pegMesh", "height", height);
  requireSegments("pegMesh", "segments", segments, 3);
  return cylinderMesh(radius, 0.0, height, segments);
}

Mesh ringMesh(double major_radius, double minor_radius, int major_segments, int minor_segments) {
  requirePositive("ringMesh", "major_radius", major_radius);
  requirePositive("ringMesh", "minor_radius", minor_radius);
  if (minor_radius >= major_radius) {
    throw Error::inOptions(
        "ringMesh", "minor_radius",
        fmt::format("{} must be less than major_radius {}", minor_radius, major_radius));
  }
  requireSegments("ringMesh", "major_segments", major_segments, 3);
  requireSegments("ringMesh", "minor_segments", minor_segments, 3);
  Mesh m;
  const auto nu = static_cast<std::uint32_t>(major_segments);
  const auto nv = static_cast<std::uint32_t>(minor_segments);
  // Vertex (u, v): u around z, v around the tube; angle 0 of v points away from the axis.
  for (std::uint32_t u = 0; u < nu; ++u) {
    const double a = 2.0 * std::numbers::pi * u / nu;
    const Eigen::Vector3d radial(std::cos(a), std::sin(a), 0.0);
    for (std::uint32_t v = 0; v < nv; ++v) {
      const double b = 2.0 * std::numbers::pi * v / nv;
      const Eigen::Vector3d n = std::cos(b) * radial + std::sin(b) * Eigen::Vector3d::UnitZ();
      m.positions.push_back((major_radius * radial + minor_radius * n).cast<float>());
      m.normals.push_back(n.cast<float>());
    }
  }
  const auto at = [&](std::uint32_t u, std::uint32_t v) { return (u % nu) * nv + v % nv; };
  for (std::uint32_t u = 0; u < nu; ++u) {
    for (std::uint32_t v = 0; v < nv; ++v) {
      // d/du runs counter-clockwise about z, d/dv up over the outside: (du x dv) points outward.
      m.indices.insert(m.indices.end(), {at(u, v), at(u + 1, v), at(u + 1, v + 1)});
      m.indices.insert(m.indices.end(), {at(u, v), at(u + 1, v + 1), at(u, v + 1)});
    }
  }
  return m;
}

}  // namespace sarpd::render
