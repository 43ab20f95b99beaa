#pragma once

// The pipeline (pipeline.hpp) in real time: the robot side and the console side each on their
// own thread with their own GL context, the two DelayChannels between them, one WallClock. The
// robot takes a camera frame every 1 / frame_rate_hz (skipping the ones it is too late for); the
// console samples the master at control_rate_hz and displays each frame as it arrives (only the
// newest when several are waiting). Same stages as runLockstep; what differs is that time is the
// wall clock, so the metrics measure this machine too (docs/demo.md).

#include <sarpd/sim/pipeline.hpp>

namespace sarpd::sim {

/// Runs for duration_s of wall time (plus start-up). Throws sarpd::Error for set-up problems;
/// an exception on either thread stops both and is rethrown here. `sink` is called on the
/// console's thread.
[[nodiscard]] PipelineResult runRealtime(const PipelineOptions& options,
                                         const FrameSink& sink = {});
/// The same with the parts already made from `options` (makePipelineParts), e.g. to check the
/// input before creating an output folder.
[[nodiscard]] PipelineResult runRealtime(const PipelineParts& parts, const PipelineOptions& options,
                                         const FrameSink& sink = {});

}  // namespace sarpd::sim
