#include "acquisition_choice.hpp"

#include <algorithm>

namespace sarpd::tracking::detail {

namespace {

double pixelsInView(const SilhouetteScore& s) {
  return s.silhouette_px + s.ignored_px;
}

}  // namespace

bool passesAcquisitionTests(const ToolAcquisitionCandidate& candidate,
                            const ToolAcquisitionResult& found, const SilhouetteScore& current,
                            const TrackerAcquisitionOptions& options, double min_score) {
  const SilhouetteScore& s = candidate.score;
  // On the other tool: placed there by that tool's fringe.
  if (s.ignored_px > options.max_ignored_share * pixelsInView(s)) return false;
  return s.normalised >= min_score && s.silhouette_px >= options.min_pixels &&
         s.score > std::max(found.prior.score, current.score) &&
         s.normalised >= std::max(found.prior.normalised, current.normalised) + options.min_gain;
}

bool showsAsMuchAsTheLostLock(const ToolAcquisitionCandidate& candidate,
                              const SilhouetteScore& current, TrackStatus status,
                              const TrackerAcquisitionOptions& options) {
  // A lock lost with its tool still in view, by the joints: the tool is hidden there (tissue,
  // a flap), and a candidate that shows less of it is a part of a tool found elsewhere.
  return status != TrackStatus::kLost ||
         pixelsInView(candidate.score) >= options.lost_min_view_share * pixelsInView(current);
}

const ToolAcquisitionCandidate* chooseAcquisition(const ToolAcquisitionResult& found,
                                                  const SilhouetteScore& current,
                                                  TrackStatus status,
                                                  const TrackerAcquisitionOptions& options) {
  const auto& c = found.candidates;
  if (!c.empty() && passesAcquisitionTests(c[0], found, current, options, options.min_score))
    return &c[0];
  if (c.size() > 1 &&
      passesAcquisitionTests(c[1], found, current, options, options.share_min_score) &&
      showsAsMuchAsTheLostLock(c[1], current, status, options))
    return &c[1];
  return nullptr;
}

}  // namespace sarpd::tracking::detail
