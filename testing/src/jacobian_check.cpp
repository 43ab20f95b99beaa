#include <sstream>

#include <sarpd/testing/jacobian_check.hpp>

namespace sarpd::testing {

Eigen::MatrixXd numericJacobian(const TangentMap& tangent_map, Eigen::Index input_dim,
                                double step) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(input_dim);
  const Eigen::Index output_dim = tangent_map(zero).size();
  Eigen::MatrixXd J(output_dim, input_dim);
  for (Eigen::Index i = 0; i < input_dim; ++i) {
    Eigen::VectorXd delta = zero;
    delta[i] = step;
    const Eigen::VectorXd plus = tangent_map(delta);
    delta[i] = -step;
    const Eigen::VectorXd minus = tangent_map(delta);
    J.col(i) = (plus - minus) / (2.0 * step);
  }
  return J;
}

::testing::AssertionResult checkJacobians(const std::string& name,
                                          const std::function<JacobianCase(std::mt19937&)>& draw,
                                          const JacobianCheckOptions& options) {
  std::mt19937 rng(options.seed);
  double worst_excess = 0.0;
  int failures = 0;
  std::string worst_report;
  for (int trial = 0; trial < options.trials; ++trial) {
    const JacobianCase c = draw(rng);
    const Eigen::MatrixXd numeric = numericJacobian(c.tangent_map, c.analytic.cols(), options.step);
    if (numeric.rows() != c.analytic.rows()) {
      return ::testing::AssertionFailure()
             << name << ": analytic Jacobian is " << c.analytic.rows() << "x" << c.analytic.cols()
             << " but the tangent map has " << numeric.rows() << " outputs";
    }
    const double scale = numeric.cwiseAbs().maxCoeff();
    const double tol = options.abs_tol + options.rel_tol * scale;
    const double err = (c.analytic - numeric).cwiseAbs().maxCoeff();
    if (!(err <= tol)) {  // also catches NaN
      ++failures;
      const double excess = std::isfinite(err) ? err / tol : 1e300;
      if (excess > worst_excess) {
        worst_excess = excess;
        std::ostringstream os;
        os << "trial " << trial << " (" << c.description << "): max |error| " << err
           << " > tolerance " << tol << "\nanalytic:\n"
           << c.analytic << "\nnumeric:\n"
           << numeric;
        worst_report = os.str();
      }
    }
  }
  if (failures == 0) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << name << ": " << failures << " of " << options.trials
                                       << " trials off; worst " << worst_report;
}

Eigen::VectorXd uniformVector(std::mt19937& rng, Eigen::Index n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i)
    v[i] = u(rng);
  return v;
}

}  // namespace sarpd::testing
