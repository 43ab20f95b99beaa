#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include <fmt/format.h>
#include <opencv2/imgproc.hpp>

#include <sarpd/common/error.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "tracker_frame.hpp"

// The options, the tracker's set-up, track() as its pipeline of stages, and stage 1 (the
// images and each tool's input). The other stages are in tracker_*.cpp.

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "HandEyeTrackerOptions";

bool finiteFk(const kinematics::PsmFk& fk) {
  return std::all_of(fk.T_base_link.begin(), fk.T_base_link.end(),
                     [](const geometry::Pose& T) { return T.matrix().allFinite(); });
}

struct ImageCheck {
  TrackProblem problem = TrackProblem::kNone;
  std::string detail;
};

/// An image's problem: the left image's (nothing is measured) or the right image's (the left
/// image only).
ImageCheck checkImage(const cv::Mat& image, const camera::CameraModel& camera, bool left) {
  if (image.empty())
    return {left ? TrackProblem::kLeftImageEmpty : TrackProblem::kRightImageEmpty, {}};
  if (image.type() != CV_8UC3 && image.type() != CV_8UC1)
    return {left ? TrackProblem::kLeftImageWrongType : TrackProblem::kRightImageWrongType, {}};
  if (image.cols != camera.width || image.rows != camera.height) {
    return {left ? TrackProblem::kLeftImageWrongSize : TrackProblem::kRightImageWrongSize,
            fmt::format("{} image is {}x{}, the calibration's is {}x{}{}", left ? "left" : "right",
                        image.cols, image.rows, camera.width, camera.height,
                        left ? "" : " (left image only)")};
  }
  return {};
}

}  // namespace

std::string ToolTrackResult::problemText() const {
  return problem_detail.empty() ? std::string(toString(problem)) : problem_detail;
}

void HandEyeTrackerOptions::validate() const {
  // A nested struct's error, after the field that holds it.
  const auto nested = [](const char* field, const auto& o) {
    try {
      o.validate();
    } catch (const Error& e) {
      throw Error::inOptions(kOptions, field, e.what());
    }
  };
  const auto in_range = [](const char* field, int v, int lo, int hi) {
    if (v < lo || v > hi)
      throw Error::inOptions(kOptions, field,
                             fmt::format("must be in [{}, {}], got {}", lo, hi, v));
  };
  const auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0))
      throw Error::inOptions(kOptions, field, fmt::format("must be finite and > 0, got {}", v));
  };
  const auto share = [](const char* field, double v) {
    if (!(v >= 0.0 && v <= 1.0))
      throw Error::inOptions(kOptions, field, fmt::format("must be in [0, 1], got {}", v));
  };

  in_range("images.max_working_width", images.max_working_width, 160, 100000);

  nested("acquisition.search", acquisition.search);
  nested("acquisition.bins", acquisition.bins);
  positive("acquisition.interval_s", acquisition.interval_s);
  if (!(acquisition.max_share >= 0.0 && acquisition.max_share <= 1.0))
    throw Error::inOptions(
        kOptions, "acquisition.max_share",
        fmt::format("must be in [0, 1] (0 = no limit), got {}", acquisition.max_share));
  in_range("acquisition.min_pixels", acquisition.min_pixels, 1, 1000000);
  if (!(acquisition.min_score > -1.0 && acquisition.min_score <= 1.0))
    throw Error::inOptions(kOptions, "acquisition.min_score",
                           fmt::format("must be in (-1, 1], got {}", acquisition.min_score));
  if (!(acquisition.share_min_score > -1.0 && acquisition.share_min_score <= 1.0))
    throw Error::inOptions(kOptions, "acquisition.share_min_score",
                           fmt::format("must be in (-1, 1], got {}", acquisition.share_min_score));
  share("acquisition.max_ignored_share", acquisition.max_ignored_share);
  share("acquisition.lost_min_view_share", acquisition.lost_min_view_share);
  if (!(std::isfinite(acquisition.min_gain) && acquisition.min_gain >= 0.0))
    throw Error::inOptions(kOptions, "acquisition.min_gain",
                           fmt::format("must be finite and >= 0, got {}", acquisition.min_gain));
  positive("acquisition.acquired_sigma_translation_m", acquisition.acquired_sigma_translation_m);
  positive("acquisition.acquired_sigma_rotation_rad", acquisition.acquired_sigma_rotation_rad);

  in_range("templates.patch_radius_px", templates.patch_radius_px, 4, 200);
  in_range("templates.surface_keypoints", templates.surface_keypoints, 0, 256);
  positive("templates.keypoint_depth_tolerance_m", templates.keypoint_depth_tolerance_m);
  nested("templates.raster", templates.raster);
  nested("templates.gradient", templates.gradient);
  nested("templates.extraction", templates.extraction);

  in_range("matching.search_radius_min_px", matching.search_radius_min_px, 1, 500);
  in_range("matching.search_radius_max_px", matching.search_radius_max_px,
           matching.search_radius_min_px, 500);
  nested("matching.match", matching.match);

  nested("context", context);

  nested("ekf.model", ekf.model);
  positive("ekf.initial_gate_chi2", ekf.initial_gate_chi2);
  if (ekf.min_keypoints < 1)
    throw Error::inOptions(kOptions, "ekf.min_keypoints", "must be at least 1, got 0");
  nested("ekf.pnp", ekf.pnp);
  nested("ekf.pnp_frames", ekf.pnp_frames);
  positive("ekf.pnp_sigma_translation_m", ekf.pnp_sigma_translation_m);
  positive("ekf.pnp_sigma_rotation_rad", ekf.pnp_sigma_rotation_rad);
  positive("ekf.pnp_camera_moved_m", ekf.pnp_camera_moved_m);
  positive("ekf.pnp_camera_moved_rad", ekf.pnp_camera_moved_rad);

  positive("window.interval_s", window.interval_s);
  positive("window.sigma_pixel_min_px", window.sigma_pixel_min_px);
  if (!(window.sigma_pixel_max_px >= window.sigma_pixel_min_px) ||
      !std::isfinite(window.sigma_pixel_max_px))
    throw Error::inOptions(kOptions, "window.sigma_pixel_max_px",
                           fmt::format("must be finite and >= window.sigma_pixel_min_px ({}), "
                                       "got {}",
                                       window.sigma_pixel_min_px, window.sigma_pixel_max_px));
  nested("window.solve", window.solve);

  positive("status.lost_after_s", status.lost_after_s);
  positive("status.max_tip_sigma_m", status.max_tip_sigma_m);
  share("status.min_silhouette_score", status.min_silhouette_score);
  in_range("status.confirm_updates", status.confirm_updates, 1, 1000);
  nested("status.reinit", status.reinit);
  nested("status.filter", status.filter);
}

HandEyeTracker::HandEyeTracker(camera::StereoRig rig, std::vector<TrackerTool> tools,
                               HandEyeTrackerOptions options)
    : rig_(std::move(rig)), options_(std::move(options)) {
  options_.validate();
  if (options_.images.eyes == TrackingEyes::kStereo) {
    rig_.validate();
  } else {
    rig_.left.validate();
  }
  if (tools.empty()) throw Error("HandEyeTracker: no tools to track");
  working_factor_ =
      (rig_.left.width + options_.images.max_working_width - 1) / options_.images.max_working_width;
  working_rig_ = rig_;
  if (working_factor_ > 1) {
    working_rig_.left = camera::resampled(rig_.left, rig_.left.width / working_factor_,
                                          rig_.left.height / working_factor_);
    if (options_.images.eyes == TrackingEyes::kStereo) {
      working_rig_.right = camera::resampled(rig_.right, rig_.right.width / working_factor_,
                                             rig_.right.height / working_factor_);
    }
  }
  window_eyes_.push_back({working_rig_.left, geometry::Pose::Identity()});
  if (options_.images.eyes == TrackingEyes::kStereo)
    window_eyes_.push_back({working_rig_.right, working_rig_.T_right_left});
  scoring_camera_ = scoringCamera(working_rig_.left, options_.acquisition.search);
  for (TrackerTool& t : tools) {
    if (t.keypoints.empty())
      throw Error(fmt::format("HandEyeTracker: tool '{}' has no keypoints", t.name));
    if (!t.T_cam_base_calib.matrix().allFinite())
      throw Error(fmt::format("HandEyeTracker: tool '{}': T_cam_base_calib is not finite", t.name));
    ToolRasterizer raster(t.parts, options_.templates.raster);
    ToolAcquirer acquirer(t.parts, options_.acquisition.search);
    ToolState s{std::move(t),
                std::move(raster),
                {},
                geometry::HandEyeFilter(options_.status.filter),
                PnpInitializer(options_.ekf.pnp_frames),
                std::move(acquirer),
                HandEyeWindow(options_.window.solve),
                std::nullopt,
                options_.ekf.model.sigma_pixel,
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
  s.ekf = initialHandEyeState(s.tool.T_cam_base_calib, options_.ekf.model);
  s.sigma_pixel = options_.ekf.model.sigma_pixel;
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
  T_cam_camstored_ = geometry::Pose::Identity();
}

void HandEyeTracker::cameraMoved(const geometry::Pose& T_camnew_camold) {
  if (!T_camnew_camold.matrix().allFinite())
    throw Error("HandEyeTracker::cameraMoved: the camera's motion is not finite");
  T_cam_camstored_ = T_camnew_camold * T_cam_camstored_;
  const bool moved_far =
      T_cam_camstored_.translation().norm() > options_.ekf.pnp_camera_moved_m ||
      Eigen::AngleAxisd(T_cam_camstored_.linear()).angle() > options_.ekf.pnp_camera_moved_rad;
  for (ToolState& s : tools_) {
    s.tool.T_cam_base_calib = T_camnew_camold * s.tool.T_cam_base_calib;
    moveHandEyeCamera(s.ekf, T_camnew_camold);
    s.filter.moveCamera(T_camnew_camold);
    s.window.moveCamera(T_camnew_camold);
    if (moved_far) s.pnp.reset();
  }
  if (moved_far) T_cam_camstored_ = geometry::Pose::Identity();
}

std::vector<ToolTrackResult> HandEyeTracker::track(std::int64_t stamp_ns, const cv::Mat& left,
                                                   const cv::Mat& right,
                                                   std::span<const ToolObservation> observations) {
  detail::TrackFrame frame;
  frame.start = std::chrono::steady_clock::now();
  frame.stamp_ns = stamp_ns;
  if (last_stamp_ns_ && stamp_ns >= *last_stamp_ns_)
    frame.dt = 1e-9 * static_cast<double>(stamp_ns - *last_stamp_ns_);
  last_stamp_ns_ = stamp_ns;
  frame.tools.resize(tools_.size());
  frame.results.resize(tools_.size());
  traces_.clear();

  checkImages(frame, left, right);  // image checks
  startTools(frame, observations);  // each tool's joints, and the EKF's random walk
  acquireTools(frame);              // the region search for tools not tracked
  buildTemplates(frame);            // rasters and templates
  matchTemplates(frame);            // matching
  keepConsistent(frame);            // geometric context
  updateEkf(frame);                 // EKF update (and the PnP start)
  updateStatus(frame);              // status and re-initialisation, which the window solve reads
  solveWindows(frame);              // window solve
  checkSilhouettes(frame);          // the silhouette's region score at the estimate
  filterResults(frame);             // eq. 4-6 filter, confidence, results

  results_ = frame.results;
  timing_ = {};
  for (const detail::EyeTask& task : frame.tasks) {
    timing_.templates_s += task.templates_s;
    timing_.edges_s += task.edges_s;
    timing_.response_maps_s += task.response_maps_s;
    timing_.matching_s += task.matching_s;
  }
  timing_.total_s = detail::secondsSince(frame.start);
  return std::move(frame.results);
}

void HandEyeTracker::checkImages(detail::TrackFrame& frame, const cv::Mat& left,
                                 const cv::Mat& right) const {
  // A wrong left image is every tool's problem this frame; a wrong right one leaves the left.
  const ImageCheck left_check = checkImage(left, rig_.left, true);
  frame.problem = left_check.problem;
  frame.problem_detail = left_check.detail;
  frame.images_ok = left_check.problem == TrackProblem::kNone;
  frame.use_right = options_.images.eyes == TrackingEyes::kStereo;
  if (frame.use_right && frame.images_ok) {
    const ImageCheck right_check = checkImage(right, rig_.right, false);
    if (right_check.problem != TrackProblem::kNone) {
      frame.use_right = false;  // still measured in the left image
      frame.problem = right_check.problem;
      frame.problem_detail = right_check.detail;
    }
  }
  if (!frame.images_ok) return;
  const auto shrink = [&](const cv::Mat& image, const camera::CameraModel& cam) {
    if (working_factor_ == 1) return image;
    cv::Mat small;
    cv::resize(image, small, cv::Size(cam.width, cam.height), 0.0, 0.0, cv::INTER_AREA);
    return small;
  };
  frame.working[0] = shrink(left, working_rig_.left);
  if (frame.use_right) frame.working[1] = shrink(right, working_rig_.right);
}

void HandEyeTracker::startTools(detail::TrackFrame& frame,
                                std::span<const ToolObservation> observations) {
  for (std::size_t t = 0; t < tools_.size(); ++t) {
    ToolState& s = tools_[t];
    if (!s.initialising_since_ns) s.initialising_since_ns = frame.stamp_ns;
    predictHandEye(s.ekf, frame.dt, options_.ekf.model);
    ToolTrackResult& r = frame.results[t];
    if (!frame.images_ok) {
      r.problem = frame.problem;
      r.problem_detail = frame.problem_detail;
    } else if (t >= observations.size() || !observations[t].fk) {
      r.problem = TrackProblem::kNoJoints;
    } else if (!finiteFk(*observations[t].fk)) {
      r.problem = TrackProblem::kJointsNotFinite;
    } else {
      frame.tools[t].fk = &*observations[t].fk;
      r.problem = frame.problem;  // kNone, or the right image's
      r.problem_detail = frame.problem_detail;
      for (int eye = 0; eye < (frame.use_right ? 2 : 1); ++eye) {
        detail::EyeTask task;
        task.tool = t;
        task.eye = eye;
        frame.tasks.push_back(std::move(task));
      }
    }
  }
}

}  // namespace sarpd::tracking
