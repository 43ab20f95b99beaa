#include <cmath>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/slave_response.hpp>

namespace sarpd::teleop {
namespace {

constexpr TimeNs kFrame = 33'333'333;
constexpr TimeNs kCommand = 10'000'000;  // 100 Hz

/// Joint j's setpoint at time t (s): each joint its own motion.
double setpointAt(std::size_t j, double t) {
  return 0.1 * static_cast<double>(j) + 0.15 * std::sin(2.5 * t + static_cast<double>(j)) +
         0.03 * std::sin(9.0 * t);
}

/// A slave whose joints follow the 100 Hz commands through a first-order lag of `tau_s`,
/// integrated at 1 kHz: the world the model must learn, which it does not share.
struct LaggingSlave {
  double tau_s;
  kinematics::PsmJoints u{}, y{};
  TimeNs t = 0;

  void runTo(TimeNs end) {
    for (; t < end; t += 1'000'000) {
      if (t % kCommand == 0)
        for (std::size_t j = 0; j < 6; ++j)
          u[j] = setpointAt(j, 1e-9 * static_cast<double>(t));
      for (std::size_t j = 0; j < 6; ++j)
        y[j] += 1e-3 / tau_s * (u[j] - y[j]);
    }
  }
};

TEST(SlaveResponsePredictor, PredictsWhereALaggingSlaveWillMeasure) {
  SlaveResponsePredictor predictor;
  LaggingSlave slave{.tau_s = 0.04, .u = {}, .y = {}, .t = 0};
  slave.runTo(1);
  for (std::size_t j = 0; j < 6; ++j)
    slave.y[j] = slave.u[j];
  TimeNs next_frame = kFrame;
  const TimeNs end = 12'000'000'000;
  for (TimeNs t = kCommand; t <= end; t += kCommand) {
    slave.runTo(t + 1);  // the command of time t is in force
    predictor.command(t, slave.u);
    if (t >= next_frame) {
      predictor.observe(next_frame, slave.u, slave.y);
      next_frame += kFrame;
    }
  }
  const SlaveResponseState state = predictor.state();
  EXPECT_EQ(state.joints_usable, 6U);
  EXPECT_EQ(state.joints, 6U);
  ASSERT_TRUE(state.sample_period_s);
  EXPECT_NEAR(*state.sample_period_s, 1e-9 * static_cast<double>(kFrame), 1e-6);
  // The lag of a first-order lag of 40 ms, and of the 100 Hz commands' hold (5 ms).
  ASSERT_TRUE(state.lag_ms);
  EXPECT_NEAR(*state.lag_ms, 45.0, 8.0);
  const std::optional<kinematics::PsmJoints> q = predictor.predict();
  ASSERT_TRUE(q);
  for (std::size_t j = 0; j < 6; ++j) {
    const double setpoint_error = std::abs(slave.u[j] - slave.y[j]);
    EXPECT_LT(std::abs((*q)[j] - slave.y[j]), 0.25 * setpoint_error) << "joint " << j;
  }
}

TEST(SlaveResponsePredictor, SaysNothingBeforeItKnowsTheGridOrHasACommand) {
  SlaveResponsePredictor predictor;
  EXPECT_FALSE(predictor.predict());
  predictor.command(1, kinematics::PsmJoints{});
  EXPECT_FALSE(predictor.predict());  // no period yet, no model
  EXPECT_FALSE(predictor.state().sample_period_s);
  for (int k = 0; k < 10; ++k)
    predictor.observe(k * kFrame + (k % 2) * 1'000'000, {}, {});
  ASSERT_TRUE(predictor.state().sample_period_s);  // the median of 9 periods
  EXPECT_NEAR(*predictor.state().sample_period_s, 1e-9 * static_cast<double>(kFrame), 1.1e-3);
  EXPECT_FALSE(predictor.predict());  // no usable joint
}

TEST(SlaveResponsePredictor, FramesOffTheGridAreNotLearntFrom) {
  SlaveResponseOptions options;
  options.sample_period_s = 1e-9 * static_cast<double>(kFrame);
  SlaveResponsePredictor predictor(options);
  kinematics::PsmJoints u{}, y{};
  for (int k = 0; k < 100; ++k) {
    for (std::size_t j = 0; j < 6; ++j) {
      y[j] = u[j];
      u[j] = setpointAt(j, 0.1 * k);
    }
    predictor.observe(k * 3 * kFrame, u, y);  // every third frame only: each a gap
  }
  EXPECT_EQ(predictor.state().updates, 0U);
  EXPECT_EQ(predictor.state().joints_usable, 0U);
}

TEST(SlaveResponseOptions, NamesTheFieldItRefuses) {
  SlaveResponseOptions o;
  o.sample_period_s = -1.0;
  try {
    o.validate();
    FAIL() << "accepted a negative period";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("SlaveResponseOptions.sample_period_s"), std::string::npos)
        << e.what();
  }
  o = {};
  o.joint.forgetting = 0.0;
  EXPECT_THROW(o.validate(), Error);
}

}  // namespace
}  // namespace sarpd::teleop
