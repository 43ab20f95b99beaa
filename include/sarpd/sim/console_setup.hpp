#pragma once

// The console of a simulated run: what it may know of the world (console::ConsoleConfig: the
// calibrated hand-eyes, never the true ones; the models; each master's mapping; where the arms
// start, since both sides start together), and the one way a command source's input reaches a
// console's master side, arm by arm.

#include <span>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/arm_teleop.hpp>
#include <sarpd/console/console_config.hpp>
#include <sarpd/sim/command_source.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

/// Each arm of `world` as its console knows it: name, models, the CALIBRATED hand-eye, its
/// master's mapping (`mappings[a]`; default ones when empty) and its start: the world's start
/// joints, following from `start_targets[a]` (the setpoint the slave starts at; FK of the start
/// joints when empty).
[[nodiscard]] std::vector<console::ConsoleArm> consoleArms(
    const WorldSetup& world, std::span<const teleop::TeleopMappingOptions> mappings = {},
    std::span<const teleop::SlaveTarget> start_targets = {});

/// The world of a session recorded on a real robot (a kRecordedScenario dataset): what its
/// console knew, the arms with their models and calibrated hand-eyes and the rig, and nothing of
/// the truth. Each arm's T_cam_base_true is its calibrated one, as readDataset gives a recorded
/// dataset's: such a dataset has no ground truth, and nothing scores against it.
[[nodiscard]] WorldSetup recordedWorld(const console::ConsoleConfig& config);

/// The master sides of a console without its display: what drives the robot where no console
/// runs (sim::driveWithoutDelay records a dataset so), with the console's own ArmTeleop.
class MasterSides {
 public:
  MasterSides(const std::vector<console::ConsoleArm>& arms,
              const teleop::PredictorOptions& predictor = {});
  console::ArmCommand master(std::size_t arm, const teleop::MasterSample& sample) {
    return arms_.at(arm).master(sample);
  }
  console::ArmCommand target(std::size_t arm, const teleop::SlaveTarget& target) {
    return arms_.at(arm).target(target);
  }
  [[nodiscard]] std::size_t arms() const { return arms_.size(); }

 private:
  std::vector<console::ArmTeleop> arms_;
};

/// Gives `command`'s input to `side` (a console::Console or MasterSides) arm by arm: its masters
/// when it has them (mapped by the console, eq. 1-2), its targets otherwise. Fills
/// command.targets with what was sent, one per arm. Every simulated arm starts with the run, so
/// an arm that sends nothing is a set-up error (sarpd::Error).
template <typename MasterSide>
void sendThrough(MasterSide& side, ConsoleCommand& command) {
  const std::size_t arms = side.arms();
  const bool masters = !command.master.empty();
  if ((masters ? command.master.size() : command.targets.size()) != arms)
    throw Error(fmt::format("console: the command source gave {} {} for {} arms",
                            masters ? command.master.size() : command.targets.size(),
                            masters ? "master samples" : "targets", arms));
  std::vector<teleop::SlaveTarget> sent;
  sent.reserve(arms);
  for (std::size_t a = 0; a < arms; ++a) {
    const console::ArmCommand c =
        masters ? side.master(a, command.master[a]) : side.target(a, command.targets[a]);
    if (!c.target)
      throw Error(fmt::format("console: arm {} sent nothing ({})", a, console::toString(c.status)));
    sent.push_back(*c.target);
  }
  command.targets = std::move(sent);
}

}  // namespace sarpd::sim
