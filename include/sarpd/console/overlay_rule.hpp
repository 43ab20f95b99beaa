#pragma once

// How one arm's predicted tool is drawn over a delayed frame: the one rule of the console.
//   - the hand-eye: the tracker's newest when it has one, the calibration when the tracker failed
//     or is off, or a hand-eye given from elsewhere (a tracker on another machine) when the
//     console does not track itself;
//   - the opacity of eq. 7-8: the prediction's tip against the FK of the joints that came with the
//     image being shown;
//   - the look: outlined, one colour per arm (blue for the first, amber for the second, ...).

#include <cstddef>
#include <optional>
#include <string>

#include <sarpd/console/console_status.hpp>
#include <sarpd/console/tracker_runner.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/psm.hpp>
#include <sarpd/render/render_options.hpp>
#include <sarpd/teleop/opacity.hpp>
#include <sarpd/teleop/predictor.hpp>

namespace sarpd::console {

using geometry::Pose;

/// The hand-eye an arm is drawn with, where it came from, and the HUD's words for that.
struct OverlayHandEye {
  Pose T_cam_base = Pose::Identity();
  HandEyeSource source = HandEyeSource::kCalibration;
  std::string text;  ///< "tracking 87%", "off (calibrated hand-eye)", ...
};

/// `tracked`: the console's own tracker's newest (nullptr: it does not track); `external`: a
/// hand-eye from elsewhere, used when there is no tracker result, named `external_source`.
[[nodiscard]] OverlayHandEye overlayHandEye(const Pose& T_cam_base_calibrated,
                                            const TrackerSnapshot* tracked, std::size_t arm,
                                            const std::optional<Pose>& external = std::nullopt,
                                            const std::string& external_source = "");

struct ToolOverlay {
  render::ToolFrameInput input;
  double opacity = 0.0;  ///< eq. 7-8, as computed (input.alpha is its float)
};

/// Arm `arm`'s predicted tool drawn with `T_cam_base`: its FK at the prediction, the opacity of
/// eq. 7-8 (prediction against `T_base_tip_shown`, the FK of the joints that came with the image),
/// the outline and the arm's colour.
[[nodiscard]] ToolOverlay toolOverlay(const kinematics::Psm& psm,
                                      const teleop::Prediction& prediction,
                                      const Pose& T_base_tip_shown, const Pose& T_cam_base,
                                      std::size_t arm, bool visible,
                                      const teleop::OpacityOptions& opacity = {});

}  // namespace sarpd::console
