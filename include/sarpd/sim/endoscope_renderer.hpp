#pragma once

// The simulated stereo endoscope: renders what the real camera would give for a scene state, with
// the TRUE camera and hand-eye, then lens distortion, blur, vignetting and noise, plus each tool's
// visible silhouette (ground truth for the prediction IoU, docs/metrics.md).
//
// Pipeline per eye: draw the scene into an ideal pinhole canvas covering the camera
// (camera::pinholeCanvasCovering) with a depth test, writing colour and a tool id; read both back;
// distort with the camera's maps (camera::applyDistortionMaps: linear for colour, nearest for the
// ids); blur, vignette, add noise.
//
// The look is deliberately not the tracker's or the AR display's (render/shaders/tool.frag.glsl):
// a point light at the endoscope tip with distance falloff, Blinn-Phong metal with a dark shaft,
// a procedural tissue background.
//
// THREADING: needs a current render::GlContext on the calling thread, from construction to
// destruction (like render::StereoArRenderer). render() binds its own framebuffers and restores
// the caller's draw framebuffer binding afterwards.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/sim/scene_state.hpp>

namespace sarpd::sim {

/// How the simulated endoscope image looks. Colours are RGB in [0, 1], written to the 8-bit
/// image as they are (no gamma).
struct EndoscopeLookOptions {
  // Light: a point light at the endoscope tip (between the two lenses).
  double light_intensity = 1.25;     ///< at distance 0
  double light_falloff_m = 0.14;     ///< distance at which the light has fallen to half
  double light_cone_exponent = 3.0;  ///< k in cos(angle off the axis)^k; 0: even all round
  double ambient = 0.12;             ///< fraction of the albedo lit without the light
  /// The light's colour as the white-balanced camera sees it (world_look.hpp's
  /// blackBodyColour), multiplying all the lighting, ambient and highlights included.
  Eigen::Vector3f light_colour{1.0F, 1.0F, 1.0F};
  // Tools: specular metal.
  Eigen::Vector3f shaft_colour{0.16F, 0.16F, 0.17F};  ///< the dark grey shaft tube
  Eigen::Vector3f metal_colour{0.55F, 0.56F, 0.58F};  ///< clevis and jaws (and any other part)
  double metal_specular = 0.9;                        ///< highlight strength
  double metal_shininess = 48.0;                      ///< Blinn-Phong exponent
  double shaft_specular = 0.5;
  double shaft_shininess = 12.0;
  // Scene.
  Eigen::Vector3f board_colour{0.72F, 0.70F, 0.62F};  ///< pale rubber board
  Eigen::Vector3f peg_colour{0.85F, 0.85F, 0.80F};
  Eigen::Vector3f ring_colour{0.15F, 0.55F, 0.20F};  ///< green rings
  double scene_specular = 0.15;
  double scene_shininess = 16.0;
  // Tissue background: a plane under the board, textured once from `seed`.
  Eigen::Vector3f tissue_colour{0.72F, 0.30F, 0.28F};  ///< pinkish red, the mean of the texture
  Eigen::Vector3f vein_colour{0.42F, 0.10F, 0.16F};
  double tissue_depth_m = 0.012;     ///< how far below the board's top face the tissue lies
  double tissue_size_m = 0.30;       ///< side of the square tissue plane, centred under the board
  int tissue_texture_px = 1024;      ///< texture side
  int tissue_veins = 40;             ///< number of vessels drawn
  double tissue_mottle = 0.35;       ///< the texture's brightness variation, +- this fraction
  double tissue_pale_patches = 1.0;  ///< how strongly paler, yellower patches show (0: none)
  double tissue_specular = 0.35;     ///< wet tissue: broad, faint highlights
  double tissue_shininess = 10.0;
  // Camera effects (image_effects.hpp), in this order after distortion.
  double blur_sigma_px = 0.8;
  double vignetting = 0.45;  ///< corner darkening, 0..1
  double noise_sigma = 3.0;  ///< grey levels
  std::uint64_t seed = 1;    ///< tissue texture and noise
  // Rendering.
  double near_m = 0.003;
  double far_m = 2.0;
  int canvas_margin_px = 2;  ///< camera::pinholeCanvasCovering

  /// Throws sarpd::Error::inOptions("EndoscopeLookOptions", field, ...).
  void validate() const;
};

/// What happened to each tool in a frame (per-frame problems are values, not exceptions).
enum class ToolRenderStatus {
  kDrawn,        ///< drawn (its mask may still be empty: out of view or hidden)
  kNotVisible,   ///< ToolSceneState::visible was false
  kInvalidPose,  ///< a non-finite pose (T_cam_base or a link): skipped, empty mask
};

/// What EndoscopeRenderer::render reads back and finishes. Each output costs a readback and a
/// remap per eye (the images also blur, vignetting and noise), so a caller that needs only one of
/// them says so: sarpd_sim publishes images and never the silhouettes; the prediction IoU's
/// camera needs the silhouettes and never the image.
enum class EndoscopeOutputs {
  kImagesAndSilhouettes,
  kImages,       ///< SimFrame::tool_masks_left and tool_masks_right stay empty
  kSilhouettes,  ///< SimFrame::left and right stay empty
};

struct SimFrame {
  std::uint64_t frame_index = 0;
  cv::Mat left;                               ///< CV_8UC3 BGR, the left camera's distorted image
  cv::Mat right;                              ///< empty for a mono camera
  std::vector<cv::Mat> tool_masks_left;       ///< CV_8UC1, 0 or 255, distorted, one per tool
  std::vector<cv::Mat> tool_masks_right;      ///< empty for a mono camera
  std::vector<ToolRenderStatus> tool_status;  ///< one per tool
};

class EndoscopeRenderer {
 public:
  /// A stereo endoscope. `tools[i]` are the parts of tool i (render::buildToolMeshes); a part's
  /// mesh must not be empty. Throws sarpd::Error for an invalid rig, options or mesh (the message
  /// names the tool and part). Needs a current GL context.
  EndoscopeRenderer(const camera::StereoRig& true_rig,
                    const std::vector<std::vector<render::ToolPartMesh>>& tools,
                    const SceneMeshes& scene, const EndoscopeLookOptions& look = {});
  /// A mono camera: SimFrame::right and tool_masks_right stay empty.
  EndoscopeRenderer(const camera::CameraModel& true_camera,
                    const std::vector<std::vector<render::ToolPartMesh>>& tools,
                    const SceneMeshes& scene, const EndoscopeLookOptions& look = {});
  ~EndoscopeRenderer();
  EndoscopeRenderer(EndoscopeRenderer&&) noexcept;
  EndoscopeRenderer& operator=(EndoscopeRenderer&&) noexcept;
  EndoscopeRenderer(const EndoscopeRenderer&) = delete;
  EndoscopeRenderer& operator=(const EndoscopeRenderer&) = delete;

  /// Renders both eyes. A scene with fewer tool states than tools leaves the missing tools out
  /// (kNotVisible); extra tool states are ignored. Never throws for per-frame content (NaN poses
  /// are skipped and reported in tool_status). What is left out of `outputs` stays empty; what
  /// is in it is the same whatever else is.
  [[nodiscard]] SimFrame render(const SceneState& scene,
                                EndoscopeOutputs outputs = EndoscopeOutputs::kImagesAndSilhouettes);
  /// Motion blur: the image a sensor integrates over its exposure, the mean of the renders of
  /// `exposure` (the scene at instants spread evenly over the exposure, in time order), finished
  /// once (distortion, blur, vignetting, noise). The silhouettes and tool_status are the middle
  /// instant's. One instant is render(). Throws sarpd::Error for none.
  [[nodiscard]] SimFrame renderExposure(
      const std::vector<SceneState>& exposure,
      EndoscopeOutputs outputs = EndoscopeOutputs::kImagesAndSilhouettes);

  [[nodiscard]] std::size_t toolCount() const;
  [[nodiscard]] bool stereo() const;
  [[nodiscard]] const EndoscopeLookOptions& look() const;
  /// The procedural tissue texture (CV_8UC3 BGR), as generated from look().seed.
  [[nodiscard]] const cv::Mat& tissueTexture() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

/// The tissue texture alone: pinkish-red fractal noise with branching vessels, from a seed
/// (CV_8UC3 BGR, size x size). Deterministic per seed. With no veins, no pale patches and a
/// faint mottle it is a lab bench's plain surface (world_look.hpp).
[[nodiscard]] cv::Mat makeTissueTexture(const EndoscopeLookOptions& look);

}  // namespace sarpd::sim
