#pragma once

// Options of the stereo AR compositor and the per-tool inputs it takes each frame.

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>

namespace sarpd::render {

/// How the tools get the lens distortion (docs/render.md compares them).
enum class DistortionMethod : std::uint8_t {
  /// Each vertex projected through the camera's lens model in the vertex shader and the tools
  /// drawn straight into the display, depth-tested and blended over the image: no pinhole pass,
  /// no per-pixel map fetch, so llvmpipe shades only the tools' own pixels. Exact at the
  /// vertices; edges are straight between them, so meshes need edges short enough for the
  /// distortion's curvature (ToolMeshOptions tessellates the built-in tools so).
  kVertexWarp,
  /// The paper's: the tools rendered into a pinhole canvas, then a composite shader samples it
  /// through the distortion map (uploaded once as a texture) for every display pixel near the
  /// tools. Exact per pixel whatever the mesh.
  kMapComposite,
};

[[nodiscard]] std::string_view distortionMethodName(DistortionMethod method);

struct StereoArRendererOptions {
  DistortionMethod distortion = DistortionMethod::kVertexWarp;
  double near_m = 0.002;  ///< depth range of the pinhole pass (m)
  double far_m = 1.0;
  /// Margin of the pinhole canvas around the undistorted image (camera::pinholeCanvasCovering).
  int canvas_margin_px = 4;
  /// Resolution of the pinhole pass relative to the display (same field of view): 0.5 renders the
  /// tools at half resolution (a quarter of the pixels) and the composite upsamples them
  /// bilinearly. 1 keeps a canvas pixel about as large as a display pixel.
  double canvas_scale = 1.0;
  /// Extra pixels around each tool's projected bounding box before scissoring.
  int bbox_margin_px = 1;
  /// Block size of the table that maps a canvas rectangle to the display pixels that sample it.
  int block_px = 8;
  double outline_offset_px = 1.5;  ///< map composite: outline width, display pixels (about)
  /// Vertex warp: width of the outline along the silhouette, display pixels; up to 1 it is drawn
  /// as lines (cheaper on llvmpipe), wider as quads.
  double warp_outline_width_px = 1.0;
  double outline_dash_px = 4.0;  ///< dash length of the dotted outline, display pixels
  /// Vertex warp: the outline is drawn this much nearer than its edge, so it shows over the part
  /// it outlines but not through a part more than this in front.
  double outline_depth_bias_m = 0.001;
  Eigen::Vector3f outline_rgb{1.0F, 0.0F, 0.0F};  ///< the paper's red highlight
  float ambient = 0.25F;                          ///< Blinn-Phong terms
  float specular = 0.35F;
  float shininess = 24.0F;

  /// Throws sarpd::Error::inOptions naming the field.
  void validate() const;
};

/// What to draw of one tool this frame.
struct ToolFrameInput {
  kinematics::PsmFk fk;                                    ///< link poses in the PSM base (Psm::fk)
  geometry::Pose T_cam_base = geometry::Pose::Identity();  ///< hand-eye: left camera <- base
  float alpha = 0.5F;                                      ///< opacity in [0, 1] (clamped)
  Eigen::Vector3f colour_rgb{0.8F, 0.8F, 0.85F};           ///< linear RGB in [0, 1]
  bool outline = false;                                    ///< dotted red outline along the edge
  bool visible = true;
};

enum class ToolStatus : std::uint8_t {
  kDrawn,        ///< drawn in at least one eye
  kHidden,       ///< visible = false
  kOutOfView,    ///< in front of neither eye's pinhole canvas
  kInvalidPose,  ///< a NaN/infinite pose or alpha: skipped
  kUnknownTool,  ///< more inputs than tools added: skipped
};

[[nodiscard]] std::string_view toolStatusName(ToolStatus status);

}  // namespace sarpd::render
