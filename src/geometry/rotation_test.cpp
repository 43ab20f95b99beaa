#include <cmath>

#include <gtest/gtest.h>

#include <sarpd/geometry/rotation.hpp>
#include <sarpd/geometry/so3.hpp>

#include "test_util.hpp"

namespace sarpd::geometry {
namespace {

Mat3 Rx(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix();
}
Mat3 Ry(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix();
}
Mat3 Rz(double a) {
  return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix();
}

TEST(Rpy, FixedAxesXyzConvention) {
  // ROS / URDF: roll about X first, then pitch about (fixed) Y, then yaw about (fixed) Z.
  const Rpy rpy{0.1, -0.4, 2.0};
  EXPECT_TRUE(rotationFromRpy(rpy).isApprox(Rz(2.0) * Ry(-0.4) * Rx(0.1), 1e-15));
  // A hand-checked case: yaw 90 degrees maps x to y.
  EXPECT_TRUE((rotationFromRpy({0, 0, M_PI / 2}) * Vec3::UnitX()).isApprox(Vec3::UnitY(), 1e-15));
}

TEST(Rpy, RoundTrip) {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::uniform_real_distribution<double> pitch(-M_PI / 2 + 1e-3, M_PI / 2 - 1e-3);
  for (int i = 0; i < 2000; ++i) {
    const Rpy rpy{angle(rng), pitch(rng), angle(rng)};
    const Rpy back = rpyFromRotation(rotationFromRpy(rpy));
    EXPECT_NEAR(back.roll, rpy.roll, 1e-9);
    EXPECT_NEAR(back.pitch, rpy.pitch, 1e-9);
    EXPECT_NEAR(back.yaw, rpy.yaw, 1e-9);
  }
}

TEST(Rpy, GimbalLockGivesSameRotation) {
  for (const double p : {M_PI / 2, -M_PI / 2}) {
    const Mat3 R = rotationFromRpy({0.7, p, -0.3});
    const Rpy back = rpyFromRotation(R);
    EXPECT_EQ(back.roll, 0.0);
    EXPECT_NEAR(back.pitch, p, 1e-7);
    EXPECT_LT((rotationFromRpy(back) - R).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(RotationAngle, KnownAngles) {
  EXPECT_NEAR(rotationAngle(Rz(0.25)), 0.25, 1e-15);
  EXPECT_NEAR(rotationAngle(Rx(-3.0)), 3.0, 1e-12);
  EXPECT_EQ(rotationAngle(Mat3::Identity()), 0.0);
}

double quatAngle(const Quat& a, const Quat& b) {
  return a.angularDistance(b);
}

TEST(Slerp, EndpointsAndMidpoint) {
  std::mt19937 rng(22);
  for (int i = 0; i < 500; ++i) {
    const Quat q0(test::randomRotation(rng));
    const Quat q1(test::randomRotation(rng));
    EXPECT_LT(quatAngle(slerpShorterArc(q0, q1, 0.0), q0), 1e-7);
    EXPECT_LT(quatAngle(slerpShorterArc(q0, q1, 1.0), q1), 1e-7);
    const Quat mid = slerpShorterArc(q0, q1, 0.5);
    EXPECT_NEAR(quatAngle(q0, mid), 0.5 * quatAngle(q0, q1), 1e-9);
    EXPECT_NEAR(quatAngle(mid, q1), 0.5 * quatAngle(q0, q1), 1e-9);
    // Eigen's slerp also takes the shorter arc: an independent reference.
    EXPECT_LT(quatAngle(slerpShorterArc(q0, q1, 0.3), q0.slerp(0.3, q1)), 1e-9);
  }
}

TEST(Slerp, TakesShorterArcWhenSignsDisagree) {
  const Quat q0(Rz(0.2));
  Quat q1(Rz(0.6));
  q1.coeffs() = -q1.coeffs();  // same rotation, other hemisphere
  const Quat mid = slerpShorterArc(q0, q1, 0.5);
  EXPECT_LT(quatAngle(mid, Quat(Rz(0.4))), 1e-12);
}

TEST(Slerp, EqualAndAntipodalInputsGiveNoNan) {
  const Quat q(Eigen::AngleAxisd(1.0, Vec3(1, 1, 0).normalized()));
  Quat anti = q;
  anti.coeffs() = -anti.coeffs();
  for (const double t : {0.0, 0.2, 0.8, 1.0}) {
    for (const Quat& other : {q, anti}) {
      const Quat r = slerpShorterArc(q, other, t);
      EXPECT_TRUE(r.coeffs().allFinite());
      EXPECT_NEAR(r.norm(), 1.0, 1e-15);
      EXPECT_LT(quatAngle(r, q), 1e-12);
    }
  }
  // Nearly equal: Omega of 1e-12 rad must not blow up through sin(Omega).
  const Quat near(Eigen::AngleAxisd(1.0 + 1e-12, Vec3(1, 1, 0).normalized()));
  const Quat r = slerpShorterArc(q, near, 0.5);
  EXPECT_TRUE(r.coeffs().allFinite());
  EXPECT_LT(quatAngle(r, q), 1e-11);
}

TEST(Slerp, NormalisesInputs) {
  Quat q0(Rz(0.1));
  Quat q1(Rz(0.5));
  q0.coeffs() *= 3.0;
  q1.coeffs() *= 0.5;
  const Quat r = slerpShorterArc(q0, q1, 0.5);
  EXPECT_NEAR(r.norm(), 1.0, 1e-15);
  EXPECT_LT(quatAngle(r, Quat(Rz(0.3))), 1e-12);
}

}  // namespace
}  // namespace sarpd::geometry
