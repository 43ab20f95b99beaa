#pragma once

// What `sarpd demo` and `sarpd replay` share: run the pipeline (lock-step or real time) and write
// its outputs into one folder: demo.mp4, metrics.json, timing.json, report.md with its plots.

#include <filesystem>
#include <string>

#include <sarpd/sim/pipeline.hpp>

namespace sarpd::apps {

/// A text progress bar on stderr: redrawn in place on a terminal, else one line per 10 %.
class Progress {
 public:
  explicit Progress(std::string label);
  void update(double fraction);

 private:
  std::string label_;
  bool tty_ = false;
  int last_ = -1;
};

/// Checks the input (options, dataset or scenario files) before creating `out`, then runs and
/// writes. `command` names the program's subcommand in messages ("sarpd demo").
/// Throws sarpd::Error for bad input, before anything is written.
void runPipelineAndWrite(const sim::PipelineOptions& options, bool realtime,
                         const std::filesystem::path& out, const std::string& command);

}  // namespace sarpd::apps
