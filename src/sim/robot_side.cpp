// The seam between the console and the robot side (robot_side.hpp).

#include <sarpd/common/error.hpp>
#include <sarpd/sim/robot_side.hpp>

namespace sarpd::sim {

void RobotSide::commandCamera(const kinematics::EcmJoints& /*q*/, TimeNs /*t*/) {
  throw Error("robot side: a camera command, but this robot side has no ECM (a fixed camera)");
}

}  // namespace sarpd::sim
