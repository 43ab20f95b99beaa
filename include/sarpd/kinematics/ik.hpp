#pragma once

// Inverse kinematics of a PSM, in closed form (the RCM structure allows it; the derivation is in
// ik.cpp and docs/kinematics.md), polished by Newton steps, with damped least squares as dVRK's
// fallback where the closed form degenerates.

#include <span>
#include <string_view>

#include <sarpd/kinematics/psm.hpp>

namespace sarpd::kinematics {

struct IkOptions {
  /// The shaft end (wrist pitch point) stays at least this far beyond the RCM, as dVRK's IK.
  double min_shaft_end_distance = 0.045;
  /// Newton steps after the closed form (each kept only if it reduces the error).
  int polish_iterations = 2;
  /// Damped least squares fallback: dq = (J^T J + lambda^2 I)^-1 J^T e, as dVRK (lambda 0.001).
  double dls_lambda = 0.001;
  int dls_max_iterations = 100;
  /// The fallback counts as reaching the target below these errors.
  double accept_position_m = 1e-6;
  double accept_rotation_rad = 1e-6;

  /// Throws sarpd::Error::inOptions naming the bad field.
  void validate() const;
};

enum class IkStatus {
  kOk,          ///< the target is reached within the joint limits
  kClamped,     ///< the solution broke a joint limit (or the shaft-end distance): joints clamped,
                ///< the pose errors say how far the clamped pose is from the target
  kUnreachable  ///< non-finite target or no geometric solution: q is the seed
};

[[nodiscard]] std::string_view ikStatusName(IkStatus status);  // "ok", "clamped", "unreachable"

struct IkResult {
  PsmJoints q{};
  IkStatus status = IkStatus::kUnreachable;
  double position_error_m = 0.0;    ///< |p(q) - p_target| (NaN for a non-finite target)
  double rotation_error_rad = 0.0;  ///< angle of R(q)^T R_target
};

/// Joints that put the tip at T_base_tip_target. Among the solutions within the limits the one
/// closest to the seed is chosen; revolute joints whose range exceeds 2 pi (the roll) take the
/// turn closest to the seed. `seed` has 6 values (non-finite ones count as 0), or none (all 0);
/// another size throws sarpd::Error.
[[nodiscard]] IkResult ik(const Psm& psm, const Pose& T_base_tip_target,
                          std::span<const double> seed, const IkOptions& options = {});

}  // namespace sarpd::kinematics
