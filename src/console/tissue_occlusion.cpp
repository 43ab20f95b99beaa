// Tissue in front of the predicted tools (tissue_occlusion.hpp).

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/console/tissue_occlusion.hpp>

namespace sarpd::console {

namespace {

constexpr const char* kOptions = "TissueOcclusionOptions";

/// A tool as the left camera at the depth's scale sees it; nullopt when hidden or out of view.
std::optional<tracking::ToolRaster> rasterOf(const tracking::ToolRasterizer& rasterizer,
                                             const camera::CameraModel& camera,
                                             double monotone_radius, const ToolPlacement& tool) {
  if (!tool.visible || !tool.T_cam_base.matrix().allFinite()) return std::nullopt;
  tracking::ToolRaster raster =
      rasterizer.draw(camera, monotone_radius, tool.T_cam_base, tool.fk, 0);
  if (raster.roi.empty()) return std::nullopt;
  return raster;
}

/// The predicted tools' rectangle in the images' own pixels, grown by margin_px.
cv::Rect imageRoiAround(std::span<const std::optional<tracking::ToolRaster>> rasters, double scale,
                        int margin_px, const cv::Size& image_size) {
  cv::Rect scaled;
  for (const auto& r : rasters)
    if (r) scaled = scaled.empty() ? r->roi : (scaled | r->roi);
  if (scaled.empty()) return {};
  // A working pixel c covers the image's (c - 0.5 + 0.5) / s ... (c + 0.5) / s.
  const cv::Point tl(static_cast<int>(std::floor(scaled.x / scale)) - margin_px,
                     static_cast<int>(std::floor(scaled.y / scale)) - margin_px);
  const cv::Point br(static_cast<int>(std::ceil(scaled.br().x / scale)) + margin_px,
                     static_cast<int>(std::ceil(scaled.br().y / scale)) + margin_px);
  return cv::Rect(tl, br) & cv::Rect(cv::Point(0, 0), image_size);
}

/// The delayed tools' own surfaces taken out of the depth (0): near each delayed tool (its
/// pixels grown by clearance_px), what is not nearer than the tool by margin_m is the tool itself
/// (or behind it). What is nearer is in front of the delayed tool too, and stays.
void clearMeasuredTools(cv::Mat& z, std::span<const std::optional<tracking::ToolRaster>> rasters,
                        int clearance_px, double margin_m) {
  cv::Mat tool_z(z.size(), CV_32FC1, cv::Scalar(std::numeric_limits<float>::infinity()));
  bool any = false;
  for (const auto& r : rasters) {
    if (!r) continue;
    const cv::Rect inside = r->roi & cv::Rect(cv::Point(0, 0), z.size());
    if (inside.empty()) continue;
    cv::Mat target = tool_z(inside);
    cv::min(target, r->depth(inside - r->roi.tl()), target);
    any = true;
  }
  if (!any) return;
  if (clearance_px > 0) {
    // The nearest tool depth within the clearance (a min filter).
    const int k = 2 * clearance_px + 1;
    cv::erode(tool_z, tool_z, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(k, k)));
  }
  cv::Mat threshold = tool_z - margin_m;
  z.setTo(0.0F, z >= threshold);
}

/// Holes in the depth (no match, or a delayed tool's own pixels) up to max_px from a measured
/// pixel take the nearest one's depth: a surface goes on behind what hides it from one eye, and a
/// predicted tool moving under it is behind it there too.
void fillHoles(cv::Mat& z, const cv::Rect& roi, int max_px) {
  if (max_px <= 0 || roi.empty()) return;
  cv::Mat z_roi = z(roi);
  const cv::Mat holes = z_roi == 0.0F;
  if (cv::countNonZero(holes) == 0 || cv::countNonZero(~holes) == 0) return;
  cv::Mat distance;
  cv::Mat labels;
  cv::distanceTransform(holes, distance, labels, cv::DIST_L2, cv::DIST_MASK_5,
                        cv::DIST_LABEL_PIXEL);
  // Each measured pixel's label is its own: its depth, by label.
  std::vector<float> depth_of(static_cast<std::size_t>(roi.area()) + 1, 0.0F);
  for (int y = 0; y < z_roi.rows; ++y)
    for (int x = 0; x < z_roi.cols; ++x)
      if (z_roi.at<float>(y, x) > 0.0F)
        depth_of[static_cast<std::size_t>(labels.at<int>(y, x))] = z_roi.at<float>(y, x);
  const auto max_distance = static_cast<float>(max_px);
  for (int y = 0; y < z_roi.rows; ++y)
    for (int x = 0; x < z_roi.cols; ++x)
      if (z_roi.at<float>(y, x) == 0.0F && distance.at<float>(y, x) <= max_distance)
        z_roi.at<float>(y, x) = depth_of[static_cast<std::size_t>(labels.at<int>(y, x))];
}

/// A predicted tool's pixels behind a surface of the depth nearer than the tool by margin_m.
ToolCover coverOf(const tracking::ToolRaster& raster, const cv::Mat& z, double margin_m) {
  ToolCover cover;
  cover.occluded_mask = cv::Mat::zeros(z.size(), CV_8UC1);
  const cv::Rect inside = raster.roi & cv::Rect(cv::Point(0, 0), z.size());
  for (int y = inside.y; y < inside.br().y; ++y) {
    const auto* part = raster.part.ptr<std::uint8_t>(y - raster.roi.y);
    const auto* tool_z = raster.depth.ptr<float>(y - raster.roi.y);
    const auto* seen_z = z.ptr<float>(y);
    auto* occluded = cover.occluded_mask.ptr<std::uint8_t>(y);
    for (int x = inside.x; x < inside.br().x; ++x) {
      const int rx = x - raster.roi.x;
      if (part[rx] == 0) continue;
      ++cover.tool_pixels;
      const float s = seen_z[x];
      if (s > 0.0F && s < tool_z[rx] - margin_m) {
        occluded[x] = 255;
        ++cover.occluded_pixels;
      }
    }
  }
  return cover;
}

}  // namespace

std::string_view toString(TissueDepthStatus status) {
  switch (status) {
    case TissueDepthStatus::kOff:
      return "off";
    case TissueDepthStatus::kMonoCamera:
      return "mono camera";
    case TissueDepthStatus::kNoToolInView:
      return "no tool in view";
    case TissueDepthStatus::kNoValidPixels:
      return "no valid depth";
    case TissueDepthStatus::kMeasured:
      return "measured";
  }
  return "unknown";
}

void TissueOcclusionOptions::validate() const {
  depth.validate();
  if (!std::isfinite(margin_m) || margin_m < 0.0)
    throw Error::inOptions(kOptions, "margin_m",
                           fmt::format("must be finite and >= 0, got {}", margin_m));
  if (!(occluded_alpha >= 0.0 && occluded_alpha <= 1.0))
    throw Error::inOptions(kOptions, "occluded_alpha",
                           fmt::format("must be in [0, 1], got {}", occluded_alpha));
  if (roi_margin_px < 0)
    throw Error::inOptions(kOptions, "roi_margin_px",
                           fmt::format("must be >= 0, got {}", roi_margin_px));
  if (fill_holes_px < 0)
    throw Error::inOptions(kOptions, "fill_holes_px",
                           fmt::format("must be >= 0, got {}", fill_holes_px));
  if (!std::isfinite(measured_tool_margin_m) || measured_tool_margin_m < 0.0)
    throw Error::inOptions(kOptions, "measured_tool_margin_m",
                           fmt::format("must be finite and >= 0, got {}", measured_tool_margin_m));
  if (measured_tool_clearance_px < 0)
    throw Error::inOptions(kOptions, "measured_tool_clearance_px",
                           fmt::format("must be >= 0, got {}", measured_tool_clearance_px));
  if (!(behind_tissue_share > 0.0 && behind_tissue_share <= 1.0))
    throw Error::inOptions(kOptions, "behind_tissue_share",
                           fmt::format("must be in (0, 1], got {}", behind_tissue_share));
}

TissueOcclusion::TissueOcclusion(const camera::StereoRig& rig,
                                 std::vector<std::vector<render::ToolPartMesh>> tool_parts,
                                 const TissueOcclusionOptions& options)
    : options_(options), depth_(rig, options.depth) {
  options_.validate();
  for (std::vector<render::ToolPartMesh>& parts : tool_parts)
    rasterizers_.emplace_back(std::move(parts));
  monotone_radius_ = tracking::monotoneRadius(depth_.leftAtScale().D);
}

TissueCover TissueOcclusion::measure(const cv::Mat& left, const cv::Mat& right,
                                     std::span<const ToolPlacement> predicted,
                                     std::span<const ToolPlacement> measured) const {
  TissueCover out;
  out.tools.resize(predicted.size());
  if (right.empty()) {
    out.status = TissueDepthStatus::kMonoCamera;
    return out;
  }
  const camera::CameraModel& camera = depth_.leftAtScale();
  const auto rastersOf = [&](std::span<const ToolPlacement> tools) {
    std::vector<std::optional<tracking::ToolRaster>> rasters;
    for (std::size_t a = 0; a < tools.size() && a < rasterizers_.size(); ++a)
      rasters.push_back(rasterOf(rasterizers_[a], camera, monotone_radius_, tools[a]));
    return rasters;
  };
  const std::vector<std::optional<tracking::ToolRaster>> predicted_rasters = rastersOf(predicted);
  const cv::Rect roi =
      imageRoiAround(predicted_rasters, options_.depth.scale, options_.roi_margin_px, left.size());
  if (roi.empty()) {
    out.status = TissueDepthStatus::kNoToolInView;
    return out;
  }
  camera::DepthMap depth = depth_.compute(left, right, roi);
  clearMeasuredTools(
      depth.z_left_m, rastersOf(measured),
      static_cast<int>(std::lround(options_.measured_tool_clearance_px * options_.depth.scale)),
      options_.measured_tool_margin_m);
  const std::size_t valid = static_cast<std::size_t>(cv::countNonZero(depth.z_left_m(depth.roi)));
  fillHoles(depth.z_left_m, depth.roi,
            static_cast<int>(std::lround(options_.fill_holes_px * options_.depth.scale)));
  out.valid_share =
      depth.roi.empty() ? 0.0 : static_cast<double>(valid) / static_cast<double>(depth.roi.area());
  if (valid == 0) {
    out.status = TissueDepthStatus::kNoValidPixels;
    return out;
  }
  out.status = TissueDepthStatus::kMeasured;
  for (std::size_t a = 0; a < predicted_rasters.size(); ++a)
    if (predicted_rasters[a])
      out.tools[a] = coverOf(*predicted_rasters[a], depth.z_left_m, options_.margin_m);
  out.z_left_m = std::move(depth.z_left_m);
  out.scale = depth.scale;
  return out;
}

}  // namespace sarpd::console
