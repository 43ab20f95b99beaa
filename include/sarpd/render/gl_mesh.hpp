#pragma once

// A render::Mesh on the GPU: interleaved position/normal vertex buffer, index buffer, VAO.
// Same threading rule as every GL object (gl_context.hpp).

#include <utility>

#include <Eigen/Core>

#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/mesh.hpp>

namespace sarpd::render {

class GlMesh {
 public:
  /// Validates the mesh (Mesh::validate: sarpd::Error naming what is wrong, prefixed by `name`)
  /// and uploads it. An empty mesh is an error too.
  GlMesh(const Mesh& mesh, const std::string& name);

  /// Draws the triangles (attributes 0 = position, 1 = normal).
  void draw() const;
  /// Replaces positions and normals by those of `mesh`, which must have as many vertices (the
  /// indices stay; sarpd::Error otherwise). The bounds stay those of the first upload. The old
  /// storage is orphaned, so a draw still pending on it is not waited for.
  void updateVertices(const Mesh& mesh);
  /// Bounds of the positions in the mesh's frame.
  [[nodiscard]] const std::pair<Eigen::Vector3f, Eigen::Vector3f>& bounds() const {
    return bounds_;
  }

 private:
  GlVertexArray vao_;
  GlBuffer vertices_;
  GlBuffer indices_;
  int index_count_ = 0;
  std::size_t vertex_count_ = 0;
  std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds_;
};

}  // namespace sarpd::render
