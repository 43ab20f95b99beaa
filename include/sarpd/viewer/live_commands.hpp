#pragma once

// The console's command stream from a person (issue 9): the virtual masters sampled through the
// dVRK-style teleop mapping of each arm (eq. 1-2), as the scripted surgeon's are
// (sim::PegTransferCommands).

#include <vector>

#include <sarpd/sim/command_source.hpp>
#include <sarpd/teleop/teleop_mapping.hpp>
#include <sarpd/viewer/virtual_master.hpp>

namespace sarpd::viewer {

class LiveMasterCommands final : public sim::CommandSource {
 public:
  /// `master` must outlive this; one mapping and initial slave target per arm, in its order.
  LiveMasterCommands(const VirtualMaster& master,
                     const std::vector<teleop::TeleopMappingOptions>& mappings,
                     const std::vector<teleop::SlaveTarget>& initial_targets);

  [[nodiscard]] sim::ConsoleCommand at(TimeNs t) override;

 private:
  const VirtualMaster* master_;
  std::vector<teleop::TeleopMapping> mappings_;
};

}  // namespace sarpd::viewer
