#pragma once

// The stereo AR compositor (paper §II-B, docs/architecture.md): the predicted tools drawn,
// lens-distorted, over both endoscope images. Per eye and frame: the image (uploaded through pixel
// buffer objects) is copied into the eye's target; where the tools are is found as rectangles (each
// part's bounding box, in slices, projected into the pinhole canvas and mapped to the display);
// then the tools are drawn with the chosen DistortionMethod (render_options.hpp):
//  * kVertexWarp (default): each vertex distorted in the vertex shader, the tools depth-tested
//    and blended straight over the image, the dotted outline along their silhouettes;
//  * kMapComposite (the paper's): the tools rendered into a pinhole canvas, then a composite
//    shader samples it through the distortion maps (uploaded once as textures) near the tools.
// Each method is a pass of its own (src/render/distortion_pass.hpp); docs/render.md has the
// details and the measured frame rates.
//
// Needs a current GlContext on the calling thread (and that context must outlive the renderer).
// Per-frame problems are statuses (ToolStatus); configuration errors throw sarpd::Error.

#include <array>
#include <memory>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/render/render_options.hpp>
#include <sarpd/render/tool_mesh.hpp>

namespace sarpd::render {

enum class Eye : int { kLeft = 0, kRight = 1 };

/// How both eyes go into one image or window.
enum class OutputLayout : int { kLeftOnly = 0, kRightOnly = 1, kSideBySide = 2, kAnaglyph = 3 };

struct FrameReport {
  std::vector<ToolStatus> tools;  ///< one per ToolFrameInput given
  /// Display pixels inside the tools' display rectangles this frame (both eyes): where the map
  /// composite ran its shader, and where the vertex warp's tools can be.
  long long composited_pixels = 0;
};

/// What the left camera sees in front of the tools (issue 31's occluded overlay): a tool's point
/// that lies more than margin_m behind it is drawn with occluded_alpha of its opacity (its
/// outline stays), in both eyes (the right eye's points are looked up in the left camera).
struct OccluderDepth {
  /// CV_32FC1, the left image resampled to any size (camera::DepthMap's z_left_m): z (m, along
  /// the left camera's axis) of what is seen at each pixel, 0 (or not finite) where unknown.
  cv::Mat z_left_m;
  double margin_m = 0.003;
  double occluded_alpha = 0.25;  ///< in [0, 1]
};

class StereoArRenderer {
 public:
  /// A stereo endoscope: both images must have the calibration's size.
  explicit StereoArRenderer(const camera::StereoRig& rig,
                            const StereoArRendererOptions& options = {});
  /// A mono camera: one eye (the left).
  explicit StereoArRenderer(const camera::CameraModel& camera,
                            const StereoArRendererOptions& options = {});
  ~StereoArRenderer();
  StereoArRenderer(StereoArRenderer&&) noexcept;
  StereoArRenderer& operator=(StereoArRenderer&&) noexcept;
  StereoArRenderer(const StereoArRenderer&) = delete;
  StereoArRenderer& operator=(const StereoArRenderer&) = delete;

  [[nodiscard]] int eyeCount() const;
  [[nodiscard]] int width(Eye eye = Eye::kLeft) const;
  [[nodiscard]] int height(Eye eye = Eye::kLeft) const;

  /// Uploads a tool's parts (each validated: a bad mesh throws sarpd::Error naming the part);
  /// returns its index, the position of its ToolFrameInput in render(). At most 15 tools (each
  /// is a code: in the pinhole canvas's alpha, in the vertex warp's stencil); a 16th throws
  /// sarpd::Error.
  std::size_t addTool(std::span<const ToolPartMesh> parts);
  [[nodiscard]] std::size_t toolCount() const;

  /// The endoscope images (CV_8UC3 BGR, or CV_8UC1 grey from a mono camera), uploaded through
  /// PBOs. Throws sarpd::Error when one is empty, of another type, or not the calibration's size;
  /// `right` is ignored for a mono camera.
  void setImages(const cv::Mat& left, const cv::Mat& right = cv::Mat());

  /// The HUD image (premultiplied BGRA, hud.hpp's renderHud) drawn at the top-left corner of each
  /// eye from now on; an empty image removes it. Uploaded only here.
  void setHud(const cv::Mat& bgra_premultiplied);

  /// The depth the next renders test the tools against (uploaded here); an empty z_left_m draws
  /// them on top again. Throws sarpd::Error for a map that is not CV_32FC1 or has another aspect
  /// than the left image (by more than a pixel), or a margin or opacity out of range.
  void setOccluderDepth(const OccluderDepth& depth);

  /// Draws both eyes into their offscreen targets. No glFinish: call finish() to wait.
  FrameReport render(std::span<const ToolFrameInput> tools);

  /// Waits until the GPU has finished (for latency measurements).
  static void finish();

  /// One eye's last render as a CV_8UC3 BGR image (read as BGRA, the alpha dropped on the CPU).
  [[nodiscard]] cv::Mat readEye(Eye eye);
  /// Both eyes in one image: side by side (2W x H), anaglyph or one eye (W x H).
  [[nodiscard]] cv::Mat readLayout(OutputLayout layout);
  /// Draws the layout into framebuffer `fbo` (0: a window's) of the given size; flip_y for a
  /// window, whose rows run bottom-up. The caller swaps buffers.
  void present(OutputLayout layout, unsigned int fbo, int target_width, int target_height,
               bool flip_y);

  /// The GL texture (RGBA8, rows top-down) holding an eye's last render, for a context that
  /// shares objects with the renderer's (DisplayWindow).
  [[nodiscard]] unsigned int outputTexture(Eye eye) const;

  /// The pinhole canvas of an eye (for tests).
  [[nodiscard]] const camera::CameraModel& camera(Eye eye) const;
  [[nodiscard]] const camera::Intrinsics& canvasIntrinsics(Eye eye) const;
  [[nodiscard]] const Eigen::Matrix4f& canvasProjection(Eye eye) const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace sarpd::render
