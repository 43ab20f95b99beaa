#pragma once

// The dotted outline of the vertex warp (internal to the render module): a mesh's silhouette
// edges from a viewpoint, found on the CPU each frame, and drawn as thin screen-space quads
// through the same distorted projection as the tools (vertex_warp.hpp). The map composite draws
// its outline from the canvas mask instead (composite.frag.glsl); here there is no mask to sample,
// and a silhouette costs a few hundred small quads where a mask would cost a pass over the
// tools' rectangles.

#include <cstdint>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::render::detail {

/// A mesh's edges with the faces that share them (vertices merged by position, so hard edges
/// with duplicated vertices count as shared). Only the topology is kept: the positions are given
/// to silhouette(), so a mesh whose vertices move (the view-aligned shaft) keeps its edges.
/// One silhouette edge in the mesh's frame, with the third corner of its face turned towards the
/// eye: the side of the edge the part covers on screen.
struct SilhouetteEdge {
  Eigen::Vector3f a;
  Eigen::Vector3f b;
  Eigen::Vector3f inside;
};

class SilhouetteEdges {
 public:
  explicit SilhouetteEdges(const Mesh& mesh);

  /// Appends the edges (end points in the mesh's frame) on the silhouette of the mesh with these
  /// positions (indexed as the constructor's mesh) seen from `eye` (the viewpoint in the mesh's
  /// frame): edges between a face turned towards the eye and one turned away, and border edges
  /// (one face) of a face turned towards it.
  void silhouette(std::span<const Eigen::Vector3f> positions, const Eigen::Vector3f& eye,
                  std::vector<SilhouetteEdge>& out) const;

  [[nodiscard]] std::size_t edgeCount() const { return edges_.size(); }

 private:
  struct Edge {
    std::uint32_t a = 0;  ///< vertex indices of the mesh
    std::uint32_t b = 0;
    std::uint32_t first_face = 0;  ///< into edge_faces_
    std::uint32_t face_count = 0;
  };
  std::vector<std::uint32_t> faces_;  ///< 3 mesh vertex indices per face
  std::vector<std::uint32_t> edge_faces_;
  std::vector<Edge> edges_;
};

/// One outline vertex: display pixel (OpenCV convention: centres at integers) and camera depth.
struct OutlineVertex {
  float u = 0.0F;
  float v = 0.0F;
  float z_m = 0.0F;
};

struct OutlineCamera {
  const camera::CameraModel* camera = nullptr;
  double r_max = 1.0;   ///< warpClampRadius
  double near_m = 0.0;  ///< points nearer than this are skipped
};

/// Appends, per edge (in the mesh's frame, T_cam_link to the camera), the segment between the
/// warped projections of its ends, moved outward (away from `inside`) by half the width plus a
/// quarter pixel so that it lies just outside the part's pixels: as a line (two vertices, for
/// GL_LINES) when width_px <= 1, else as two triangles width_px wide, extended by half the width
/// at both ends so that consecutive segments join. Edges with an end nearer than near_m, and
/// edges wholly beyond one side of the image, are left out.
void appendOutlineSegments(const std::vector<SilhouetteEdge>& edges_link,
                           const geometry::Pose& T_cam_link, const OutlineCamera& camera,
                           double width_px, std::vector<OutlineVertex>& out);

}  // namespace sarpd::render::detail
