#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sarpd/geometry/so3.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_util.hpp"

namespace sarpd::geometry {
namespace {

using sarpd::testing::checkJacobians;
using sarpd::testing::JacobianCase;
using test::randomRotation;
using test::randomRotationVector;

TEST(So3, HatVee) {
  const Vec3 a(1.0, -2.0, 3.0);
  const Vec3 b(-0.5, 4.0, 2.0);
  EXPECT_TRUE((hat(a) * b).isApprox(a.cross(b), 1e-15));
  EXPECT_TRUE(vee(hat(a)).isApprox(a, 1e-15));
}

TEST(So3, ExpMatchesEigenAngleAxis) {
  std::mt19937 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const Vec3 theta = randomRotationVector(rng, 3.14);
    const Mat3 expected = Eigen::AngleAxisd(theta.norm(), theta.normalized()).toRotationMatrix();
    EXPECT_LT((so3Exp(theta) - expected).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(So3, LogInvertsExpEverywhereIncludingNearZeroAndPi) {
  std::mt19937 rng(2);
  for (const double angle :
       {0.0, 1e-12, 1e-8, 1e-5, 1e-3, 0.5, 2.0, 3.1, M_PI - 1e-6, M_PI - 1e-9}) {
    for (int i = 0; i < 50; ++i) {
      const Vec3 theta = randomRotationVector(rng, 1.0).normalized() * angle;
      const Vec3 back = so3Log(so3Exp(theta));
      EXPECT_LT((back - theta).norm(), 1e-9 + 1e-12 * angle) << "angle " << angle;
    }
  }
}

TEST(So3, LogOfHalfTurnHasAnglePi) {
  const Mat3 R = Eigen::AngleAxisd(M_PI, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(so3Log(R).norm(), M_PI, 1e-12);
  EXPECT_TRUE(so3Exp(so3Log(R)).isApprox(R, 1e-12));
}

TEST(So3, JacobiansInverseOfEachOther) {
  std::mt19937 rng(3);
  for (int i = 0; i < 200; ++i) {
    const Vec3 theta = randomRotationVector(rng);
    EXPECT_TRUE((so3RightJacobian(theta) * so3RightJacobianInverse(theta)).isIdentity(1e-10));
    EXPECT_TRUE((so3LeftJacobian(theta) * so3LeftJacobianInverse(theta)).isIdentity(1e-10));
  }
}

TEST(So3, ExpJacobian) {
  EXPECT_TRUE(checkJacobians("J_R_theta", [](std::mt19937& rng) {
    const Vec3 theta = randomRotationVector(rng);
    Mat3 J;
    const Mat3 R = so3Exp(theta, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Minus(so3Exp(theta + Vec3(d)), R);
                        },
                        "theta"};
  }));
}

TEST(So3, ExpJacobianNearZero) {
  EXPECT_TRUE(checkJacobians("J_R_theta small", [](std::mt19937& rng) {
    const Vec3 theta = randomRotationVector(rng, 1e-6);
    Mat3 J;
    const Mat3 R = so3Exp(theta, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Minus(so3Exp(theta + Vec3(d)), R);
                        },
                        "small theta"};
  }));
}

TEST(So3, LogJacobian) {
  EXPECT_TRUE(checkJacobians("J_theta_R", [](std::mt19937& rng) {
    const Mat3 R = so3Exp(randomRotationVector(rng, 3.0));
    Mat3 J;
    const Vec3 theta = so3Log(R, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Log(so3Plus(R, Vec3(d))) - theta;
                        },
                        "R"};
  }));
}

TEST(So3, LeftJacobianMovesPerturbationToTheLeft) {
  // Exp(theta + d) = Exp(Jl(theta) d) Exp(theta) to first order.
  EXPECT_TRUE(checkJacobians("Jl", [](std::mt19937& rng) {
    const Vec3 theta = randomRotationVector(rng);
    const Mat3 R = so3Exp(theta);
    return JacobianCase{so3LeftJacobian(theta),
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Log(so3Exp(theta + Vec3(d)) * R.transpose());
                        },
                        "theta"};
  }));
}

TEST(So3, ComposeInverseActJacobians) {
  EXPECT_TRUE(checkJacobians("J_out_ab", [](std::mt19937& rng) {
    const Mat3 A = randomRotation(rng);
    const Mat3 B = randomRotation(rng);
    Mat3 J;
    const Mat3 C = so3Compose(A, B, &J, nullptr);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Minus(so3Plus(A, Vec3(d)) * B, C);
                        },
                        "A, B"};
  }));
  EXPECT_TRUE(checkJacobians("J_out_bc", [](std::mt19937& rng) {
    const Mat3 A = randomRotation(rng);
    const Mat3 B = randomRotation(rng);
    Mat3 J;
    const Mat3 C = so3Compose(A, B, nullptr, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Minus(A * so3Plus(B, Vec3(d)), C);
                        },
                        "A, B"};
  }));
  EXPECT_TRUE(checkJacobians("J_Rinv_R", [](std::mt19937& rng) {
    const Mat3 R = randomRotation(rng);
    Mat3 J;
    const Mat3 Ri = so3Inverse(R, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return so3Minus(so3Plus(R, Vec3(d)).transpose(), Ri);
                        },
                        "R"};
  }));
  EXPECT_TRUE(checkJacobians("J_Rv_R", [](std::mt19937& rng) {
    const Mat3 R = randomRotation(rng);
    const Vec3 v = sarpd::testing::uniformVector(rng, 3, -2.0, 2.0);
    Mat3 J;
    const Vec3 w = so3Act(R, v, &J, nullptr);
    return JacobianCase{
        J, [=](const Eigen::VectorXd& d) -> Eigen::VectorXd { return so3Plus(R, Vec3(d)) * v - w; },
        "R, v"};
  }));
  EXPECT_TRUE(checkJacobians("J_Rv_v", [](std::mt19937& rng) {
    const Mat3 R = randomRotation(rng);
    const Vec3 v = sarpd::testing::uniformVector(rng, 3, -2.0, 2.0);
    Mat3 J;
    const Vec3 w = so3Act(R, v, nullptr, &J);
    return JacobianCase{
        J, [=](const Eigen::VectorXd& d) -> Eigen::VectorXd { return R * (v + Vec3(d)) - w; },
        "R, v"};
  }));
}

TEST(So3, OrthonormalizeProjectsOntoRotations) {
  std::mt19937 rng(4);
  for (int i = 0; i < 100; ++i) {
    const Mat3 R = randomRotation(rng);
    const Mat3 noisy = R + 1e-4 * Mat3::Random();
    const Mat3 P = so3Orthonormalize(noisy);
    EXPECT_TRUE(isRotation(P, 1e-12));
    EXPECT_LT((P - R).cwiseAbs().maxCoeff(), 1e-3);
  }
  EXPECT_FALSE(isRotation(-Mat3::Identity()));
  EXPECT_FALSE(isRotation(2.0 * Mat3::Identity()));
  Mat3 nan = Mat3::Identity();
  nan(1, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(isRotation(nan));
}

}  // namespace
}  // namespace sarpd::geometry
