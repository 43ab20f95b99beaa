// CameraPredictor (camera_predictor.hpp): the camera the commands in flight will produce.

#include <sarpd/console/camera_predictor.hpp>
#include <sarpd/kinematics/ecm_camera.hpp>

namespace sarpd::console {

CameraPredictor::CameraPredictor(teleop::PredictorModel model,
                                 const teleop::SlaveResponseOptions& response)
    : model_(model), response_(response) {}

void CameraPredictor::observe(const DelayedFrame& frame) {
  if (model_ != teleop::PredictorModel::kDynamic || !frame.q_ecm || !frame.q_ecm_setpoint) return;
  if (!kinematics::finiteJoints(*frame.q_ecm) || !kinematics::finiteJoints(*frame.q_ecm_setpoint))
    return;
  response_.observe(frame.stamp, *frame.q_ecm_setpoint, *frame.q_ecm);
}

void CameraPredictor::command(TimeNs t, const kinematics::EcmJoints& q) {
  commanded_ = q;
  if (model_ == teleop::PredictorModel::kDynamic) response_.command(t, q);
}

std::optional<CameraPrediction> CameraPredictor::predict() const {
  if (!commanded_) return std::nullopt;
  if (model_ == teleop::PredictorModel::kDynamic)
    if (const std::optional<kinematics::EcmJoints> q = response_.predict())
      return CameraPrediction{*q, teleop::PredictorModel::kDynamic};
  return CameraPrediction{*commanded_, teleop::PredictorModel::kSetpoint};
}

std::optional<teleop::SlaveResponseState> CameraPredictor::state() const {
  if (model_ != teleop::PredictorModel::kDynamic) return std::nullopt;
  return response_.state();
}

}  // namespace sarpd::console
