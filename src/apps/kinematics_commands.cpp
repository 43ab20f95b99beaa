#include "commands.hpp"

namespace sarpd::apps {

// Placeholder until the kinematics module lands.
void addKinematicsCommands(CLI::App& app) { (void)app; }

}  // namespace sarpd::apps
