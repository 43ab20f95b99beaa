#pragma once

// The moving endoscope on the console's side (issue 31). The ECM's measured joints come with each
// delayed frame and give the camera that took it; the camera commands the console sent give the
// camera the commands in flight will put it at (the paper's prediction, for the camera: the last
// command, as the setpoint predictor does for the PSMs). Each arm's hand-eye is calibrated in the
// camera of the ECM's reference joints, so in a frame's camera it is
// T_camframe_camref * T_camref_base, the constant part being what the tracker estimates.
//
// The predicted view draws the predicted tools from the predicted camera over the delayed images
// warped to it (view_warp.hpp); `--view delayed` keeps the paper's display, the tools drawn in
// the delayed image's camera. A predicted camera that would put a predicted tool behind it is
// refused, and the delayed view is shown instead.

#include <cstddef>
#include <optional>
#include <span>
#include <string_view>

#include <sarpd/console/view_warp.hpp>
#include <sarpd/geometry/types.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/kinematics/ecm_camera.hpp>

namespace sarpd::console {

/// What the console knows of the endoscope's arm.
struct ConsoleEcm {
  kinematics::EcmDefinition definition;
  /// The left camera on the ECM's tip (calibrated).
  geometry::Pose T_tip_cam = geometry::Pose::Identity();
  /// The ECM's joints when the arms' hand-eyes were calibrated: their camera is the reference.
  kinematics::EcmJoints q_reference{};

  /// A valid ECM (kinematics::Ecm's checks), finite T_tip_cam, q_reference within the limits;
  /// throws sarpd::Error naming the field ("ConsoleEcm.q_reference: ...").
  void validate() const;
};

enum class CameraView {
  kPredicted,  ///< the view the commands will produce: the camera predicted, the image warped
  kDelayed,    ///< the paper's: the tools drawn in the delayed image's camera
};
[[nodiscard]] std::string_view toString(CameraView view);
/// "predicted" or "delayed"; nullopt otherwise.
[[nodiscard]] std::optional<CameraView> cameraViewFromName(std::string_view name);

struct CameraViewOptions {
  CameraView view = CameraView::kPredicted;
  /// A predicted camera that puts a predicted tool tip nearer than this along its axis (or
  /// behind it) is refused (m).
  double min_tool_depth_m = 0.01;
  /// Below this motion between the delayed camera and the predicted one nothing is warped (m,
  /// rad): the encoders' noise is not a camera motion.
  double still_below_m = 1e-4;
  double still_below_rad = 2e-4;
  ViewWarpOptions warp;

  /// Throws sarpd::Error::inOptions("CameraViewOptions", field, ...).
  void validate() const;
};

/// Where the camera of a delayed frame was.
enum class FrameCameraStatus {
  kFixed,            ///< no ECM: the reference camera throughout
  kMeasured,         ///< from the frame's ECM joints
  kJointsMissing,    ///< the frame came without them: the last good ones (the reference first)
  kJointsNotFinite,  ///< NaN or infinite: the last good ones (the reference first)
};
inline constexpr std::size_t kFrameCameraStatusCount = 4;
[[nodiscard]] std::string_view toString(FrameCameraStatus status);

/// Which camera the tools were drawn from.
enum class ViewStatus {
  kDelayed,      ///< the delayed image's camera (the option, a fixed camera, no command yet)
  kStill,        ///< predicted, and the camera will not have moved: the delayed images as they are
  kPredicted,    ///< predicted, the images warped to it
  kBehindTools,  ///< the predicted camera would put a tool behind it: the delayed view instead
};
inline constexpr std::size_t kViewStatusCount = 4;
[[nodiscard]] std::string_view toString(ViewStatus status);

struct FrameCamera {
  geometry::Pose T_cam_camref = geometry::Pose::Identity();
  FrameCameraStatus status = FrameCameraStatus::kFixed;
};

/// The frames' cameras from their ECM joints, the last good joints kept for a frame without.
class EcmViewpoint {
 public:
  /// Validates `ecm` (sarpd::Error naming the field).
  explicit EcmViewpoint(const ConsoleEcm& ecm);

  /// The camera of a frame with these measured joints (nullopt: it came without).
  FrameCamera frame(const std::optional<kinematics::EcmJoints>& q_measured);
  /// T_cam_camref: the camera of joints q from the reference camera.
  [[nodiscard]] geometry::Pose cameraFromReference(const kinematics::EcmJoints& q) const;
  [[nodiscard]] const kinematics::EcmCamera& camera() const { return camera_; }

 private:
  kinematics::EcmCamera camera_;
  kinematics::EcmJoints q_reference_{};
  std::optional<kinematics::EcmJoints> last_good_;
};

struct ViewChoice {
  ViewStatus status = ViewStatus::kDelayed;
  /// T_campred_camframe: the drawn camera from the delayed frame's (the identity but for
  /// kPredicted).
  geometry::Pose T_view_frame = geometry::Pose::Identity();
  /// How far the predicted camera is from the frame's, and how far it turned (also with the
  /// delayed view, whenever a camera command was given).
  double ahead_m = 0.0;
  double ahead_rad = 0.0;
};

/// Which camera to draw from: the predicted one (T_campred_camref; nullopt when none was
/// commanded) unless the options say delayed, it has not moved, or it would put one of the
/// predicted tips (in the frame's camera) nearer than min_tool_depth_m.
[[nodiscard]] ViewChoice chooseView(const CameraViewOptions& options,
                                    const geometry::Pose& T_camframe_camref,
                                    const std::optional<geometry::Pose>& T_campred_camref,
                                    std::span<const geometry::Vec3> p_tips_frame_cam);

}  // namespace sarpd::console
