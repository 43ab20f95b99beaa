#include <cmath>

#include <sarpd/common/error.hpp>
#include <sarpd/render/render_options.hpp>

namespace sarpd::render {

void StereoArRendererOptions::validate() const {
  constexpr const char* kType = "StereoArRendererOptions";
  if (!(std::isfinite(near_m) && near_m > 0.0)) {
    throw Error::inOptions(kType, "near_m", "must be finite and positive");
  }
  if (!(std::isfinite(far_m) && far_m > near_m)) {
    throw Error::inOptions(kType, "far_m", "must be finite and greater than near_m");
  }
  if (canvas_margin_px < 0) throw Error::inOptions(kType, "canvas_margin_px", "must be >= 0");
  if (!(std::isfinite(canvas_scale) && canvas_scale >= 0.125 && canvas_scale <= 2.0)) {
    throw Error::inOptions(kType, "canvas_scale", "must be in [0.125, 2]");
  }
  if (bbox_margin_px < 0) throw Error::inOptions(kType, "bbox_margin_px", "must be >= 0");
  if (block_px < 1) throw Error::inOptions(kType, "block_px", "must be >= 1");
  if (!(std::isfinite(outline_offset_px) && outline_offset_px > 0.0)) {
    throw Error::inOptions(kType, "outline_offset_px", "must be finite and positive");
  }
  if (!(std::isfinite(warp_outline_width_px) && warp_outline_width_px > 0.0 &&
        warp_outline_width_px <= 16.0)) {
    throw Error::inOptions(kType, "warp_outline_width_px", "must be in (0, 16]");
  }
  if (!(std::isfinite(outline_dash_px) && outline_dash_px > 0.0)) {
    throw Error::inOptions(kType, "outline_dash_px", "must be finite and positive");
  }
  if (!(std::isfinite(outline_depth_bias_m) && outline_depth_bias_m >= 0.0)) {
    throw Error::inOptions(kType, "outline_depth_bias_m", "must be finite and >= 0");
  }
  if (distortion != DistortionMethod::kVertexWarp &&
      distortion != DistortionMethod::kMapComposite) {
    throw Error::inOptions(kType, "distortion", "is not a DistortionMethod");
  }
  if (!outline_rgb.allFinite() || outline_rgb.minCoeff() < 0.0F || outline_rgb.maxCoeff() > 1.0F) {
    throw Error::inOptions(kType, "outline_rgb", "must be in [0, 1]");
  }
  if (!(ambient >= 0.0F && ambient <= 1.0F)) {
    throw Error::inOptions(kType, "ambient", "must be in [0, 1]");
  }
  if (!(specular >= 0.0F && specular <= 1.0F)) {
    throw Error::inOptions(kType, "specular", "must be in [0, 1]");
  }
  if (!(shininess >= 1.0F && std::isfinite(shininess))) {
    throw Error::inOptions(kType, "shininess", "must be finite and >= 1");
  }
}

std::string_view distortionMethodName(DistortionMethod method) {
  switch (method) {
    case DistortionMethod::kVertexWarp:
      return "vertex-warp";
    case DistortionMethod::kMapComposite:
      return "map-composite";
  }
  return "unknown";
}

std::string_view toolStatusName(ToolStatus status) {
  switch (status) {
    case ToolStatus::kDrawn:
      return "drawn";
    case ToolStatus::kHidden:
      return "hidden";
    case ToolStatus::kOutOfView:
      return "out of view";
    case ToolStatus::kInvalidPose:
      return "invalid pose";
    case ToolStatus::kUnknownTool:
      return "unknown tool";
  }
  return "unknown";
}

}  // namespace sarpd::render
