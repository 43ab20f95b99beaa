// Stage 3 of HandEyeTracker::track, per tool and eye: the raster at (delayed joints, current
// hand-eye), the named keypoints it shows and surface points on it, the shaft's silhouette
// points, and the templates cut from the raster around each point.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>
#include <opencv2/core/utility.hpp>

#include <sarpd/camera/camera_model.hpp>
#include <sarpd/geometry/cylinder_silhouette.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/hand_eye_tracker.hpp>

#include "tracker_frame.hpp"

namespace sarpd::tracking {

void HandEyeTracker::buildTemplates(detail::TrackFrame& frame) const {
  const TrackerTemplateOptions& tp = options_.templates;
  // One tool in one eye: its raster and the points to measure on it.
  const auto prepare = [&](detail::EyeTask& task) {
    const auto task_start = std::chrono::steady_clock::now();
    const ToolState& s = tools_[task.tool];
    const kinematics::PsmFk& fk = *frame.tools[task.tool].fk;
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
      const int m = 3 * tp.patch_radius_px;
      clip |= cv::Rect(static_cast<int>(uv->x()) - m, static_cast<int>(uv->y()) - m, 2 * m + 1,
                       2 * m + 1);
    }
    if (clip.empty()) return;
    task.raster = s.raster.draw(cam, T_eye_base, fk, tp.patch_radius_px, clip);
    const ToolRaster& raster = task.raster;
    if (raster.roi.empty()) return;
    const cv::Rect image(0, 0, cam.width, cam.height);
    // One search per point: its template cut from the raster around its projection (in the
    // next loop, where the cuts of all tools and eyes share the threads).
    const double nominal_sigma = options_.ekf.model.sigma_pixel;
    const double excess_noise_sq =
        std::max(0.0, s.sigma_pixel * s.sigma_pixel - nominal_sigma * nominal_sigma);
    const auto add = [&](std::size_t keypoint, const geometry::Vec3& p_base) {
      geometry::Mat26 J_eye;
      const auto uv = camera::projectFromFrame(cam, T_eye_base, p_base, nullptr, &J_eye);
      if (!uv || !uv->allFinite()) return;
      int radius = options_.matching.search_radius_max_px;
      if (s.status != TrackStatus::kInitialising) {
        // Three standard deviations of the keypoint's projection under the EKF's covariance ...
        const geometry::Mat26 J = J_eye * Ad;
        const Eigen::Matrix2d S = J * s.ekf.P * J.transpose();
        // Plus the measurement noise the residuals show beyond the configured one (which the
        // margin covers): on real images a match may sit several pixels from a right estimate.
        const double sigma = std::sqrt(
            std::max(0.0,
                     Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(S).eigenvalues().maxCoeff()) +
            excess_noise_sq);
        radius = detail::windowRadius(sigma, tp.gradient.spread, options_.matching);
      }
      const cv::Point anchor(static_cast<int>(std::lround(uv->x())),
                             static_cast<int>(std::lround(uv->y())));
      if (!image.contains(anchor)) return;  // the keypoint is out of view
      // A keypoint behind the tool's own surface (the far side of the clevis) moves with the
      // pose differently from the edges its patch shows: left out.
      if (!raster.visible(*uv, (T_eye_base * p_base).z(), tp.keypoint_depth_tolerance_m)) return;
      const int pr = tp.patch_radius_px;
      detail::PendingSearch pending;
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
    if (tp.surface_keypoints > 0) {
      std::vector<cv::Point> cells;
      const int step = tp.patch_radius_px;
      for (int y = step / 2; y < raster.roi.height; y += step) {
        for (int x = step / 2; x < raster.roi.width; x += step) {
          const int label = raster.part.at<std::uint8_t>(y, x);
          if (label == 0 || s.tool.parts[static_cast<std::size_t>(label - 1)].cylinder) continue;
          cells.emplace_back(x, y);
        }
      }
      const std::size_t want = static_cast<std::size_t>(tp.surface_keypoints);
      const geometry::Pose T_base_eye = T_eye_base.inverse();
      for (std::size_t c = 0; c < want && c < cells.size(); ++c) {
        const cv::Point cell = cells[cells.size() <= want ? c : c * cells.size() / want];
        const geometry::Vec2 uv(cell.x + raster.roi.x, cell.y + raster.roi.y);
        const auto xy = camera::undistortToNormalized(cam, uv);
        if (!xy) continue;
        const double z = raster.depth.at<float>(cell);
        add(detail::kSurfaceKeypoint, T_base_eye * geometry::Vec3(xy->x() * z, xy->y() * z, z));
      }
    }
    // The shaft's silhouette lines: the tangent points of its circle seen from the eye, at
    // heights up the shaft from its wrist end.
    const render::ToolPartMesh* shaft = s.shaft_part ? &s.tool.parts[*s.shaft_part] : nullptr;
    if (shaft != nullptr && s.status != TrackStatus::kInitialising &&
        tp.shaft_edge_length_m > 0.0) {
      const geometry::Pose T_eye_link = T_eye_base * fk.link(shaft->link);
      const double r = shaft->cylinder->radius;
      const double z_end = shaft->cylinder->z_rings.back();
      // The eye in the link frame; not when looking along the shaft.
      if (const auto tangents =
              geometry::cylinderTangents(T_eye_link.inverse().translation(), r, 1.01)) {
        for (double dz = 0.003; dz <= tp.shaft_edge_length_m + 1e-9; dz += tp.shaft_edge_step_m) {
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
            const double sigma =
                std::sqrt(std::max(0.0, (h * s.ekf.P * h.transpose())(0, 0)) + excess_noise_sq);
            task.edges.push_back({*uv, normal, p_base,
                                  detail::windowRadius(sigma, 2, options_.matching), std::nullopt});
          }
        }
      }
    }
    // The raster's gradients once over all the patches, which overlap (a surface point every
    // patch radius).
    cv::Rect patches;
    for (const detail::PendingSearch& p : task.pending)
      patches |= p.patch;
    if (!task.pending.empty())
      task.raster_gradients = renderGradients(raster.shade, patches, tp.gradient);
    task.templates_s = detail::secondsSince(task_start);
  };
  // Independent per tool and eye.
  cv::parallel_for_(cv::Range(0, static_cast<int>(frame.tasks.size())),
                    [&](const cv::Range& range) {
                      for (int i = range.start; i < range.end; ++i)
                        prepare(frame.tasks[static_cast<std::size_t>(i)]);
                    });
  // The templates, cut from the rasters: a tool's share of them differs from the other's by
  // several times (its size in the image, its keypoints in view), and the tasks are only
  // four.
  std::vector<std::pair<std::size_t, std::size_t>> cuts;  // (task, pending search)
  for (std::size_t i = 0; i < frame.tasks.size(); ++i)
    for (std::size_t k = 0; k < frame.tasks[i].pending.size(); ++k)
      cuts.emplace_back(i, k);
  cv::parallel_for_(cv::Range(0, static_cast<int>(cuts.size())), [&](const cv::Range& range) {
    for (int i = range.start; i < range.end; ++i) {
      const auto cut_start = std::chrono::steady_clock::now();
      const auto [t, k] = cuts[static_cast<std::size_t>(i)];
      detail::PendingSearch& p = frame.tasks[t].pending[k];
      TemplateExtraction e =
          extractTemplate(frame.tasks[t].raster_gradients, p.patch, p.anchor, tp.extraction);
      p.ok = e.status == TemplateStatus::kOk;
      if (p.ok) p.search.templ = std::move(e.templ);
      p.seconds = detail::secondsSince(cut_start);
    }
  });
  // In the order the points were added; the windows of a task's searches make the region of
  // its response maps.
  for (std::size_t i = 0; i < frame.tasks.size(); ++i) {
    detail::EyeTask& task = frame.tasks[i];
    for (detail::PendingSearch& p : task.pending) {
      task.templates_s += p.seconds;
      if (!p.ok) continue;
      task.region |=
          searchRegion(p.search.templ, cv::Point2d(p.search.predicted.x(), p.search.predicted.y()),
                       p.search.radius);
      task.searches.push_back(std::move(p.search));
    }
    task.pending.clear();
  }
}

}  // namespace sarpd::tracking
