#include <cmath>
#include <numbers>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/sim/peg_transfer_setup.hpp>

namespace sarpd::sim {
namespace {

constexpr const char* kLayout = "PegTransferLayout";
constexpr const char* kSetup = "PegTransferSetup";

bool finite(const Vec3& v) {
  return v.allFinite();
}

void requirePositive(double value, const char* field) {
  if (!std::isfinite(value) || value <= 0.0)
    throw Error::inOptions(kLayout, field, fmt::format("must be finite and > 0, got {}", value));
}

void requireUnit(const Vec3& v, const char* field) {
  if (!finite(v) || std::abs(v.norm() - 1.0) > 1e-6)
    throw Error::inOptions(kLayout, field,
                           fmt::format("must be a finite unit vector, got norm {}", v.norm()));
}

/// Jaws pointing into the board (along -up), tilted by `tilt` towards `towards` (in the board
/// plane), with the wrist-yaw axis x_tip along `yaw_axis` (made orthogonal): the jaws open across
/// a rim that runs along the yaw axis' perpendicular.
Mat3 toolOrientation(const Vec3& up, const Vec3& towards, double tilt, const Vec3& yaw_axis) {
  const Vec3 z = (-std::cos(tilt) * up + std::sin(tilt) * towards).normalized();
  const Vec3 x = (yaw_axis - yaw_axis.dot(z) * z).normalized();
  Mat3 R;
  R.col(0) = x;
  R.col(1) = z.cross(x);
  R.col(2) = z;
  return R;
}

}  // namespace

Vec3 PegTransferLayout::ringTargetCam(std::size_t ring) const {
  return pegs_cam.at(ring_target_peg.at(ring)) +
         (ring_start_cam.at(ring) - pegs_cam.at(ring_start_peg.at(ring)));
}

Vec3 PegTransferLayout::graspPointCam(PegArm arm, const Vec3& p_ring_cam) const {
  const double side = arm == PegArm::kA ? 1.0 : -1.0;
  return p_ring_cam + side * graspRadius() * grasp_direction_cam;
}

void PegTransferLayout::validate() const {
  requireUnit(up_cam, "up_cam");
  requireUnit(grasp_direction_cam, "grasp_direction_cam");
  if (std::abs(up_cam.dot(grasp_direction_cam)) > 1e-6)
    throw Error::inOptions(kLayout, "grasp_direction_cam",
                           "must lie in the board plane (orthogonal to up_cam)");
  if (!finite(board_centre_cam) || board_centre_cam.z() <= 0.0)
    throw Error::inOptions(kLayout, "board_centre_cam",
                           "must be finite and in front of the camera (z > 0)");
  if (!finite(handoff_cam) || handoff_cam.z() <= 0.0)
    throw Error::inOptions(kLayout, "handoff_cam",
                           "must be finite and in front of the camera (z > 0)");
  requirePositive(peg_height, "peg_height");
  requirePositive(peg_radius, "peg_radius");
  requirePositive(ring_inner_radius, "ring_inner_radius");
  requirePositive(ring_outer_radius, "ring_outer_radius");
  requirePositive(ring_thickness, "ring_thickness");
  if (ring_inner_radius <= peg_radius || ring_outer_radius <= ring_inner_radius)
    throw Error::inOptions(
        kLayout, "ring_outer_radius",
        fmt::format("need peg_radius < ring_inner_radius < ring_outer_radius, got "
                    "{} < {} < {}",
                    peg_radius, ring_inner_radius, ring_outer_radius));
  if (pegs_cam.empty()) throw Error::inOptions(kLayout, "pegs_cam", "must not be empty");
  for (std::size_t i = 0; i < pegs_cam.size(); ++i)
    if (!finite(pegs_cam[i]) || pegs_cam[i].z() <= 0.0)
      throw Error::inOptions(kLayout, fmt::format("pegs_cam[{}]", i),
                             "must be finite and in front of the camera (z > 0)");
  if (ring_start_cam.empty())
    throw Error::inOptions(kLayout, "ring_start_cam", "must not be empty");
  if (ring_start_peg.size() != ring_start_cam.size())
    throw Error::inOptions(kLayout, "ring_start_peg",
                           fmt::format("needs one peg per ring ({}), got {}", ring_start_cam.size(),
                                       ring_start_peg.size()));
  if (ring_target_peg.size() != ring_start_cam.size())
    throw Error::inOptions(kLayout, "ring_target_peg",
                           fmt::format("needs one peg per ring ({}), got {}", ring_start_cam.size(),
                                       ring_target_peg.size()));
  for (std::size_t i = 0; i < ring_start_cam.size(); ++i) {
    if (!finite(ring_start_cam[i]))
      throw Error::inOptions(kLayout, fmt::format("ring_start_cam[{}]", i), "must be finite");
    if (ring_start_peg[i] >= pegs_cam.size())
      throw Error::inOptions(kLayout, fmt::format("ring_start_peg[{}]", i),
                             fmt::format("peg index {} out of range (there are {} pegs)",
                                         ring_start_peg[i], pegs_cam.size()));
    if (ring_target_peg[i] >= pegs_cam.size())
      throw Error::inOptions(kLayout, fmt::format("ring_target_peg[{}]", i),
                             fmt::format("peg index {} out of range (there are {} pegs)",
                                         ring_target_peg[i], pegs_cam.size()));
  }
}

void PegTransferSetup::validate() const {
  layout.validate();
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const PegTransferArm& arm = arms[a];
    const auto field = [a](const char* name) { return fmt::format("arms[{}].{}", a, name); };
    if (!arm.T_cam_base.matrix().allFinite() || !geometry::isRotation(arm.T_cam_base.linear()))
      throw Error::inOptions(kSetup, field("T_cam_base"), "must be a finite rigid transform");
    arm.mapping.validate();
    if (!(arm.mapping.R_base_cam - arm.T_cam_base.linear().transpose()).isZero(1e-6))
      throw Error::inOptions(kSetup, field("mapping.R_base_cam"),
                             "must be the rotation of T_cam_base, transposed (the calibrated "
                             "hand-eye the operator knows)");
    if (arm.mapping.gripper_to_jaw_scale == 0.0)
      throw Error::inOptions(kSetup, field("mapping.gripper_to_jaw_scale"),
                             "must not be 0: the operator controls the jaw through the gripper");
    if (!arm.T_display_master_home.matrix().allFinite() ||
        !geometry::isRotation(arm.T_display_master_home.linear()))
      throw Error::inOptions(kSetup, field("T_display_master_home"),
                             "must be a finite rigid transform");
    if (!arm.R_cam_tip.allFinite() || !geometry::isRotation(arm.R_cam_tip))
      throw Error::inOptions(kSetup, field("R_cam_tip"), "must be a rotation matrix");
    if (!arm.T_cam_tip_rest.matrix().allFinite() ||
        !geometry::isRotation(arm.T_cam_tip_rest.linear()))
      throw Error::inOptions(kSetup, field("T_cam_tip_rest"), "must be a finite rigid transform");
  }
}

Pose baseFrameAimedAt(const Vec3& p_rcm_cam, const Vec3& shaft_cam) {
  const Vec3 d = shaft_cam.normalized();
  Vec3 yaw = Vec3::UnitY() - Vec3::UnitY().dot(d) * d;
  if (yaw.norm() < 1e-6) yaw = Vec3::UnitX() - Vec3::UnitX().dot(d) * d;
  yaw.normalize();
  // dVRK's PSM base: at q1 = q2 = 0 the shaft runs along -z_base, the outer-yaw axis is -y_base
  // and the outer-pitch axis -x_base (modified DH of docs/kinematics.md).
  Mat3 R_cam_base;
  R_cam_base.col(2) = -d;
  R_cam_base.col(1) = -yaw;
  R_cam_base.col(0) = R_cam_base.col(1).cross(R_cam_base.col(2));
  Pose T = Pose::Identity();
  T.linear() = R_cam_base;
  T.translation() = p_rcm_cam;
  return T;
}

PegTransferSetup defaultPegTransferSetup() {
  PegTransferSetup setup;
  PegTransferLayout& L = setup.layout;
  const Vec3 up = L.up_cam;
  // Front row nearer the bottom of the image (+y), back row above it; 25 mm between pegs.
  constexpr double kSpacing = 0.025;
  constexpr double kRow = 0.012;
  for (const double row : {kRow, -kRow})
    for (int i = -1; i <= 1; ++i)
      L.pegs_cam.push_back(L.board_centre_cam + Vec3(kSpacing * i, row, 0.0) + L.peg_height * up);
  for (std::size_t i = 0; i < 3; ++i) {
    // The ring rests on the board around the peg: its centre half a thickness above the board.
    const Vec3 peg_base = L.pegs_cam[i] - L.peg_height * up;
    L.ring_start_cam.push_back(peg_base + 0.5 * L.ring_thickness * up);
    L.ring_start_peg.push_back(i);
    L.ring_target_peg.push_back(i + 3);
  }

  // The RCMs 0.09 m either side of the endoscope and 0.05 m behind its tip, the shafts aimed at a
  // point 10 mm above the board centre.
  const Vec3 aim = L.board_centre_cam + 0.01 * up;
  constexpr double kTilt = 15.0 * std::numbers::pi / 180.0;
  const std::array<const char*, kPegArmCount> names{"PSM2", "PSM1"};
  for (std::size_t a = 0; a < kPegArmCount; ++a) {
    const double side = a == 0 ? -1.0 : 1.0;  // A on the left (-x), B on the right
    PegTransferArm& arm = setup.arms[a];
    arm.name = names[a];
    const Vec3 p_rcm(0.09 * side, 0.0, -0.05);
    arm.T_cam_base = baseFrameAimedAt(p_rcm, aim - p_rcm);
    arm.mapping.R_cam_display = Mat3::Identity();
    arm.mapping.R_base_cam = arm.T_cam_base.linear().transpose();
    // Jaws down, tilted 15 degrees the way the shaft leans (away from the arm's side), which
    // halves the wrist bend; the yaw axis along the image's y so the jaws open across a rim
    // grasped on the left or right of a ring.
    arm.R_cam_tip = toolOrientation(up, Vec3(-side, 0.0, 0.0), kTilt, Vec3(0.0, -side, 0.0));
    arm.T_cam_tip_rest = Pose::Identity();
    arm.T_cam_tip_rest.linear() = arm.R_cam_tip;
    arm.T_cam_tip_rest.translation() =
        L.board_centre_cam + Vec3(0.04 * side, 0.0, 0.0) + 0.025 * up;
    // The masters' homes a shoulder width apart, held as the surgeon sees the tools.
    arm.T_display_master_home = Pose::Identity();
    arm.T_display_master_home.translation() = Vec3(0.15 * side, 0.0, 0.0);
    arm.T_display_master_home.linear() = arm.mapping.R_cam_display.transpose() * arm.R_cam_tip;
  }
  return setup;
}

}  // namespace sarpd::sim
