#include "pipeline_drivers.hpp"

namespace sarpd::sim {

teleop::DelayChannelOptions linkOptions(const PipelineParts& parts, const PipelineOptions& options,
                                        LinkDirection direction) {
  teleop::DelayChannelOptions link;
  link.delay_s = 0.5 * options.delay_s;
  link.seed = parts.run.seed;
  switch (direction) {
    case LinkDirection::kToRobot:
      link.windows = parts.faults.to_robot;
      break;
    case LinkDirection::kToConsole:
      link.seed = ~parts.run.seed;  // another stream (seeds are hashed before use)
      link.windows = parts.faults.to_console;
      break;
    case LinkDirection::kTruth:
      break;
  }
  return link;
}

console::ConsoleConfig consoleConfig(const PipelineParts& parts, const PipelineOptions& options,
                                     bool asynchronous_tracking) {
  console::ConsoleConfig config;
  config.arms = parts.console_arms;
  config.rig = parts.world.rig_calibrated;
  console::ConsoleOptions& c = config.options;
  c.delay_s = options.delay_s;
  c.prediction = options.prediction;
  c.predictor.model = options.predictor;
  c.tracking = options.tracking;
  c.tracking_eyes = options.tracking_eyes;
  c.tracking_acquisition = options.tracking_acquisition;
  c.tracking_window_solve = options.tracking_window_solve;
  c.tissue = options.tissue;
  c.camera.view = options.view;
  c.asynchronous_tracking = asynchronous_tracking;
  if (const std::optional<EcmSetup>& ecm = parts.world.ecm)
    config.ecm = console::ConsoleEcm{ecm->definition, ecm->T_tip_cam_calibrated, ecm->q_home};
  return config;
}

std::optional<FaultSummary> faultResult(const PipelineParts& parts, const PipelineOptions& options,
                                        const std::vector<FrameMetrics>& frames,
                                        const console::RejectedInputs& rejected,
                                        std::size_t nan_in_commands,
                                        const teleop::DelayChannelStats& to_robot,
                                        const teleop::DelayChannelStats& to_console) {
  if (parts.faults.empty()) return std::nullopt;
  FaultSummary s = summarizeFaults(parts.faults, 0.5 * options.delay_s, frames);
  s.rejected = rejected;
  s.nan_in_commands = nan_in_commands;
  s.to_robot = to_robot;
  s.to_console = to_console;
  return s;
}

}  // namespace sarpd::sim
