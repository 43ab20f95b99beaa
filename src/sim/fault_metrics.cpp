#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/sim/fault_metrics.hpp>

namespace sarpd::sim {

namespace {

double rounded(double v) {
  return std::round(v * 1e6) / 1e6;
}

/// A display that shows the run as it should be: a good new frame, every tool tracked and its
/// prediction where the robot went.
bool recovered(const FrameMetrics& fm, double iou_min) {
  if (fm.repeated || fm.stale) return false;
  return std::all_of(fm.tools.begin(), fm.tools.end(), [iou_min](const ToolFrameMetrics& tool) {
    if (tool.tracking_status && *tool.tracking_status != tracking::TrackStatus::kTracking)
      return false;
    return tool.prediction_iou && *tool.prediction_iou >= iou_min;
  });
}

nlohmann::json linkJson(const teleop::DelayChannelStats& s) {
  return {{"sent", s.sent},
          {"lost", s.lost},
          {"outage_lost", s.outage_lost},
          {"delivered", s.delivered},
          {"duplicated", s.duplicated}};
}

}  // namespace

void FaultRecoveryOptions::validate() const {
  if (!(iou_min >= 0.0 && iou_min <= 1.0))
    throw Error::inOptions("FaultRecoveryOptions", "iou_min",
                           fmt::format("must be in [0, 1], got {}", iou_min));
}

std::vector<FaultRecovery> timeRecoveries(const std::vector<FaultEvent>& events,
                                          const std::vector<FrameMetrics>& frames,
                                          const FaultRecoveryOptions& options) {
  options.validate();
  std::vector<FaultRecovery> out;
  for (const FaultEvent& event : events) {
    FaultRecovery r{event, std::nullopt};
    for (const FrameMetrics& fm : frames) {
      const double t_s = teleop::nsToSeconds(fm.t);
      if (t_s < event.settles_at_s || !recovered(fm, options.iou_min)) continue;
      r.recovery_s = t_s - event.settles_at_s;
      break;
    }
    out.push_back(std::move(r));
  }
  return out;
}

FaultSummary summarizeFaults(const FaultSchedule& schedule, double half_delay_s,
                             const std::vector<FrameMetrics>& frames,
                             const FaultRecoveryOptions& options) {
  FaultSummary s;
  s.schedule = schedule.name;
  s.faults = timeRecoveries(faultEvents(schedule, half_delay_s), frames, options);
  for (const FaultRecovery& r : s.faults) {
    if (!r.recovery_s) {
      ++s.unrecovered;
      continue;
    }
    s.recovery_s_max = std::max(s.recovery_s_max.value_or(0.0), *r.recovery_s);
  }
  if (s.unrecovered > 0) s.recovery_s_max.reset();
  for (const FrameMetrics& fm : frames) {
    s.repeated_frames += fm.repeated ? 1 : 0;
    s.stale_frames += fm.stale ? 1 : 0;
  }
  return s;
}

nlohmann::json faultsJson(const FaultSummary& summary) {
  nlohmann::json events = nlohmann::json::array();
  for (const FaultRecovery& r : summary.faults) {
    events.push_back({{"kind", r.event.kind},
                      {"start_s", rounded(r.event.start_s)},
                      {"end_s", rounded(r.event.end_s)},
                      {"settles_at_s", rounded(r.event.settles_at_s)},
                      {"recovery_s", r.recovery_s ? nlohmann::json(rounded(*r.recovery_s))
                                                  : nlohmann::json(nullptr)}});
  }
  nlohmann::json rejected = nlohmann::json::object();
  for (std::size_t k = 1; k < console::kFrameRejectionCount; ++k)
    rejected[std::string(toString(static_cast<FrameRejection>(k)))] = summary.rejected.frames[k];
  rejected["master commands"] = summary.rejected.master_commands;
  return {
      {"schedule", summary.schedule},
      {"recovery_s_max", summary.recovery_s_max ? nlohmann::json(rounded(*summary.recovery_s_max))
                                                : nlohmann::json(nullptr)},
      {"unrecovered", summary.unrecovered},
      {"rejected_inputs", summary.rejected.total()},
      {"rejected", rejected},
      {"nan_in_commands", summary.nan_in_commands},
      {"repeated_frames", summary.repeated_frames},
      {"stale_frames", summary.stale_frames},
      {"events", events},
      {"link",
       {{"to_robot", linkJson(summary.to_robot)}, {"to_console", linkJson(summary.to_console)}}}};
}

}  // namespace sarpd::sim
