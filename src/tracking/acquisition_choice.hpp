#pragma once

// Which of a region search's candidates (ToolAcquisitionResult::candidates) replaces a tool's
// estimate, if any: the rule of HandEyeTracker's stage 2, apart so that it can be tested on its
// own. Internal to the tracking module.

#include <sarpd/tracking/hand_eye_tracker.hpp>
#include <sarpd/tracking/tool_acquisition.hpp>
#include <sarpd/tracking/track_status.hpp>

namespace sarpd::tracking::detail {

/// Whether `candidate` passes the tests with `min_score` as its normalised score's floor: at
/// least min_pixels in view, at most max_ignored_share of them on a tracked tool's pixels, and
/// a score above the calibration's (`found.prior`) and the estimate's (`current`), the
/// normalised one by min_gain.
bool passesAcquisitionTests(const ToolAcquisitionCandidate& candidate,
                            const ToolAcquisitionResult& found, const SilhouetteScore& current,
                            const TrackerAcquisitionOptions& options, double min_score);

/// Whether `candidate` shows at least lost_min_view_share of the pixels (silhouette and
/// ignored) that the estimate (`current`) puts in view, where the tool's `status` is kLost and
/// the estimate is its last lock; true for any other status.
bool showsAsMuchAsTheLostLock(const ToolAcquisitionCandidate& candidate,
                              const SilhouetteScore& current, TrackStatus status,
                              const TrackerAcquisitionOptions& options);

/// The nats chain's best when it passes the tests with min_score, else the share chain's when
/// it passes them with share_min_score and shows as much of a lost tool as its lock, else none
/// (nullptr). The share chain finds a tool of which a small part is in view, but takes a wrong
/// lock more often (docs/tracking.md). The pointer is into `found`.
const ToolAcquisitionCandidate* chooseAcquisition(const ToolAcquisitionResult& found,
                                                  const SilhouetteScore& current,
                                                  TrackStatus status,
                                                  const TrackerAcquisitionOptions& options);

}  // namespace sarpd::tracking::detail
