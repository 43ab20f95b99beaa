#pragma once

// How the tools get the lens distortion, one pass per DistortionMethod (internal to the render
// module). StereoArRenderer does what both methods share (the image upload and copy, where the
// tools are, the HUD, readback and present) and hands the drawing of the tools in each eye to a
// DistortionPass: VertexWarpPass (vertex_warp_pass.hpp) or MapCompositePass
// (map_composite_pass.hpp), each with its own per-eye GL objects and per-tool data.
//
// An abstract class rather than a std::variant: the method is chosen once per renderer and
// draw() runs once per eye and frame, so the virtual call costs nothing, while the renderer needs
// neither pass's internals nor a visit at each call site, and a further method is one more
// subclass.

#include <cstddef>
#include <span>
#include <vector>

#include <Eigen/Core>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/distortion_maps.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/render/gl_mesh.hpp>
#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/render_options.hpp>
#include <sarpd/render/tool_mesh.hpp>

#include "occluder_shader.hpp"
#include "tool_footprint.hpp"

namespace sarpd::render::detail {

/// At most this many tools. A tool's code is its index + 1: the map composite writes it into the
/// canvas alpha and looks up its opacity and outline flag in arrays of kMaxTools + 1
/// (composite.frag.glsl); the vertex warp keeps it in the low 4 bits of the stencil.
constexpr std::size_t kMaxTools = 15;

/// A tool part as both passes draw it: the mesh in its link's frame.
struct ToolPartGl {
  kinematics::PsmLink link;
  GlMesh mesh;
};

struct ToolGl {
  std::vector<ToolPartGl> parts;
};

/// One eye as the renderer holds it and a pass reads it (the renderer's own upload state is
/// not here). `output_fbo` is the display the pass draws into: it already holds the image.
struct PassEye {
  std::size_t index = 0;  ///< 0 left, 1 right
  camera::CameraModel camera;
  geometry::Pose T_eye_left = geometry::Pose::Identity();
  camera::PinholeCanvas canvas;  ///< the tools' rectangles are in its pixels
  /// glProjectionFromVisionIntrinsics of the canvas.
  Eigen::Matrix4f projection = Eigen::Matrix4f::Identity();
  GlTexture image;  ///< this frame's image, RGBA8, rows top-down
  GlTexture output;
  GlFramebuffer output_fbo;
};

/// One eye's frame as the renderer found it.
struct PassFrame {
  std::span<const ToolGl> tools;           ///< every tool added
  std::span<const ToolFrameInput> inputs;  ///< this frame's, indexed as `tools`
  /// Tools to draw in this eye: drawable (a finite pose, known, visible) with a rectangle that
  /// reaches a display pixel. Empty when display_rects is.
  std::span<const std::size_t> in_view;
  std::span<const Rect> canvas_rects;   ///< where in_view's tools are, merged, canvas pixels
  std::span<const Rect> display_rects;  ///< disjoint display rectangles that sample them
  bool outline = false;                 ///< a tool in view has its outline on
  /// What the left camera sees in front of the tools (setOccluderDepth); null: drawn on top.
  const OccluderGl* occluder = nullptr;
};

class DistortionPass {
 public:
  DistortionPass() = default;
  virtual ~DistortionPass() = default;
  DistortionPass(const DistortionPass&) = delete;
  DistortionPass& operator=(const DistortionPass&) = delete;
  DistortionPass(DistortionPass&&) = delete;
  DistortionPass& operator=(DistortionPass&&) = delete;

  /// Makes the pass's GL objects for one eye, once per eye in index order, after the
  /// renderer's: it may attach to `eye.output_fbo`, which must be complete afterwards. `maps`
  /// are the eye's distortion maps (display pixel -> canvas point).
  virtual void addEye(PassEye& eye, const camera::DistortionMaps& maps) = 0;

  /// Called for each tool the renderer adds (already validated as GlMeshes, tool index =
  /// the number of earlier calls), after every addEye. Throws and keeps nothing on failure.
  virtual void addTool(std::span<const ToolPartMesh> parts) = 0;

  /// Draws the tools in view into the eye's output; returns the display pixels of the tools'
  /// rectangles it worked in (FrameReport::composited_pixels).
  [[nodiscard]] virtual long long draw(const PassEye& eye, const PassFrame& frame) = 0;
};

}  // namespace sarpd::render::detail
