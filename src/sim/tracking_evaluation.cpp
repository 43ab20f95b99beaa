#include <sarpd/geometry/rotation.hpp>
#include <sarpd/sim/tracking_evaluation.hpp>

namespace sarpd::sim {

void evaluateTracking(const camera::CameraModel& camera, const kinematics::PsmFk& fk_measured,
                      const Pose& T_cam_base_tracked, const Pose& T_cam_base_calibrated,
                      const TrackingTruth& truth,
                      std::span<const kinematics::ToolKeypoint> keypoints, ToolFrameMetrics& out) {
  const Vec3 p_tip_true = truth.T_cam_base_true * truth.fk_true.T_base_tip().translation();
  const Vec3 p_tip_base = fk_measured.T_base_tip().translation();
  out.tracking_tip_error = (T_cam_base_tracked * p_tip_base - p_tip_true).norm();
  out.kinematics_only_tip_error = (T_cam_base_calibrated * p_tip_base - p_tip_true).norm();
  double sum = 0.0;
  int count = 0;
  for (const kinematics::ToolKeypoint& k : keypoints) {
    const auto shown =
        camera::project(camera, T_cam_base_tracked * (fk_measured.link(k.link) * k.p_link));
    const auto seen =
        camera::project(truth.camera_true ? *truth.camera_true : camera,
                        truth.T_cam_base_true * (truth.fk_true.link(k.link) * k.p_link));
    if (!shown || !seen) continue;
    sum += (*shown - *seen).norm();
    ++count;
  }
  if (count > 0) out.reprojection_error = sum / count;
  out.handeye_error_translation =
      (T_cam_base_tracked.translation() - truth.T_cam_base_true.translation()).norm();
  out.handeye_error_rotation = geometry::rotationAngle(T_cam_base_tracked.linear() *
                                                       truth.T_cam_base_true.linear().transpose());
}

}  // namespace sarpd::sim
