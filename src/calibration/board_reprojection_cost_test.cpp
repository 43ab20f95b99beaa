// The analytic Jacobians of eq. 9's cost against finite differences (the project's one helper).

#include "board_reprojection_cost.hpp"

#include <array>

#include <gtest/gtest.h>

#include <sarpd/geometry/se3.hpp>
#include <sarpd/testing/jacobian_check.hpp>

#include "calibration_test_util.hpp"

namespace sarpd::calibration::detail {
namespace {

TEST(BoardReprojectionCost, JacobiansMatchFiniteDifferencesOverRandomTrials) {
  const testing::SyntheticCapture s = testing::syntheticCapture(30, 0.0, 11);
  for (int block = 0; block < 3; ++block) {
    const auto draw = [&](std::mt19937& rng) {
      const std::size_t image = rng() % s.observations.size();
      const geometry::Vec3 corner(static_cast<double>(rng() % 8), static_cast<double>(rng() % 5),
                                  0.0);
      const auto cost = std::make_shared<BoardReprojectionCost>(
          s.camera, s.T_cam_base_true, s.observations[image].T_base_link, s.T_link_board_true,
          corner, geometry::Vec2(300, 200));
      // Perturbations up to 0.05 (m, rad) from the references, and a square near the truth.
      const Eigen::VectorXd x = sarpd::testing::uniformVector(rng, 13, -0.05, 0.05);
      auto parameters = std::make_shared<std::array<double, 13>>();
      for (int i = 0; i < 12; ++i)
        (*parameters)[static_cast<std::size_t>(i)] = 0.1 * x(i);
      (*parameters)[12] = s.square_true * (1.0 + x(12));
      const auto evaluate = [cost, parameters](const Eigen::VectorXd& delta, int which,
                                               Eigen::MatrixXd* J) {
        std::array<double, 13> p = *parameters;
        const int offset = which == 0 ? 0 : which == 1 ? 6 : 12;
        for (Eigen::Index i = 0; i < delta.size(); ++i)
          p[static_cast<std::size_t>(offset + i)] += delta(i);
        const std::array<const double*, 3> blocks{p.data(), p.data() + 6, p.data() + 12};
        Eigen::Matrix<double, 2, 6, Eigen::RowMajor> J0;
        Eigen::Matrix<double, 2, 6, Eigen::RowMajor> J1;
        Eigen::Matrix<double, 2, 1> J2;
        std::array<double*, 3> jacobians{J0.data(), J1.data(), J2.data()};
        Eigen::Vector2d r;
        EXPECT_TRUE(cost->Evaluate(blocks.data(), r.data(), jacobians.data()));
        if (J != nullptr)
          *J = which == 0   ? Eigen::MatrixXd(J0)
               : which == 1 ? Eigen::MatrixXd(J1)
                            : Eigen::MatrixXd(J2);
        return r;
      };
      const Eigen::Index dim = block == 2 ? 1 : 6;
      Eigen::MatrixXd analytic;
      const Eigen::VectorXd r0 = evaluate(Eigen::VectorXd::Zero(dim), block, &analytic);
      return sarpd::testing::JacobianCase{
          analytic,
          [evaluate, r0, block](const Eigen::VectorXd& delta) -> Eigen::VectorXd {
            return evaluate(delta, block, nullptr) - r0;
          },
          "image " + std::to_string(image)};
    };
    sarpd::testing::JacobianCheckOptions options;
    options.trials = 200;
    options.abs_tol = 1e-4;  // pixels per metre or radian: entries of order 1e4
    options.step = 1e-7;
    EXPECT_TRUE(sarpd::testing::checkJacobians(block == 0   ? "J_uv_handeye"
                                               : block == 1 ? "J_uv_mount"
                                                            : "J_uv_square",
                                               draw, options));
  }
}

TEST(BoardReprojectionCost, ZeroPerturbationIsTheReferencePose) {
  geometry::Vec6 tau;
  tau << 0.01, -0.02, 0.03, 0.1, 0.2, -0.3;
  const geometry::Pose T0 = geometry::se3Exp(tau);
  const std::array<double, 6> zero{};
  EXPECT_TRUE(perturbed(T0, zero.data()).isApprox(T0, 1e-15));
}

}  // namespace
}  // namespace sarpd::calibration::detail
