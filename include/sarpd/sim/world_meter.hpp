#pragma once

// How hard a run's world was (issue 29: metrics.json's world.*), measured on the robot's frames as
// they are taken, with their truth: the slave's lag behind the setpoints it was sent, its RMS
// joint tracking error, the tip error the robot's kinematic errors alone cause at the true
// hand-eye, the lens's deviation from its calibration. It reads the frames' measured joints,
// setpoints and truth, never the world's drawn parameters (a dataset of a real robot has none),
// so it measures the same way on a simulated robot, a recorded dataset and a real one. The one
// exception is the look (light, background, smoke, JPEG), which it repeats as drawn: an image's
// look has no single measure.

#include <cstdint>
#include <vector>

#include <sarpd/kinematics/psm.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

/// The shift s in [0, max_shift_s] (1 ms steps) that minimises the mean of
/// sum_j (measured_j(t) - setpoint_j(t - s))^2 / var(setpoint_j) over the samples t with
/// t - s inside the series (the setpoints interpolated linearly), the joints that barely move
/// (standard deviation below 1e-6) left out. nullopt with fewer than 10 samples or no moving
/// joint. The series are per arm: all arms share the shift.
struct JointSeries {
  std::vector<TimeNs> stamp;
  std::vector<kinematics::PsmJoints> measured;
  std::vector<kinematics::PsmJoints> setpoint;
};
[[nodiscard]] std::optional<double> bestAligningShift(const std::vector<JointSeries>& arms,
                                                      double max_shift_s = 0.25);

class WorldMeter {
 public:
  /// `world`: the run's (its name, the arms' nominal kinematics and true hand-eyes, both rigs).
  explicit WorldMeter(const WorldSetup& world);

  /// A frame as the robot took it, before any fault (its truth may be empty).
  void observe(const RobotFrame& frame);
  /// What was measured, for the run of `seed`.
  [[nodiscard]] WorldInfo summary(std::uint64_t seed) const;

 private:
  WorldSetup world_;
  std::vector<kinematics::Psm> psms_;  ///< the nominal kinematics (the console's)
  std::vector<JointSeries> series_;
  double tip_error_sq_ = 0.0;
  std::size_t tip_samples_ = 0;
  double depth_sum_ = 0.0;
};

}  // namespace sarpd::sim
