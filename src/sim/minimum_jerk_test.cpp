#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sarpd/geometry/so3.hpp>
#include <sarpd/sim/minimum_jerk.hpp>
#include <sarpd/testing/jacobian_check.hpp>

namespace sarpd::sim {
namespace {

ToolState state(const Vec3& p, const Vec3& rotation_vector, double jaw) {
  ToolState s;
  s.T_cam_tip.linear() = geometry::so3Exp(rotation_vector);
  s.T_cam_tip.translation() = p;
  s.jaw = jaw;
  return s;
}

double angleBetween(const geometry::Mat3& A, const geometry::Mat3& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

TEST(MinimumJerk, ProfileEndPointsAndSymmetry) {
  EXPECT_DOUBLE_EQ(minimumJerkProfile(0.0), 0.0);
  EXPECT_DOUBLE_EQ(minimumJerkProfile(1.0), 1.0);
  EXPECT_DOUBLE_EQ(minimumJerkProfile(0.5), 0.5);
  // By hand: 10/8 - 15/16 + 6/32 at s = 1/2 is 0.5; at s = 1/4: 10/64 - 15/256 + 6/1024.
  EXPECT_NEAR(minimumJerkProfile(0.25), 10.0 / 64 - 15.0 / 256 + 6.0 / 1024, 1e-15);
  EXPECT_DOUBLE_EQ(minimumJerkProfile(-0.3), 0.0);
  EXPECT_DOUBLE_EQ(minimumJerkProfile(1.7), 1.0);
  for (double s = 0.0; s <= 1.0; s += 0.01)
    EXPECT_NEAR(minimumJerkProfile(s) + minimumJerkProfile(1.0 - s), 1.0, 1e-14) << s;
}

// The analytic derivatives against central differences (the project's Jacobian check, 1x1).
TEST(MinimumJerk, ProfileDerivativesMatchFiniteDifferences) {
  EXPECT_TRUE(testing::checkJacobians("d profile / ds", [](std::mt19937& rng) {
    const double s = std::uniform_real_distribution<double>(0.001, 0.999)(rng);
    testing::JacobianCase c;
    c.analytic = Eigen::MatrixXd::Constant(1, 1, minimumJerkProfileRate(s));
    c.tangent_map = [s](const Eigen::VectorXd& d) {
      return Eigen::VectorXd::Constant(1, minimumJerkProfile(s + d(0)) - minimumJerkProfile(s));
    };
    c.description = "s = " + std::to_string(s);
    return c;
  }));
  EXPECT_TRUE(testing::checkJacobians("d^2 profile / ds^2", [](std::mt19937& rng) {
    const double s = std::uniform_real_distribution<double>(0.001, 0.999)(rng);
    testing::JacobianCase c;
    c.analytic = Eigen::MatrixXd::Constant(1, 1, minimumJerkProfileAcceleration(s));
    c.tangent_map = [s](const Eigen::VectorXd& d) {
      return Eigen::VectorXd::Constant(
          1, minimumJerkProfileRate(s + d(0)) - minimumJerkProfileRate(s));
    };
    c.description = "s = " + std::to_string(s);
    return c;
  }));
}

TEST(MinimumJerk, SegmentHitsEndPointsWithZeroVelocityAndAcceleration) {
  const ToolState from = state({0.01, -0.02, 0.1}, {0.1, 0.2, -0.3}, 0.1);
  const ToolState to = state({-0.03, 0.01, 0.12}, {-0.4, 0.5, 0.9}, 0.9);
  const MinimumJerkSegment seg{from, to, 1'000'000'000, 800'000'000};
  EXPECT_TRUE(seg.at(seg.start).T_cam_tip.isApprox(from.T_cam_tip, 1e-12));
  EXPECT_TRUE(seg.at(seg.end()).T_cam_tip.isApprox(to.T_cam_tip, 1e-12));
  EXPECT_DOUBLE_EQ(seg.at(seg.end()).jaw, to.jaw);
  EXPECT_TRUE(seg.at(seg.start - 5).T_cam_tip.isApprox(from.T_cam_tip, 1e-12));  // holds outside
  EXPECT_TRUE(seg.at(seg.end() + 5).T_cam_tip.isApprox(to.T_cam_tip, 1e-12));

  // Finite differences with h = 0.1 ms: the mean speed is |dp| / 0.8 s; at the ends the velocity
  // and the acceleration must be orders of magnitude below their mid-segment values.
  const TimeNs h = 100'000;
  const double hs = 1e-4;
  const auto p = [&](TimeNs t) -> Vec3 { return seg.at(t).T_cam_tip.translation(); };
  const auto jaw = [&](TimeNs t) { return seg.at(t).jaw; };
  const auto rot = [&](TimeNs t) -> geometry::Mat3 { return seg.at(t).T_cam_tip.linear(); };
  const TimeNs mid = seg.start + seg.duration / 2;
  const double v_mid = (p(mid + h) - p(mid - h)).norm() / (2 * hs);
  const double mean_speed =
      (to.T_cam_tip.translation() - from.T_cam_tip.translation()).norm() / 0.8;
  EXPECT_NEAR(v_mid, 1.875 * mean_speed, 1e-3 * mean_speed);  // peak = 30/16 of the mean
  for (const TimeNs end : {seg.start, seg.end()}) {
    const double v = (p(end + h) - p(end - h)).norm() / (2 * hs);
    const double a = (p(end + h) - 2 * p(end) + p(end - h)).norm() / (hs * hs);
    EXPECT_LT(v, 1e-4 * v_mid) << "velocity at t = " << end;
    EXPECT_LT(a, 1e-2 * v_mid / 0.8) << "acceleration at t = " << end;
    EXPECT_LT(std::abs(jaw(end + h) - jaw(end - h)) / (2 * hs), 1e-4);
    EXPECT_LT(angleBetween(rot(end - h), rot(end + h)) / (2 * hs), 1e-4);
  }
}

TEST(MinimumJerk, SegmentIsMonotoneAlongAStraightLineAndTheShorterArc) {
  const ToolState from = state({0.0, 0.0, 0.1}, {0.0, 0.0, 0.0}, 0.8);
  const ToolState to = state({0.02, 0.01, 0.09}, {0.0, 0.0, 2.5}, 0.05);
  const MinimumJerkSegment seg{from, to, 0, 1'000'000'000};
  const Vec3 d = to.T_cam_tip.translation() - from.T_cam_tip.translation();
  const double total_angle = angleBetween(from.T_cam_tip.linear(), to.T_cam_tip.linear());
  double last_progress = -1.0, last_angle = -1.0, last_jaw = 10.0;
  for (TimeNs t = 0; t <= seg.duration; t += 5'000'000) {
    const ToolState s = seg.at(t);
    const Vec3 off = s.T_cam_tip.translation() - from.T_cam_tip.translation();
    EXPECT_LT((off - off.dot(d) / d.squaredNorm() * d).norm(), 1e-12) << "off the line";
    const double progress = off.dot(d) / d.squaredNorm();
    const double angle = angleBetween(from.T_cam_tip.linear(), s.T_cam_tip.linear());
    EXPECT_GE(progress, last_progress - 1e-15);
    EXPECT_GE(angle, last_angle - 1e-12);
    EXPECT_LE(s.jaw, last_jaw + 1e-15);
    // The rotation advances by the same profile as the position (slerp at that fraction).
    EXPECT_NEAR(angle, progress * total_angle, 1e-9);
    last_progress = progress;
    last_angle = angle;
    last_jaw = s.jaw;
  }
  EXPECT_NEAR(last_progress, 1.0, 1e-12);
}

}  // namespace
}  // namespace sarpd::sim
