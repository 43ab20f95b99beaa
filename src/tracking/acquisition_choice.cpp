#include "acquisition_choice.hpp"

#include <algorithm>

namespace sarpd::tracking::detail {

bool passesAcquisitionTests(const ToolAcquisitionCandidate& candidate,
                            const ToolAcquisitionResult& found, const SilhouetteScore& current,
                            const TrackerAcquisitionOptions& options, double min_score) {
  const SilhouetteScore& s = candidate.score;
  const double in_view = s.silhouette_px + s.ignored_px;
  // On the other tool: placed there by that tool's fringe.
  if (s.ignored_px > options.max_ignored_share * in_view) return false;
  return s.normalised >= min_score && s.silhouette_px >= options.min_pixels &&
         s.score > std::max(found.prior.score, current.score) &&
         s.normalised >= std::max(found.prior.normalised, current.normalised) + options.min_gain;
}

const ToolAcquisitionCandidate* chooseAcquisition(const ToolAcquisitionResult& found,
                                                  const SilhouetteScore& current,
                                                  const TrackerAcquisitionOptions& options) {
  const auto& c = found.candidates;
  if (!c.empty() && passesAcquisitionTests(c[0], found, current, options, options.min_score))
    return &c[0];
  if (c.size() > 1 &&
      passesAcquisitionTests(c[1], found, current, options, options.share_min_score))
    return &c[1];
  return nullptr;
}

}  // namespace sarpd::tracking::detail
