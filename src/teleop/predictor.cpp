#include <cmath>
#include <limits>

#include <fmt/format.h>

#include <sarpd/common/error.hpp>
#include <sarpd/geometry/se3.hpp>
#include <sarpd/teleop/predictor.hpp>

namespace sarpd::teleop {
namespace {

constexpr double kNsPerSecond = 1e9;

}  // namespace

const char* toString(PredictorModel model) {
  switch (model) {
    case PredictorModel::kSetpoint:
      return "setpoint";
    case PredictorModel::kDynamic:
      return "dynamic";
  }
  return "unknown";
}

void PredictorOptions::validate() const {
  servo.validate();
  response.validate();
  if (!std::isfinite(divergence_position_m) || divergence_position_m < 0.0) {
    throw Error::inOptions("PredictorOptions", "divergence_position_m",
                           fmt::format("must be finite and >= 0, got {}", divergence_position_m));
  }
  if (!std::isfinite(divergence_rotation_rad) || divergence_rotation_rad < 0.0) {
    throw Error::inOptions("PredictorOptions", "divergence_rotation_rad",
                           fmt::format("must be finite and >= 0, got {}", divergence_rotation_rad));
  }
}

Predictor::Predictor(kinematics::Psm psm, PredictorOptions options, const PsmJoints& q0,
                     double jaw0)
    : psm_(std::move(psm)), options_(std::move(options)) {
  options_.validate();
  reset(q0, jaw0);
}

void Predictor::reset(const PsmJoints& q, double jaw) {
  for (const double v : q) {
    if (!std::isfinite(v)) throw Error("Predictor: the seed joints must be finite");
  }
  prediction_ = Prediction{};
  prediction_.q = q;
  prediction_.jaw = std::isfinite(jaw) ? jaw : 0.0;
  prediction_.T_base_tip = psm_.tipPose(q);
  last_stamp_.reset();
}

const Prediction& Predictor::update(const SlaveTarget& target) {
  if (last_stamp_ && target.stamp <= *last_stamp_) return prediction_;
  const double dt_s =
      last_stamp_ ? static_cast<double>(target.stamp - *last_stamp_) / kNsPerSecond : 0.0;
  last_stamp_ = target.stamp;

  const ServoStep step =
      servoStep(psm_, options_.servo, prediction_.q, prediction_.jaw, target, dt_s);
  prediction_.stamp = target.stamp;
  prediction_.status = step.status;
  if (step.status == ServoStatus::kUnreachable) {
    // Hold the last valid prediction; it is not where the operator asked to go.
    prediction_.diverges = true;
    if (target.T_base_tip.matrix().allFinite()) {
      const geometry::PoseDistance d =
          geometry::poseDistance(prediction_.T_base_tip, target.T_base_tip);
      prediction_.position_error_m = d.translation;
      prediction_.rotation_error_rad = d.rotation;
    } else {
      prediction_.position_error_m = std::numeric_limits<double>::infinity();
      prediction_.rotation_error_rad = std::numeric_limits<double>::infinity();
    }
    return prediction_;
  }
  prediction_.q = step.q;
  prediction_.jaw = step.jaw;
  prediction_.T_base_tip = psm_.tipPose(step.q);
  const geometry::PoseDistance d =
      geometry::poseDistance(prediction_.T_base_tip, target.T_base_tip);
  prediction_.position_error_m = d.translation;
  prediction_.rotation_error_rad = d.rotation;
  prediction_.diverges = d.translation > options_.divergence_position_m ||
                         d.rotation > options_.divergence_rotation_rad;
  return prediction_;
}

}  // namespace sarpd::teleop
