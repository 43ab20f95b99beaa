#pragma once

// The one reusable finite-difference check for every analytic Jacobian in sarpd (manif style).
//
// A Jacobian J_out_in is checked through a "tangent map": a function of a small input
// perturbation delta (in the input's tangent space) that returns the output's change, already
// expressed in the output's tangent space (for a vector output, y(x + delta) - y(x); for a
// rotation output, Log(R(x)^T R(x (+) delta)), and so on). Its central difference must equal
// J_out_in. The same helper drives many random trials and reports the worst one.

#include <functional>
#include <random>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

namespace sarpd::testing {

using TangentMap = std::function<Eigen::VectorXd(const Eigen::VectorXd& delta)>;

struct JacobianCheckOptions {
  double step = 1e-6;      ///< central-difference step in the input tangent space
  double abs_tol = 1e-6;   ///< accepted |J - J_numeric| per entry ...
  double rel_tol = 1e-5;   ///< ... plus this fraction of the largest |J_numeric| entry
  int trials = 1000;       ///< random inputs per check
  std::uint32_t seed = 7;  ///< trials are reproducible
};

/// Central finite difference of a tangent map at delta = 0, for an input of dimension `input_dim`.
Eigen::MatrixXd numericJacobian(const TangentMap& tangent_map, Eigen::Index input_dim,
                                double step = 1e-6);

/// One trial: the analytic Jacobian and the tangent map it should match.
struct JacobianCase {
  Eigen::MatrixXd analytic;
  TangentMap tangent_map;
  std::string description;  ///< printed when the trial fails, e.g. the input values
};

/// Draws `options.trials` cases with `draw(rng)` and compares each analytic Jacobian with its
/// central difference. Fails with the worst trial's matrices when any entry is off.
::testing::AssertionResult checkJacobians(const std::string& name,
                                          const std::function<JacobianCase(std::mt19937&)>& draw,
                                          const JacobianCheckOptions& options = {});

/// Helpers for drawing random inputs.
Eigen::VectorXd uniformVector(std::mt19937& rng, Eigen::Index n, double lo, double hi);

}  // namespace sarpd::testing
