#pragma once

// Tissue in front of the predicted tools (issue 31), on the console's side and from its own data
// only: the delayed stereo pair's depth (camera::StereoDepth), computed where the predicted tools
// will be drawn, against the predicted tools' own depth (tracking::ToolRasterizer, the lens
// model of the display). A predicted tool's pixel is behind tissue where the pair sees a surface
// more than a margin nearer than the tool. The delayed tools themselves are not tissue: the FK
// of the frame's joints says where they are, and near them (their pixels grown by a clearance)
// a depth that is not nearer than the delayed tool by the margin is taken out.
//
// The renderer gets the depth (StereoArRenderer::setOccluderDepth) and fades what is behind it;
// the HUD and the DisplayRecord get each tool's judged share. docs/tissue.md has the method,
// the parameters' reasons and what was measured.

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include <opencv2/core.hpp>

#include <sarpd/camera/stereo_depth.hpp>
#include <sarpd/camera/stereo_rig.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm_frames.hpp>
#include <sarpd/render/tool_mesh.hpp>
#include <sarpd/tracking/tool_raster.hpp>

namespace sarpd::console {

struct TissueOcclusionOptions {
  bool enabled = false;  ///< off: the tools are drawn on top, as the paper's display does
  camera::StereoDepthOptions depth;
  /// A surface nearer than the tool by more than this is in front of it: a few times the depth's
  /// error at 10 cm (docs/tissue.md).
  double margin_m = 0.004;
  double occluded_alpha = 0.25;  ///< the share of a tool's opacity kept behind tissue
  int roi_margin_px = 12;        ///< around the predicted tools, image pixels
  /// Near the delayed tools (their pixels grown by this, image pixels), a depth not nearer than
  /// the delayed tool is the tool's own: the hand-eye's error and the matcher's fattening of
  /// edges.
  int measured_tool_clearance_px = 10;
  /// There, only a surface nearer than the delayed tool by this much is in front of it: the
  /// delayed tool's depth from its FK is off by the hand-eye's error along the view, and its own
  /// pixels must not pass for tissue in front of the prediction.
  double measured_tool_margin_m = 0.01;
  /// Holes in the depth up to this far (image pixels) from a measured pixel take its depth: a
  /// surface goes on behind a delayed tool and across a patch the matcher could not match.
  int fill_holes_px = 8;
  /// The HUD says a tool is behind tissue from this share of its pixels.
  double behind_tissue_share = 0.1;

  /// Throws sarpd::Error::inOptions("TissueOcclusionOptions", field, ...).
  void validate() const;
};

enum class TissueDepthStatus {
  kOff,            ///< not enabled
  kMonoCamera,     ///< no right image: no depth
  kNoToolInView,   ///< no predicted tool in the left image: nothing to test
  kNoValidPixels,  ///< the pair gave no depth where the tools are: drawn on top
  kMeasured,       ///< depth where the tools are; each tool's share below
};

[[nodiscard]] std::string_view toString(TissueDepthStatus status);

/// A tool to test or to clear: its FK and the hand-eye it is drawn with.
struct ToolPlacement {
  kinematics::PsmFk fk;
  geometry::Pose T_cam_base = geometry::Pose::Identity();
  bool visible = true;
};

/// One predicted tool against the depth.
struct ToolCover {
  std::size_t tool_pixels = 0;      ///< its pixels in the left image, at the depth's scale
  std::size_t occluded_pixels = 0;  ///< those behind tissue
  /// CV_8UC1 of the depth map's size: 255 where the tool is judged behind tissue.
  cv::Mat occluded_mask;
  [[nodiscard]] double share() const {
    return tool_pixels == 0
               ? 0.0
               : static_cast<double>(occluded_pixels) / static_cast<double>(tool_pixels);
  }
};

struct TissueCover {
  TissueDepthStatus status = TissueDepthStatus::kOff;
  /// The depth the renderer tests against (camera::DepthMap's, the delayed tools cleared);
  /// empty unless kMeasured.
  cv::Mat z_left_m;
  double scale = 1.0;
  double valid_share = 0.0;  ///< of the region's pixels with a measured depth (before the fill)
  /// One per predicted tool; nullopt for a tool not tested (hidden, or not in view).
  std::vector<std::optional<ToolCover>> tools;
};

class TissueOcclusion {
 public:
  /// `tool_parts[i]`: the meshes of arm i's tool (render::buildToolMeshes). Throws sarpd::Error
  /// for bad options, a rig whose images differ in size, or a bad mesh.
  TissueOcclusion(const camera::StereoRig& rig,
                  std::vector<std::vector<render::ToolPartMesh>> tool_parts,
                  const TissueOcclusionOptions& options);

  /// The predicted tools against the delayed pair, whose joints put its own tools at
  /// `measured` (one per arm, as `predicted`). An empty `right` is kMonoCamera.
  [[nodiscard]] TissueCover measure(const cv::Mat& left, const cv::Mat& right,
                                    std::span<const ToolPlacement> predicted,
                                    std::span<const ToolPlacement> measured) const;

  [[nodiscard]] const TissueOcclusionOptions& options() const { return options_; }

 private:
  TissueOcclusionOptions options_;
  camera::StereoDepth depth_;
  std::vector<tracking::ToolRasterizer> rasterizers_;
  double monotone_radius_ = 1.0;
};

}  // namespace sarpd::console
