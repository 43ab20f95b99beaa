#include <gtest/gtest.h>

#include <sarpd/testing/jacobian_check.hpp>

namespace sarpd::testing {
namespace {

// The helper must pass a correct Jacobian and, just as important, fail a wrong one.
JacobianCase sinCase(std::mt19937& rng, bool correct) {
  const Eigen::VectorXd x = uniformVector(rng, 2, -3.0, 3.0);
  JacobianCase c;
  c.analytic = Eigen::MatrixXd(1, 2);
  c.analytic << std::cos(x[0]) * x[1], std::sin(x[0]);
  if (!correct) c.analytic(0, 1) += 1e-3;
  c.tangent_map = [x](const Eigen::VectorXd& d) {
    Eigen::VectorXd y(1);
    y[0] = std::sin(x[0] + d[0]) * (x[1] + d[1]) - std::sin(x[0]) * x[1];
    return y;
  };
  c.description = "x = sin-product";
  return c;
}

TEST(JacobianCheck, AcceptsCorrectJacobian) {
  EXPECT_TRUE(checkJacobians("sin product", [](std::mt19937& r) { return sinCase(r, true); }));
}

TEST(JacobianCheck, RejectsWrongJacobian) {
  const auto result =
      checkJacobians("sin product", [](std::mt19937& r) { return sinCase(r, false); });
  EXPECT_FALSE(result);
  EXPECT_NE(std::string(result.message()).find("1000 of 1000 trials off"), std::string::npos);
}

TEST(JacobianCheck, RejectsWrongShape) {
  const auto result = checkJacobians("shape", [](std::mt19937& r) {
    JacobianCase c = sinCase(r, true);
    c.analytic = Eigen::MatrixXd::Zero(2, 2);
    return c;
  });
  EXPECT_FALSE(result);
}

}  // namespace
}  // namespace sarpd::testing
