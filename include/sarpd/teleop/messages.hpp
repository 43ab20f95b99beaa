#pragma once

// The small value types that cross the master-slave link (paper Fig. 2).

#include <sarpd/geometry/types.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::teleop {

using geometry::Pose;

/// One sample of the master tool manipulator (MTM), as the console reads it.
struct MasterSample {
  TimeNs stamp = 0;
  Pose T_display_master = Pose::Identity();  ///< MTM pose in the surgeon's display frame
  double gripper = 0.0;                      ///< gripper opening (rad)
  bool clutch_pressed = false;               ///< the clutch pedal: pressed stops following
  bool operator_present = true;              ///< head in the console (dVRK's operator-present)
};

/// The slave target s_m of eq. 1-2: where the tool tip should go, in the slave arm's base frame.
struct SlaveTarget {
  TimeNs stamp = 0;  ///< the master sample it was computed from
  Pose T_base_tip = Pose::Identity();
  double jaw = 0.0;  ///< jaw opening (rad)
};

}  // namespace sarpd::teleop
