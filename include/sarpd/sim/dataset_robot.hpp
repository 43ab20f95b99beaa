#pragma once

// A dataset (dataset.hpp) as the robot side of the pipeline: it plays the recorded frames, the
// delay applied: the frame recorded at t (all commands up to t executed, no delay) is what the
// robot shows at t + d/2, and before d/2 it shows the rest frame at the camera's frame times.
// The commands it receives are the dataset's own (RecordedCommands), so it does not act on them.

#include <memory>
#include <optional>

#include <sarpd/sim/dataset.hpp>
#include <sarpd/sim/robot_side.hpp>

namespace sarpd::sim {

class DatasetRobot final : public RobotSide {
 public:
  /// Shares the (read-only) dataset with the pipeline's other parts.
  DatasetRobot(std::shared_ptr<const Dataset> dataset, TimeNs half_delay);

  void command(const std::vector<teleop::SlaveTarget>& targets, TimeNs t) override;
  void advance(TimeNs t) override;
  [[nodiscard]] std::optional<TimeNs> nextFrameTime() const override;
  [[nodiscard]] RobotFrame capture(TimeNs t) override;

 private:
  std::shared_ptr<const Dataset> dataset_;
  TimeNs half_delay_ = 0;
  std::uint64_t next_rest_ = 0;  ///< rest frames shown so far
  std::size_t next_frame_ = 0;   ///< recorded frames shown so far
  std::uint64_t rest_count_ = 0;
};

}  // namespace sarpd::sim
