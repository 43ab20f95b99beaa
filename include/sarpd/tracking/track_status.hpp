#pragma once

// The tracker's status of one tool, and which images it measures in: small enough for the
// metrics and the console's records to carry without the tracker itself.

#include <string_view>

namespace sarpd::tracking {

enum class TrackStatus {
  kInitialising,  ///< looking for the tool with wide windows; PnP once enough is seen
  kTracking,      ///< the EKF is updated with enough keypoints
  /// Updated as when tracking, but the tip's uncertainty under the EKF's covariance is above
  /// TrackerStatusOptions::max_tip_sigma_m: a lock too young or too weakly measured to trust
  /// (docs/tracking.md). The tracker works on as when tracking; only the label differs.
  kUncertain,
  kLost,  ///< no usable keypoints for a while: the last hand-eye is kept
};

/// "initialising", "tracking", "uncertain", "lost": the words of the log, the HUD and metrics.json.
[[nodiscard]] constexpr std::string_view toString(TrackStatus status) {
  switch (status) {
    case TrackStatus::kInitialising:
      return "initialising";
    case TrackStatus::kTracking:
      return "tracking";
    case TrackStatus::kUncertain:
      return "uncertain";
    case TrackStatus::kLost:
      return "lost";
  }
  return "unknown";
}

/// Which images the keypoints are measured in.
enum class TrackingEyes {
  kMono,    ///< the left image only, as the paper
  kStereo,  ///< both: the right image's keypoints constrain the depth as well
};

}  // namespace sarpd::tracking
