#pragma once

// dVRK's base frame of an arm (its console configuration's "base-frame", or set_base_frame at
// run time): the pose of the arm's kinematic base, where its FK starts, in the frame dVRK
// reports and takes Cartesian poses in. dVRK publishes measured_cp with the base frame applied and
// local/measured_cp without it, and reads servo_cp in measured_cp's frame; it publishes no base
// frame of its own. So the base frame is measured_cp * inverse(local/measured_cp) of two poses
// taken together (dVRK stamps both from one reading of the arm), and a command computed in the
// kinematic base goes out as base_frame * T_base_tip.
//
// ROS-free: plain poses and stamps.

#include <cstddef>
#include <deque>
#include <optional>

#include <sarpd/geometry/types.hpp>
#include <sarpd/teleop/clock.hpp>

namespace sarpd::ros1 {

using geometry::Pose;
using teleop::TimeNs;

class BaseFrameEstimate {
 public:
  /// Two poses whose stamps are at most `stamp_tolerance_ns` apart were taken together.
  explicit BaseFrameEstimate(TimeNs stamp_tolerance_ns = 500'000);

  /// measured_cp: the tip in dVRK's frame (base frame applied).
  void addMeasured(TimeNs stamp, const Pose& T_frame_tip);
  /// local/measured_cp: the tip in the kinematic base.
  void addLocal(TimeNs stamp, const Pose& T_base_tip);

  /// The newest pair's base frame (T_frame_base); nullopt before a pair was found.
  [[nodiscard]] const std::optional<Pose>& T_frame_base() const { return estimate_; }
  /// Pairs found so far.
  [[nodiscard]] std::size_t pairs() const { return pairs_; }

 private:
  struct Stamped {
    TimeNs stamp;
    Pose T;
  };
  /// Pairs `sample` with the nearest stamp of `others` within the tolerance.
  [[nodiscard]] const Stamped* match(const std::deque<Stamped>& others, TimeNs stamp) const;
  void keep(std::deque<Stamped>& samples, TimeNs stamp, const Pose& T);

  TimeNs tolerance_;
  std::deque<Stamped> measured_;
  std::deque<Stamped> local_;
  std::optional<Pose> estimate_;
  std::size_t pairs_ = 0;
};

}  // namespace sarpd::ros1
