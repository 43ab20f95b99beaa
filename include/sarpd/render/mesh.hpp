#pragma once

// Triangle meshes on the CPU: the value type the renderer uploads and the tracker shares, plus the
// closed primitives (cylinder, box, prism) the tool and scene models are built from. No GL here.

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include <sarpd/geometry/types.hpp>

namespace sarpd::render {

/// Triangle mesh on the CPU, float for upload; counter-clockwise front faces, unit normals.
struct Mesh {
  std::vector<Eigen::Vector3f> positions;  ///< metres, in the frame named by whoever owns it
  std::vector<Eigen::Vector3f> normals;    ///< one per position
  std::vector<std::uint32_t> indices;      ///< 3 per triangle

  [[nodiscard]] bool empty() const { return indices.empty(); }
  [[nodiscard]] std::size_t triangleCount() const { return indices.size() / 3; }
  /// sarpd::Error naming what is wrong: sizes, an index out of range, a non-finite position, a
  /// normal that is not of unit length.
  void validate() const;
};

/// The mesh with positions p_out = T_out_in * p_in and normals rotated alike.
[[nodiscard]] Mesh transformed(const Mesh& mesh, const geometry::Pose& T_out_in);
/// Appends `other`'s vertices and triangles (indices shifted) to `into`.
void append(Mesh& into, const Mesh& other);
/// Axis-aligned bounds (min, max) of the positions; both zero for a mesh without positions.
[[nodiscard]] std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds(const Mesh& mesh);

/// Volume enclosed by a closed mesh (divergence theorem, sum of signed tetrahedra to the origin):
/// positive when the triangles wind counter-clockwise seen from outside.
[[nodiscard]] double signedVolume(const Mesh& mesh);
/// True when the surface is closed and consistently wound: after merging vertices at equal
/// positions (hard edges duplicate vertices for their normals), every directed edge a->b occurs
/// exactly once and so does b->a.
[[nodiscard]] bool isClosed(const Mesh& mesh);

/// A convex profile point in the xy plane with its outward unit normal (for smooth sides).
struct ProfilePoint {
  Eigen::Vector2d p;
  Eigen::Vector2d n;
};

/// Closed prism along z from z_begin to z_end over a convex profile given counter-clockwise in xy:
/// sides shaded with the profile's normals, flat caps.
[[nodiscard]] Mesh prismMesh(std::span<const ProfilePoint> profile, double z_begin, double z_end);
/// The same prism with a ring of side vertices at every z of `z_rings` (increasing, at least two):
/// the renderer's vertex warp bends a mesh only at its vertices (render_options.hpp), so long
/// sides need rings. Throws sarpd::Error for fewer than two rings or a decreasing z.
[[nodiscard]] Mesh prismMesh(std::span<const ProfilePoint> profile,
                             std::span<const double> z_rings);
/// Capped cylinder of `radius` about z from z_begin to z_end, `segments` around (a vertex at
/// angle 0, so segments divisible by 4 give exact axis-aligned bounds).
[[nodiscard]] Mesh cylinderMesh(double radius, double z_begin, double z_end, int segments);
/// The same with a ring of side vertices at every z of z_rings (increasing, at least two).
[[nodiscard]] Mesh cylinderMesh(double radius, std::span<const double> z_rings, int segments);
/// A flat rectangle in z = 0 centred on the origin, size_x by size_y, facing +z (counter-clockwise
/// seen from +z, normals +z): a plane of tissue, a flap. Open: one face, no back.
[[nodiscard]] Mesh rectangleMesh(double size_x, double size_y);
/// Axis-aligned box from min to max, flat faces.
[[nodiscard]] Mesh boxMesh(const Eigen::Vector3d& min, const Eigen::Vector3d& max);
/// Convex hexahedron with flat faces from its corners: c[0..3] one face (a quad loop), c[4..7] the
/// opposite face with c[4+i] joined to c[i]. Each face is wound outward whatever the input order.
/// segments > 1 cuts the four side faces into that many strips from the first face to the
/// opposite one (vertices for the renderer's vertex warp; sarpd::Error if segments < 1).
[[nodiscard]] Mesh hexahedronMesh(const std::array<Eigen::Vector3d, 8>& c, int segments = 1);

}  // namespace sarpd::render
