#pragma once

// One joint's response to its setpoint, learnt on-line (docs/prediction.md): the slave's PID,
// friction and inertia make the measured joint lag and overshoot the setpoint, by tens of
// milliseconds. The model is a second-order ARX on one sample grid (the camera's frames) with a
// unit gain at rest, so a joint that holds still is predicted where its setpoint is:
//
//   y_k - u_k = a1 (y_{k-1} - u_k) + a2 (y_{k-2} - u_k) + b1 (u_{k-1} - u_k) + b2 (u_{k-2} - u_k)
//
// u is the setpoint, y the measured joint. Its four parameters are fitted by recursive least
// squares with forgetting on the delayed (setpoint, measured) pairs. The regressors are
// differences, so the fit does not depend on where the joint is, and a joint at rest teaches it
// nothing (such samples are skipped, so the covariance does not wind up).
//
// The model is used only when it is stable and predicts the recent samples better than the
// setpoint does, both run over the same horizon as a prediction: otherwise the setpoint stands.

#include <array>
#include <cstddef>
#include <deque>
#include <span>

#include <Eigen/Core>

namespace sarpd::teleop {

struct JointResponseOptions {
  /// RLS forgetting factor per sample: 0.995 remembers about 200 samples (7 s at 30 Hz).
  double forgetting = 0.995;
  /// A sample whose regressor (rad or m) is shorter than this is not learnt from.
  double excitation = 1e-5;
  /// Samples learnt from before the model may be used.
  std::size_t min_updates = 60;
  /// Both roots of z^2 - a1 z - a2 inside this radius, or the model is not used.
  double max_pole_radius = 0.97;
  /// The RLS covariance at the start (and its bound on the trace afterwards).
  double initial_covariance = 1e4;
  /// The smoothing of the mean squared errors that decide between model and setpoint (per
  /// sample: 0.98 is about 50 samples).
  double error_smoothing = 0.98;
  /// Samples of setpoint history a prediction runs over, from rest (the model's transient has
  /// died out well within it).
  std::size_t horizon_samples = 16;

  /// Throws sarpd::Error::inOptions("JointResponseOptions", field, ...).
  void validate() const;
};

/// The fit, as plain data.
struct JointResponseFit {
  Eigen::Vector4d theta = Eigen::Vector4d::Zero();  ///< a1, a2, b1, b2
  Eigen::Matrix4d P = Eigen::Matrix4d::Identity();
  std::size_t updates = 0;    ///< samples learnt from
  double model_mse = 0.0;     ///< smoothed squared error of the model's predictions
  double setpoint_mse = 0.0;  ///< the same for "the joint is at its setpoint"
  std::size_t scored = 0;     ///< samples the two errors were scored on
};

class JointResponseModel {
 public:
  explicit JointResponseModel(JointResponseOptions options = {});

  /// The next sample on the grid: setpoint u and measured y at the same instant.
  void observe(double u, double y);
  /// The samples stop being one grid apart (a dropped frame, a restart): the next one starts a
  /// new chain.
  void breakChain();

  /// Stable, learnt from enough samples, and better than the setpoint on the recent ones.
  [[nodiscard]] bool usable() const;
  /// The measured joint the model expects at the newest of `u` (oldest first), run from rest at
  /// the oldest. An empty `u` throws.
  [[nodiscard]] double predict(std::span<const double> u) const;
  /// The lag of the joint behind its setpoint at low frequency (the model's group delay at
  /// zero frequency), in samples.
  [[nodiscard]] double lagSamples() const;
  [[nodiscard]] const JointResponseFit& fit() const { return fit_; }
  [[nodiscard]] const JointResponseOptions& options() const { return options_; }

 private:
  [[nodiscard]] bool stable() const;
  void learn(double u, double y);
  void score(double y);

  JointResponseOptions options_;
  JointResponseFit fit_;
  std::deque<double> u_;  ///< this chain's setpoints, newest last (horizon_samples at most)
  std::deque<double> y_;  ///< this chain's measured joints (the last two)
};

}  // namespace sarpd::teleop
