#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/cylinder_silhouette.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "HandEyeTrackerOptions";
/// The keypoint index of a surface point (hand_eye_tracker.hpp's surface_keypoints).
constexpr std::size_t kSurfaceKeypoint = static_cast<std::size_t>(-1);

/// One keypoint's search in one eye.
struct Search {
  std::size_t keypoint = 0;
  geometry::Vec2 predicted = geometry::Vec2::Zero();  ///< working pixels
  geometry::Vec3 p_base = geometry::Vec3::Zero();
  GradientTemplate templ;
  int radius = 0;
  MatchResult match;
};

/// One point of a shaft's silhouette line and its 1D search.
struct EdgeSearch {
  geometry::Vec2 predicted = geometry::Vec2::Zero();  ///< working pixels
  geometry::Vec2 normal = geometry::Vec2::Zero();     ///< unit, away from the shaft's axis
  geometry::Vec3 p_base = geometry::Vec3::Zero();
  int radius = 0;
  std::optional<double> offset;  ///< along the normal, when an edge was found
};

/// A point whose template is still to be cut from the raster: a search once it has one.
struct PendingSearch {
  Search search;
  cv::Rect patch;      ///< in the raster
  cv::Point2d anchor;  ///< in the raster
  bool ok = false;     ///< the template was cut
  double seconds = 0.0;
};

/// The work of one tool in one eye: its raster, templates, response maps and matches.
struct EyeTask {
  std::size_t tool = 0;
  int eye = 0;
  ToolRaster raster;
  RenderGradients raster_gradients;  ///< over the pending searches' patches
  std::vector<PendingSearch> pending;
  std::vector<Search> searches;
  std::vector<EdgeSearch> edges;
  ResponseMaps maps;  ///< of the eye's image over the searches' windows
  double templates_s = 0.0;
  double edges_s = 0.0;
  double response_maps_s = 0.0;
  double matching_s = 0.0;
};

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

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

bool finiteFk(const kinematics::PsmFk& fk) {
  return std::all_of(fk.T_base_link.begin(), fk.T_base_link.end(),
                     [](const geometry::Pose& T) { return T.matrix().allFinite(); });
}

std::string imageProblem(const cv::Mat& image, const camera::CameraModel& camera,
                         std::string_view which) {
  if (image.empty()) return fmt::format("{} image is empty", which);
  if (image.type() != CV_8UC3) return fmt::format("{} image is not BGR 8-bit", which);
  if (image.cols != camera.width || image.rows != camera.height) {
    return fmt::format("{} image is {}x{}, the calibration's is {}x{}", which, image.cols,
                       image.rows, camera.width, camera.height);
  }
  return {};
}

geometry::Vec2 toFullSize(const geometry::Vec2& uv, int factor) {
  // Pixel centres at integers: (u + 0.5) * f - 0.5 (camera::resampled's convention).
  return (uv.array() + 0.5) * factor - 0.5;
}

geometry::Mat6 diagonalCovariance(double sigma_t, double sigma_r) {
  geometry::Mat6 P = geometry::Mat6::Zero();
  P.diagonal() << geometry::Vec3::Constant(sigma_t * sigma_t),
      geometry::Vec3::Constant(sigma_r * sigma_r);
  return P;
}

}  // namespace

void HandEyeTrackerOptions::validate() const {
  ekf.validate();
  gradient.validate();
  templates.validate();
  match.validate();
  context.validate();
  pnp.validate();
  pnp_frames.validate();
  reinit.validate();
  filter.validate();
  raster.validate();
  acquisition_search.validate();
  acquisition_colours.validate();
  window.validate();
  const auto positive_int = [](const char* field, int v, int lo, int hi) {
    if (v < lo || v > hi)
      throw Error::inOptions(kOptions, field,
                             fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  };
  positive_int("patch_radius_px", patch_radius_px, 4, 200);
  positive_int("search_radius_min_px", search_radius_min_px, 1, 500);
  positive_int("search_radius_max_px", search_radius_max_px, search_radius_min_px, 500);
  positive_int("max_working_width", max_working_width, 160, 100000);
  positive_int("confirm_updates", confirm_updates, 1, 1000);
  positive_int("surface_keypoints", surface_keypoints, 0, 256);
  positive_int("acquisition_min_pixels", acquisition_min_pixels, 1, 1000000);
  if (min_keypoints < 1)
    throw Error::inOptions(kOptions, "min_keypoints", "must be at least 1, got 0");
  const auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
  };
  positive("lost_after_s", lost_after_s);
  positive("keypoint_depth_tolerance_m", keypoint_depth_tolerance_m);
  positive("initial_gate_chi2", initial_gate_chi2);
  positive("pnp_sigma_translation_m", pnp_sigma_translation_m);
  positive("pnp_sigma_rotation_rad", pnp_sigma_rotation_rad);
  positive("acquisition_interval_s", acquisition_interval_s);
  positive("acquired_sigma_translation_m", acquired_sigma_translation_m);
  positive("acquired_sigma_rotation_rad", acquired_sigma_rotation_rad);
  positive("window_solve_interval_s", window_solve_interval_s);
  if (!(acquisition_min_score > -1.0 && acquisition_min_score <= 1.0))
    throw Error::inOptions(kOptions, "acquisition_min_score",
                           fmt::format("must be in (-1, 1], got {}", acquisition_min_score));
  if (!(acquisition_max_share >= 0.0 && acquisition_max_share <= 1.0))
    throw Error::inOptions(
        kOptions, "acquisition_max_share",
        fmt::format("must be in [0, 1] (0 = no limit), got {}", acquisition_max_share));
  if (!(std::isfinite(acquisition_min_gain) && acquisition_min_gain >= 0.0))
    throw Error::inOptions(kOptions, "acquisition_min_gain",
                           fmt::format("must be finite and >= 0, got {}", acquisition_min_gain));
}

HandEyeTracker::HandEyeTracker(camera::StereoRig rig, std::vector<TrackerTool> tools,
                               HandEyeTrackerOptions options)
    : rig_(std::move(rig)), options_(std::move(options)) {
  options_.validate();
  if (options_.eyes == TrackingEyes::kStereo) {
    rig_.validate();
  } else {
    rig_.left.validate();
  }
  if (tools.empty()) throw Error("HandEyeTracker: no tools to track");
  working_factor_ = (rig_.left.width + options_.max_working_width - 1) / options_.max_working_width;
  working_rig_ = rig_;
  if (working_factor_ > 1) {
    working_rig_.left = camera::resampled(rig_.left, rig_.left.width / working_factor_,
                                          rig_.left.height / working_factor_);
    if (options_.eyes == TrackingEyes::kStereo) {
      working_rig_.right = camera::resampled(rig_.right, rig_.right.width / working_factor_,
                                             rig_.right.height / working_factor_);
    }
  }
  window_eyes_.push_back({working_rig_.left, geometry::Pose::Identity()});
  if (options_.eyes == TrackingEyes::kStereo)
    window_eyes_.push_back({working_rig_.right, working_rig_.T_right_left});
  scoring_camera_ = scoringCamera(working_rig_.left, options_.acquisition_search);
  for (TrackerTool& t : tools) {
    if (t.keypoints.empty())
      throw Error(fmt::format("HandEyeTracker: tool '{}' has no keypoints", t.name));
    if (!t.T_cam_base_calib.matrix().allFinite())
      throw Error(fmt::format("HandEyeTracker: tool '{}': T_cam_base_calib is not finite", t.name));
    ToolRasterizer raster(t.parts, options_.raster);
    ToolAcquirer acquirer(t.parts, options_.acquisition_search);
    ToolState s{std::move(t),
                std::move(raster),
                {},
                geometry::HandEyeFilter(options_.filter),
                PnpInitializer(options_.pnp_frames),
                std::move(acquirer),
                HandEyeWindow(options_.window),
                std::nullopt,
                std::nullopt,
                std::nullopt,
                TrackStatus::kInitialising,
                std::nullopt,
                std::nullopt,
                0,
                0.0,
                false};
    for (std::size_t k = 0; k < s.tool.parts.size(); ++k)
      if (s.tool.parts[k].cylinder) s.shaft_part = k;
    resetTool(s);
    tools_.push_back(std::move(s));
  }
  results_.resize(tools_.size());
  for (std::size_t i = 0; i < tools_.size(); ++i) {
    results_[i].T_cam_base_ekf = tools_[i].tool.T_cam_base_calib;
    results_[i].T_cam_base = tools_[i].tool.T_cam_base_calib;
  }
}

void HandEyeTracker::resetTool(ToolState& s) const {
  s.ekf = initialHandEyeState(s.tool.T_cam_base_calib, options_.ekf);
  s.filter.reset();
  s.pnp.reset();
  s.window.reset();
  s.last_window_solve_ns.reset();
  s.last_acquisition_ns.reset();
  s.initialising_since_ns.reset();
  s.status = TrackStatus::kInitialising;
  s.last_update_ns.reset();
  s.consecutive = 0;
  s.confidence = 0.0;
  s.acquired = false;
}

void HandEyeTracker::reset() {
  for (ToolState& s : tools_)
    resetTool(s);
  last_stamp_ns_.reset();
  next_acquisition_ns_.reset();
}

std::vector<ToolTrackResult> HandEyeTracker::track(std::int64_t stamp_ns, const cv::Mat& left,
                                                   const cv::Mat& right,
                                                   std::span<const ToolObservation> observations) {
  const auto start = std::chrono::steady_clock::now();
  const std::size_t n = tools_.size();
  std::vector<ToolTrackResult> out(n);
  double dt = 0.0;
  if (last_stamp_ns_ && stamp_ns >= *last_stamp_ns_)
    dt = 1e-9 * static_cast<double>(stamp_ns - *last_stamp_ns_);
  last_stamp_ns_ = stamp_ns;
  traces_.clear();

  // The images: a wrong one is every tool's problem this frame.
  std::string frame_problem = imageProblem(left, rig_.left, "left");
  bool use_right = options_.eyes == TrackingEyes::kStereo;
  if (use_right && frame_problem.empty()) {
    const std::string p = imageProblem(right, rig_.right, "right");
    if (!p.empty()) {
      use_right = false;  // still measured in the left image
      frame_problem = p + " (left image only)";
    }
  }
  const bool images_ok = imageProblem(left, rig_.left, "left").empty();
  std::array<cv::Mat, 2> working;
  if (images_ok) {
    const auto shrink = [&](const cv::Mat& image, const camera::CameraModel& cam) {
      if (working_factor_ == 1) return image;
      cv::Mat small;
      cv::resize(image, small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
      return small;
    };
    working[0] = shrink(left, working_rig_.left);
    if (use_right) working[1] = shrink(right, working_rig_.right);
  }

  // Per tool: the random walk, and whether it can be measured.
  std::vector<EyeTask> tasks;
  std::vector<const kinematics::PsmFk*> fks(n, nullptr);
  for (std::size_t t = 0; t < n; ++t) {
    ToolState& s = tools_[t];
    if (!s.initialising_since_ns) s.initialising_since_ns = stamp_ns;
    predictHandEye(s.ekf, dt, options_.ekf);
    ToolTrackResult& r = out[t];
    if (!images_ok) {
      r.problem = frame_problem;
    } else if (t >= observations.size() || !observations[t].fk) {
      r.problem = "no joints for this frame";
    } else if (!finiteFk(*observations[t].fk)) {
      r.problem = "joints not finite";
    } else {
      fks[t] = &*observations[t].fk;
      if (!frame_problem.empty()) r.problem = frame_problem;
      for (int eye = 0; eye < (use_right ? 2 : 1); ++eye) {
        EyeTask task;
        task.tool = t;
        task.eye = eye;
        tasks.push_back(std::move(task));
      }
    }
  }

  // The region-based search for tools still initialising, in the left image at the search's
  // scoring size; the tools being tracked are left out of the image it scores against (their
  // pixels count nothing), so that one tool's search does not settle on the other tool.
  if (options_.acquisition && images_ok) {
    std::vector<std::size_t> searching;
    for (std::size_t t = 0; t < n; ++t) {
      const ToolState& s = tools_[t];
      if (fks[t] == nullptr || s.status == TrackStatus::kTracking) continue;
      // Only once the keypoints have had their chance: where they find the tool, they place it
      // better than any silhouette (and it is tracked before the interval is over).
      std::int64_t since = s.initialising_since_ns.value();
      if (s.status == TrackStatus::kLost && s.last_update_ns)
        since = std::max(since, *s.last_update_ns);
      if (s.last_acquisition_ns) since = std::max(since, *s.last_acquisition_ns);
      if (1e-9 * static_cast<double>(stamp_ns - since) < options_.acquisition_interval_s) continue;
      searching.push_back(t);
    }
    // The share of the time the searches may take, on the wall clock.
    if (next_acquisition_ns_ && stamp_ns < *next_acquisition_ns_) searching.clear();
    if (!searching.empty()) {
      const auto search_start = std::chrono::steady_clock::now();
      const camera::CameraModel& cam = scoring_camera_;
      cv::Mat small;
      cv::resize(working[0], small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
      cv::Mat log_odds = instrumentLogOdds(small, options_.acquisition_colours);
      for (std::size_t t = 0; t < n; ++t) {
        const ToolState& s = tools_[t];
        if (fks[t] == nullptr || s.status != TrackStatus::kTracking) continue;
        cv::Mat other = s.acquirer.silhouette(cam, s.ekf.T_cam_base, *fks[t]);
        cv::dilate(other, other, cv::Mat(), cv::Point(-1, -1), 2);
        log_odds.setTo(0.0F, other);
      }
      std::vector<ToolAcquisitionResult> found(searching.size());
      std::vector<SilhouetteScore> current(searching.size());
      // One tool after the other: each search scores its hypotheses in parallel (a search in a
      // parallel loop over the tools would run serially, and one tool searching is the usual case).
      for (std::size_t i = 0; i < searching.size(); ++i) {
        const std::size_t t = searching[i];
        // Around the calibration: the truth is within its error of it, while the estimate may
        // have been taken anywhere by wrong matches.
        const ToolState& s = tools_[t];
        found[i] = s.acquirer.acquire(cam, log_odds, s.tool.T_cam_base_calib, *fks[t]);
        current[i] = s.acquirer.score(cam, log_odds, s.ekf.T_cam_base, *fks[t]);
      }
      if (options_.acquisition_max_share > 0.0) {
        const double share = options_.acquisition_max_share;
        const double wait_s = secondsSince(search_start) * (1.0 - share) / share;
        next_acquisition_ns_ = stamp_ns + static_cast<std::int64_t>(1e9 * wait_s);
      }
      for (std::size_t i = 0; i < searching.size(); ++i) {
        ToolState& s = tools_[searching[i]];
        ToolTrackResult& r = out[searching[i]];
        const ToolAcquisitionResult& a = found[i];
        s.last_acquisition_ns = stamp_ns;
        r.acquisition_score = a.best.normalised;
        if (a.best.normalised >= options_.acquisition_min_score &&
            a.best.silhouette_px >= options_.acquisition_min_pixels &&
            a.best.score > std::max(a.prior.score, current[i].score) &&
            a.best.normalised >= std::max(a.prior.normalised, current[i].normalised) +
                                     options_.acquisition_min_gain) {
          s.ekf.T_cam_base = a.T_cam_base;
          s.ekf.P = diagonalCovariance(options_.acquired_sigma_translation_m,
                                       options_.acquired_sigma_rotation_rad);
          // A lost tool found elsewhere starts again from there.
          s.status = TrackStatus::kInitialising;
          s.filter.reset();
          s.window.reset();
          s.acquired = true;
          r.acquired = true;
        }
      }
    }
  }

  // A search window: three standard deviations of the predicted position, plus a margin, within
  // the options' bounds.
  const auto windowRadius = [&](double sigma, int margin_px) {
    return std::clamp(static_cast<int>(std::ceil(3.0 * sigma)) + margin_px,
                      options_.search_radius_min_px, options_.search_radius_max_px);
  };
  // Rasters, templates, response maps and matches: independent per tool and eye.
  cv::parallel_for_(cv::Range(0, static_cast<int>(tasks.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      EyeTask& task = tasks[static_cast<std::size_t>(i)];
      const auto task_start = std::chrono::steady_clock::now();
      const ToolState& s = tools_[task.tool];
      const kinematics::PsmFk& fk = *fks[task.tool];
      const camera::CameraModel& cam = task.eye == 0 ? working_rig_.left : working_rig_.right;
      const geometry::Pose T_eye_cam =
          task.eye == 0 ? geometry::Pose::Identity() : working_rig_.T_right_left;
      const geometry::Pose T_eye_base = T_eye_cam * s.ekf.T_cam_base;
      const geometry::Mat6 Ad = geometry::se3Adjoint(T_eye_cam);
      // Only around the keypoints (the wrist): most of a shaft's pixels are of no use here.
      cv::Rect clip;
      for (const kinematics::ToolKeypoint& key : s.tool.keypoints) {
        const auto uv = camera::project(cam, T_eye_base * (fk.link(key.link) * key.p_link));
        if (!uv || !uv->allFinite() || uv->cwiseAbs().maxCoeff() > 1e5) continue;
        const int m = 3 * options_.patch_radius_px;
        clip |= cv::Rect(static_cast<int>(uv->x()) - m, static_cast<int>(uv->y()) - m, 2 * m + 1,
                         2 * m + 1);
      }
      if (clip.empty()) continue;
      task.raster = s.raster.draw(cam, T_eye_base, fk, options_.patch_radius_px, clip);
      const ToolRaster& raster = task.raster;
      if (raster.roi.empty()) continue;
      const cv::Rect image(0, 0, cam.width, cam.height);
      // One search per point: its template cut from the raster around its projection (in the
      // next loop, where the cuts of all tools and eyes share the threads).
      const auto add = [&](std::size_t keypoint, const geometry::Vec3& p_base) {
        geometry::Mat26 J_eye;
        const auto uv = camera::projectFromFrame(cam, T_eye_base, p_base, nullptr, &J_eye);
        if (!uv || !uv->allFinite()) return;
        int radius = options_.search_radius_max_px;
        if (s.status != TrackStatus::kInitialising) {
          // Three standard deviations of the keypoint's projection under the EKF's covariance.
          const geometry::Mat26 J = J_eye * Ad;
          const Eigen::Matrix2d S = J * s.ekf.P * J.transpose();
          const double sigma = std::sqrt(std::max(
              0.0, Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff()));
          radius = windowRadius(sigma, options_.gradient.spread);
        }
        const cv::Point anchor(static_cast<int>(std::lround(uv->x())),
                               static_cast<int>(std::lround(uv->y())));
        if (!image.contains(anchor)) return;  // the keypoint is out of view
        // A keypoint behind the tool's own surface (the far side of the clevis) moves with the
        // pose differently from the edges its patch shows: left out.
        if (!raster.visible(*uv, (T_eye_base * p_base).z(), options_.keypoint_depth_tolerance_m))
          return;
        const int pr = options_.patch_radius_px;
        PendingSearch pending;
        pending.search = {keypoint, *uv, p_base, {}, radius, {}};
        pending.patch = cv::Rect(anchor.x - pr - raster.roi.x, anchor.y - pr - raster.roi.y,
                                 2 * pr + 1, 2 * pr + 1);
        pending.anchor = cv::Point2d(uv->x() - raster.roi.x, uv->y() - raster.roi.y);
        task.pending.push_back(std::move(pending));
      };
      for (std::size_t k = 0; k < s.tool.keypoints.size(); ++k) {
        const kinematics::ToolKeypoint& key = s.tool.keypoints[k];
        add(k, fk.link(key.link) * key.p_link);
      }
      // Surface points of the raster on a grid, beyond the named keypoints: a tool shows only a
      // few of those at a time (the others are on its far side), and each seen surface point
      // is as good a measurement (its base-frame position is the raster's depth, unprojected).
      // Not on the shaft: its template would slide along the axis (the aperture problem).
      if (options_.surface_keypoints > 0) {
        std::vector<cv::Point> cells;
        const int step = options_.patch_radius_px;
        for (int y = step / 2; y < raster.roi.height; y += step) {
          for (int x = step / 2; x < raster.roi.width; x += step) {
            const int label = raster.part.at<std::uint8_t>(y, x);
            if (label == 0 || s.tool.parts[static_cast<std::size_t>(label - 1)].cylinder) continue;
            cells.emplace_back(x, y);
          }
        }
        const std::size_t want = static_cast<std::size_t>(options_.surface_keypoints);
        const geometry::Pose T_base_eye = T_eye_base.inverse();
        for (std::size_t c = 0; c < want && c < cells.size(); ++c) {
          const cv::Point cell = cells[cells.size() <= want ? c : c * cells.size() / want];
          const geometry::Vec2 uv(cell.x + raster.roi.x, cell.y + raster.roi.y);
          const auto xy = camera::undistortToNormalized(cam, uv);
          if (!xy) continue;
          const double z = raster.depth.at<float>(cell);
          add(kSurfaceKeypoint, T_base_eye * geometry::Vec3(xy->x() * z, xy->y() * z, z));
        }
      }
      // The shaft's silhouette lines: the tangent points of its circle seen from the eye, at
      // heights up the shaft from its wrist end.
      const render::ToolPartMesh* shaft = s.shaft_part ? &s.tool.parts[*s.shaft_part] : nullptr;
      if (shaft != nullptr && s.status != TrackStatus::kInitialising &&
          options_.shaft_edge_length_m > 0.0) {
        const geometry::Pose T_eye_link = T_eye_base * fk.link(shaft->link);
        const double r = shaft->cylinder->radius;
        const double z_end = shaft->cylinder->z_rings.back();
        // The eye in the link frame; not when looking along the shaft.
        if (const auto tangents =
                geometry::cylinderTangents(T_eye_link.inverse().translation(), r, 1.01)) {
          for (double dz = 0.003; dz <= options_.shaft_edge_length_m + 1e-9;
               dz += options_.shaft_edge_step_m) {
            const double z = z_end - dz;
            const auto axis_uv = camera::project(cam, T_eye_link * geometry::Vec3(0.0, 0.0, z));
            if (!axis_uv) continue;
            for (const int side : {-1, 1}) {
              const geometry::Vec3 p_base =
                  fk.link(shaft->link) * geometry::cylinderTangentPoint(*tangents, r, z, side);
              geometry::Mat26 J_eye;
              const auto uv = camera::projectFromFrame(cam, T_eye_base, p_base, nullptr, &J_eye);
              if (!uv) continue;
              const geometry::Vec2 outward = *uv - *axis_uv;
              if (outward.norm() < 1.0) continue;
              const geometry::Vec2 normal = outward.normalized();
              const Eigen::Matrix<double, 1, 6> h = normal.transpose() * (J_eye * Ad);
              const double sigma = std::sqrt(std::max(0.0, (h * s.ekf.P * h.transpose())(0, 0)));
              task.edges.push_back({*uv, normal, p_base, windowRadius(sigma, 2), std::nullopt});
            }
          }
        }
      }
      // The raster's gradients once over all the patches, which overlap (a surface point every
      // patch radius).
      cv::Rect patches;
      for (const PendingSearch& p : task.pending)
        patches |= p.patch;
      if (!task.pending.empty())
        task.raster_gradients = renderGradients(raster.shade, patches, options_.gradient);
      task.templates_s = secondsSince(task_start);
    }
  });
  // The templates, cut from the rasters: a tool's share of them differs from the other's by
  // several times (its size in the image, its keypoints in view), and the tasks are only four.
  std::vector<std::pair<std::size_t, std::size_t>> cuts;  // (task, pending search)
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (std::size_t k = 0; k < tasks[i].pending.size(); ++k)
      cuts.emplace_back(i, k);
  cv::parallel_for_(cv::Range(0, static_cast<int>(cuts.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const auto cut_start = std::chrono::steady_clock::now();
      const auto [t, k] = cuts[static_cast<std::size_t>(i)];
      PendingSearch& p = tasks[t].pending[k];
      TemplateExtraction e =
          extractTemplate(tasks[t].raster_gradients, p.patch, p.anchor, options_.templates);
      p.ok = e.status == TemplateStatus::kOk;
      if (p.ok) p.search.templ = std::move(e.templ);
      p.seconds = secondsSince(cut_start);
    }
  });
  // In the order the points were added; the windows of a task's searches make the region of
  // its response maps.
  std::vector<cv::Rect> regions(tasks.size());
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EyeTask& task = tasks[i];
    for (PendingSearch& p : task.pending) {
      task.templates_s += p.seconds;
      if (!p.ok) continue;
      regions[i] |=
          searchRegion(p.search.templ, cv::Point2d(p.search.predicted.x(), p.search.predicted.y()),
                       p.search.radius);
      task.searches.push_back(std::move(p.search));
    }
    task.pending.clear();
  }
  cv::parallel_for_(cv::Range(0, static_cast<int>(tasks.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      EyeTask& task = tasks[static_cast<std::size_t>(i)];
      const camera::CameraModel& cam = task.eye == 0 ? working_rig_.left : working_rig_.right;
      const auto edges_start = std::chrono::steady_clock::now();
      const cv::Mat& eye_image = working[static_cast<std::size_t>(task.eye)];
      for (EdgeSearch& e : task.edges) {
        e.offset = findEdge(eye_image, e.predicted, e.normal, e.radius, options_.edge_min_step,
                            options_.edge_ambiguity);
      }
      task.edges_s = secondsSince(edges_start);
      if (task.searches.empty()) continue;
      const auto maps_start = std::chrono::steady_clock::now();
      task.maps = computeResponseMaps(
          eye_image, regions[static_cast<std::size_t>(i)] & cv::Rect(0, 0, cam.width, cam.height),
          options_.gradient);
      task.response_maps_s = secondsSince(maps_start);
    }
  });
  // The matches in a loop of their own too, for the same reason as the cuts.
  std::vector<std::pair<std::size_t, std::size_t>> matches;  // (task, search)
  for (std::size_t i = 0; i < tasks.size(); ++i)
    for (std::size_t k = 0; k < tasks[i].searches.size(); ++k)
      matches.emplace_back(i, k);
  std::vector<double> match_s(matches.size(), 0.0);
  cv::parallel_for_(cv::Range(0, static_cast<int>(matches.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const auto match_start = std::chrono::steady_clock::now();
      const auto [t, k] = matches[static_cast<std::size_t>(i)];
      Search& search = tasks[t].searches[k];
      search.match = matchTemplate(tasks[t].maps, search.templ,
                                   cv::Point2d(search.predicted.x(), search.predicted.y()),
                                   search.radius, options_.match);
      match_s[static_cast<std::size_t>(i)] = secondsSince(match_start);
    }
  });
  for (std::size_t i = 0; i < matches.size(); ++i)
    tasks[matches[i].first].matching_s += match_s[i];

  // Per tool: the context, the EKF, the status.
  for (std::size_t t = 0; t < n; ++t) {
    ToolState& s = tools_[t];
    ToolTrackResult& r = out[t];
    const bool measured = fks[t] != nullptr;
    const bool pnp_start = options_.pnp_initialisation;
    double score_sum = 0.0;
    double sq_sum = 0.0;
    std::vector<KeypointMeasurement> left_kept;
    std::vector<WindowMeasurement> window_frame;
    if (measured) {
      for (EyeTask& task : tasks) {
        if (task.tool != t) continue;
        std::vector<ContextDetection> detections;
        std::vector<std::size_t> index;
        for (std::size_t i = 0; i < task.searches.size(); ++i) {
          const Search& search = task.searches[i];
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
        std::vector<KeypointMeasurement> kept;
        std::vector<bool> kept_flag(task.searches.size(), false);
        for (std::size_t d = 0; d < detections.size(); ++d) {
          if (!context.decisions[d].kept()) continue;
          kept.push_back({detections[d].detected_px, task.searches[index[d]].p_base});
          kept_flag[index[d]] = true;
          score_sum += detections[d].score;
        }
        r.kept += kept.size();
        for (std::size_t i = 0; i < task.searches.size(); ++i) {
          const Search& search = task.searches[i];
          traces_.push_back(
              {t, task.eye,
               search.keypoint == kSurfaceKeypoint ? std::string("surface")
                                                   : s.tool.keypoints[search.keypoint].name,
               toFullSize(search.predicted, working_factor_),
               toFullSize(geometry::Vec2(search.match.anchor_px.x, search.match.anchor_px.y),
                          working_factor_),
               search.match.score, search.match.found(), kept_flag[i]});
        }
        if (task.eye == 0) left_kept = kept;
        for (const EdgeSearch& e : task.edges) {
          if (!e.offset) continue;
          kept.push_back({e.predicted + *e.offset * e.normal, e.p_base, e.normal});
        }
        if (options_.window_solve) {
          for (const KeypointMeasurement& k : kept)
            window_frame.push_back({static_cast<std::size_t>(task.eye), k});
        }
        // While PnP starts the track, the EKF waits for it: its gate is no guard yet against a
        // consistent set of wrong matches.
        if (kept.empty() || (pnp_start && s.status == TrackStatus::kInitialising)) continue;
        // Initialising, the calibration may be off by more than its covariance says: the gate
        // opens wider (the geometric context has already removed what disagrees).
        HandEyeEkfOptions ekf = options_.ekf;
        if (s.status == TrackStatus::kInitialising) ekf.gate_chi2 = options_.initial_gate_chi2;
        const HandEyeUpdateReport u =
            task.eye == 0
                ? updateHandEye(s.ekf, working_rig_.left, kept, ekf)
                : updateHandEye(s.ekf, working_rig_.right, working_rig_.T_right_left, kept, ekf);
        r.used += u.used;
        sq_sum += u.rms_residual_px * u.rms_residual_px * static_cast<double>(u.used);
      }
    }
    if (r.used > 0) r.rms_residual_px = std::sqrt(sq_sum / static_cast<double>(r.used));
    const bool counted = r.used >= options_.min_keypoints;

    // PnP start: a few frames of kept left-image keypoints (the joints differ between them, so
    // the points spread in the base frame).
    if (pnp_start && s.status == TrackStatus::kInitialising && !left_kept.empty()) {
      s.pnp.addFrame(left_kept);
      if (s.pnp.ready()) {
        const PnpResult pnp =
            s.pnp.estimate(working_rig_.left, s.tool.T_cam_base_calib, options_.pnp);
        s.pnp.reset();
        if (pnp.ok()) {
          s.ekf.T_cam_base = pnp.T_cam_base;
          s.ekf.P =
              diagonalCovariance(options_.pnp_sigma_translation_m, options_.pnp_sigma_rotation_rad);
          s.filter.reset();
          s.status = TrackStatus::kTracking;
          s.last_update_ns = stamp_ns;
          r.pnp_started = true;
        }
      }
    }

    if (counted) {
      s.last_update_ns = stamp_ns;
      ++s.consecutive;
      if (s.status != TrackStatus::kTracking && s.consecutive >= options_.confirm_updates)
        s.status = TrackStatus::kTracking;
    } else {
      s.consecutive = 0;
    }
    if (s.status == TrackStatus::kTracking &&
        (!s.last_update_ns ||
         1e-9 * static_cast<double>(stamp_ns - *s.last_update_ns) > options_.lost_after_s)) {
      s.status = TrackStatus::kLost;
    }
    if (needsReinit(s.ekf.T_cam_base, s.tool.T_cam_base_calib, options_.reinit)) {
      if (s.status == TrackStatus::kTracking) {
        resetTool(s);
      } else {
        // Wrong matches took an estimate that was never confirmed beyond what the calibration
        // may be off: back to the calibration, the search's timers kept.
        s.ekf = initialHandEyeState(s.tool.T_cam_base_calib, options_.ekf);
        s.consecutive = 0;
        s.acquired = false;
      }
      r.reinitialised = true;
    }
    if (options_.window_solve && s.status == TrackStatus::kTracking) {
      // The kept measurements of tracked frames only: while initialising, a consistent set of
      // wrong matches may still pass the context.
      if (counted) (void)s.window.addFrame(stamp_ns, window_frame);
      const bool due = !s.last_window_solve_ns ||
                       1e-9 * static_cast<double>(stamp_ns - *s.last_window_solve_ns) >=
                           options_.window_solve_interval_s;
      if (due && s.window.ready()) {
        s.last_window_solve_ns = stamp_ns;
        const std::vector<WindowMeasurement> stored = s.window.measurements();
        const auto solved =
            solveHandEyeWindow(window_eyes_, stored, s.ekf.T_cam_base, options_.window);
        if (solved && solved->cost < solved->cost_start) {
          s.ekf.T_cam_base = solved->T_cam_base;
          r.window_solved = true;
        }
      }
    }
    // An acquired estimate passed the search's tests against the calibration: it is drawn while
    // the keypoints confirm it (3 frames), not the calibration it beat.
    if (s.status == TrackStatus::kTracking ||
        (s.status == TrackStatus::kInitialising && s.acquired))
      (void)s.filter.update(s.ekf.T_cam_base);

    const double instant =
        counted && r.templates > 0
            ? std::min(1.0, static_cast<double>(r.used) / static_cast<double>(r.templates)) *
                  (r.kept > 0 ? score_sum / static_cast<double>(r.kept) : 0.0)
            : 0.0;
    s.confidence = s.status == TrackStatus::kTracking ? 0.7 * s.confidence + 0.3 * instant
                                                      : 0.7 * s.confidence;
    r.status = s.status;
    r.confidence = s.confidence;
    r.T_cam_base_ekf = s.ekf.T_cam_base;
    r.T_cam_base = s.filter.estimate().value_or(s.tool.T_cam_base_calib);
  }
  results_ = out;
  timing_ = {};
  for (const EyeTask& task : tasks) {
    timing_.templates_s += task.templates_s;
    timing_.edges_s += task.edges_s;
    timing_.response_maps_s += task.response_maps_s;
    timing_.matching_s += task.matching_s;
  }
  timing_.total_s = secondsSince(start);
  return out;
}

}  // namespace sarpd::tracking
