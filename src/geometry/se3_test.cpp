#include <unsupported/Eigen/MatrixFunctions>

#include <gtest/gtest.h>

#include <sarpd/geometry/se3.hpp>
#include <sarpd/geometry/so3.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "test_util.hpp"

namespace sarpd::geometry {
namespace {

using sarpd::testing::checkJacobians;
using sarpd::testing::JacobianCase;
using test::randomPose;
using test::randomTangent;

Eigen::Matrix4d twistMatrix(const Vec6& tau) {
  Eigen::Matrix4d X = Eigen::Matrix4d::Zero();
  X.topLeftCorner<3, 3>() = hat(tau.tail<3>());
  X.topRightCorner<3, 1>() = tau.head<3>();
  return X;
}

TEST(Se3, ExpEqualsMatrixExponentialOfTwist) {
  std::mt19937 rng(11);
  for (int i = 0; i < 500; ++i) {
    const Vec6 tau = randomTangent(rng);
    const Eigen::Matrix4d expected = twistMatrix(tau).exp();
    EXPECT_LT((se3Exp(tau).matrix() - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Se3, LogInvertsExp) {
  std::mt19937 rng(12);
  for (const double angle : {0.0, 1e-9, 1e-4, 0.05, 0.2, 1.0, 3.0}) {
    for (int i = 0; i < 100; ++i) {
      const Vec6 tau = randomTangent(rng, angle);
      EXPECT_LT((se3Log(se3Exp(tau)) - tau).norm(), 1e-10) << "angle " << angle;
    }
  }
}

TEST(Se3, AdjointConjugatesTangents) {
  std::mt19937 rng(13);
  for (int i = 0; i < 200; ++i) {
    const Pose T = randomPose(rng);
    const Vec6 tau = randomTangent(rng, 1.0);
    const Pose lhs = T * se3Exp(tau) * T.inverse();
    const Pose rhs = se3Exp(se3Adjoint(T) * tau);
    EXPECT_LT((lhs.matrix() - rhs.matrix()).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Se3, JacobiansInverseOfEachOther) {
  std::mt19937 rng(14);
  for (int i = 0; i < 200; ++i) {
    const Vec6 tau = randomTangent(rng);
    EXPECT_TRUE((se3RightJacobian(tau) * se3RightJacobianInverse(tau)).isIdentity(1e-9));
    EXPECT_TRUE((se3LeftJacobian(tau) * se3LeftJacobianInverse(tau)).isIdentity(1e-9));
  }
}

JacobianCase expCase(std::mt19937& rng, double max_angle) {
  const Vec6 tau = randomTangent(rng, max_angle);
  Mat6 J;
  const Pose T = se3Exp(tau, &J);
  return {J,
          [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
            return se3Minus(se3Exp(tau + Vec6(d)), T);
          },
          "tau"};
}

TEST(Se3, ExpJacobian) {
  EXPECT_TRUE(checkJacobians("J_T_tau", [](std::mt19937& r) { return expCase(r, 3.0); }));
  // The series branch of Q (angles below 0.1 rad) and its switch-over.
  EXPECT_TRUE(checkJacobians("J_T_tau small", [](std::mt19937& r) { return expCase(r, 0.12); }));
}

TEST(Se3, LeftJacobianMovesPerturbationToTheLeft) {
  EXPECT_TRUE(checkJacobians("Jl", [](std::mt19937& rng) {
    const Vec6 tau = randomTangent(rng);
    const Pose T = se3Exp(tau);
    return JacobianCase{se3LeftJacobian(tau),
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return se3Log(se3Exp(tau + Vec6(d)) * T.inverse());
                        },
                        "tau"};
  }));
}

TEST(Se3, LogJacobian) {
  EXPECT_TRUE(checkJacobians("J_tau_T", [](std::mt19937& rng) {
    const Pose T = randomPose(rng);
    Mat6 J;
    const Vec6 tau = se3Log(T, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return se3Log(se3Plus(T, Vec6(d))) - tau;
                        },
                        "T"};
  }));
}

TEST(Se3, ComposeJacobians) {
  EXPECT_TRUE(checkJacobians("J_out_ab", [](std::mt19937& rng) {
    const Pose A = randomPose(rng);
    const Pose B = randomPose(rng);
    Mat6 J;
    const Pose C = se3Compose(A, B, &J, nullptr);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return se3Minus(se3Plus(A, Vec6(d)) * B, C);
                        },
                        "A, B"};
  }));
  EXPECT_TRUE(checkJacobians("J_out_bc", [](std::mt19937& rng) {
    const Pose A = randomPose(rng);
    const Pose B = randomPose(rng);
    Mat6 J;
    const Pose C = se3Compose(A, B, nullptr, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return se3Minus(A * se3Plus(B, Vec6(d)), C);
                        },
                        "A, B"};
  }));
}

TEST(Se3, InverseJacobian) {
  EXPECT_TRUE(checkJacobians("J_Tinv_T", [](std::mt19937& rng) {
    const Pose T = randomPose(rng);
    Mat6 J;
    const Pose Ti = se3Inverse(T, &J);
    return JacobianCase{J,
                        [=](const Eigen::VectorXd& d) -> Eigen::VectorXd {
                          return se3Minus(se3Plus(T, Vec6(d)).inverse(), Ti);
                        },
                        "T"};
  }));
  std::mt19937 rng(15);
  const Pose T = randomPose(rng);
  EXPECT_TRUE((se3Inverse(T) * T).matrix().isIdentity(1e-12));
}

TEST(Se3, ActJacobians) {
  EXPECT_TRUE(checkJacobians("J_p_T", [](std::mt19937& rng) {
    const Pose T = randomPose(rng);
    const Vec3 p = sarpd::testing::uniformVector(rng, 3, -0.5, 0.5);
    Mat36 J;
    const Vec3 q = se3Act(T, p, &J, nullptr);
    return JacobianCase{
        J, [=](const Eigen::VectorXd& d) -> Eigen::VectorXd { return se3Plus(T, Vec6(d)) * p - q; },
        "T, p"};
  }));
  EXPECT_TRUE(checkJacobians("J_p_p", [](std::mt19937& rng) {
    const Pose T = randomPose(rng);
    const Vec3 p = sarpd::testing::uniformVector(rng, 3, -0.5, 0.5);
    Mat3 J;
    const Vec3 q = se3Act(T, p, nullptr, &J);
    return JacobianCase{
        J, [=](const Eigen::VectorXd& d) -> Eigen::VectorXd { return T * (p + Vec3(d)) - q; },
        "T, p"};
  }));
}

TEST(Se3, PoseFromMatrixAndDistance) {
  Eigen::Matrix4d M = Eigen::Matrix4d::Identity();
  M.topLeftCorner<3, 3>() = Eigen::AngleAxisd(0.3, Vec3::UnitZ()).toRotationMatrix();
  M.topRightCorner<3, 1>() = Vec3(0.1, 0.2, 0.3);
  M(0, 0) += 1e-7;  // as read from a file with limited digits
  const Pose T = poseFromMatrix(M);
  EXPECT_TRUE(isRotation(T.linear(), 1e-12));
  const PoseDistance d = poseDistance(T, makePose(Mat3::Identity(), Vec3(0.1, 0.2, 0.7)));
  EXPECT_NEAR(d.translation, 0.4, 1e-12);
  EXPECT_NEAR(d.rotation, 0.3, 1e-6);
}

}  // namespace
}  // namespace sarpd::geometry
