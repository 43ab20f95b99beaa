#pragma once

// The peg-transfer task as plain data, in the left endoscope camera frame (metres, x right, y down,
// z away from the lens): a board seen from above, two rows of pegs, rings on the front row, and
// the two arms (their calibrated hand-eye, their teleop mapping, the master home poses).

#include <array>
#include <cstddef>
#include <string>
#include <vector>

#include <sarpd/geometry/types.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::sim {

using geometry::Mat3;
using geometry::Pose;
using geometry::Vec3;

/// The two arms of the peg transfer: A picks the ring up, B takes it over and places it.
enum class PegArm : std::size_t { kA = 0, kB = 1 };
inline constexpr std::size_t kPegArmCount = 2;
[[nodiscard]] constexpr std::size_t index(PegArm arm) {
  return static_cast<std::size_t>(arm);
}

struct PegTransferLayout {
  Vec3 up_cam = -Vec3::UnitZ();                  ///< unit normal of the board, towards the camera
  Vec3 board_centre_cam = Vec3(0.0, 0.0, 0.12);  ///< on the board surface
  double peg_height = 0.018;                     ///< board to peg top
  double peg_radius = 0.0015;
  std::vector<Vec3> pegs_cam;  ///< peg top centres: front row first, then the back row
  double ring_inner_radius = 0.003;
  double ring_outer_radius = 0.0075;
  double ring_thickness = 0.003;
  /// Ring centres at the start (each on a peg, resting on the board).
  std::vector<Vec3> ring_start_cam;
  std::vector<std::size_t> ring_start_peg;   ///< the peg each ring starts on
  std::vector<std::size_t> ring_target_peg;  ///< the peg each ring is transferred to
  /// Ring centre at the hand-off, in the air between the rows.
  Vec3 handoff_cam = Vec3(0.0, 0.0, 0.095);
  /// Unit vector in the board plane from a ring's centre to the rim point arm A grasps; arm B
  /// grasps the opposite rim point.
  Vec3 grasp_direction_cam = -Vec3::UnitX();

  /// Radius of the rim's centre line, where the jaws close.
  [[nodiscard]] double graspRadius() const { return 0.5 * (ring_inner_radius + ring_outer_radius); }
  /// The ring centre once ring i sits on its target peg (same place on the peg as at the start).
  [[nodiscard]] Vec3 ringTargetCam(std::size_t ring) const;
  /// Where `arm` grasps a ring whose centre is at p_ring_cam.
  [[nodiscard]] Vec3 graspPointCam(PegArm arm, const Vec3& p_ring_cam) const;

  /// Throws sarpd::Error::inOptions("PegTransferLayout", field, ...).
  void validate() const;
};

/// One arm as the operator knows it.
struct PegTransferArm {
  std::string name;                       ///< dVRK's name: "PSM2" (A, left), "PSM1" (B, right)
  std::string arm_model = "PSM-Classic";  ///< kinematics::builtinArm name
  std::string tool_model = "LND400006";   ///< kinematics::builtinTool name
  Pose T_cam_base = Pose::Identity();     ///< the *calibrated* hand-eye (base = the RCM)
  teleop::TeleopMappingOptions mapping;   ///< R_base_cam agrees with T_cam_base
  Pose T_display_master_home = Pose::Identity();  ///< the centre of the master's workspace
  Mat3 R_cam_tip = Mat3::Identity();       ///< tool orientation: jaws down into the board, tilted
  Pose T_cam_tip_rest = Pose::Identity();  ///< where the tool starts and ends
};

struct PegTransferSetup {
  PegTransferLayout layout;
  std::array<PegTransferArm, kPegArmCount> arms;  ///< indexed by PegArm

  [[nodiscard]] const PegTransferArm& arm(PegArm a) const { return arms[index(a)]; }
  void validate() const;
};

/// The default scene: 2 rows of 3 pegs 25 mm apart on a board 0.12 m in front of the endoscope,
/// 3 rings on the front row; arm A = PSM2 with its RCM 0.09 m left of the endoscope tip and
/// 0.05 m behind it, arm B = PSM1 mirrored on the right, both shafts aimed at the board centre;
/// identity display-to-camera registration, scale 0.2.
[[nodiscard]] PegTransferSetup defaultPegTransferSetup();

/// A base frame at p_rcm_cam whose PSM shaft (at q1 = q2 = 0, along -z_base) points along
/// shaft_cam, with the outer-yaw axis (-y_base) as near to the camera's y as that allows.
[[nodiscard]] Pose baseFrameAimedAt(const Vec3& p_rcm_cam, const Vec3& shaft_cam);

}  // namespace sarpd::sim
