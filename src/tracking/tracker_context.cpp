// Stage 5 of HandEyeTracker::track, per tool and eye: the geometric context
// (geometric_context.hpp) keeps the detections whose layout agrees with the projection; the
// kept keypoints and the shaft's edge points found are what the EKF and the window are given.

#include <algorithm>
#include <cstddef>
#include <string>
#include <vector>

#include <sarpd/tracking/geometric_context.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

void HandEyeTracker::keepConsistent(detail::TrackFrame& frame) {
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    detail::ToolFrame& tf = frame.tools[t];
    if (tf.fk == nullptr) continue;
    const ToolState& s = tools_[t];
    ToolTrackResult& r = frame.results[t];
    for (detail::EyeTask& task : frame.tasks) {
      if (task.tool != t) continue;
      std::vector<ContextDetection> detections;
      std::vector<std::size_t> index;
      for (std::size_t i = 0; i < task.searches.size(); ++i) {
        const detail::Search& search = task.searches[i];
        ++r.templates;
        r.search_radius_px = std::max(r.search_radius_px, search.radius);
        if (!search.match.found()) continue;
        ++r.found;
        detections.push_back({search.predicted,
                              geometry::Vec2(search.match.anchor_px.x, search.match.anchor_px.y),
                              search.match.score});
        index.push_back(i);
      }
      const GeometricContextResult context = checkGeometricContext(detections, options_.context);
      std::vector<KeypointMeasurement>& kept = task.kept;
      std::vector<bool> kept_flag(task.searches.size(), false);
      for (std::size_t d = 0; d < detections.size(); ++d) {
        if (!context.decisions[d].kept()) continue;
        kept.push_back({detections[d].detected_px, task.searches[index[d]].p_base});
        kept_flag[index[d]] = true;
        tf.score_sum += detections[d].score;
      }
      r.kept += kept.size();
      for (std::size_t i = 0; i < task.searches.size(); ++i) {
        const detail::Search& search = task.searches[i];
        traces_.push_back(
            {t, task.eye,
             search.keypoint == detail::kSurfaceKeypoint ? std::string("surface")
                                                         : s.tool.keypoints[search.keypoint].name,
             detail::toFullSize(search.predicted, working_factor_),
             detail::toFullSize(geometry::Vec2(search.match.anchor_px.x, search.match.anchor_px.y),
                                working_factor_),
             search.match.score, search.match.found(), kept_flag[i]});
      }
      if (task.eye == 0) tf.left_kept = kept;
      for (const detail::EdgeSearch& e : task.edges) {
        if (!e.offset) continue;
        kept.push_back({e.predicted + *e.offset * e.normal, e.p_base, e.normal});
      }
      if (options_.window.enabled) {
        for (const KeypointMeasurement& k : kept)
          tf.window_frame.push_back({static_cast<std::size_t>(task.eye), k});
      }
    }
  }
}

}  // namespace sarpd::tracking
