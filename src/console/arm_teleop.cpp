#include <cmath>
#include <utility>

#include <sarpd/console/arm_teleop.hpp>

namespace sarpd::console {

namespace {

bool finiteTarget(const teleop::SlaveTarget& target) {
  return std::isfinite(target.jaw) && target.T_base_tip.matrix().allFinite();
}

}  // namespace

ArmTeleop::ArmTeleop(const ConsoleArm& arm, const teleop::PredictorOptions& predictor,
                     TimeNs history)
    : psm_(arm.psm()),
      mapping_options_(arm.mapping),
      predictor_(psm_, predictor, arm.start ? arm.start->q : kinematics::PsmJoints{},
                 arm.start ? arm.start->jaw : 0.0),
      model_(predictor.model),
      response_(predictor.response),
      shown_(predictor_.current()),
      history_(history) {
  mapping_options_.validate();
  if (arm.start) start(*arm.start);
}

void ArmTeleop::start(const ArmStart& start) {
  mapping_.emplace(
      mapping_options_,
      teleop::SlaveTarget{.stamp = 0, .T_base_tip = start.T_base_tip, .jaw = start.jaw});
  // Until a good input comes, "hold" is the pose the arm starts in.
  const teleop::Prediction& now = predictor_.current();
  last_good_ = {.stamp = 0, .T_base_tip = now.T_base_tip, .jaw = now.jaw};
  last_input_.reset();
}

bool ArmTeleop::measured(const kinematics::PsmJoints& q, double jaw) {
  if (mapping_ || !state_.ready()) return false;
  predictor_.reset(q, jaw);
  response_.clearCommands();
  shown_ = predictor_.current();
  start({.q = q, .jaw = jaw, .T_base_tip = psm_.tipPose(q)});
  return true;
}

void ArmTeleop::resync() {
  mapping_.reset();
  last_mapping_.reset();
}

void ArmTeleop::setState(const ArmState& state) {
  state_ = state;
  if (!state_.ready()) resync();
}

ArmCommand ArmTeleop::master(const teleop::MasterSample& sample) {
  if (!state_.ready()) return {std::nullopt, CommandStatus::kArmNotReady, std::nullopt};
  if (!mapping_) return {std::nullopt, CommandStatus::kWaitingForJoints, std::nullopt};
  // Not after the last input sent on (a refused one's stand-in included): out of order.
  if (last_input_ && sample.stamp <= *last_input_)
    return refuse(sample.stamp, teleop::MappingStatus::kRejectedStampNotMonotonic);
  const teleop::MappingStatus status = mapping_->update(sample);
  if (teleop::isRejected(status)) return refuse(sample.stamp, status);
  last_mapping_ = status;
  const bool holding = status == teleop::MappingStatus::kClutched ||
                       status == teleop::MappingStatus::kOperatorAbsent;
  // The mapping's target keeps the stamp of the sample it followed last while it holds.
  return send(mapping_->target(), sample.stamp,
              holding ? CommandStatus::kHolding : CommandStatus::kFollowing, status);
}

ArmCommand ArmTeleop::target(const teleop::SlaveTarget& target) {
  if (!state_.ready()) return {std::nullopt, CommandStatus::kArmNotReady, std::nullopt};
  if (!mapping_) return {std::nullopt, CommandStatus::kWaitingForJoints, std::nullopt};
  if (!finiteTarget(target) || (last_input_ && target.stamp <= *last_input_))
    return refuse(target.stamp, std::nullopt);
  return send(target, target.stamp, CommandStatus::kFollowing, std::nullopt);
}

ArmCommand ArmTeleop::refuse(TimeNs input_time, std::optional<teleop::MappingStatus> mapping) {
  ++refused_;
  if (last_input_ && input_time <= *last_input_)
    return {std::nullopt, CommandStatus::kRefused, mapping};
  teleop::SlaveTarget held = last_good_;
  held.stamp = input_time;
  return send(held, input_time, CommandStatus::kRefused, mapping);
}

ArmCommand ArmTeleop::send(const teleop::SlaveTarget& target, TimeNs input_time,
                           CommandStatus status, std::optional<teleop::MappingStatus> mapping) {
  if (status != CommandStatus::kRefused) last_good_ = target;
  last_input_ = input_time;
  shown_ = predictor_.update(target);
  if (model_ == teleop::PredictorModel::kDynamic) {
    response_.command(input_time, shown_.q);
    if (const std::optional<kinematics::PsmJoints> q = response_.predict()) {
      shown_.q = *q;
      shown_.T_base_tip = psm_.tipPose(*q);
      shown_.model = teleop::PredictorModel::kDynamic;
    }
  }
  predicted_tips_.emplace_back(input_time, shown_.T_base_tip.translation());
  while (predicted_tips_.size() > 1 && predicted_tips_.front().first < input_time - history_)
    predicted_tips_.pop_front();
  return {target, status, mapping};
}

void ArmTeleop::observeResponse(TimeNs stamp, const kinematics::PsmJoints& setpoint,
                                const kinematics::PsmJoints& measured) {
  if (model_ == teleop::PredictorModel::kDynamic) response_.observe(stamp, setpoint, measured);
}

std::optional<teleop::SlaveResponseState> ArmTeleop::responseState() const {
  if (model_ != teleop::PredictorModel::kDynamic) return std::nullopt;
  return response_.state();
}

std::optional<Vec3> ArmTeleop::predictedTipAt(TimeNs stamp) {
  auto after = std::upper_bound(
      predicted_tips_.begin(), predicted_tips_.end(), stamp,
      [](TimeNs value, const std::pair<TimeNs, Vec3>& e) { return value < e.first; });
  if (after == predicted_tips_.begin()) return std::nullopt;
  const Vec3 tip = std::prev(after)->second;
  predicted_tips_.erase(predicted_tips_.begin(), std::prev(after));
  return tip;
}

}  // namespace sarpd::console
