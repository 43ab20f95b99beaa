#pragma once

// The vertex warp's shaft (internal to the render module). A shaft is a cylinder, so it may be
// turned about its own axis without changing what is drawn; the vertex warp uses that to remake
// its cross-section for each eye and frame with two vertices exactly on the silhouette (the
// tangent points seen from the eye), a fan of front facets between them and a few back ones
// (culled). The silhouette is then exact whatever the view, with fewer facets than a uniform
// polygon needs for a sub-pixel silhouette (the thin facets at a uniform 24-gon's sides were
// the largest cost of the tool pass on llvmpipe; docs/render.md has the figures).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include <sarpd/geometry/types.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::render::detail {

class ViewAlignedCylinder {
 public:
  /// A capped cylinder about z of `radius`, with a ring at every z of z_rings (increasing, at
  /// least two); front_segments facets between the silhouettes, back_segments behind.
  ViewAlignedCylinder(double radius, std::vector<double> z_rings, int front_segments = 6,
                      int back_segments = 6);

  /// The mesh seen from `eye` (in the cylinder's frame). Every call gives the same vertex count
  /// and indices; positions and normals follow the eye.
  [[nodiscard]] Mesh meshFor(const Eigen::Vector3d& eye) const;

  /// The mesh for the eye T_eye_cyl looks from, cut where its points would come nearer than
  /// min_depth (rings beyond the cut are moved onto it, so the vertex count stays): the vertex
  /// warp cannot draw what crosses the near plane (its clip coordinates are not linear in the
  /// point). nullopt when nothing of the cylinder is that far in front of the eye.
  [[nodiscard]] std::optional<Mesh> meshFor(const geometry::Pose& T_eye_cyl,
                                            double min_depth) const;

 private:
  [[nodiscard]] Mesh build(const Eigen::Vector3d& eye, const std::vector<double>& z_rings) const;

  double radius_;
  std::vector<double> z_rings_;
  int front_segments_;
  int back_segments_;
};

}  // namespace sarpd::render::detail
