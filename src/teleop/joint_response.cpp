#include <algorithm>
#include <cmath>
#include <complex>
#include <vector>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/joint_response.hpp>

namespace sarpd::teleop {

void JointResponseOptions::validate() const {
  const auto fail = [](const char* field, const std::string& why) {
    throw Error::inOptions("JointResponseOptions", field, why);
  };
  if (!(forgetting > 0.5 && forgetting <= 1.0))
    fail("forgetting", fmt::format("must be in (0.5, 1], got {}", forgetting));
  if (!std::isfinite(excitation) || excitation < 0.0)
    fail("excitation", fmt::format("must be finite and >= 0, got {}", excitation));
  if (min_updates < 4) fail("min_updates", fmt::format("must be >= 4, got {}", min_updates));
  if (!(max_pole_radius > 0.0 && max_pole_radius < 1.0))
    fail("max_pole_radius", fmt::format("must be in (0, 1), got {}", max_pole_radius));
  if (!std::isfinite(initial_covariance) || initial_covariance <= 0.0)
    fail("initial_covariance", fmt::format("must be finite and > 0, got {}", initial_covariance));
  if (!(error_smoothing >= 0.0 && error_smoothing < 1.0))
    fail("error_smoothing", fmt::format("must be in [0, 1), got {}", error_smoothing));
  if (horizon_samples < 3 || horizon_samples > 1000)
    fail("horizon_samples", fmt::format("must be in [3, 1000], got {}", horizon_samples));
}

JointResponseModel::JointResponseModel(JointResponseOptions options) : options_(options) {
  options_.validate();
  fit_.P = Eigen::Matrix4d::Identity() * options_.initial_covariance;
}

void JointResponseModel::breakChain() {
  u_.clear();
  y_.clear();
}

void JointResponseModel::observe(double u, double y) {
  if (!std::isfinite(u) || !std::isfinite(y)) {
    breakChain();  // nothing to learn from, and the grid is broken
    return;
  }
  u_.push_back(u);
  if (u_.size() > options_.horizon_samples) u_.pop_front();
  // Scored before it is learnt from: the errors are those of predictions the model made.
  if (u_.size() == options_.horizon_samples) score(y);
  learn(u, y);
  y_.push_back(y);
  if (y_.size() > 2) y_.pop_front();
}

void JointResponseModel::score(double y) {
  const std::vector<double> window(u_.begin(), u_.end());
  const double model_error = y - predict(window);
  const double setpoint_error = y - u_.back();
  const double s = fit_.scored == 0 ? 0.0 : options_.error_smoothing;
  fit_.model_mse = s * fit_.model_mse + (1.0 - s) * model_error * model_error;
  fit_.setpoint_mse = s * fit_.setpoint_mse + (1.0 - s) * setpoint_error * setpoint_error;
  ++fit_.scored;
}

void JointResponseModel::learn(double u, double y) {
  if (y_.size() < 2 || u_.size() < 3) return;
  const std::size_t n = u_.size();
  const double u1 = u_[n - 2];
  const double u2 = u_[n - 3];
  const double y1 = y_[1];
  const double y2 = y_[0];
  const Eigen::Vector4d phi(y1 - u, y2 - u, u1 - u, u2 - u);
  if (phi.norm() < options_.excitation) return;  // at rest: nothing to learn
  const double z = y - u;
  const double lambda = options_.forgetting;
  const Eigen::Vector4d P_phi = fit_.P * phi;
  const Eigen::Vector4d gain = P_phi / (lambda + phi.dot(P_phi));
  fit_.theta += gain * (z - phi.dot(fit_.theta));
  fit_.P = (fit_.P - gain * P_phi.transpose()) / lambda;
  fit_.P = 0.5 * (fit_.P + fit_.P.transpose());
  // Forgetting inflates the covariance along directions the data stops exciting: bound it.
  const double bound = 4.0 * options_.initial_covariance;
  if (fit_.P.trace() > bound) fit_.P *= bound / fit_.P.trace();
  ++fit_.updates;
}

bool JointResponseModel::stable() const {
  const double a1 = fit_.theta[0];
  const double a2 = fit_.theta[1];
  // The roots of z^2 - a1 z - a2.
  const std::complex<double> root = std::sqrt(std::complex<double>(a1 * a1 + 4.0 * a2, 0.0));
  const double r = std::max(std::abs(0.5 * (a1 + root)), std::abs(0.5 * (a1 - root)));
  return r < options_.max_pole_radius;
}

bool JointResponseModel::usable() const {
  return fit_.updates >= options_.min_updates && fit_.theta.allFinite() && stable() &&
         fit_.scored > 0 && fit_.model_mse < fit_.setpoint_mse;
}

double JointResponseModel::predict(std::span<const double> u) const {
  if (u.empty()) throw Error("JointResponseModel::predict: no setpoint given");
  const double a1 = fit_.theta[0];
  const double a2 = fit_.theta[1];
  const double b1 = fit_.theta[2];
  const double b2 = fit_.theta[3];
  double y1 = u[0];  // at rest at the oldest setpoint
  double y2 = u[0];
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double u0 = u[k];
    const double um1 = u[k == 0 ? 0 : k - 1];
    const double um2 = u[k < 2 ? 0 : k - 2];
    const double y = u0 + a1 * (y1 - u0) + a2 * (y2 - u0) + b1 * (um1 - u0) + b2 * (um2 - u0);
    y2 = y1;
    y1 = y;
  }
  return y1;
}

double JointResponseModel::lagSamples() const {
  // y = B(z)/A(z) u with A = 1 - a1 z^-1 - a2 z^-2 and B = (1-a1-a2-b1-b2) + b1 z^-1 + b2 z^-2:
  // the group delay at z = 1 is sum(k B_k)/B(1) - sum(k A_k)/A(1), and B(1) = A(1).
  const double a1 = fit_.theta[0];
  const double a2 = fit_.theta[1];
  const double gain = 1.0 - a1 - a2;
  if (std::abs(gain) < 1e-9) return 0.0;
  return (fit_.theta[2] + 2.0 * fit_.theta[3] + a1 + 2.0 * a2) / gain;
}

}  // namespace sarpd::teleop
