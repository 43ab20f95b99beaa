#include <cmath>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include <sarpd/common/error.hpp>
#include <sarpd/teleop/joint_response.hpp>

namespace sarpd::teleop {
namespace {

/// A setpoint that keeps moving: sines of unrelated periods, in radians, on a 30 Hz grid (enough
/// of them to excite all four parameters).
double movingSetpoint(int k) {
  const double t = k / 30.0;
  return 0.3 + 0.2 * std::sin(2.1 * t) + 0.05 * std::sin(7.3 * t + 0.4) +
         0.03 * std::sin(13.7 * t + 1.0) + 0.02 * std::sin(4.4 * t + 2.0);
}

/// The unit-gain ARX of joint_response.hpp with parameters a1, a2, b1, b2, run on `u`.
std::vector<double> runArx(const std::vector<double>& u, double a1, double a2, double b1,
                           double b2) {
  std::vector<double> y(u.size());
  double y1 = u[0], y2 = u[0];
  for (std::size_t k = 0; k < u.size(); ++k) {
    const double um1 = u[k == 0 ? 0 : k - 1], um2 = u[k < 2 ? 0 : k - 2];
    y[k] = u[k] + a1 * (y1 - u[k]) + a2 * (y2 - u[k]) + b1 * (um1 - u[k]) + b2 * (um2 - u[k]);
    y2 = y1;
    y1 = y[k];
  }
  return y;
}

/// Random steps held for 2 to 9 samples (a fixed linear congruential sequence): an input that
/// excites every parameter, unlike slow motion, which leaves them nearly collinear.
std::vector<double> randomSteps(int samples) {
  std::vector<double> u;
  std::uint32_t state = 12345U;
  const auto next = [&] {
    state = state * 1664525U + 1013904223U;
    return static_cast<double>(state >> 8) / static_cast<double>(1U << 24);
  };
  while (static_cast<int>(u.size()) < samples) {
    const double level = 0.2 * next();
    const int hold = 2 + static_cast<int>(8.0 * next());
    for (int i = 0; i < hold; ++i)
      u.push_back(level);
  }
  u.resize(static_cast<std::size_t>(samples));
  return u;
}

// Poles 0.63 (complex), unit gain at rest: a lagging, slightly ringing joint.
constexpr double kA1 = 1.2, kA2 = -0.4, kB1 = 0.1, kB2 = 0.05;

TEST(JointResponseModel, IdentifiesASecondOrderResponseFromSteps) {
  const std::vector<double> u = randomSteps(400);
  const std::vector<double> y = runArx(u, kA1, kA2, kB1, kB2);
  JointResponseModel model;
  for (std::size_t k = 0; k < u.size(); ++k)
    model.observe(u[k], y[k]);
  const JointResponseFit& fit = model.fit();
  EXPECT_NEAR(fit.theta[0], kA1, 1e-2);
  EXPECT_NEAR(fit.theta[1], kA2, 1e-2);
  EXPECT_NEAR(fit.theta[2], kB1, 1e-2);
  EXPECT_NEAR(fit.theta[3], kB2, 1e-2);
  EXPECT_TRUE(model.usable());
  // The lag of H(z) at zero frequency: (b1 + 2 b2 + a1 + 2 a2) / (1 - a1 - a2) samples.
  EXPECT_NEAR(model.lagSamples(), (kB1 + 2 * kB2 + kA1 + 2 * kA2) / (1 - kA1 - kA2), 0.02);
}

TEST(JointResponseModel, PredictsASlowMotionsResponseWhereTheSetpointMissesIt) {
  // Slow motion leaves the parameters loosely determined, but not the response.
  std::vector<double> u;
  for (int k = 0; k < 400; ++k)
    u.push_back(movingSetpoint(k));
  const std::vector<double> y = runArx(u, kA1, kA2, kB1, kB2);
  JointResponseModel model;
  for (std::size_t k = 0; k < u.size(); ++k)
    model.observe(u[k], y[k]);
  const JointResponseFit& fit = model.fit();
  EXPECT_TRUE(model.usable());
  EXPECT_LT(fit.model_mse, 1e-3 * fit.setpoint_mse);
  EXPECT_NEAR(model.lagSamples(), (kB1 + 2 * kB2 + kA1 + 2 * kA2) / (1 - kA1 - kA2), 0.3);
  // Run from rest over the horizon, it lands where the system does (the transient has died).
  const std::size_t n = model.options().horizon_samples;
  const std::vector<double> window(u.end() - static_cast<long>(n), u.end());
  EXPECT_LT(std::abs(model.predict(window) - y.back()), 0.02 * std::abs(u.back() - y.back()));
}

TEST(JointResponseModel, APureOneSampleDelayLagsOneSample) {
  JointResponseModel model;
  double previous = movingSetpoint(0);
  for (int k = 0; k < 300; ++k) {
    model.observe(movingSetpoint(k), previous);
    previous = movingSetpoint(k);
  }
  EXPECT_TRUE(model.usable());
  EXPECT_NEAR(model.lagSamples(), 1.0, 0.02);
}

TEST(JointResponseModel, AJointAtRestTeachesNothing) {
  JointResponseModel model;
  for (int k = 0; k < 300; ++k)
    model.observe(0.5, 0.5);
  EXPECT_EQ(model.fit().updates, 0U);
  EXPECT_FALSE(model.usable());
}

TEST(JointResponseModel, ASlaveAtItsSetpointKeepsTheSetpoint) {
  // The model cannot beat a setpoint that is exact: it is not used.
  JointResponseModel model;
  for (int k = 0; k < 300; ++k)
    model.observe(movingSetpoint(k), movingSetpoint(k));
  EXPECT_GT(model.fit().updates, 200U);
  EXPECT_FALSE(model.usable());
}

TEST(JointResponseModel, TooFewSamplesAreNotEnough) {
  JointResponseModel model;
  double previous = movingSetpoint(0);
  for (int k = 0; k < 30; ++k) {
    model.observe(movingSetpoint(k), previous);
    previous = movingSetpoint(k);
  }
  EXPECT_LT(model.fit().updates, model.options().min_updates);
  EXPECT_FALSE(model.usable());
}

TEST(JointResponseModel, ABrokenChainLearnsAgainOnlyOnceItHasTwoSamples) {
  JointResponseModel model;
  for (int k = 0; k < 50; ++k)
    model.observe(movingSetpoint(k), movingSetpoint(k - 1));
  const std::size_t before = model.fit().updates;
  model.breakChain();
  model.observe(movingSetpoint(60), movingSetpoint(59));
  model.observe(movingSetpoint(61), movingSetpoint(60));
  EXPECT_EQ(model.fit().updates, before);  // no y_{k-2} yet
  model.observe(movingSetpoint(62), movingSetpoint(61));
  EXPECT_EQ(model.fit().updates, before + 1);
  // A non-finite sample breaks the chain too, and is not learnt from.
  model.observe(std::nan(""), 0.0);
  model.observe(movingSetpoint(63), movingSetpoint(62));
  EXPECT_EQ(model.fit().updates, before + 1);
}

TEST(JointResponseModel, PredictNeedsASetpoint) {
  const JointResponseModel model;
  EXPECT_THROW((void)model.predict({}), Error);
}

TEST(JointResponseOptions, NamesTheFieldItRefuses) {
  const auto message = [](JointResponseOptions o) {
    try {
      o.validate();
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  JointResponseOptions o;
  EXPECT_EQ(message(o), "");
  o.forgetting = 1.5;
  EXPECT_NE(message(o).find("JointResponseOptions.forgetting"), std::string::npos) << message(o);
  o = {};
  o.max_pole_radius = 1.0;
  EXPECT_NE(message(o).find("max_pole_radius"), std::string::npos);
  o = {};
  o.horizon_samples = 2;
  EXPECT_NE(message(o).find("horizon_samples"), std::string::npos);
  o = {};
  o.min_updates = 0;
  EXPECT_NE(message(o).find("min_updates"), std::string::npos);
}

}  // namespace
}  // namespace sarpd::teleop
