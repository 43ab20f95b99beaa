#include "commands.hpp"

namespace sarpd::apps {

// Placeholder until the camera module lands.
void addCameraCommands(CLI::App& app) { (void)app; }

}  // namespace sarpd::apps
