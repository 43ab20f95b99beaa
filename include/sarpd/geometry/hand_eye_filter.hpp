#pragma once

// The first-order IIR filter that smooths the tracker's hand-eye estimate (paper eq. 4-6):
//   q[n] = slerp(q[n-1], q_hat[n], a)       (eq. 4, 5: on the shorter arc)
//   p[n] = (1 - a) p[n-1] + a p_hat[n]       (eq. 6)
// a = 1 follows the measurement, a = 0 holds the first one.

#include <optional>

#include <sarpd/geometry/types.hpp>

namespace sarpd::geometry {

struct HandEyeFilterOptions {
  double a = 0.8;  ///< paper §III-C
  /// Throws sarpd::Error naming the field when an option is out of range.
  void validate() const;
};

/// The filter's state is plain data.
struct HandEyeFilterState {
  bool initialised = false;
  Quat q_cam_base = Quat::Identity();
  Vec3 p_cam_base = Vec3::Zero();
};

enum class HandEyeFilterUpdate {
  kInitialised,         ///< first measurement, taken as it is
  kUpdated,             ///< eq. 4-6 applied
  kRejectedNonFinite,   ///< a NaN or Inf in the measurement: state unchanged
  kRejectedNotRotation  ///< the rotation block is not a rotation (1e-3): state unchanged
};

class HandEyeFilter {
 public:
  explicit HandEyeFilter(HandEyeFilterOptions options = {});

  /// Feeds one measured T_cam_base (the tracker's T-hat). Its rotation is projected onto SO(3).
  HandEyeFilterUpdate update(const Pose& T_cam_base_measured);
  /// The filtered T_cam_base, or nothing before the first accepted measurement.
  [[nodiscard]] std::optional<Pose> estimate() const;
  [[nodiscard]] const HandEyeFilterState& state() const { return state_; }
  [[nodiscard]] const HandEyeFilterOptions& options() const { return options_; }
  void reset() { state_ = HandEyeFilterState{}; }
  /// The camera moved by a known T_camnew_camold: the filtered hand-eye moves with it, so that
  /// the smoothing goes on in the new camera (nothing before the first measurement).
  void moveCamera(const Pose& T_camnew_camold);

 private:
  HandEyeFilterOptions options_;
  HandEyeFilterState state_;
};

}  // namespace sarpd::geometry
