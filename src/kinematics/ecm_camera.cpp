// The stereo endoscope on the ECM's tip (ecm_camera.hpp).

#include <cmath>

#include <sarpd/kinematics/ecm_camera.hpp>

namespace sarpd::kinematics {

Pose EcmCamera::cameraInBase(const EcmJoints& q) const {
  return ecm.tipPose(q) * T_tip_cam;
}

Pose EcmCamera::cameraMotion(const EcmJoints& q_to, const EcmJoints& q_from) const {
  return cameraInBase(q_to).inverse() * cameraInBase(q_from);
}

bool finiteJoints(const EcmJoints& q) {
  for (const double v : q)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace sarpd::kinematics
