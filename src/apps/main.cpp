#include <cstdio>
#include <exception>

#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <sarpd/common/data_dir.hpp>
#include <sarpd/common/error.hpp>

#include "commands.hpp"
#include "version.hpp"

namespace {

// Exit codes: 0 success, 2 bad input or usage (a message on stderr), 1 an unexpected failure.
constexpr int kExitBadInput = 2;
constexpr int kExitInternal = 1;

int run(int argc, char** argv) {
  CLI::App app{
      "sarpd: stereoscopic augmented-reality predictive display for surgical robots "
      "teleoperated under delay",
      "sarpd"};
  // The version, the commit and where the shipped data is read from (installed or the source's).
  app.set_version_flag("--version",
                       fmt::format("sarpd {} (commit {})\ndata: {}", sarpd::apps::kVersion,
                                   sarpd::apps::kGitCommit, sarpd::shippedDataDir().string()));
  // A usage error is one line, as every other bad input is.
  app.failure_message([](const CLI::App*, const CLI::Error& e) {
    return fmt::format("sarpd: error: {} (see --help)\n", e.what());
  });
  app.require_subcommand(1);
  sarpd::apps::addKinematicsCommands(app);
  sarpd::apps::addCameraCommands(app);
  sarpd::apps::addRenderCommands(app);
  sarpd::apps::addDemoCommands(app);
  sarpd::apps::addSimCommands(app);
  sarpd::apps::addReplayCommands(app);
  sarpd::apps::addTrackCommands(app);
  sarpd::apps::addBenchConsoleCommands(app);
  sarpd::apps::addCalibrateCommands(app);
  sarpd::apps::addStudyCommands(app);
  sarpd::apps::addViewCommands(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);  // prints help, version or the parse error
    return code == 0 ? 0 : kExitBadInput;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const sarpd::Error& e) {
    std::fputs(fmt::format("sarpd: error: {}\n", e.what()).c_str(), stderr);
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fputs(fmt::format("sarpd: internal error: {}\n", e.what()).c_str(), stderr);
    return kExitInternal;
  }
}
