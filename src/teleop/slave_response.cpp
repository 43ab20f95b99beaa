#include <algorithm>
#include <cmath>
#include <tuple>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/slave_response.hpp>

namespace sarpd::teleop {
namespace {

/// Frames whose periods' median is the grid when SlaveResponseOptions::sample_period_s is 0.
constexpr std::size_t kPeriodFrames = 9;

}  // namespace

void SlaveResponseOptions::validate() const {
  joint.validate();
  if (!std::isfinite(sample_period_s) || sample_period_s < 0.0 || sample_period_s > 1.0)
    throw Error::inOptions("SlaveResponseOptions", "sample_period_s",
                           fmt::format("must be in [0, 1] s, got {}", sample_period_s));
  if (!(gap_tolerance > 0.0 && gap_tolerance < 1.0))
    throw Error::inOptions("SlaveResponseOptions", "gap_tolerance",
                           fmt::format("must be in (0, 1), got {}", gap_tolerance));
}

template <typename Joints>
JointsResponsePredictor<Joints>::JointsResponsePredictor(SlaveResponseOptions options)
    : options_(options), joints_(std::tuple_size_v<Joints>, JointResponseModel(options.joint)) {
  options_.validate();
  if (options_.sample_period_s > 0.0) period_ = secondsToNs(options_.sample_period_s);
}

template <typename Joints>
void JointsResponsePredictor<Joints>::learnPeriod(TimeNs gap) {
  first_gaps_.push_back(gap);
  if (first_gaps_.size() < kPeriodFrames) return;
  std::nth_element(first_gaps_.begin(), first_gaps_.begin() + kPeriodFrames / 2, first_gaps_.end());
  period_ = first_gaps_[kPeriodFrames / 2];
  first_gaps_.clear();
}

template <typename Joints>
void JointsResponsePredictor<Joints>::observe(TimeNs stamp, const Joints& setpoint,
                                              const Joints& measured) {
  if (last_frame_ && stamp <= *last_frame_) return;
  const std::optional<TimeNs> gap =
      last_frame_ ? std::optional<TimeNs>(stamp - *last_frame_) : std::nullopt;
  last_frame_ = stamp;
  if (!period_) {
    if (gap) learnPeriod(*gap);
    return;
  }
  const double tolerance = options_.gap_tolerance * static_cast<double>(*period_);
  const bool on_grid = gap && std::abs(static_cast<double>(*gap - *period_)) <= tolerance;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!on_grid) joints_[j].breakChain();
    joints_[j].observe(setpoint[j], measured[j]);
  }
}

template <typename Joints>
void JointsResponsePredictor<Joints>::command(TimeNs stamp, const Joints& q_setpoint) {
  if (!commands_.empty() && stamp <= commands_.back().first) return;
  commands_.emplace_back(stamp, q_setpoint);
  // Keep the horizon on the grid, and one command before it (the one in force at its start).
  const TimeNs keep =
      period_ ? *period_ * static_cast<TimeNs>(options_.joint.horizon_samples) : secondsToNs(1.0);
  while (commands_.size() > 2 && commands_[1].first < stamp - keep)
    commands_.pop_front();
}

template <typename Joints>
void JointsResponsePredictor<Joints>::clearCommands() {
  commands_.clear();
}

template <typename Joints>
std::vector<double> JointsResponsePredictor<Joints>::setpointsOnGrid(std::size_t joint,
                                                                     TimeNs period) const {
  // The command in force at each grid instant, oldest first, ending at the newest command.
  const std::size_t n = options_.joint.horizon_samples;
  std::vector<double> u(n);
  const TimeNs newest = commands_.back().first;
  auto it = commands_.begin();
  for (std::size_t k = 0; k < n; ++k) {
    const TimeNs t = newest - static_cast<TimeNs>(n - 1 - k) * period;
    while (std::next(it) != commands_.end() && std::next(it)->first <= t)
      ++it;
    u[k] = it->second[joint];
  }
  return u;
}

template <typename Joints>
std::optional<Joints> JointsResponsePredictor<Joints>::predict() const {
  if (commands_.empty() || !period_) return std::nullopt;
  Joints q = commands_.back().second;
  bool any = false;
  for (std::size_t j = 0; j < joints_.size(); ++j) {
    if (!joints_[j].usable()) continue;
    q[j] = joints_[j].predict(setpointsOnGrid(j, *period_));
    any = true;
  }
  return any ? std::optional(q) : std::nullopt;
}

template <typename Joints>
SlaveResponseState JointsResponsePredictor<Joints>::state() const {
  SlaveResponseState s;
  s.joints = joints_.size();
  s.updates = joints_.front().fit().updates;
  double lag = 0.0;
  for (const JointResponseModel& m : joints_) {
    s.updates = std::min(s.updates, m.fit().updates);
    if (!m.usable()) continue;
    ++s.joints_usable;
    lag += m.lagSamples();
  }
  if (period_) {
    s.sample_period_s = nsToSeconds(*period_);
    if (s.joints_usable > 0)
      s.lag_ms = 1e3 * lag / static_cast<double>(s.joints_usable) * *s.sample_period_s;
  }
  return s;
}

template class JointsResponsePredictor<kinematics::PsmJoints>;
template class JointsResponsePredictor<kinematics::EcmJoints>;

}  // namespace sarpd::teleop
