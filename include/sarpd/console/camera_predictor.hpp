#pragma once

// The camera at the commands' arrival (issue 31: the console predicts the camera "as for the
// PSMs"). With the setpoint predictor it is the last camera command, where the ECM is told to go.
// With the dynamic one (--predictor dynamic) it is where the ECM will *measure* its joints when
// the commands in flight arrive: its joints lag their setpoint (a real ECM's PID, the simulator's
// 30 ms), and while the camera turns at 20 deg/s that lag alone moves the view by half a degree.
// The model is the PSMs' (teleop::JointsResponsePredictor), learnt from the delayed frames' ECM
// (setpoint, measured) pairs; a joint whose model is not usable stays at its command.

#include <optional>

#include <sarpd/console/delayed_frame.hpp>
#include <sarpd/kinematics/ecm.hpp>
#include <sarpd/teleop/predictor.hpp>
#include <sarpd/teleop/slave_response.hpp>

namespace sarpd::console {

struct CameraPrediction {
  kinematics::EcmJoints q{};  ///< the ECM's joints the view is drawn from
  /// kDynamic: the response model's (the joints the ECM will measure); kSetpoint: the command.
  teleop::PredictorModel model = teleop::PredictorModel::kSetpoint;
};

class CameraPredictor {
 public:
  /// `model` and `response` as the PSMs' predictor has them (PredictorOptions); validates them.
  CameraPredictor(teleop::PredictorModel model, const teleop::SlaveResponseOptions& response);

  /// A delayed frame: with kDynamic its ECM (setpoint, measured) pair, when it carries both and
  /// both are finite, is learnt from.
  void observe(const DelayedFrame& frame);
  /// A camera command the console sent at input time `t` (finite: Console::camera checks).
  void command(TimeNs t, const kinematics::EcmJoints& q);

  /// nullopt before any command.
  [[nodiscard]] std::optional<CameraPrediction> predict() const;
  /// The response model's fit (kDynamic only).
  [[nodiscard]] std::optional<teleop::SlaveResponseState> state() const;

 private:
  teleop::PredictorModel model_;
  teleop::EcmResponsePredictor response_;
  std::optional<kinematics::EcmJoints> commanded_;
};

}  // namespace sarpd::console
