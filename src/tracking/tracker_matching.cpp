// Stage 4 of HandEyeTracker::track: per tool and eye the 1D searches for the shaft's edges and
// the response maps over the searches' windows, then every template matched in them.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include <opencv2/core/utility.hpp>

#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

namespace {

/// Mean of the colour channels at a sub-pixel position (bilinear); nullopt outside the image.
std::optional<double> greyAt(const cv::Mat& bgr, double x, double y) {
  const int x0 = static_cast<int>(std::floor(x));
  const int y0 = static_cast<int>(std::floor(y));
  if (x0 < 0 || y0 < 0 || x0 + 1 >= bgr.cols || y0 + 1 >= bgr.rows) return std::nullopt;
  const double fx = x - x0;
  const double fy = y - y0;
  const auto g = [&](int xx, int yy) {
    const cv::Vec3b& p = bgr.at<cv::Vec3b>(yy, xx);
    return (static_cast<double>(p[0]) + p[1] + p[2]) / 3.0;
  };
  return (1 - fy) * ((1 - fx) * g(x0, y0) + fx * g(x0 + 1, y0)) +
         fy * ((1 - fx) * g(x0, y0 + 1) + fx * g(x0 + 1, y0 + 1));
}

/// The strongest grey-level step along uv + s n, |s| <= radius, to sub-pixel; nullopt when it is
/// weaker than min_step or another step 3 px or more away is nearly as strong.
std::optional<double> findEdge(const cv::Mat& bgr, const geometry::Vec2& uv,
                               const geometry::Vec2& n, int radius, double min_step,
                               double ambiguity) {
  const int count = 2 * radius + 3;
  std::vector<double> grey(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    const double s = i - radius - 1;
    const auto v = greyAt(bgr, uv.x() + s * n.x(), uv.y() + s * n.y());
    if (!v) return std::nullopt;
    grey[static_cast<std::size_t>(i)] = *v;
  }
  std::vector<double> step(static_cast<std::size_t>(count), 0.0);
  int best = -1;
  for (int i = 1; i + 1 < count; ++i) {
    step[static_cast<std::size_t>(i)] =
        std::abs(grey[static_cast<std::size_t>(i + 1)] - grey[static_cast<std::size_t>(i - 1)]);
    if (best < 0 || step[static_cast<std::size_t>(i)] > step[static_cast<std::size_t>(best)])
      best = i;
  }
  const double peak = step[static_cast<std::size_t>(best)];
  if (!(peak >= min_step) || best <= 1 || best + 2 >= count) return std::nullopt;
  for (int i = 1; i + 1 < count; ++i) {
    if (std::abs(i - best) >= 3 && step[static_cast<std::size_t>(i)] > ambiguity * peak)
      return std::nullopt;
  }
  // A parabola through the peak and its neighbours.
  const double a = step[static_cast<std::size_t>(best - 1)];
  const double c = step[static_cast<std::size_t>(best + 1)];
  const double denom = a - 2.0 * peak + c;
  const double sub = denom < 0.0 ? std::clamp(0.5 * (a - c) / denom, -0.5, 0.5) : 0.0;
  return best - radius - 1 + sub;
}

}  // namespace

void HandEyeTracker::matchTemplates(detail::TrackFrame& frame) const {
  const TrackerMatchingOptions& mo = options_.matching;
  // One tool in one eye: the 1D searches for the shaft's edges, and the response maps over its
  // searches' windows.
  const auto prepare = [&](detail::EyeTask& task) {
    const camera::CameraModel& cam = task.eye == 0 ? working_rig_.left : working_rig_.right;
    const auto edges_start = std::chrono::steady_clock::now();
    const cv::Mat& eye_image = frame.working[static_cast<std::size_t>(task.eye)];
    for (detail::EdgeSearch& e : task.edges) {
      e.offset =
          findEdge(eye_image, e.predicted, e.normal, e.radius, mo.edge_min_step, mo.edge_ambiguity);
    }
    task.edges_s = detail::secondsSince(edges_start);
    if (task.searches.empty()) return;
    const auto maps_start = std::chrono::steady_clock::now();
    task.maps = computeResponseMaps(eye_image, task.region & cv::Rect(0, 0, cam.width, cam.height),
                                    options_.templates.gradient);
    task.response_maps_s = detail::secondsSince(maps_start);
  };
  cv::parallel_for_(cv::Range(0, static_cast<int>(frame.tasks.size())),
                    [&](const cv::Range& range) {
                      for (int i = range.start; i < range.end; ++i)
                        prepare(frame.tasks[static_cast<std::size_t>(i)]);
                    });
  // The matches in a loop of their own: a tool's share of them differs from the other's by
  // several times, and the tasks are only four (as the template cuts of stage 3).
  std::vector<std::pair<std::size_t, std::size_t>> matches;  // (task, search)
  for (std::size_t i = 0; i < frame.tasks.size(); ++i)
    for (std::size_t k = 0; k < frame.tasks[i].searches.size(); ++k)
      matches.emplace_back(i, k);
  std::vector<double> match_s(matches.size(), 0.0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(matches.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const auto match_start = std::chrono::steady_clock::now();
      const auto [t, k] = matches[static_cast<std::size_t>(i)];
      detail::Search& search = frame.tasks[t].searches[k];
      search.match = matchTemplate(frame.tasks[t].maps, search.templ,
                                   cv::Point2d(search.predicted.x(), search.predicted.y()),
                                   search.radius, mo.match);
      match_s[static_cast<std::size_t>(i)] = detail::secondsSince(match_start);
    }
  });
  for (std::size_t i = 0; i < matches.size(); ++i)
    frame.tasks[matches[i].first].matching_s += match_s[i];
}

}  // namespace sarpd::tracking
