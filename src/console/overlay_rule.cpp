#include <fmt/format.h>

#include <sarpd/console/overlay_rule.hpp>
#include <sarpd/teleop/opacity.hpp>

namespace sarpd::console {

OverlayHandEye overlayHandEye(const Pose& T_cam_base_calibrated, const TrackerSnapshot* tracked,
                              std::size_t arm, const std::optional<Pose>& external,
                              const std::string& external_source) {
  OverlayHandEye out{T_cam_base_calibrated, HandEyeSource::kCalibration,
                     "off (calibrated hand-eye)"};
  if (tracked == nullptr) {
    if (external) out = {*external, HandEyeSource::kExternal, external_source};
    return out;
  }
  if (!tracked->error.empty()) {
    out.source = HandEyeSource::kTrackerFailed;
    out.text = "failed (calibrated hand-eye)";
    return out;
  }
  const tracking::ToolTrackResult& r = tracked->results.at(arm);
  out.T_cam_base = r.T_cam_base;
  out.source = HandEyeSource::kTracker;
  out.text = fmt::format("{} {:.0f}%", tracking::toString(r.status), 100.0 * r.confidence);
  return out;
}

ToolOverlay toolOverlay(const kinematics::Psm& psm, const teleop::Prediction& prediction,
                        const Pose& T_base_tip_shown, const Pose& T_cam_base, std::size_t arm,
                        bool visible, const teleop::OpacityOptions& opacity) {
  // eq. 7-8: the prediction against the FK of the joints that came with this image.
  const double alpha =
      teleop::opacity(prediction.T_base_tip.translation(), T_base_tip_shown.translation(), opacity);
  ToolOverlay out;
  out.opacity = alpha;
  render::ToolFrameInput& in = out.input;
  in.fk = psm.fk(prediction.q, prediction.jaw);
  in.T_cam_base = T_cam_base;
  in.alpha = static_cast<float>(alpha);
  in.outline = true;
  in.colour_rgb =
      arm % 2 == 0 ? Eigen::Vector3f(0.55F, 0.8F, 1.0F) : Eigen::Vector3f(1.0F, 0.85F, 0.45F);
  in.visible = visible;
  return out;
}

}  // namespace sarpd::console
