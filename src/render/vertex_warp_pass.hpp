#pragma once

// DistortionMethod::kVertexWarp as a DistortionPass (internal to the render module): each vertex
// distorted in the vertex shader (tool_warp.vert.glsl, vertex_warp.hpp on the CPU) and the tools
// drawn straight into the eye's display, depth- and stencil-tested and blended over the image,
// then the dotted outline along their silhouettes (silhouette_edges.hpp). No pinhole pass and
// no per-pixel map fetch, so only the tools' own pixels are shaded; docs/render.md has the
// details and the figures.

#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <sarpd/render/gl_mesh.hpp>
#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/render_options.hpp>

#include "distortion_pass.hpp"
#include "silhouette_edges.hpp"
#include "view_aligned_cylinder.hpp"

namespace sarpd::render::detail {

class VertexWarpPass final : public DistortionPass {
 public:
  /// Builds the programs; needs a current context (as every GL call here).
  explicit VertexWarpPass(const StereoArRendererOptions& options);

  /// The eye's depth-stencil target, attached to its output, and its outline buffer.
  void addEye(PassEye& eye, const camera::DistortionMaps& maps) override;
  /// Per part: face culling, silhouette edges, and a shaft's view-aligned mesh per eye.
  void addTool(std::span<const ToolPartMesh> parts) override;
  /// The parts nearest first, each blended once per tool and pixel, then the outline.
  [[nodiscard]] long long draw(const PassEye& eye, const PassFrame& frame) override;

 private:
  /// The warp's own state of one eye.
  struct Eye {
    /// Attached to the eye's output. Not cleared per frame: see draw().
    GlRenderbuffer depth_stencil;
    double r_max = 1.0;  ///< warpClampRadius
    int frame = 0;       ///< this frame's slice of the depth range and stencil codes
    /// One outline buffer per eye, so that writing one eye's outline never waits for the
    /// other's to be drawn.
    GlVertexArray outline_vao;
    GlBuffer outline_vertices;
  };

  /// The warp's own data of a tool part (indexed as ToolGl::parts).
  struct Part {
    /// Closed and wound outward: its back faces are hidden, so they are culled (half the
    /// triangles to set up, and no second blend of the far side).
    bool cull = false;
    SilhouetteEdges edges;                   ///< for the outline
    std::vector<Eigen::Vector3f> positions;  ///< the mesh's, for the outline
    /// A CylinderPart: the cross-section remade per eye (view_aligned_cylinder.hpp) and drawn
    /// from one dynamic mesh per eye instead of the shared one.
    std::optional<ViewAlignedCylinder> cylinder;
    std::vector<GlMesh> eye_meshes;
  };

  /// tool_warp.vert.glsl's camera uniforms from the eye's vision camera model: the shader
  /// projects vision camera-frame points with the lens model itself (no GL projection matrix).
  void setWarpUniformsFromVisionCamera(const GlProgram& program, const PassEye& eye) const;

  StereoArRendererOptions options_;
  GlProgram warp_program_;
  GlProgram warp_occluded_program_;  ///< with the occluder test (occluder_shader.hpp)
  GlProgram outline_program_;
  std::vector<Eye> eyes_;
  std::vector<std::vector<Part>> tools_;
};

}  // namespace sarpd::render::detail
