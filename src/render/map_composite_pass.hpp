#pragma once

// DistortionMethod::kMapComposite, the paper's (§II-B), as a DistortionPass (internal to the
// render module): the tools rendered into a pinhole canvas with a margin wide enough for the
// barrel distortion, then a composite shader (composite.frag.glsl) samples the canvas through
// the eye's distortion map, uploaded once as a texture, for each display pixel near the tools.
// Exact per pixel whatever the mesh; docs/render.md has the details and the figures.

#include <span>
#include <vector>

#include <sarpd/render/gl_objects.hpp>
#include <sarpd/render/render_options.hpp>

#include "distortion_pass.hpp"
#include "tool_footprint.hpp"

namespace sarpd::render::detail {

class MapCompositePass final : public DistortionPass {
 public:
  /// Builds the programs; needs a current context (as every GL call here).
  explicit MapCompositePass(const StereoArRendererOptions& options);

  /// The eye's distortion map texture and its pinhole canvas target.
  void addEye(PassEye& eye, const camera::DistortionMaps& maps) override;
  /// Nothing of its own: the pinhole pass draws the shared meshes as they are.
  void addTool(std::span<const ToolPartMesh> parts) override;
  /// The pinhole pass into the canvas, then the composite into the display.
  [[nodiscard]] long long draw(const PassEye& eye, const PassFrame& frame) override;

 private:
  /// The composite's own state of one eye.
  struct Eye {
    /// RGBA8: the offset (map - display pixel) in 16-bit fixed point, see encodeMap.
    GlTexture map;
    float map_scale = 1.0F;   ///< fixed-point units per pixel
    float map_offset = 0.0F;  ///< fixed-point code of a zero offset
    /// The lit tool colour (rgb) and the tool's code (a, see kMaxTools): one target instead
    /// of colour + mask, which halves what the pinhole pass writes and the composite fetches.
    GlTexture canvas_colour;
    GlRenderbuffer canvas_depth;
    GlFramebuffer canvas_fbo;
    std::vector<Rect> dirty;  ///< canvas rectangles drawn by the last frame
  };

  /// The maps as one RGBA8 texture of offsets: llvmpipe fetches RGBA8 several times faster than
  /// RG32F (docs/render.md).
  static void encodeMap(const camera::DistortionMaps& maps, Eye& eye);
  void drawFullscreen() const;

  StereoArRendererOptions options_;
  GlVertexArray empty_vao_;
  GlProgram tool_program_;
  GlProgram tool_occluded_program_;  ///< with the occluder test (occluder_shader.hpp)
  GlProgram composite_program_;
  std::vector<Eye> eyes_;
};

}  // namespace sarpd::render::detail
