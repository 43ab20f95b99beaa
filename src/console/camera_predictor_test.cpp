// The predicted camera: the last command with the setpoint predictor; with the dynamic one the
// joints a lagging ECM will measure, learnt from the frames' (setpoint, measured) pairs.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/console/camera_predictor.hpp>

namespace sarpd::console {
namespace {

constexpr TimeNs kFrame = 33'333'333;
constexpr TimeNs kCommand = 10'000'000;  // 100 Hz

/// The operator's camera control: a minimum-jerk move of yaw, pitch and insertion every 2 s
/// (1.2 s long, then still), roll never moved.
kinematics::EcmJoints commandAt(double t) {
  const int move = static_cast<int>(t / 2.0);
  const double s = std::min(1.0, std::fmod(t, 2.0) / 1.2);
  const double blend = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  const double from = (move % 2 == 0) ? -1.0 : 1.0;
  const double to = -from;
  const double a = from + (to - from) * blend;
  return {0.1 * a, -0.06 * a, 0.05 + 0.006 * a, 0.0};
}

/// An ECM whose joints follow the commands through a first-order lag of `tau_s` at 1 kHz: the
/// world the predictor learns, which it does not share.
struct LaggingEcm {
  double tau_s = 0.03;
  kinematics::EcmJoints u = commandAt(0.0);
  kinematics::EcmJoints y = commandAt(0.0);
  TimeNs t = 0;

  void runTo(TimeNs end) {
    for (; t < end; t += 1'000'000) {
      if (t % kCommand == 0) u = commandAt(1e-9 * static_cast<double>(t));
      for (std::size_t j = 0; j < 4; ++j)
        y[j] += 1e-3 / tau_s * (u[j] - y[j]);
    }
  }
};

DelayedFrame frameOf(TimeNs stamp, const LaggingEcm& ecm) {
  DelayedFrame f;
  f.stamp = stamp;
  f.q_ecm = ecm.y;
  f.q_ecm_setpoint = ecm.u;
  return f;
}

/// Runs `seconds` of commands and frames (the frames' pairs without delay: the model only
/// relates them to each other) and returns the worst error of the predicted camera joints
/// against the ECM's over the last move, and the command's.
std::pair<double, double> run(CameraPredictor& predictor, LaggingEcm& ecm, double seconds) {
  double predicted = 0.0;
  double commanded = 0.0;
  TimeNs next_frame = kFrame;
  const auto end = static_cast<TimeNs>(seconds * 1e9);
  for (TimeNs t = kCommand; t <= end; t += kCommand) {
    ecm.runTo(t + 1);
    predictor.command(t, ecm.u);
    if (t >= next_frame) {
      predictor.observe(frameOf(next_frame, ecm));
      next_frame += kFrame;
    }
    if (t < end - 2'000'000'000) continue;
    const std::optional<CameraPrediction> p = predictor.predict();
    EXPECT_TRUE(p.has_value());
    for (std::size_t j = 0; j < 3; ++j) {
      predicted = std::max(predicted, std::abs(p->q[j] - ecm.y[j]));
      commanded = std::max(commanded, std::abs(ecm.u[j] - ecm.y[j]));
    }
  }
  return {predicted, commanded};
}

TEST(CameraPredictor, TheDynamicModelPredictsWhereALaggingEcmWillBe) {
  CameraPredictor predictor(teleop::PredictorModel::kDynamic, {});
  EXPECT_FALSE(predictor.predict().has_value());  // no command yet
  LaggingEcm ecm;
  const auto [predicted, commanded] = run(predictor, ecm, 12.0);
  const std::optional<CameraPrediction> p = predictor.predict();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->model, teleop::PredictorModel::kDynamic);
  const std::optional<teleop::SlaveResponseState> state = predictor.state();
  ASSERT_TRUE(state.has_value());
  EXPECT_EQ(state->joints, 4U);
  EXPECT_EQ(state->joints_usable, 3U);  // the roll never moved: at its command
  EXPECT_EQ(p->q[3], ecm.u[3]);
  ASSERT_TRUE(state->lag_ms.has_value());
  EXPECT_NEAR(*state->lag_ms, 35.0, 8.0);  // the lag and the 100 Hz commands' hold
  EXPECT_LT(predicted, 0.25 * commanded);
  std::printf("a 30 ms ECM lag over the last move: %.2f mrad predicted, %.2f mrad at the command\n",
              1e3 * predicted, 1e3 * commanded);
}

TEST(CameraPredictor, TheSetpointPredictorIsTheLastCommand) {
  CameraPredictor predictor(teleop::PredictorModel::kSetpoint, {});
  LaggingEcm ecm;
  (void)run(predictor, ecm, 6.0);
  const std::optional<CameraPrediction> p = predictor.predict();
  ASSERT_TRUE(p.has_value());
  EXPECT_EQ(p->model, teleop::PredictorModel::kSetpoint);
  EXPECT_EQ(p->q, ecm.u);
  EXPECT_FALSE(predictor.state().has_value());
}

// Frames without the ECM's setpoint, or with NaN joints, teach the model nothing: it stays at
// the command.
TEST(CameraPredictor, FramesWithoutBothFiniteJointsAreNotLearnt) {
  CameraPredictor predictor(teleop::PredictorModel::kDynamic, {});
  LaggingEcm ecm;
  TimeNs next_frame = kFrame;
  for (TimeNs t = kCommand; t <= 8'000'000'000; t += kCommand) {
    ecm.runTo(t + 1);
    predictor.command(t, ecm.u);
    if (t < next_frame) continue;
    DelayedFrame f = frameOf(next_frame, ecm);
    if ((next_frame / kFrame) % 2 == 0)
      f.q_ecm_setpoint.reset();
    else
      (*f.q_ecm)[1] = std::numeric_limits<double>::quiet_NaN();
    predictor.observe(f);
    next_frame += kFrame;
  }
  EXPECT_EQ(predictor.state()->updates, 0U);
  EXPECT_EQ(predictor.predict()->model, teleop::PredictorModel::kSetpoint);
  EXPECT_EQ(predictor.predict()->q, ecm.u);
}

TEST(CameraPredictor, BadOptionsAreNamed) {
  teleop::SlaveResponseOptions bad;
  bad.gap_tolerance = 2.0;
  try {
    CameraPredictor predictor(teleop::PredictorModel::kDynamic, bad);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("gap_tolerance"), std::string::npos);
  }
}

}  // namespace
}  // namespace sarpd::console
