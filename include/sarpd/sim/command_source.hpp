#pragma once

// What the operator side gives the console, one ConsoleCommand per master sample: the masters,
// which the console maps to slave targets (eq. 1-2, console::ArmTeleop), or, for a source without
// masters, the slave targets themselves. Three sources give it: the scripted peg-transfer surgeon
// at the masters, the recorded da Vinci targets (docs/demo.md: the recording is of the slave, so
// its poses are the commands), and the commands stored in a dataset (replay does not run the
// mapping again). Once through a console (sendThrough, console_setup.hpp), a ConsoleCommand holds
// the targets sent as well: what a dataset records.

#include <memory>
#include <optional>
#include <vector>

#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/sim/davinci_replay.hpp>
#include <sarpd/sim/ecm_world.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/teleop/messages.hpp>

namespace sarpd::sim {

struct ConsoleCommand {
  TimeNs stamp = 0;
  /// One per arm: the targets of a source without masters, or those the console sent.
  std::vector<teleop::SlaveTarget> targets;
  std::vector<teleop::MasterSample> master;  ///< one per arm, or empty (no master)
  /// The camera control's ECM joints (a moving endoscope, ecm_world.hpp); none for a fixed one.
  std::optional<kinematics::EcmJoints> camera;
};

class CommandSource {
 public:
  CommandSource() = default;
  CommandSource(const CommandSource&) = delete;
  CommandSource& operator=(const CommandSource&) = delete;
  virtual ~CommandSource() = default;
  /// The command of master time t; t increases from call to call.
  [[nodiscard]] virtual ConsoleCommand at(TimeNs t) = 0;
};

/// The scripted surgeon's master samples, one per arm (the console maps them).
class PegTransferCommands final : public CommandSource {
 public:
  /// `ecm`: the camera control's script as well (WorldSetup::ecm), when the camera moves.
  explicit PegTransferCommands(PegTransferOperator op, std::optional<EcmSetup> ecm = std::nullopt);
  [[nodiscard]] ConsoleCommand at(TimeNs t) override;

 private:
  PegTransferOperator op_;
  std::optional<EcmSetup> ecm_;
};

/// The recorded end-effector poses and jaws, resampled at t, as the targets (no master).
class DavinciCommands final : public CommandSource {
 public:
  explicit DavinciCommands(std::vector<DavinciReplay> arms);
  [[nodiscard]] ConsoleCommand at(TimeNs t) override;

 private:
  std::vector<DavinciReplay> arms_;
};

/// Commands stored in a dataset: at(t) gives the targets of the last one stamped at or before t
/// (the first one before that), without its master samples: replay sends what was sent.
class RecordedCommands final : public CommandSource {
 public:
  /// `commands` sorted by stamp, not empty.
  explicit RecordedCommands(std::vector<ConsoleCommand> commands);
  [[nodiscard]] ConsoleCommand at(TimeNs t) override;

 private:
  std::vector<ConsoleCommand> commands_;
  std::size_t next_ = 0;
};

}  // namespace sarpd::sim
