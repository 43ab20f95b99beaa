#pragma once

// The console's command stream, one ConsoleCommand per master sample: the slave targets the
// teleop mapping (eq. 1-2) produces for each arm, and the master samples they came from when
// there is a master. Three sources give it: the scripted peg-transfer surgeon through the mapping,
// the recorded da Vinci targets (docs/demo.md: the recording is of the slave, so its poses are
// the commands), and the commands stored in a dataset.

#include <memory>
#include <vector>

#include <sarpd/sim/davinci_replay.hpp>
#include <sarpd/sim/peg_transfer_operator.hpp>
#include <sarpd/teleop/messages.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>

namespace sarpd::sim {

struct ConsoleCommand {
  TimeNs stamp = 0;
  std::vector<teleop::SlaveTarget> targets;  ///< one per arm
  std::vector<teleop::MasterSample> master;  ///< one per arm, or empty (no master)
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

/// The scripted surgeon's master samples through one TeleopMapping per arm.
class PegTransferCommands final : public CommandSource {
 public:
  explicit PegTransferCommands(PegTransferOperator op);
  [[nodiscard]] ConsoleCommand at(TimeNs t) override;

 private:
  PegTransferOperator op_;
  std::vector<teleop::TeleopMapping> mappings_;
};

/// The recorded end-effector poses and jaws, resampled at t, as the targets (no master).
class DavinciCommands final : public CommandSource {
 public:
  explicit DavinciCommands(std::vector<DavinciReplay> arms);
  [[nodiscard]] ConsoleCommand at(TimeNs t) override;

 private:
  std::vector<DavinciReplay> arms_;
};

/// Commands stored in a dataset: at(t) gives the last one stamped at or before t (the first one
/// before that).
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
