#include <sarpd/kinematics/tool_placement.hpp>

namespace sarpd::kinematics {

Pose cameraFromBasePlacingWrist(const PsmFk& fk, const Vec3& p_wrist_cam,
                                const Vec3& shaft_dir_cam) {
  // The roll frame's z runs along the shaft towards the tip (tool_geometry.hpp).
  const Vec3 z = -shaft_dir_cam.normalized();
  const Vec3 x = z.unitOrthogonal();
  Pose T_cam_roll = Pose::Identity();
  T_cam_roll.linear().col(0) = x;
  T_cam_roll.linear().col(1) = z.cross(x);
  T_cam_roll.linear().col(2) = z;
  T_cam_roll.translation() = p_wrist_cam;
  return T_cam_roll * fk.link(PsmLink::kRoll).inverse(Eigen::Isometry);
}

}  // namespace sarpd::kinematics
