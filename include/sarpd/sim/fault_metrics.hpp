#pragma once

// What a fault schedule did to a run and how the console took it (issue 10): metrics.json's
// `faults` object. The recovery of each fault is timed from the moment its last effect reaches
// the console (FaultEvent::settles_at_s) to the first display at or after it that shows a good
// new frame, not stale, with every tool tracked (when tracking is on) and every prediction IoU
// at or above `iou_min`.

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sarpd/console/frame_check.hpp>
#include <sarpd/sim/fault_schedule.hpp>
#include <sarpd/sim/metrics.hpp>
#include <sarpd/teleop/delay_channel.hpp>

namespace sarpd::sim {

using console::FrameRejection;
using console::RejectedInputs;

struct FaultRecovery {
  FaultEvent event;
  /// Seconds from event.settles_at_s to the first recovered display; nullopt: none before the
  /// run ended.
  std::optional<double> recovery_s;
};

struct FaultSummary {
  std::string schedule;  ///< FaultSchedule::name
  std::vector<FaultRecovery> faults;
  /// The longest recovery; nullopt when a fault never recovered (or there were none).
  std::optional<double> recovery_s_max;
  std::size_t unrecovered = 0;
  RejectedInputs rejected;
  /// Non-finite numbers in the commands the console sent to the robot (must be 0).
  std::size_t nan_in_commands = 0;
  std::size_t repeated_frames = 0;  ///< displays of a frame shown before (the rate kept)
  std::size_t stale_frames = 0;     ///< displays the HUD marked stale
  teleop::DelayChannelStats to_robot;
  teleop::DelayChannelStats to_console;
};

struct FaultRecoveryOptions {
  double iou_min = 0.8;  ///< the issue's "prediction IoU back above 0.8"
  void validate() const;
};

/// Times each fault's recovery over the displayed frames (in display order).
[[nodiscard]] std::vector<FaultRecovery> timeRecoveries(const std::vector<FaultEvent>& events,
                                                        const std::vector<FrameMetrics>& frames,
                                                        const FaultRecoveryOptions& options = {});

/// The summary of a run with a schedule: the recoveries, the counts of repeated and stale
/// displays; the caller fills in the rejections, the commands' NaNs and the link statistics.
[[nodiscard]] FaultSummary summarizeFaults(const FaultSchedule& schedule, double half_delay_s,
                                           const std::vector<FrameMetrics>& frames,
                                           const FaultRecoveryOptions& options = {});

/// metrics.json's `faults` object (keys in docs/metrics.md; numbers rounded to 6 decimals).
[[nodiscard]] nlohmann::json faultsJson(const FaultSummary& summary);

}  // namespace sarpd::sim
