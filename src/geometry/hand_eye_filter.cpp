#include <cmath>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/hand_eye_filter.hpp>
#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>

namespace sarpd::geometry {

void HandEyeFilterOptions::validate() const {
  if (!std::isfinite(a) || a < 0.0 || a > 1.0) {
    throw Error::inOptions(
        "HandEyeFilterOptions", "a",
        fmt::format("must be in [0, 1] (1 follows the measurement, 0 holds), got {}", a));
  }
}

HandEyeFilter::HandEyeFilter(HandEyeFilterOptions options) : options_(options) {
  options_.validate();
}

HandEyeFilterUpdate HandEyeFilter::update(const Pose& T_cam_base_measured) {
  const Mat3 M = T_cam_base_measured.linear();
  const Vec3 p_hat = T_cam_base_measured.translation();
  if (!M.allFinite() || !p_hat.allFinite()) return HandEyeFilterUpdate::kRejectedNonFinite;
  if (!isRotation(M, 1e-3)) return HandEyeFilterUpdate::kRejectedNotRotation;
  Quat q_hat(so3Orthonormalize(M));
  q_hat.normalize();

  if (!state_.initialised) {
    state_.initialised = true;
    state_.q_cam_base = q_hat;
    state_.p_cam_base = p_hat;
    return HandEyeFilterUpdate::kInitialised;
  }
  const double a = options_.a;
  state_.q_cam_base = slerpShorterArc(state_.q_cam_base, q_hat, a);  // eq. 4, 5
  state_.p_cam_base = (1.0 - a) * state_.p_cam_base + a * p_hat;     // eq. 6
  return HandEyeFilterUpdate::kUpdated;
}

void HandEyeFilter::moveCamera(const Pose& T_camnew_camold) {
  if (!state_.initialised) return;
  const Pose moved = T_camnew_camold * makePose(state_.q_cam_base, state_.p_cam_base);
  state_.q_cam_base = Quat(moved.linear()).normalized();
  state_.p_cam_base = moved.translation();
}

std::optional<Pose> HandEyeFilter::estimate() const {
  if (!state_.initialised) return std::nullopt;
  return makePose(state_.q_cam_base, state_.p_cam_base);
}

}  // namespace sarpd::geometry
