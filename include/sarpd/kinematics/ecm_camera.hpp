#pragma once

// The stereo endoscope on the ECM's tip (issue 31): where the left camera is for the ECM's joints,
// and how the camera moved between two sets of joints. With the camera moving, each PSM's
// hand-eye is T_cam_base(t) = inv(T_ecmbase_cam(q_ecm(t))) * T_ecmbase_psmbase: the constant part
// (the PSM's base in the ECM's) times the camera's known motion.

#include <sarpd/kinematics/ecm.hpp>

namespace sarpd::kinematics {

struct EcmCamera {
  Ecm ecm;
  /// The left camera on the endoscope's tip (a calibrated transform, not part of the arm).
  Pose T_tip_cam = Pose::Identity();

  /// T_ecmbase_cam: the left camera in the ECM's base at joints q (NaN joints give NaN).
  [[nodiscard]] Pose cameraInBase(const EcmJoints& q) const;
  /// T_camto_camfrom: a point in the camera of joints q_from, read in the camera of joints q_to.
  [[nodiscard]] Pose cameraMotion(const EcmJoints& q_to, const EcmJoints& q_from) const;
};

/// Every joint finite.
[[nodiscard]] bool finiteJoints(const EcmJoints& q);

}  // namespace sarpd::kinematics
