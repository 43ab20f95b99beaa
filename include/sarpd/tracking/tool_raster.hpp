#pragma once

// The tracker's template images (docs/architecture.md, tracking step 1): a tool drawn at (joints,
// hand-eye) through the camera's own lens model, on the CPU. Each vertex goes through
// camera::project (so the picture has the image's barrel distortion, as the display's vertex warp
// does), triangles are filled with a z-buffer and Gouraud-shaded by a headlight.
//
// Why the CPU and not GL: the templates are small (the tool's bounding box at the working size),
// a few thousand triangles, and they are needed on the tracker's worker threads. A GL context
// belongs to one thread and on this project's 2-core machine llvmpipe's threads are the same
// cores the display draws with; filling ~2k small triangles here costs well under a millisecond
// (bench: `sarpd bench track`), with no context, no readback and the exact same lens model as the
// measurement function of the EKF.

#include <cstdint>
#include <span>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/render/tool_mesh.hpp>

namespace sarpd::tracking {

struct ToolRasterOptions {
  /// Triangles with a vertex nearer than this (m) are left out: a projection through the lens
  /// model is only right in front of the camera.
  double near_m = 0.003;
  /// Grey level of a surface facing the camera and of one seen edge-on; the background is 0.
  double lit_level = 230.0;
  double grazing_level = 40.0;
  /// Throws sarpd::Error::inOptions("ToolRasterOptions", field, ...).
  void validate() const;
};

/// A tool drawn into the rectangle it covers.
struct ToolRaster {
  cv::Rect roi;   ///< in the image; empty when nothing of the tool is in view
  cv::Mat shade;  ///< CV_8UC1, roi.size(): grey level, 0 where the tool is not
  cv::Mat part;   ///< CV_8UC1, roi.size(): 1 + index of the part seen there, 0 for none
  cv::Mat depth;  ///< CV_32FC1, roi.size(): depth (m) of what is seen, +inf for nothing

  /// Whether a point at depth z_m that projects to pixel uv (image pixels) is seen: in the roi
  /// and not behind the drawn surface there by more than tolerance_m.
  [[nodiscard]] bool visible(const geometry::Vec2& uv, double z_m, double tolerance_m) const;
};

/// The meshes of one tool, kept in their link frames, and the rasteriser that draws them.
class ToolRasterizer {
 public:
  /// Throws sarpd::Error for no parts, an invalid mesh or more than 254 parts.
  explicit ToolRasterizer(std::vector<render::ToolPartMesh> parts, ToolRasterOptions options = {});

  /// The tool with its links at `fk`, seen through `camera` from T_cam_base. The rectangle is
  /// the tool's projected bounding box grown by margin_px, clipped to the image and, when `clip`
  /// is not empty, to it (the tracker needs the wrist, not the whole shaft).
  [[nodiscard]] ToolRaster draw(const camera::CameraModel& camera, const geometry::Pose& T_cam_base,
                                const kinematics::PsmFk& fk, int margin_px = 2,
                                cv::Rect clip = {}) const;

  /// The same with the camera's monotoneRadius(camera.D) given: a search draws hundreds of
  /// hypotheses through one camera, and the radius takes thousands of steps to find.
  [[nodiscard]] ToolRaster draw(const camera::CameraModel& camera, double monotone_radius,
                                const geometry::Pose& T_cam_base, const kinematics::PsmFk& fk,
                                int margin_px, cv::Rect clip = {}) const;

  [[nodiscard]] std::span<const render::ToolPartMesh> parts() const { return parts_; }

 private:
  std::vector<render::ToolPartMesh> parts_;
  ToolRasterOptions options_;
};

/// The largest normalised radius below which the lens model's radial map r -> r * radial(r) still
/// grows (beyond it the polynomial folds back and a projection is meaningless), at most r_cap.
[[nodiscard]] double monotoneRadius(const camera::Distortion& D, double r_cap = 4.0);

}  // namespace sarpd::tracking
