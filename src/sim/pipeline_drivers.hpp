#pragma once

// What the lock-step and the real-time drivers build alike (internal to sim_pipeline): the
// console's config, the link's channels, the demo's video frame and the fault summary of a run.

#include <cstddef>
#include <optional>
#include <vector>

#include <sarpd/console/console.hpp>
#include <sarpd/console/frame_check.hpp>
#include <sarpd/sim/fault_metrics.hpp>
#include <sarpd/sim/pipeline.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

enum class LinkDirection {
  kToRobot,    ///< the commands
  kToConsole,  ///< the frames the console shows
  kTruth,      ///< the frames' ground truth for the metrics: d/2 exactly, never faulted
};

/// d/2 and the schedule's windows for that direction. The two directions draw from different
/// seeds, so that their losses and jitter are independent.
[[nodiscard]] teleop::DelayChannelOptions linkOptions(const PipelineParts& parts,
                                                      const PipelineOptions& options,
                                                      LinkDirection direction);

/// The console of a run; `asynchronous_tracking` in real time.
[[nodiscard]] console::ConsoleConfig consoleConfig(const PipelineParts& parts,
                                                   const PipelineOptions& options,
                                                   bool asynchronous_tracking);

/// The run's fault summary, or nothing without a schedule.
[[nodiscard]] std::optional<FaultSummary> faultResult(const PipelineParts& parts,
                                                      const PipelineOptions& options,
                                                      const std::vector<FrameMetrics>& frames,
                                                      const console::RejectedInputs& rejected,
                                                      std::size_t nan_in_commands,
                                                      const teleop::DelayChannelStats& to_robot,
                                                      const teleop::DelayChannelStats& to_console);

}  // namespace sarpd::sim
