// The sliding window and its robust solve (hand_eye_window.hpp).

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/tracking/hand_eye_window.hpp>

namespace sarpd::tracking {

namespace {

constexpr const char* kOptions = "HandEyeWindowOptions";

bool finite(const KeypointMeasurement& k) {
  return k.uv.allFinite() && k.p_base.allFinite() && (!k.normal || k.normal->allFinite());
}

void requireEye(const WindowMeasurement& m, std::span<const WindowEye> eyes) {
  if (m.eye >= eyes.size())
    throw Error(fmt::format("hand-eye window: eye {} of a measurement, the rig has {}", m.eye,
                            eyes.size()));
}

/// Accumulates the weighted normal equations (when H and g are given) and the robust cost of
/// T_cam_base over the measurements.
WindowCost accumulate(std::span<const WindowEye> eyes,
                      std::span<const WindowMeasurement> measurements,
                      const geometry::Pose& T_cam_base, double c, geometry::Mat6* H,
                      geometry::Vec6* g) {
  const double c2 = c * c;
  std::vector<geometry::Pose> T_eye_base;
  std::vector<geometry::Mat6> Ad;
  for (const WindowEye& e : eyes) {
    T_eye_base.push_back(e.T_eye_cam * T_cam_base);
    // T_eye_cam * Exp(delta) * T = Exp(Ad(T_eye_cam) delta) * (T_eye_cam * T).
    Ad.push_back(geometry::se3Adjoint(e.T_eye_cam));
  }
  WindowCost out;
  for (const WindowMeasurement& m : measurements) {
    requireEye(m, eyes);
    const KeypointMeasurement& k = m.keypoint;
    if (!finite(k)) continue;
    geometry::Mat26 J_eye;
    const auto uv = camera::projectFromFrame(eyes[m.eye].camera, T_eye_base[m.eye], k.p_base,
                                             nullptr, H != nullptr ? &J_eye : nullptr);
    if (!uv) continue;
    const geometry::Vec2 r = k.uv - *uv;
    ++out.measurements;
    if (k.normal) {
      const geometry::Vec2 n = k.normal->normalized();
      const double rn = n.dot(r);
      const double s = rn * rn;
      out.cost += c2 * std::log1p(s / c2);
      if (H == nullptr) continue;
      // The Cauchy loss's weight: rho'(s) = 1 / (1 + s / c^2).
      const double w = 1.0 / (1.0 + s / c2);
      const Eigen::Matrix<double, 1, 6> h = n.transpose() * (J_eye * Ad[m.eye]);
      *H += w * h.transpose() * h;
      *g += w * h.transpose() * rn;
      continue;
    }
    const double s = r.squaredNorm();
    out.cost += c2 * std::log1p(s / c2);
    if (H == nullptr) continue;
    const double w = 1.0 / (1.0 + s / c2);
    const geometry::Mat26 J = J_eye * Ad[m.eye];
    *H += w * J.transpose() * J;
    *g += w * J.transpose() * r;
  }
  return out;
}

}  // namespace

void HandEyeWindowOptions::validate() const {
  if (!(std::isfinite(frame_interval_s) && frame_interval_s >= 0.0))
    throw Error::inOptions(kOptions, "frame_interval_s",
                           fmt::format("must be finite and >= 0, got {}", frame_interval_s));
  if (max_frames < 1)
    throw Error::inOptions(kOptions, "max_frames", fmt::format("must be >= 1, got {}", max_frames));
  if (min_frames < 1 || min_frames > max_frames)
    throw Error::inOptions(
        kOptions, "min_frames",
        fmt::format("must be in [1, max_frames = {}], got {}", max_frames, min_frames));
  if (!(std::isfinite(loss_scale_px) && loss_scale_px > 0.0))
    throw Error::inOptions(kOptions, "loss_scale_px",
                           fmt::format("must be finite and > 0, got {}", loss_scale_px));
  if (iterations < 1)
    throw Error::inOptions(kOptions, "iterations", fmt::format("must be >= 1, got {}", iterations));
}

WindowCost handEyeWindowCost(std::span<const WindowEye> eyes,
                             std::span<const WindowMeasurement> measurements,
                             const geometry::Pose& T_cam_base, double loss_scale_px) {
  return accumulate(eyes, measurements, T_cam_base, loss_scale_px, nullptr, nullptr);
}

std::optional<double> handEyeWindowResidualScale(std::span<const WindowEye> eyes,
                                                 std::span<const WindowMeasurement> measurements,
                                                 const geometry::Pose& T_cam_base) {
  std::vector<double> abs_residuals;
  for (const WindowMeasurement& m : measurements) {
    requireEye(m, eyes);
    const KeypointMeasurement& k = m.keypoint;
    if (!finite(k)) continue;
    const auto uv = camera::projectFromFrame(eyes[m.eye].camera, eyes[m.eye].T_eye_cam * T_cam_base,
                                             k.p_base, nullptr, nullptr);
    if (!uv) continue;
    const geometry::Vec2 r = k.uv - *uv;
    if (k.normal) {
      abs_residuals.push_back(std::abs(k.normal->normalized().dot(r)));
    } else {
      abs_residuals.push_back(std::abs(r.x()));
      abs_residuals.push_back(std::abs(r.y()));
    }
  }
  if (abs_residuals.empty()) return std::nullopt;
  const auto mid = abs_residuals.begin() + static_cast<std::ptrdiff_t>(abs_residuals.size() / 2);
  std::nth_element(abs_residuals.begin(), mid, abs_residuals.end());
  return 1.4826 * *mid;
}

std::optional<HandEyeWindowSolution> solveHandEyeWindow(
    std::span<const WindowEye> eyes, std::span<const WindowMeasurement> measurements,
    const geometry::Pose& T_cam_base_start, const HandEyeWindowOptions& options) {
  options.validate();
  const double c = options.loss_scale_px;
  HandEyeWindowSolution out;
  out.T_cam_base = T_cam_base_start;
  geometry::Mat6 H = geometry::Mat6::Zero();
  geometry::Vec6 g = geometry::Vec6::Zero();
  const WindowCost start = accumulate(eyes, measurements, T_cam_base_start, c, &H, &g);
  if (start.measurements == 0) return std::nullopt;
  out.cost_start = start.cost;
  out.cost = start.cost;
  out.measurements = start.measurements;
  double lambda = 1e-4;
  for (int it = 0; it < options.iterations; ++it) {
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      geometry::Mat6 A = H;
      A.diagonal() += lambda * H.diagonal().cwiseMax(1e-12);
      const geometry::Vec6 delta = A.ldlt().solve(g);
      if (!delta.allFinite()) return out;
      const geometry::Pose candidate = geometry::se3Exp(delta) * out.T_cam_base;
      geometry::Mat6 H_next = geometry::Mat6::Zero();
      geometry::Vec6 g_next = geometry::Vec6::Zero();
      const WindowCost next = accumulate(eyes, measurements, candidate, c, &H_next, &g_next);
      // A step that takes measurements behind their eye is not a fair comparison: refused.
      if (next.measurements == start.measurements && next.cost <= out.cost) {
        improved = true;
        const bool converged = out.cost - next.cost <= 1e-12 * (1.0 + out.cost);
        out.T_cam_base = candidate;
        out.cost = next.cost;
        H = H_next;
        g = g_next;
        lambda = std::max(lambda * 0.1, 1e-12);
        if (converged) return out;
      } else {
        lambda *= 10.0;
      }
    }
    if (!improved) break;
  }
  return out;
}

HandEyeWindow::HandEyeWindow(const HandEyeWindowOptions& options) : options_(options) {
  options_.validate();
}

bool HandEyeWindow::addFrame(std::int64_t stamp_ns,
                             std::span<const WindowMeasurement> measurements) {
  if (last_stored_ns_ && stamp_ns < *last_stored_ns_) reset();
  if (last_stored_ns_ &&
      1e-9 * static_cast<double>(stamp_ns - *last_stored_ns_) < options_.frame_interval_s)
    return false;
  std::vector<WindowMeasurement> frame;
  for (const WindowMeasurement& m : measurements)
    if (finite(m.keypoint)) frame.push_back(m);
  if (frame.empty()) return false;
  frames_.push_back({std::move(frame), std::nullopt});
  last_stored_ns_ = stamp_ns;
  while (frames_.size() > options_.max_frames)
    frames_.pop_front();
  return true;
}

std::vector<WindowMeasurement> HandEyeWindow::measurements() const {
  std::vector<WindowMeasurement> out;
  for (const StoredFrame& frame : frames_)
    out.insert(out.end(), frame.measurements.begin(), frame.measurements.end());
  return out;
}

void HandEyeWindow::moveCamera(const geometry::Pose& T_camnew_camold) {
  if (!T_camnew_camold.matrix().allFinite())
    throw Error("hand-eye window: the camera's motion is not finite");
  if (T_camnew_camold.matrix() == geometry::Pose::Identity().matrix()) return;
  const geometry::Pose T_camold_camnew = T_camnew_camold.inverse();
  for (StoredFrame& frame : frames_)
    frame.T_framecam_cam =
        frame.T_framecam_cam.value_or(geometry::Pose::Identity()) * T_camold_camnew;
}

WindowProblem HandEyeWindow::problem(std::span<const WindowEye> eyes) const {
  WindowProblem out;
  out.eyes.assign(eyes.begin(), eyes.end());
  for (const StoredFrame& frame : frames_) {
    // A frame from the current camera uses the rig's eyes; one from another camera its own.
    std::size_t first_eye = 0;
    if (frame.T_framecam_cam) {
      first_eye = out.eyes.size();
      for (const WindowEye& e : eyes)
        out.eyes.push_back({e.camera, e.T_eye_cam * *frame.T_framecam_cam});
    }
    for (WindowMeasurement m : frame.measurements) {
      requireEye(m, eyes);
      m.eye += first_eye;
      out.measurements.push_back(m);
    }
  }
  return out;
}

void HandEyeWindow::reset() {
  frames_.clear();
  last_stored_ns_.reset();
}

}  // namespace sarpd::tracking
