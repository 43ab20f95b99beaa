// The moving endoscope on the console's side (camera_view.hpp).

#include <cmath>
#include <string>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/camera_view.hpp>

namespace sarpd::console {

namespace {

constexpr const char* kViewOptions = "CameraViewOptions";

double angleOf(const geometry::Pose& T) {
  return Eigen::AngleAxisd(T.linear()).angle();
}

kinematics::Ecm validatedEcm(const ConsoleEcm& ecm) {
  ecm.validate();
  return kinematics::Ecm(ecm.definition);
}

}  // namespace

void ConsoleEcm::validate() const {
  std::optional<kinematics::Ecm> ecm;
  try {
    ecm.emplace(definition);
  } catch (const Error& e) {
    throw Error(fmt::format("ConsoleEcm.definition: {}", e.what()));
  }
  if (!T_tip_cam.matrix().allFinite()) throw Error("ConsoleEcm.T_tip_cam: not finite");
  if (!ecm->withinLimits(q_reference))
    throw Error(fmt::format("ConsoleEcm.q_reference: ({}, {}, {}, {}) is not within {}'s limits",
                            q_reference[0], q_reference[1], q_reference[2], q_reference[3],
                            definition.name));
}

std::string_view toString(CameraView view) {
  switch (view) {
    case CameraView::kPredicted:
      return "predicted";
    case CameraView::kDelayed:
      return "delayed";
  }
  return "?";
}

std::optional<CameraView> cameraViewFromName(std::string_view name) {
  for (const CameraView v : {CameraView::kPredicted, CameraView::kDelayed})
    if (name == toString(v)) return v;
  return std::nullopt;
}

void CameraViewOptions::validate() const {
  const auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      throw Error::inOptions(kViewOptions, field, fmt::format("must be finite and > 0, got {}", v));
  };
  positive("min_tool_depth_m", min_tool_depth_m);
  positive("still_below_m", still_below_m);
  positive("still_below_rad", still_below_rad);
  try {
    warp.validate();
  } catch (const Error& e) {
    throw Error::inOptions(kViewOptions, "warp", e.what());
  }
}

std::string_view toString(FrameCameraStatus status) {
  switch (status) {
    case FrameCameraStatus::kFixed:
      return "fixed";
    case FrameCameraStatus::kMeasured:
      return "measured";
    case FrameCameraStatus::kJointsMissing:
      return "ECM joints missing";
    case FrameCameraStatus::kJointsNotFinite:
      return "ECM joints not finite";
  }
  return "?";
}

std::string_view toString(ViewStatus status) {
  switch (status) {
    case ViewStatus::kDelayed:
      return "delayed";
    case ViewStatus::kStill:
      return "still";
    case ViewStatus::kPredicted:
      return "predicted";
    case ViewStatus::kBehindTools:
      return "behind the tools";
  }
  return "?";
}

EcmViewpoint::EcmViewpoint(const ConsoleEcm& ecm)
    : camera_{validatedEcm(ecm), ecm.T_tip_cam}, q_reference_(ecm.q_reference) {}

geometry::Pose EcmViewpoint::cameraFromReference(const kinematics::EcmJoints& q) const {
  return camera_.cameraMotion(q, q_reference_);
}

FrameCamera EcmViewpoint::frame(const std::optional<kinematics::EcmJoints>& q_measured) {
  FrameCamera out;
  if (q_measured && kinematics::finiteJoints(*q_measured)) {
    last_good_ = q_measured;
    out.status = FrameCameraStatus::kMeasured;
  } else {
    out.status =
        q_measured ? FrameCameraStatus::kJointsNotFinite : FrameCameraStatus::kJointsMissing;
  }
  out.T_cam_camref = cameraFromReference(last_good_.value_or(q_reference_));
  return out;
}

ViewChoice chooseView(const CameraViewOptions& options, const geometry::Pose& T_camframe_camref,
                      const std::optional<geometry::Pose>& T_campred_camref,
                      std::span<const geometry::Vec3> p_tips_frame_cam) {
  ViewChoice out;
  if (!T_campred_camref) return out;
  const geometry::Pose T_view_frame = *T_campred_camref * T_camframe_camref.inverse();
  out.ahead_m = T_view_frame.inverse().translation().norm();
  out.ahead_rad = angleOf(T_view_frame);
  if (options.view == CameraView::kDelayed) return out;
  if (out.ahead_m < options.still_below_m && out.ahead_rad < options.still_below_rad) {
    out.status = ViewStatus::kStill;
    return out;
  }
  for (const geometry::Vec3& p : p_tips_frame_cam)
    if (!((T_view_frame * p).z() >= options.min_tool_depth_m)) {
      out.status = ViewStatus::kBehindTools;
      return out;
    }
  out.status = ViewStatus::kPredicted;
  out.T_view_frame = T_view_frame;
  return out;
}

}  // namespace sarpd::console
