#include <utility>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/dataset_robot.hpp>
#include <sarpd/sim/simulated_robot.hpp>

namespace sarpd::sim {

DatasetRobot::DatasetRobot(std::shared_ptr<const Dataset> dataset, TimeNs half_delay)
    : dataset_(std::move(dataset)), half_delay_(half_delay) {
  if (!dataset_) throw Error("DatasetRobot: no dataset");
  if (half_delay_ < 0) throw Error("DatasetRobot: the delay must be >= 0");
  // The camera's frame times before the first command arrives show the robot at rest.
  while (frameTime(rest_count_, dataset_->frame_rate_hz) < half_delay_)
    ++rest_count_;
}

void DatasetRobot::command(const std::vector<teleop::SlaveTarget>& /*targets*/, TimeNs /*t*/) {
  // The recorded robot already executed these very commands (the dataset's own).
}

void DatasetRobot::advance(TimeNs /*t*/) {}

std::optional<TimeNs> DatasetRobot::nextFrameTime() const {
  if (next_rest_ < rest_count_) return frameTime(next_rest_, dataset_->frame_rate_hz);
  if (next_frame_ < dataset_->frames.size())
    return dataset_->frames[next_frame_].stamp + half_delay_;
  return std::nullopt;
}

RobotFrame DatasetRobot::capture(TimeNs t) {
  if (next_rest_ < rest_count_) {
    const std::uint64_t k = next_rest_++;
    RobotFrame frame = loadFrame(*dataset_, dataset_->rest);
    frame.index = k;
    frame.stamp = t;
    return frame;
  }
  // Frames due before t are skipped (a late robot in real time); the latest due one is shown.
  while (next_frame_ + 1 < dataset_->frames.size() &&
         dataset_->frames[next_frame_ + 1].stamp + half_delay_ <= t)
    ++next_frame_;
  if (next_frame_ >= dataset_->frames.size()) throw Error("DatasetRobot: no frame left");
  RobotFrame frame = loadFrame(*dataset_, dataset_->frames[next_frame_++]);
  frame.index += rest_count_;
  frame.stamp = t;
  return frame;
}

}  // namespace sarpd::sim
