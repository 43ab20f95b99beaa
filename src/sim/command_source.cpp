#include <utility>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/command_source.hpp>

namespace sarpd::sim {

PegTransferCommands::PegTransferCommands(PegTransferOperator op, std::optional<EcmSetup> ecm)
    : op_(std::move(op)), ecm_(std::move(ecm)) {}

ConsoleCommand PegTransferCommands::at(TimeNs t) {
  ConsoleCommand c;
  c.stamp = t;
  for (std::size_t a = 0; a < kPegArmCount; ++a)
    c.master.push_back(op_.sample(static_cast<PegArm>(a), t));
  if (ecm_) c.camera = ecm_->commandAt(teleop::nsToSeconds(t));
  return c;
}

DavinciCommands::DavinciCommands(std::vector<DavinciReplay> arms) : arms_(std::move(arms)) {
  if (arms_.empty()) throw Error("DavinciCommands: no arm to replay");
}

ConsoleCommand DavinciCommands::at(TimeNs t) {
  ConsoleCommand c;
  c.stamp = t;
  for (const DavinciReplay& arm : arms_) {
    teleop::SlaveTarget target;
    target.stamp = t;
    target.T_base_tip = arm.targetAt(t);
    target.jaw = arm.jawAt(t);
    c.targets.push_back(target);
  }
  return c;
}

RecordedCommands::RecordedCommands(std::vector<ConsoleCommand> commands)
    : commands_(std::move(commands)) {
  if (commands_.empty()) throw Error("RecordedCommands: no command recorded");
}

ConsoleCommand RecordedCommands::at(TimeNs t) {
  while (next_ + 1 < commands_.size() && commands_[next_ + 1].stamp <= t)
    ++next_;
  ConsoleCommand c = commands_[next_];
  c.master.clear();
  // A command stamped at t: the slave and the predictor see the console's time, as live.
  c.stamp = t;
  for (teleop::SlaveTarget& target : c.targets)
    target.stamp = t;
  return c;
}

}  // namespace sarpd::sim
