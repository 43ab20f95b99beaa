#pragma once

// Placing a tool in a camera's view for tests, benchmarks and scene set-up: the hand-eye that puts
// a given FK's wrist where it is wanted.

#include <sarpd/kinematics/psm_frames.hpp>

namespace sarpd::kinematics {

/// The T_cam_base that puts the roll frame's origin (the wrist-pitch point) of `fk` at
/// `p_wrist_cam`, with the shaft running back from the wrist along `shaft_dir_cam` (towards the
/// RCM). The roll about the shaft is fixed but arbitrary (Eigen's unitOrthogonal).
[[nodiscard]] Pose cameraFromBasePlacingWrist(const PsmFk& fk, const Vec3& p_wrist_cam,
                                              const Vec3& shaft_dir_cam);

}  // namespace sarpd::kinematics
