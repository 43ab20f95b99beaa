#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/viewer/live_commands.hpp>

namespace sarpd::viewer {

LiveMasterCommands::LiveMasterCommands(const VirtualMaster& master,
                                       const std::vector<teleop::TeleopMappingOptions>& mappings,
                                       const std::vector<teleop::SlaveTarget>& initial_targets)
    : master_(&master) {
  if (mappings.size() != master.armCount() || initial_targets.size() != master.armCount())
    throw Error(fmt::format("LiveMasterCommands: {} masters, {} mappings, {} initial targets",
                            master.armCount(), mappings.size(), initial_targets.size()));
  for (std::size_t a = 0; a < mappings.size(); ++a)
    mappings_.emplace_back(mappings[a], initial_targets[a]);
}

sim::ConsoleCommand LiveMasterCommands::at(TimeNs t) {
  sim::ConsoleCommand c;
  c.stamp = t;
  for (std::size_t a = 0; a < mappings_.size(); ++a) {
    const teleop::MasterSample sample = master_->sample(a, t);
    mappings_[a].update(sample);
    c.master.push_back(sample);
    c.targets.push_back(mappings_[a].target());
  }
  return c;
}

}  // namespace sarpd::viewer
