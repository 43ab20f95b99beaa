#pragma once

// The pipeline (pipeline.hpp) in lock-step on a simulated clock that jumps from event to event
// (master sample, camera frame, a delivery on either link), in integer nanoseconds: the same
// options give the same metrics.json byte for byte. Only timing.json (wall clock) differs.
//
// THREADING: creates its own headless GL context on the calling thread.

#include <sarpd/sim/pipeline.hpp>

namespace sarpd::sim {

/// Runs the console from t = 0 to the end. Throws sarpd::Error for set-up problems (no GL
/// context, unreadable files); per-frame problems are statuses inside the metrics.
[[nodiscard]] PipelineResult runLockstep(const PipelineOptions& options,
                                         const FrameSink& sink = {});
/// The same with the parts already made from `options` (makePipelineParts), e.g. to check the
/// input before creating an output folder.
[[nodiscard]] PipelineResult runLockstep(const PipelineParts& parts, const PipelineOptions& options,
                                         const FrameSink& sink = {});

}  // namespace sarpd::sim
