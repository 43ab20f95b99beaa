#pragma once

// A scenario's robot-side frames in memory, for benchmarks and tests that need real simulated
// images and joints without writing a dataset: the same loop as `sarpd sim record` (commands at
// the control rate, frames at the frame rate, no delay).

#include <cstddef>
#include <vector>

#include <sarpd/sim/robot_side.hpp>
#include <sarpd/sim/scenario.hpp>
#include <sarpd/sim/world_setup.hpp>

namespace sarpd::sim {

struct FrameSequence {
  WorldSetup world;
  std::vector<RobotFrame> frames;
};

/// The first `count` frames of the scenario. Makes its own headless GL context (none may be
/// current on the calling thread). Throws sarpd::Error for bad options.
[[nodiscard]] FrameSequence simulateFrames(const ScenarioOptions& scenario, std::size_t count,
                                           double frame_rate_hz = 30.0,
                                           double control_rate_hz = 100.0);

}  // namespace sarpd::sim
